"""Full control loop (gait + IK + env.step) against raw stepSimulation of the same world.

Both run in this one process, interleaved round by round, so machine noise hits both alike;
the figures are medians over the rounds. The raw loop replays the very walk the env produced:
the joint targets the env commanded are recorded, then sent again with one
``setJointMotorControlArray`` call and ``physics_substeps`` bare ``stepSimulation`` calls per
control step, on the same robot, ground, time step, sub-steps and solver iterations. So both
loops simulate the same contacts; the difference is the gait, IK, observation and reward work.

Usage::

    python benchmarks/env_throughput.py [--steps 2000] [--rounds 5] [--substeps 4] [--solver-iterations 30]
    python benchmarks/env_throughput.py --agent results/paper-ars/agents/none__ars__s0 --terrain train-3

With ``--agent``, the env loop walks that trained agent's policy (its context wrapper, on one
terrain of its scenario) instead of the zero action, and the raw side replays that walk: a trained
policy's gait makes other contacts than the open-loop trot, and costs the physics more.

The last line reads ``... ratio=<env steps per s / raw steps per s>``.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from lancar_bench.envs.bullet import pybullet
from lancar_bench.envs.quadruped import QuadrupedEnv


def time_env(env, steps: int, seed: int, policy=None, options=None) -> tuple[float, list[list[float]]]:
    """Env steps per wall second (zero action, or ``policy``), and the joint targets it commanded."""
    observation, _ = env.reset(seed=seed, options=options)
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    quadruped = env.unwrapped
    targets = []
    start = time.perf_counter()
    for _ in range(steps):
        observation, _, terminated, _, _ = env.step(zero if policy is None else policy(observation))
        targets.append(quadruped.joint_targets)
        if terminated:
            raise RuntimeError("the walk fell; the benchmark needs an uninterrupted walk")
    return steps / (time.perf_counter() - start), targets


def time_raw(env, targets: list[list[float]], seed: int, options=None) -> float:
    """Control steps per wall second replaying ``targets`` with bare PyBullet calls."""
    env.reset(seed=seed, options=options)
    env = env.unwrapped
    world, robot, joints = env._client, env._robot, env._joints
    step_simulation, command = world.stepSimulation, world.setJointMotorControlArray
    forces, kp, kd = env._forces, env._kp, env._kd
    substeps = range(env.physics_substeps)
    start = time.perf_counter()
    for row in targets:
        command(
            robot,
            joints,
            pybullet.POSITION_CONTROL,
            targetPositions=row,
            forces=forces,
            positionGains=kp,
            velocityGains=kd,
        )
        for _ in substeps:
            step_simulation()
    return len(targets) / (time.perf_counter() - start)


def agent_env(folder: Path, terrain_id: str, steps: int, env_options: dict):
    """The agent's evaluation env on ``terrain_id``, its policy, and the reset options choosing it."""
    from lancar_bench.encoders.wrapper import make_context_env
    from lancar_bench.registry import load_scenario
    from lancar_bench.training import load_agent

    agent, config = load_agent(folder)
    pack = load_scenario(config.scenario)
    terrains = {t.id: t for t in (*pack.training, *pack.cases)}
    env = make_context_env(
        pack, config.method, [terrains[terrain_id]], "eval", steps + 1, config.encoder_options, env_options
    )
    return env, agent.predict, {"terrain_id": terrain_id}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="control steps per measurement")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds; medians are reported")
    parser.add_argument("--substeps", type=int, default=None, help="physics sub-steps (env default if unset)")
    parser.add_argument("--solver-iterations", type=int, default=None, help="solver iterations (env default)")
    parser.add_argument("--agent", type=Path, default=None, help="a trained agent's folder: walk its policy")
    parser.add_argument("--terrain", default="train-0", help="with --agent: a terrain id of its scenario")
    args = parser.parse_args()
    kwargs = {}
    if args.substeps is not None:
        kwargs["physics_substeps"] = args.substeps
    if args.solver_iterations is not None:
        kwargs["solver_iterations"] = args.solver_iterations
    policy, options = None, None
    if args.agent is not None:
        env, policy, options = agent_env(args.agent, args.terrain, args.steps, kwargs)
    else:
        env = QuadrupedEnv(**kwargs)
    env_rates, raw_rates = [], []
    for round_index in range(args.rounds):
        env_rate, targets = time_env(env, args.steps, round_index, policy, options)
        env_rates.append(env_rate)
        raw_rates.append(time_raw(env, targets, round_index, options))
    settings = env.unwrapped
    env.close()
    env_median, raw_median = statistics.median(env_rates), statistics.median(raw_rates)
    ratios = [e / r for e, r in zip(env_rates, raw_rates, strict=True)]
    substeps, iterations = settings.physics_substeps, settings.solver_iterations
    print(f"settings: physics_substeps={substeps} solver_iterations={iterations}")
    print("env steps/s per round: " + ", ".join(f"{x:.0f}" for x in env_rates))
    print("raw steps/s per round: " + ", ".join(f"{x:.0f}" for x in raw_rates))
    print(
        f"env_steps_per_s={env_median:.0f} raw_steps_per_s={raw_median:.0f} "
        f"ratio_range={min(ratios):.3f}-{max(ratios):.3f} ratio={env_median / raw_median:.3f}"
    )


if __name__ == "__main__":
    main()
