"""A Gymnasium wrapper that puts an episode on a scenario terrain and appends its context."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from lancar_bench.encoders.base import PHASES, ContextEncoder, Phase
from lancar_bench.errors import LancarError
from lancar_bench.scenarios import ScenarioPack, ScenarioTerrain

SELECTORS = ("random", "cycle")


class ContextObservationWrapper(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Each episode walks one of ``terrains``; the observation is ``[sensors, context]``.

    The terrain is ``options["terrain_id"]`` when given, else chosen by ``selector`` (domain
    randomisation, seeded by the first seeded reset): ``"random"`` draws uniformly per episode;
    ``"cycle"`` walks a seeded permutation of the terrains in order, so episode k and episode
    k + len(terrains) share a terrain (ARS uses this to pair +delta and -delta). Context is fixed
    within an episode, the paper's assumption. ``info`` gains ``terrain_id`` and ``context``.
    """

    def __init__(
        self,
        env: gym.Env,
        encoder: ContextEncoder,
        terrains: Sequence[ScenarioTerrain],
        phase: Phase,
        selector: str = "random",
    ) -> None:
        gym.utils.RecordConstructorArgs.__init__(
            self, encoder=encoder, terrains=terrains, phase=phase, selector=selector
        )
        if selector not in SELECTORS:
            raise LancarError(
                f"unknown terrain selector {selector!r}; valid selectors are {', '.join(SELECTORS)}"
            )
        self.selector = selector
        self._cycle_position = 0
        gym.Wrapper.__init__(self, env)
        if phase not in PHASES:
            raise LancarError(f"unknown phase {phase!r}; valid phases are {', '.join(PHASES)}")
        if not terrains:
            raise LancarError("the context wrapper needs at least one terrain")
        self.encoder, self.terrains, self.phase = encoder, tuple(terrains), phase
        self._by_id = {t.id: t for t in self.terrains}
        inner = env.observation_space
        low = np.concatenate([inner.low, np.zeros(encoder.dim, np.float32)])
        high = np.concatenate([inner.high, np.ones(encoder.dim, np.float32)])
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._context = np.zeros(encoder.dim, np.float32)
        self._context_info: dict[str, Any] = {}
        # Own generator for the terrain draw, so choosing a terrain never costs an extra reset.
        self._terrain_rng = np.random.default_rng()
        self._order = np.arange(len(self.terrains))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        """Choose the terrain, reset the inner env on it, and encode its context."""
        options = dict(options or {})
        if seed is not None:
            self._terrain_rng = np.random.default_rng(seed)
            self._order = self._terrain_rng.permutation(len(self.terrains))
            self._cycle_position = 0
        terrain_id = options.pop("terrain_id", None)
        if terrain_id is None and self.selector == "cycle":
            terrain = self.terrains[int(self._order[self._cycle_position % len(self.terrains)])]
            self._cycle_position += 1
        elif terrain_id is None:
            terrain = self.terrains[int(self._terrain_rng.integers(len(self.terrains)))]
        elif terrain_id in self._by_id:
            terrain = self._by_id[terrain_id]
        else:
            raise LancarError(f"unknown terrain_id {terrain_id!r}; valid ids are {', '.join(self._by_id)}")
        options["terrain"] = terrain.terrain
        obs, info = self.env.reset(seed=seed, options=options)
        self._context = np.asarray(self.encoder.encode(terrain, self.phase), dtype=np.float32)
        self._context_info = {"terrain_id": terrain.id, "context": self.encoder.describe(terrain, self.phase)}
        return self._augment(obs), self._info(info)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        """Step the inner env and append the episode's context."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self._augment(obs), reward, terminated, truncated, self._info(info)

    def _info(self, info: dict[str, Any]) -> dict[str, Any]:
        """Fresh dicts every call: users keep what an env returns to them."""
        return {
            **info,
            "terrain_id": self._context_info["terrain_id"],
            "context": dict(self._context_info["context"]),
        }

    def _augment(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, self._context]).astype(np.float32)


def make_context_env(
    pack: ScenarioPack,
    method: str,
    terrains: Sequence[ScenarioTerrain],
    phase: Phase,
    episode_steps: int,
    encoder_options: Mapping[str, Any] | None = None,
    env_options: Mapping[str, Any] | None = None,
    selector: str = "random",
) -> ContextObservationWrapper:
    """``lancar_bench/Quadruped-v0`` limited to ``episode_steps``, wrapped with ``method``'s context."""
    import lancar_bench
    from lancar_bench.registry import load_encoder

    encoder = load_encoder(method, pack, **dict(encoder_options or {}))
    env = gym.make(lancar_bench.ENV_ID, max_episode_steps=episode_steps, **dict(env_options or {}))
    return ContextObservationWrapper(env, encoder, terrains, phase, selector=selector)
