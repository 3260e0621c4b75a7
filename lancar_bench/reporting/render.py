"""Writing a run's tables, summary and figures from its saved results."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from lancar_bench.atomic import write_text_atomic
from lancar_bench.errors import LancarError
from lancar_bench.layout import EPISODES_FILE
from lancar_bench.reporting.figures import (
    load_curves,
    load_evaluation_curves,
    plot_aggregates,
    plot_evaluation_curves,
    plot_training_curves,
)
from lancar_bench.reporting.summary import summary_markdown
from lancar_bench.reporting.tables import Results, to_latex, to_markdown
from lancar_bench.store import RunStore


def write_tables(
    frame: pd.DataFrame | Results,
    out_dir: Path,
    curves: pd.DataFrame | None = None,
    evaluation_curves: pd.DataFrame | None = None,
) -> list[Path]:
    """``table.tex``, ``table.md`` and ``summary.md`` for a results table (and its agents' curves)."""
    out_dir = Path(out_dir)
    results = Results.of(frame)  # aggregated once for all three
    outputs = {
        "table.tex": to_latex(results),
        "table.md": to_markdown(results),
        "summary.md": summary_markdown(results, curves, evaluation_curves),
    }
    for name, text in outputs.items():
        write_text_atomic(out_dir / name, text)
    return [out_dir / name for name in outputs]


def render_run(root: Path) -> tuple[list[Path], pd.DataFrame]:
    """Re-render everything of a run folder from its cells and agents; return the files and episodes."""
    store = RunStore(Path(root))
    store.read_record()
    episodes = store.write_episodes()
    curves, evaluation_curves = load_curves(store.agents), load_evaluation_curves(store.agents)
    written = [store.root / EPISODES_FILE, *write_tables(episodes, store.root, curves, evaluation_curves)]
    written += plot_training_curves(curves, store.root)
    written += plot_evaluation_curves(evaluation_curves, store.root)
    written += plot_aggregates(episodes, store.root)
    return written, episodes


def render_from_csv(path: Path, out_dir: Path) -> list[Path]:
    """Tables and summary from any long table with method, backbone, case, mean_episodic_reward."""
    path = Path(path)
    try:
        frame = pd.read_csv(path)
    except FileNotFoundError:
        raise LancarError(f"no such file: {path}") from None
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as error:
        raise LancarError(f"{path}: not a CSV table ({error})") from None
    return write_tables(Results.of(frame, source=str(path)), out_dir)
