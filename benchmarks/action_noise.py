"""How the open-loop trot tolerates noisy actions, with and without the action filter.

Usage::

    python benchmarks/action_noise.py [--seeds 3] [--steps 500]

For each action-filter factor and each noise level, Gaussian white noise is added to the zero
action every step; prints the mean 500-step return (paper reward) and the falls over the seeds.
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool

import numpy as np

FILTERS = (1.0, 0.35, 0.2)
SIGMAS = (0.0, 0.1, 0.3)


def measure(job: tuple[float, int, int]) -> tuple[float, list[str]]:
    from lancar_bench.envs.quadruped import QuadrupedEnv

    action_filter, seeds, steps = job
    env = QuadrupedEnv(action_filter=action_filter)
    cells = []
    for sigma in SIGMAS:
        returns, falls = [], 0
        for seed in range(seeds):
            rng = np.random.default_rng(seed)
            env.reset(seed=seed)
            total = 0.0
            for _ in range(steps):
                _, reward, terminated, _, _ = env.step(np.clip(rng.normal(0.0, sigma, 14), -1, 1))
                total += reward
                if terminated:
                    falls += 1
                    break
            returns.append(total)
        cells.append(f"sigma={sigma}: return {np.mean(returns):.0f}, falls {falls}/{seeds}")
    env.close()
    return action_filter, cells


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=500)
    args = parser.parse_args()
    with Pool(2) as pool:
        for action_filter, cells in pool.map(measure, [(f, args.seeds, args.steps) for f in FILTERS]):
            print(f"action_filter={action_filter}: " + "; ".join(cells))


if __name__ == "__main__":
    main()
