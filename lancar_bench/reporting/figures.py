"""Training-curve figures (matplotlib, headless), like the paper's training-curve figure."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from lancar_bench.labels import BACKBONES, METHODS, backbone_label, method_label, ordered
from lancar_bench.layout import CURVE_FILE, EVALUATION_CURVE_FILE
from lancar_bench.matrix import TrainCell
from lancar_bench.reporting.inputs import normalise_results
from lancar_bench.reporting.statistics import (
    TERRAIN_AGGREGATES,
    aggregate_interval,
    aggregate_score,
    evaluation_means,
    mean_curve,
    mean_evaluation_curve,
    score_matrix,
)
from lancar_bench.reporting.tables import case_groups


def load_curves(agents_dir: Path) -> pd.DataFrame:
    """Every agent's training curve, with method, backbone and seed columns."""
    return _agent_tables(agents_dir, CURVE_FILE)


def load_evaluation_curves(agents_dir: Path) -> pd.DataFrame:
    """Every agent's evaluation curve (``evaluation_curve.csv``), with method, backbone and seed columns."""
    return _agent_tables(agents_dir, EVALUATION_CURVE_FILE)


def _agent_tables(agents_dir: Path, name: str) -> pd.DataFrame:
    frames = []
    for folder in sorted(Path(agents_dir).glob("*__*__s*")):
        table = folder / name
        agent = TrainCell.from_key(folder.name)
        if agent is None or not table.is_file():
            continue
        frame = pd.read_csv(table)
        frames.append(frame.assign(method=agent.method, backbone=agent.backbone, seed=agent.seed))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def _mean_line(ax, x: pd.Series, mean: pd.Series, spread: pd.Series, seeds: int, method: str) -> None:
    """A method's mean over seeds, with a band of ±1 standard deviation when there are several."""
    label = method_label(method) + (f" ({seeds} seeds)" if seeds > 1 else "")
    (line,) = ax.plot(x.to_numpy(), mean.to_numpy(), label=label, linewidth=1.4)
    if seeds > 1:
        ax.fill_between(
            x.to_numpy(),
            (mean - spread).to_numpy(),
            (mean + spread).to_numpy(),
            color=line.get_color(),
            alpha=0.2,
        )


