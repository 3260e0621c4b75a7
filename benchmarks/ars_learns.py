"""Does ARS learn? Mean evaluation reward of the initial policy and of the trained one.

Usage::

    python benchmarks/ars_learns.py [--backbone ars] [--preset quick] [--method embedding] [--seed 0]
                                    [--episodes 4]

The initial ARS policy (and CEM's, ``--backbone cem`` from plugins/lancar-bench-cem) is the zero
linear policy, i.e. the open-loop trot. Both policies are
evaluated deterministically on every training terrain of ``lancar-paper`` with the same fixed
evaluation seeds and the preset's episode length. The last line reads
``before=<mean> after=<mean> gain=<after - before>``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from lancar_bench.evaluation import evaluate
from lancar_bench.registry import load_scenario
from lancar_bench.training import TrainingEnvFactory, build_backbone, load_agent, resolve_config, train


def report(label: str, results) -> float:
    mean = statistics.mean(r.reward for r in results)
    by_terrain: dict[str, list[float]] = {}
    for r in results:
        by_terrain.setdefault(r.terrain_id, []).append(r.reward)
    cells = ", ".join(f"{k}={statistics.mean(v):.0f}" for k, v in by_terrain.items())
    falls = sum(r.fell for r in results)
    print(f"{label}: mean={mean:.1f} falls={falls}/{len(results)} per terrain: {cells}", flush=True)
    return mean


def before_and_after(config, episodes: int):
    """Evaluate the initial policy, train, evaluate the trained one.

    Returns ``(before results, after results, training seconds)``; both evaluations run on every
    training terrain of the pack with the same fixed seeds and the config's env options.
    """
    pack = load_scenario(config.scenario)

    def on_training_terrains(act):
        return evaluate(
            act,
            pack,
            config.method,
            pack.training,
            "train",
            episodes,
            config.episode_steps,
            encoder_options=config.encoder_options,
            env_options=config.env_options,
        )

    initial = build_backbone(config)
    initial.build(TrainingEnvFactory(config, initial.terrain_selector), 1, config.seed)
    try:
        before = on_training_terrains(initial.predict)
    finally:
        initial.close()
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        train(config, Path(folder) / "agent")
        seconds = time.perf_counter() - start
        trained, _ = load_agent(Path(folder) / "agent")
        after = on_training_terrains(trained.predict)
    return before, after, seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backbone", default="ars")
    parser.add_argument("--preset", default="quick")
    parser.add_argument("--method", default="embedding")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--episodes", type=int, default=4, help="evaluation episodes per training terrain")
    parser.add_argument("--train-steps", type=int, default=None)
    args = parser.parse_args()
    config = resolve_config(
        args.backbone, args.method, preset=args.preset, seed=args.seed, train_steps=args.train_steps
    )
    before_results, after_results, seconds = before_and_after(config, args.episodes)
    before = report("before (initial zero policy)", before_results)
    rate = config.train_steps / seconds
    print(f"trained {config.train_steps} steps in {seconds:.0f} s ({rate:.0f} steps/s)")
    after = report("after (trained)", after_results)
    print(
        f"backbone={config.backbone} preset={config.preset} method={config.method} "
        f"before={before:.1f} after={after:.1f} gain={after - before:.1f}"
    )


if __name__ == "__main__":
    main()
