"""Episodic return of the open-loop walk (zero action) over full 5000-step episodes.

Usage::

    python benchmarks/open_loop_return.py [--seeds 4] [--steps 5000] [--terrain key=value ...]

Prints one line per seed and a median, for comparison with spot-mini-mini's open-loop walk
(about 27,000 over 5000 steps) and the paper's Table III (30-41 x 10^3 for ARS).
"""

from __future__ import annotations

import argparse
import statistics

from lancar_bench.rollout import parse_terrain_assignments, rollout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--terrain", action="append", default=[], help="key=value, repeatable")
    args = parser.parse_args()
    terrain = parse_terrain_assignments(args.terrain)
    returns = []
    for seed in range(args.seeds):
        summary, _ = rollout(terrain, steps=args.steps, seed=seed)
        returns.append(summary.episode_return)
        print(
            f"seed={seed} steps={summary.steps} return={summary.episode_return:.0f} "
            f"distance={summary.distance:.2f} drift={summary.drift:.2f} fell={summary.fell}"
        )
    print(f"terrain={terrain.as_dict()} median_return={statistics.median(returns):.0f}")


if __name__ == "__main__":
    main()
