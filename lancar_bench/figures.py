"""Training-curve figures (matplotlib, headless), like the paper's training-curve figure."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from lancar_bench.report import BACKBONE_ORDER, METHOD_LABELS, METHOD_ORDER


def load_curves(agents_dir: Path) -> pd.DataFrame:
    """Every agent's training curve, with method, backbone and seed columns."""
    frames = []
    for folder in sorted(Path(agents_dir).glob("*__*__s*")):
        curve = folder / "training_curve.csv"
        if not curve.is_file():
            continue
        method, backbone, seed = folder.name.split("__")
        frame = pd.read_csv(curve)
        frames.append(frame.assign(method=method, backbone=backbone, seed=int(seed[1:])))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()


def plot_training_curves(curves: pd.DataFrame, out_dir: Path) -> list[Path]:
    """One PNG per (backbone, method) under ``figures/``, and ``training_curves.png`` with them all."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if curves.empty:
        return []
    out_dir = Path(out_dir)
    (out_dir / "figures").mkdir(parents=True, exist_ok=True)
    written = []
    backbones = [b for b in BACKBONE_ORDER if b in set(curves.backbone)] + sorted(
        set(curves.backbone) - set(BACKBONE_ORDER)
    )
    methods = [m for m in METHOD_ORDER if m in set(curves.method)] + sorted(
        set(curves.method) - set(METHOD_ORDER)
    )
    figure, axes = plt.subplots(1, len(backbones), figsize=(4 * len(backbones), 3.2), squeeze=False)
    for column, backbone in enumerate(backbones):
        ax = axes[0][column]
        for method in methods:
            part = curves[(curves.backbone == backbone) & (curves.method == method)].dropna(
                subset=["mean_episode_reward"]
            )
            if part.empty:
                continue
            for seed, run in part.groupby("seed"):
                label = METHOD_LABELS.get(method, method) if seed == part.seed.min() else None
                ax.plot(run.step, run.mean_episode_reward, label=label, linewidth=1.2)
            single, single_ax = plt.subplots(figsize=(5, 3.2))
            for seed, run in part.groupby("seed"):
                single_ax.plot(run.step, run.mean_episode_reward, label=f"seed {seed}")
            single_ax.set(
                title=f"{backbone.upper()} / {METHOD_LABELS.get(method, method)}",
                xlabel="environment steps",
                ylabel="mean episode reward",
            )
            single_ax.legend(fontsize=7)
            single.tight_layout()
            path = out_dir / "figures" / f"training_curve__{backbone}__{method}.png"
            single.savefig(path, dpi=110)
            plt.close(single)
            written.append(path)
        ax.set(title=backbone.upper(), xlabel="environment steps")
        if column == 0:
            ax.set_ylabel("mean episode reward")
        ax.legend(fontsize=7)
    figure.tight_layout()
    combined = out_dir / "training_curves.png"
    figure.savefig(combined, dpi=110)
    plt.close(figure)
    return [combined, *written]