def _backbone_panels(backbones: list[str], rows: int = 1):
    """Headless pyplot, and a figure of ``rows`` × one panel per backbone (``axes[row][column]``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(
        rows, len(backbones), figsize=(4.5 * len(backbones), 3.4 * rows), squeeze=False
    )
    return plt, figure, axes


def _save(plt, figure, path: Path) -> Path:
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def plot_training_curves(curves: pd.DataFrame, out_dir: Path) -> list[Path]:
    """``training_curves.png`` (a panel per backbone, a line per method) and per-seed figures.

    ``figures/`` gets one PNG per (backbone, method) with a line per seed.

    With several seeds a method's line is the mean over seeds and its band spans ±1 standard
    deviation over seeds at each logged step.
    """
    if curves.empty:
        return []
    out_dir = Path(out_dir)
    (out_dir / "figures").mkdir(parents=True, exist_ok=True)
    written = []
    backbones = ordered(BACKBONES, curves.backbone)
    methods = ordered(METHODS, curves.method)
    plt, figure, axes = _backbone_panels(backbones)
    for column, backbone in enumerate(backbones):
        ax = axes[0][column]
        for method in methods:
            part = curves[(curves.backbone == backbone) & (curves.method == method)].dropna(
                subset=["mean_episode_reward"]
            )
            if part.empty:
                continue
            averaged = mean_curve(part)
            steps = pd.Series(averaged.index, index=averaged.index)
            _mean_line(ax, steps, averaged["mean"], averaged["std"], part.seed.nunique(), method)
            written.append(_per_seed_figure(plt, part, backbone, method, out_dir))
        ax.set(title=backbone_label(backbone), xlabel="environment steps")
        if column == 0:
            ax.set_ylabel("mean episode reward")
        ax.legend(fontsize=7)
    if curves.seed.nunique() > 1:
        figure.suptitle("mean over seeds, band ±1 std", fontsize=8)
    return [_save(plt, figure, out_dir / "training_curves.png"), *written]


def plot_evaluation_curves(points: pd.DataFrame, out_dir: Path) -> list[Path]:
    """``evaluation_curves.png``: the policy's own return during training, a panel per backbone.

    A line per method: the mean over seeds of the policy's return on the training terrains at each
    point of its evaluation curve (:mod:`lancar_bench.evaluation_curve`), band ±1 std over seeds.
    The top row aggregates a point's terrains by their mean, the bottom row by their IQM, which one
    terrain's swing cannot move alone (``summary.md`` reads the plateau on both).
    """
    if points.empty:
        return []
    backbones = ordered(BACKBONES, points.backbone)
    plt, figure, axes = _backbone_panels(backbones, rows=len(TERRAIN_AGGREGATES))
    for row, (aggregate, label) in enumerate(TERRAIN_AGGREGATES.items()):
        for column, backbone in enumerate(backbones):
            ax = axes[row][column]
            for method in ordered(METHODS, points.method):
                part = points[(points.backbone == backbone) & (points.method == method)]
                if part.empty:
                    continue
                mean = mean_evaluation_curve(evaluation_means(part, over_terrains=aggregate))
                _mean_line(ax, mean["step"], mean["reward"], mean["std"], part.seed.nunique(), method)
            end = points[points.backbone == backbone].step.max()
            ax.axvline(0.8 * end, color="grey", linewidth=0.6, linestyle=":")
            title = f"{backbone_label(backbone)}: {label} over training terrains"
            ax.set(title=title, xlabel="environment steps")
            if column == 0:
                ax.set_ylabel("policy's return")
            ax.legend(fontsize=7)
    figure.suptitle("the policy itself during training: mean over seeds, ±1 std; dotted: 80%", fontsize=8)
    return [_save(plt, figure, Path(out_dir) / "evaluation_curves.png")]


def _per_seed_figure(plt, part: pd.DataFrame, backbone: str, method: str, out_dir: Path) -> Path:
    single, single_ax = plt.subplots(figsize=(5, 3.2))
    for seed, run in part.groupby("seed"):
        single_ax.plot(run.step, run.mean_episode_reward, label=f"seed {seed}")
    single_ax.set(
        title=f"{backbone_label(backbone)} / {method_label(method)}",
        xlabel="environment steps",
        ylabel="mean episode reward",
    )
    single_ax.legend(fontsize=7)
    return _save(plt, single, out_dir / "figures" / f"training_curve__{backbone}__{method}.png")


def plot_aggregates(episodes: pd.DataFrame, out_dir: Path) -> list[Path]:
    """``aggregates.png``: each method's aggregate score per context level with its 95% interval.

    One panel per backbone; intervals from the stratified bootstrap over training seeds
    (:mod:`lancar_bench.reporting.statistics`).
    """
    if episodes.empty or "seed" not in episodes.columns:
        return []
    data = normalise_results(episodes)
    backbones = ordered(BACKBONES, data.backbone)
    methods = ordered(METHODS, data.method)
    groups = case_groups(data)
    plt, figure, axes = _backbone_panels(backbones)
    for column, backbone in enumerate(backbones):
        ax = axes[0][column]
        for offset, (label, cases) in enumerate(groups):
            xs, ys, errors = [], [], [[], []]
            for index, method in enumerate(methods):
                scores = score_matrix(data, method, backbone, cases)
                if scores is None:
                    continue
                value = aggregate_score(scores)
                low, high = aggregate_interval(scores) or (value, value)
                xs.append(index + (offset - (len(groups) - 1) / 2) * 0.2)
                ys.append(value)
                errors[0].append(value - low)
                errors[1].append(high - value)
            ax.errorbar(xs, ys, yerr=errors, fmt="o", capsize=3, label=label)
        ax.set_xticks(range(len(methods)), [method_label(m) for m in methods], rotation=20, fontsize=7)
        ax.set(
            title=backbone_label(backbone), ylabel="aggregate score (mean reward)" if column == 0 else None
        )
        ax.legend(fontsize=7)
    figure.suptitle(
        f"mean over cases and {data.seed.nunique()} seed(s); bars: 95% stratified bootstrap CI", fontsize=8
    )
    return [_save(plt, figure, Path(out_dir) / "aggregates.png")]
