"""Evaluate a trained policy on scenario terrains: fixed, recorded seeds; one record per episode."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from lancar_bench.encoders.base import Phase
from lancar_bench.encoders.wrapper import make_context_env
from lancar_bench.scenarios import ScenarioPack, ScenarioTerrain
from lancar_bench.seeds import EVALUATION_SEED_BASE, evaluation_seeds


@dataclass(frozen=True)
class EpisodeResult:
    """One evaluation episode."""

    terrain_id: str
    episode: int
    seed: int
    reward: float
    distance: float
    steps: int
    fell: bool
    context: Mapping[str, str | None]
    """What the policy was told at the episode's start."""
    segment_distances: tuple[float, ...] = ()
    """Metres walked on each stretch of ground (one entry when the ground does not change)."""
    fell_segment: int | None = None
    """The stretch the robot fell on, or None."""


def run_episode(
    env: gym.Env, act: Callable[[np.ndarray], np.ndarray], seed: int, terrain_id: str, episode: int = 0
) -> EpisodeResult:
    """Episode number ``episode``: ``act`` on ``terrain_id`` from reset ``seed``."""
    obs, info = env.reset(seed=seed, options={"terrain_id": terrain_id})
    told, start_x = dict(info["context"]), float(info["x"])
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(act(obs))
        total += float(reward)
        steps += 1
        if terminated or truncated:
            break
    starts = [patch.start for patch in env.unwrapped.ground.patches]
    return EpisodeResult(
        terrain_id=terrain_id,
        episode=episode,
        seed=seed,
        reward=total,
        distance=float(info["distance"]),
        steps=steps,
        fell=bool(info["fell"]),
        context=told,
        segment_distances=segment_distances(starts, start_x, float(info["x"])),
        fell_segment=int(info["segment"]) if info["fell"] else None,
    )


def segment_distances(starts: Sequence[float], start_x: float, end_x: float) -> tuple[float, ...]:
    """Metres walked forward on each stretch ``[starts[k], starts[k + 1])`` between two positions."""
    lows = [float("-inf"), *starts[1:]]  # the first stretch also holds what lies behind the start
    highs = [*starts[1:], float("inf")]
    return tuple(
        max(0.0, min(end_x, high) - max(start_x, low)) for low, high in zip(lows, highs, strict=True)
    )


def evaluate(
    act: Callable[[np.ndarray], np.ndarray],
    pack: ScenarioPack,
    method: str,
    terrains: Sequence[ScenarioTerrain],
    phase: Phase,
    episodes: int,
    episode_steps: int,
    encoder_options: Mapping[str, Any] | None = None,
    seed_base: int = EVALUATION_SEED_BASE,
    env_options: Mapping[str, Any] | None = None,
) -> list[EpisodeResult]:
    """``episodes`` episodes on each of ``terrains``, the policy seeing ``method``'s context."""
    env = make_context_env(pack, method, terrains, phase, episode_steps, encoder_options, env_options)
    results = []
    try:
        for terrain in terrains:
            for episode, seed in enumerate(evaluation_seeds(episodes, seed_base)):
                results.append(run_episode(env, act, seed, terrain.id, episode))
    finally:
        env.close()
    return results
