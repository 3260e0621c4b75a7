"""A run's folder: what is written where, atomically, and how it is read back.

::

    <out>/config.json                  resolved configuration, its hash, versions, git revision, seeds,
                                       host CPUs, executor and workers
    <out>/.lock                        held by the run's process while it runs (lancar_bench.run_lock)
    <out>/agents/<method>__<backbone>__s<seed>/   one trained agent (model, curve, config with timing)
    <out>/cells/<case>__<method>__<backbone>__s<seed>.csv   the episodes of one evaluation cell
    <out>/cells/<...>.timing.json      that cell's wall time, env steps/s and host
    <out>/failed.json                  the tasks that failed in the last pass, with their errors
    <out>/episodes.csv (+ .parquet)    every episode, one row each
    <out>/table.tex, table.md, summary.md, training_curves.png, figures/

Every cell file and agent folder is written under a temporary name and renamed when complete,
so a run killed at any moment leaves only whole cells; ``--resume`` deletes the leftovers.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

import pandas as pd

from lancar_bench.atomic import atomic_folder, write_text_atomic
from lancar_bench.errors import LancarError
from lancar_bench.layout import (
    AGENTS_DIR,
    CELLS_DIR,
    CONFIG_FILE,
    EPISODE_COLUMNS,
    EPISODES_FILE,
    EPISODES_PARQUET,
    FAILED_FILE,
    LOCK_FILE,
    TIMING_SUFFIX,
    TRANSLATIONS_FILE,
)
from lancar_bench.matrix import EvalCell, RunConfig, TrainCell

HIDDEN_OK = (LOCK_FILE,)
"""Entries a new run's folder may already hold (the lock is taken before the folder is checked)."""


