"""What each cell of the paper preset costs: training and evaluation seconds per backbone.

Usage::

    python benchmarks/paper_cell_cost.py [--backbones ars,ppo,sac,td3] [--scale 1.0]

The paper preset trains 2M steps per agent on 5000-step episodes, and evaluates 16 episodes of
5000 steps per cell: hours to days per agent, too long to run here. Each backbone therefore
trains a slice at the paper's settings (ARS one full update, 2 x 16 directions x 5000 steps;
PPO 10 rollouts of 2048; SAC and TD3 3000 steps with gradient steps from step 100, the regime
of almost all of 2M steps), on one worker with one torch thread, as a cell of the matrix runs.
The rate extrapolates to 2M steps (ARS's and PPO's cost per step is flat; SAC's and TD3's grows
a little with the replay buffer, which makes the figure a lower bound). One evaluation episode of
the trained slice gives the seconds per evaluation step; a cell is 16 x 5000 of those.
Prints a Markdown table and a JSON line (the input of docs/scaling.md's estimate).
"""

from __future__ import annotations

import argparse
import heapq
import json
import tempfile
import time
from pathlib import Path

from lancar_bench.evaluation import evaluate
from lancar_bench.registry import load_scenario
from lancar_bench.training import load_agent, resolve_config, train

PAPER_STEPS = 2_000_000
EVAL_STEPS = 16 * 5000
SLICES = {
    "ars": (160_000, {}),
    "ppo": (20_480, {}),
    "sac": (3_000, {"learning_starts": 100}),
    "td3": (3_000, {"learning_starts": 100}),
}


def measure(backbone: str, scale: float) -> dict[str, float]:
    steps, overrides = SLICES[backbone]
    steps = max(1, int(steps * scale))
    config = resolve_config(
        backbone, "embedding", preset="paper", n_envs=1, train_steps=steps, hyperparameters=overrides
    )
    pack = load_scenario(config.scenario)
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        train(config, Path(folder) / "agent")
        train_seconds = time.perf_counter() - start
        agent, _ = load_agent(Path(folder) / "agent")
        start = time.perf_counter()
        (result,) = evaluate(
            agent.predict, pack, "embedding", [pack.case("A")], "eval", 1, config.episode_steps,
            encoder_options=config.encoder_options,
        )  # fmt: skip
        eval_seconds = time.perf_counter() - start
    train_rate, eval_rate = steps / train_seconds, result.steps / eval_seconds
    return {
        "backbone": backbone,
        "slice_steps": steps,
        "train_steps_per_s": train_rate,
        "train_hours_2M": PAPER_STEPS / train_rate / 3600,
        "eval_steps": result.steps,
        "eval_steps_per_s": eval_rate,
        "eval_cell_seconds": EVAL_STEPS / eval_rate,
    }


def simulate(
    train_seconds: dict[str, float], eval_seconds: dict[str, float], workers: int, methods: int = 3
) -> float:
    """Wall seconds of the paper matrix (``methods`` x the backbones, 10 cases) on ``workers`` cores.

    The runner's order: every training queued first, each agent's 10 evaluations queued when it
    finishes; a free worker takes the longest queued task (the executors' ``TaskQueue``).
    """
    from lancar_bench.executors.base import Task, TaskQueue

    queue = TaskQueue()
    for index, backbone in enumerate(b for _ in range(methods) for b in train_seconds):
        queue.push(Task(f"train:{backbone}:{index}", print, (), cost=train_seconds[backbone]))
    running: list[tuple[float, str]] = []
    clock = 0.0
    while queue or running:
        while queue and len(running) < workers:
            task = queue.pop()
            heapq.heappush(running, (clock + task.cost, task.key))
        clock, key = heapq.heappop(running)
        kind, backbone, _ = key.split(":")
        if kind == "train":
            for case in range(10):
                queue.push(Task(f"eval:{backbone}:{case}", print, (), cost=eval_seconds[backbone]))
    return clock


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backbones", default="ars,ppo,sac,td3")
    parser.add_argument("--scale", type=float, default=1.0, help="shrink the training slices (a quick look)")
    args = parser.parse_args()
    rows = []
    for backbone in args.backbones.split(","):
        rows.append(measure(backbone, args.scale))
        print(json.dumps(rows[-1]), flush=True)
    print("\n| backbone | slice (steps) | training steps/s | 2M steps (h) | eval steps/s | eval cell (s) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['backbone']} | {r['slice_steps']} | {r['train_steps_per_s']:.0f} | "
            f"{r['train_hours_2M']:.2f} | {r['eval_steps_per_s']:.0f} | {r['eval_cell_seconds']:.0f} |"
        )
    print(json.dumps({r["backbone"]: r for r in rows}))
    if [r["backbone"] for r in rows] == ["ars"]:
        trains, evals = {"ars": rows[0]["train_hours_2M"] * 3600}, {"ars": rows[0]["eval_cell_seconds"]}
        minutes = simulate(trains, evals, 2) / 60
        print(f"\nthe paper's ARS column (3 agents, 30 cells) on 2 workers: {minutes:.0f} min")
    if {r["backbone"] for r in rows} == set(SLICES):
        trains = {r["backbone"]: r["train_hours_2M"] * 3600 for r in rows}
        evals = {r["backbone"]: r["eval_cell_seconds"] for r in rows}
        total = sum(3 * trains[b] + 30 * evals[b] for b in trains)
        print(f"\nthe paper matrix: {total / 3600:.1f} core-hours (12 agents of 2M steps, 120 cells)")
        print("\n| cores | estimated wall time (h) |\n|---|---|")
        for workers in (1, 2, 4, 8, 12, 16, 32, 64, 128):
            print(f"| {workers} | {simulate(trains, evals, workers) / 3600:.1f} |")


if __name__ == "__main__":
    main()
