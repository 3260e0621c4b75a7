"""Where does ARS stop improving on this env? Last-fifth gains of training curves at several budgets.

Usage::

    lancar-bench train --backbone ars --method embedding --preset standard --train-steps 960000 \\
        --seed 100 --out results/plateau/embedding__ars__s100          # ~28 min on one core
    python benchmarks/ars_plateau.py results/plateau/embedding__ars__s100 [--run results/reference]

For a budget T, the gain is ``lancar_bench.reporting.statistics.last_fifth_gain`` of the curve cut at T: the
mean training reward over the last tenth of the steps against the tenth that ends at 80%. A
plateau is a gain under 2%. With ``--run``, the run's agents' curves (the mean over seeds per
method) are drawn beside the long one and their gains printed. Writes ``plateau.png`` next to the
long agent's folder.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from lancar_bench.reporting.figures import load_curves
from lancar_bench.reporting.statistics import last_fifth_gain, mean_curve

BUDGETS = (192_000, 320_000, 400_000, 480_000, 640_000, 800_000, 960_000)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("agent", type=Path, help="A trained agent's folder with a long training curve.")
    parser.add_argument("--run", type=Path, default=None, help="A run folder whose curves to compare.")
    args = parser.parse_args()
    long = pd.read_csv(args.agent / "training_curve.csv")
    print(f"{args.agent.name}: {int(long.step.max())} steps")
    print("| budget | last-fifth gain | mean training reward over the last tenth |")
    print("|---|---|---|")
    for budget in BUDGETS:
        part = long[long.step <= budget]
        if part.step.max() < 0.95 * budget:
            continue
        gain = last_fifth_gain(part)
        late = part[part.step > 0.9 * part.step.max()].mean_episode_reward.mean()
        print(f"| {budget:,} | {gain:+.1f}% | {late:.1f} |")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots(figsize=(6.5, 3.6))
    ax.plot(
        long.step, long.mean_episode_reward, color="black", linewidth=1.2, label=f"{args.agent.name} (1 seed)"
    )
    if args.run is not None:
        curves = load_curves(args.run / "agents")
        for method, part in curves[curves.backbone == "ars"].groupby("method"):
            mean = mean_curve(part)["mean"]
            seeds = part.seed.nunique()
            ax.plot(
                mean.index, mean.to_numpy(), linewidth=1.0, label=f"{args.run.name}: {method} ({seeds} seeds)"
            )
            print(f"{args.run.name} {method} ({seeds} seeds): last-fifth gain {last_fifth_gain(part):+.1f}%")
    ax.set(xlabel="environment steps", ylabel="mean training episode reward", title="ARS on lancar-paper")
    ax.legend(fontsize=7)
    figure.tight_layout()
    path = args.agent.parent / "plateau.png"
    figure.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
