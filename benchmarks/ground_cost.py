"""What ground made of patches, and rough ground, cost the env against the paper's flat plane.

Usage::

    python benchmarks/ground_cost.py [--steps 1500] [--rounds 5]

One env per kind of ground, all in this process, interleaved round by round (machine noise hits
them alike); each round walks ``--steps`` open-loop steps from reset seed 0 and times them. Kinds:
``plane`` (one flat terrain: the paper's ground, PyBullet's plane), ``patches`` (concrete then ice
at 0.7 m, two boxes), ``rough 2 cm`` and ``rough 5 cm`` (the same two patches, the second a height
field of that amplitude). Prints env steps per second (median over rounds) and the ratio to
``plane``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from lancar_bench.envs.quadruped import QuadrupedEnv

CONCRETE = {"lateral_friction": 0.75, "stiffness": 0.95, "damping": 0.03}
ICE = {"lateral_friction": 0.05, "stiffness": 0.9, "damping": 0.02}
GROUNDS = {
    "plane": CONCRETE,
    "patches": [{"from": 0, **CONCRETE}, {"from": 0.7, **ICE}],
    "rough 2 cm": [{"from": 0, **CONCRETE}, {"from": 0.7, **CONCRETE, "roughness": 2.0}],
    "rough 5 cm": [{"from": 0, **CONCRETE}, {"from": 0.7, **CONCRETE, "roughness": 5.0}],
}


def walk(env: QuadrupedEnv, ground, steps: int) -> float:
    """Seconds for ``steps`` open-loop steps after a reset onto ``ground`` (reset not timed)."""
    env.reset(seed=0, options={"terrain": ground})
    zero = np.zeros(14, np.float32)
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, _, _ = env.step(zero)
        if terminated:
            env.reset(seed=0, options={"terrain": ground})
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    envs = {name: QuadrupedEnv() for name in GROUNDS}
    times: dict[str, list[float]] = {name: [] for name in GROUNDS}
    for _ in range(args.rounds):
        for name, ground in GROUNDS.items():
            times[name].append(walk(envs[name], ground, args.steps))
    plane = args.steps / statistics.median(times["plane"])
    print("| ground | env steps/s (median) | ratio to plane |")
    print("|---|---|---|")
    for name in GROUNDS:
        rate = args.steps / statistics.median(times[name])
        print(f"| {name} | {rate:.0f} | {rate / plane:.2f} |")
    for env in envs.values():
        env.close()


if __name__ == "__main__":
    main()