def read_folder(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` by relative POSIX path (an agent, to send to a worker)."""
    folder = Path(folder)
    return {
        path.relative_to(folder).as_posix(): path.read_bytes()
        for path in sorted(folder.rglob("*"))
        if path.is_file()
    }


def write_folder(folder: Path, files: dict[str, bytes]) -> Path:
    """Recreate what :func:`read_folder` read, into the new folder ``folder``; return it."""
    folder = Path(folder)
    for name, data in files.items():
        target = folder / name
        if folder.resolve() not in target.resolve().parents:
            raise LancarError(f"refusing to write {name!r} outside {folder}")
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def config_from_record(record: dict[str, Any]) -> RunConfig:
    """The :class:`RunConfig` a saved ``config.json`` holds."""
    return RunConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in record["config"].items()})


class RunStore:
    """The folder of one run."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self.agents = self.root / AGENTS_DIR
        self.cells = self.root / CELLS_DIR

    # ------------------------------------------------------------------ configuration
    def check(self, config: RunConfig, resume: bool) -> bool:
        """Whether ``--resume`` continues a saved run of the same configuration; writes nothing.

        A new run needs an empty or missing folder; a resumed one the same configuration hash.
        """
        existing = self.root / CONFIG_FILE
        if existing.is_file():
            if not resume:
                raise LancarError(
                    f"{self.root} already holds a run; use --resume to continue it, or a new --out"
                )
            saved = config_from_record(json.loads(existing.read_text()))
            if saved.config_hash != config.config_hash:
                raise LancarError(
                    f"cannot resume {self.root}: it was made with a different configuration ("
                    + "; ".join(config.differences(saved))
                    + ")"
                )
            return True
        if self.root.exists() and any(p.name not in HIDDEN_OK for p in self.root.iterdir()) and not resume:
            raise LancarError(f"{self.root} exists and is not empty; choose a new --out")
        return False

    def begin(self, record: dict[str, Any]) -> None:
        """Write a new run's ``config.json`` (after :meth:`check` said it is new)."""
        self.root.mkdir(parents=True, exist_ok=True)
        write_text_atomic(self.root / CONFIG_FILE, json.dumps(record, indent=2))

    def read_record(self) -> dict[str, Any]:
        """The saved ``config.json``."""
        path = self.root / CONFIG_FILE
        if not path.is_file():
            raise LancarError(f"{self.root}: no {CONFIG_FILE}; not a lancar-bench run folder")
        return json.loads(path.read_text())

    def clean_partials(self) -> None:
        """Delete what a killed run left half-written (temporary names only)."""
        for folder in (self.agents, self.cells, self.root):
            if not folder.is_dir():
                continue
            for leftover in folder.glob(".*"):
                if ".partial-" in leftover.name or leftover.name.endswith(".tmp"):
                    shutil.rmtree(leftover, ignore_errors=True) if leftover.is_dir() else leftover.unlink(
                        missing_ok=True
                    )

    # ------------------------------------------------------------------ cells
    def agent_dir(self, cell: TrainCell) -> Path:
        """Folder of one trained agent."""
        return self.agents / cell.key

    def agent_done(self, cell: TrainCell) -> bool:
        """Whether the agent finished training (its folder only appears complete)."""
        return (self.agent_dir(cell) / CONFIG_FILE).is_file()

    def commit_agent(self, cell: TrainCell, files: dict[str, bytes]) -> None:
        """Write one trained agent's folder atomically (a temporary folder, then a rename)."""
        with atomic_folder(self.agent_dir(cell)) as partial:
            write_folder(partial, files)
            for path in (partial, *partial.rglob("*")):
                os.chmod(path, 0o755 if path.is_dir() else 0o644)

    def cell_path(self, cell: EvalCell) -> Path:
        """CSV of one evaluation cell."""
        return self.cells / f"{cell.key}.csv"

    def cell_done(self, cell: EvalCell) -> bool:
        """Whether the evaluation cell is committed."""
        return self.cell_path(cell).is_file()

    def commit_cell(
        self, cell: EvalCell, rows: list[dict[str, Any]], timing: dict[str, Any] | None = None
    ) -> None:
        """Write one evaluation cell atomically (its timing first: the CSV marks the cell done)."""
        if timing is not None:
            write_text_atomic(self.cell_timing_path(cell), json.dumps(timing, indent=2))
        frame = pd.DataFrame(rows, columns=list(EPISODE_COLUMNS))
        write_text_atomic(self.cell_path(cell), frame.to_csv(index=False))

    def cell_timing_path(self, cell: EvalCell) -> Path:
        """The timing record of one evaluation cell."""
        return self.cells / f"{cell.key}{TIMING_SUFFIX}"

    def record_failures(self, failures: dict[str, str]) -> None:
        """``failed.json``: the tasks that failed in this pass (removed when none did)."""
        path = self.root / FAILED_FILE
        if failures:
            write_text_atomic(path, json.dumps(dict(sorted(failures.items())), indent=2))
        else:
            path.unlink(missing_ok=True)

    def read_failures(self) -> dict[str, str]:
        """What ``failed.json`` holds (empty without one)."""
        path = self.root / FAILED_FILE
        return json.loads(path.read_text()) if path.is_file() else {}

    # ------------------------------------------------------------------ translations
    def read_translations(self) -> dict[str, Any] | None:
        """What ``translations.json`` holds (None before the run wrote one)."""
        path = self.root / TRANSLATIONS_FILE
        return json.loads(path.read_text()) if path.is_file() else None

    def write_translations(self, record: dict[str, Any]) -> None:
        """Write ``translations.json`` atomically."""
        write_text_atomic(self.root / TRANSLATIONS_FILE, json.dumps(record, indent=2, ensure_ascii=False))

    # ------------------------------------------------------------------ results
    def episodes(self) -> pd.DataFrame:
        """Every committed episode, in a stable order."""
        files = sorted(self.cells.glob("*.csv")) if self.cells.is_dir() else []
        if not files:
            raise LancarError(f"{self.root}: no evaluation cells yet")
        frame = pd.concat(
            [pd.read_csv(f, keep_default_na=False, na_values=[""]) for f in files], ignore_index=True
        )
        return frame.sort_values(
            ["method", "backbone", "seed", "case", "episode"], kind="stable"
        ).reset_index(drop=True)

    def write_episodes(self) -> pd.DataFrame:
        """Merge the cells into ``episodes.csv`` (and parquet where pyarrow is installed)."""
        frame = self.episodes()
        write_text_atomic(self.root / EPISODES_FILE, frame.to_csv(index=False))
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            return frame
        frame.to_parquet(self.root / EPISODES_PARQUET, index=False)
        return frame
