"""Training and evaluation throughput against the bare env loop, side by side in one process.

Per round, on the same context-wrapped env (``lancar-paper``'s training terrains, the ``cycle``
selector, the same episode limit):

- **bare**: the env loop alone, one reset per episode and the zero action (the ARS start policy);
- **ars**: ``Backbone.learn`` of a fresh ARS agent (zero policy) for ``--ars-steps`` env steps;
- **ppo**: PPO's collection phase only (``collect_rollouts`` of one rollout of ``n_steps``);
- **eval**: an evaluation cell as the runner runs it (``evaluation.evaluate`` with the agent's
  ``predict``) of ``--eval-episodes`` episodes on case A, with the ARS agent just trained.

The bare loop on the evaluation's terrain (case A, evaluation phase) is timed too, so each ratio
compares like with like. Rounds are interleaved, so machine noise hits all sides alike; figures
are medians over rounds.

Usage::

    python benchmarks/training_throughput.py [--rounds 3] [--episode-steps 500] [--ars-steps 32000]

The last lines read ``ars/bare=...``, ``ppo_collect/bare=...`` and ``eval/bare=...``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from lancar_bench.encoders.wrapper import make_context_env
from lancar_bench.evaluation import evaluate
from lancar_bench.registry import load_scenario
from lancar_bench.training import TrainingEnvFactory, build_backbone, load_agent, resolve_config, train

SCENARIO = "lancar-paper"


def bare_loop(env, steps: int, seed: int, options: dict | None = None) -> float:
    """Env steps per second of zero-action episodes, one reset each, ``steps`` steps in all."""
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    env.reset(seed=seed, options=options)
    done, start = 0, time.perf_counter()
    while done < steps:
        while True:
            _, _, terminated, truncated, _ = env.step(zero)
            done += 1
            if terminated or truncated:
                break
        env.reset(options=options)
    return done / (time.perf_counter() - start)


def ars_learn(episode_steps: int, steps: int, seed: int) -> float:
    """Env steps per second of ``Backbone.learn`` for a fresh ARS agent (envs already built)."""
    config = resolve_config("ars", "embedding", preset="standard", seed=seed, episode_steps=episode_steps)
    backbone = build_backbone(config)
    backbone.build(TrainingEnvFactory(config, backbone.terrain_selector), 1, seed)
    try:
        start = time.perf_counter()
        backbone.learn(steps, log_every=steps)
        seconds = time.perf_counter() - start
        return backbone.curve[-1].steps / seconds
    finally:
        backbone.close()


def ppo_collect(episode_steps: int, seed: int) -> float:
    """Env steps per second of one PPO rollout collection (no gradient updates)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Nothing(BaseCallback):
        def _on_step(self) -> bool:
            return True

    config = resolve_config("ppo", "embedding", preset="standard", seed=seed, episode_steps=episode_steps)
    backbone = build_backbone(config)
    backbone.build(TrainingEnvFactory(config, backbone.terrain_selector), 1, seed)
    try:
        model = backbone.model
        _, callback = model._setup_learn(model.n_steps, Nothing())
        start = time.perf_counter()
        model.collect_rollouts(model.env, callback, model.rollout_buffer, n_rollout_steps=model.n_steps)
        return model.n_steps / (time.perf_counter() - start)
    finally:
        backbone.close()


def eval_cell(agent_folder: Path, episodes: int, episode_steps: int) -> float:
    """Env steps per second of an evaluation cell on case A, as the runner evaluates."""
    agent, training = load_agent(agent_folder)
    pack = load_scenario(SCENARIO)
    start = time.perf_counter()
    results = evaluate(agent.predict, pack, "embedding", [pack.case("A")], "eval", episodes, episode_steps)
    return sum(r.steps for r in results) / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--episode-steps", type=int, default=500)
    parser.add_argument("--ars-steps", type=int, default=32_000, help="two updates at 500-step episodes")
    parser.add_argument("--eval-episodes", type=int, default=8)
    args = parser.parse_args()
    pack = load_scenario(SCENARIO)
    train_env = make_context_env(
        pack, "embedding", pack.training, "train", args.episode_steps, selector="cycle"
    )
    eval_env = make_context_env(pack, "embedding", [pack.case("A")], "eval", args.episode_steps)
    eval_options = {"terrain_id": pack.case("A").id}
    rates: dict[str, list[float]] = {k: [] for k in ("bare", "ars", "ppo_collect", "bare_eval", "eval")}
    with tempfile.TemporaryDirectory() as scratch:
        config = resolve_config("ars", "embedding", preset="smoke", episode_steps=args.episode_steps)
        agent = train(config, Path(scratch) / "agent")  # a trained agent to evaluate (smoke budget)
        for round_index in range(args.rounds):
            rates["bare"].append(bare_loop(train_env, args.ars_steps, seed=round_index))
            rates["ars"].append(ars_learn(args.episode_steps, args.ars_steps, seed=round_index))
            rates["ppo_collect"].append(ppo_collect(args.episode_steps, seed=round_index))
            eval_steps = args.eval_episodes * args.episode_steps
            rates["bare_eval"].append(bare_loop(eval_env, eval_steps, seed=round_index, options=eval_options))
            rates["eval"].append(eval_cell(agent, args.eval_episodes, args.episode_steps))
            print(
                f"round {round_index}: " + ", ".join(f"{k} {v[-1]:.0f}" for k, v in rates.items()), flush=True
            )
    train_env.close()
    eval_env.close()
    median = {k: statistics.median(v) for k, v in rates.items()}
    print("steps/s (medians): " + ", ".join(f"{k}={v:.0f}" for k, v in median.items()))
    for name, bare in (("ars", "bare"), ("ppo_collect", "bare"), ("eval", "bare_eval")):
        ratios = [x / b for x, b in zip(rates[name], rates[bare], strict=True)]
        print(
            f"{name}/{bare}={median[name] / median[bare]:.3f} (per round {min(ratios):.3f}-{max(ratios):.3f})"
        )


if __name__ == "__main__":
    main()
