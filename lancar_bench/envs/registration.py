"""Registration of the lancar-bench environments with Gymnasium."""

from __future__ import annotations

import gymnasium as gym

ENV_ID = "lancar_bench/Quadruped-v0"
MAX_EPISODE_STEPS = 5000


def register_envs() -> None:
    """Register ``lancar_bench/Quadruped-v0``; calling it again does nothing.

    The entry point is a string, so PyBullet is only imported when the env is made.
    """
    if ENV_ID in gym.registry:
        return
    gym.register(
        id=ENV_ID,
        entry_point="lancar_bench.envs.quadruped:QuadrupedEnv",
        max_episode_steps=MAX_EPISODE_STEPS,
    )
