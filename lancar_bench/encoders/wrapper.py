"""A Gymnasium wrapper that puts an episode on a scenario terrain and appends its context."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from lancar_bench.encoders.base import PHASES, ContextEncoder, Phase
from lancar_bench.errors import LancarError
from lancar_bench.ground import Ground, Patch
from lancar_bench.language.training_sentences import spoken_variant
from lancar_bench.registry import load_encoder
from lancar_bench.scenarios import ScenarioPack, ScenarioTerrain, check_spoken
from lancar_bench.terrain import PROPERTY_NAMES

SELECTORS = ("random", "cycle")


class ContextObservationWrapper(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Each episode walks one of ``terrains``; the observation is ``[sensors, context]``.

    The terrain is ``options["terrain_id"]`` when given, else chosen by ``selector`` (domain
    randomisation, seeded by the first seeded reset): ``"random"`` draws uniformly per episode;
    ``"cycle"`` walks a seeded permutation of the terrains in order, so episode k and episode
    k + len(terrains) share a terrain (ARS uses this to pair +delta and -delta). Context is fixed
    within an episode, the paper's assumption. ``info`` gains ``terrain_id`` and ``context``.

    A reset that follows a reset without any step in between keeps that reset's terrain (and
    sentence): the episode it chose was never walked. Callers that reset twice per episode
    (sb3-contrib's ARS evaluates each candidate with ``evaluate_policy``, which resets, after the
    VecEnv's own auto-reset) would otherwise skip every other terrain of the cycle.

    ``spoken`` (training only): how many properties each episode's sentence names, one count drawn
    per episode, then a random subset of that size, described by the template describer; None
    keeps each terrain's own sentence. This is how training sentences leave properties unspoken
    the way evaluation sentences do (:func:`lancar_bench.language.training_sentences.spoken_variant`).

    **Ground that changes.** A terrain with segments (a case of ``lancar-transitions``) is walked as
    a ground of patches, and the context follows the robot: when the base crosses into the next
    segment, that segment's sentence, encoded, replaces the last one, from that step on, as a
    person walking beside the robot would announce it ("now it is ice"). ``info["segment"]`` is the
    active segment and ``info["context"]`` what the policy was told about it. With
    ``transitions`` (training only; ``[training] transitions`` of the pack), that share of episodes
    gets a second training terrain, with its own sentence, from a boundary drawn uniformly in
    ``boundary``, so that policies see the context change while training. (Then the +δ and −δ
    candidates of an ARS direction still share their first terrain, not the change.)
    """

    def __init__(
        self,
        env: gym.Env,
        encoder: ContextEncoder,
        terrains: Sequence[ScenarioTerrain],
        phase: Phase,
        selector: str = "random",
        spoken: Sequence[int] | None = None,
        transitions: float = 0.0,
        boundary: tuple[float, float] = (0.5, 2.0),
    ) -> None:
        gym.utils.RecordConstructorArgs.__init__(
            self,
            encoder=encoder,
            terrains=terrains,
            phase=phase,
            selector=selector,
            spoken=spoken,
            transitions=transitions,
            boundary=boundary,
        )
        self.transitions = float(transitions) if phase == "train" else 0.0
        self.boundary = (float(boundary[0]), float(boundary[1]))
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
        self.spoken = check_spoken(spoken)
        self.sensor_dim = int(np.prod(env.observation_space.shape))
        """Observation entries that are sensors; the last :attr:`context_dim` are the context."""
        self.context_dim = int(encoder.dim)
        self._variants: dict[tuple[str, tuple[str, ...]], ScenarioTerrain] = {}
        self._episode: ScenarioTerrain | None = None
        self._stepped = False
        inner = env.observation_space
        low = np.concatenate([inner.low, np.zeros(encoder.dim, np.float32)])
        high = np.concatenate([inner.high, np.ones(encoder.dim, np.float32)])
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._context = np.zeros(encoder.dim, np.float32)
        self._context_info: dict[str, Any] = {}
        self._walk: tuple[tuple[ScenarioTerrain, ...], Ground] = ((), Ground.flat(self.terrains[0].terrain))
        self._segment = 0
        # Own generator for the terrain draw, so choosing a terrain never costs an extra reset.
        self._terrain_rng = np.random.default_rng()
        self._order = np.arange(len(self.terrains))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        """Choose the terrain (and its sentence), reset the inner env on it, and encode its context."""
        options = dict(options or {})
        if seed is not None:
            self._terrain_rng = np.random.default_rng(seed)
            self._order = self._terrain_rng.permutation(len(self.terrains))
            self._cycle_position = 0
        terrain_id = options.pop("terrain_id", None)
        if terrain_id is not None:
            if terrain_id not in self._by_id:
                valid = ", ".join(self._by_id)
                raise LancarError(f"unknown terrain_id {terrain_id!r}; valid ids are {valid}")
            episode = self._spoken_variant(self._by_id[terrain_id])
        elif self._episode is not None and not self._stepped and seed is None:
            episode = self._episode  # the last reset's episode was never walked: walk it now
        else:
            episode = self._spoken_variant(self._next_terrain())
        if episode is not self._episode or self._stepped:
            self._walk = self._changing(episode)
        self._episode, self._stepped = episode, False
        views, ground = self._walk
        options["terrain"] = ground if len(views) > 1 else episode.terrain
        obs, info = self.env.reset(seed=seed, options=options)
        self._tell(episode.id, views, 0)
        return self._augment(obs), self._info(info)

    def _changing(self, episode: ScenarioTerrain) -> tuple[tuple[ScenarioTerrain, ...], Ground]:
        """The episode's segments (what is said of each stretch) and its ground.

        A training episode changes ground with probability ``transitions``: a second training
        terrain (its own sentence, spoken as the pack says) from a boundary drawn in ``boundary``.
        """
        if not self.transitions or len(self.terrains) < 2 or self._terrain_rng.random() >= self.transitions:
            return episode.views(), episode.ground
        others = [t for t in self.terrains if t.id != episode.id]
        second = self._spoken_variant(others[int(self._terrain_rng.integers(len(others)))])
        at = float(self._terrain_rng.uniform(*self.boundary))
        ground = Ground((Patch(0.0, episode.terrain), Patch(at, second.terrain)))
        return (episode, second), ground

    def _tell(self, terrain_id: str, views: tuple[ScenarioTerrain, ...], segment: int) -> None:
        """Encode segment ``segment``'s sentence: the context from this step on."""
        told = views[segment]
        self._segment = segment
        self._context = np.asarray(self.encoder.encode(told, self.phase), dtype=np.float32)
        self._context_info = {
            "terrain_id": terrain_id,
            "context": self.encoder.told_levels(told, self.phase),
            "segment": segment,
        }

    def _next_terrain(self) -> ScenarioTerrain:
        if self.selector == "cycle":
            terrain = self.terrains[int(self._order[self._cycle_position % len(self.terrains)])]
            self._cycle_position += 1
            return terrain
        return self.terrains[int(self._terrain_rng.integers(len(self.terrains)))]

    def _spoken_variant(self, terrain: ScenarioTerrain) -> ScenarioTerrain:
        """The terrain with this episode's sentence: ``spoken`` properties of it, drawn at random."""
        if self.spoken is None or self.phase != "train":
            return terrain
        count = int(self.spoken[int(self._terrain_rng.integers(len(self.spoken)))])
        chosen = self._terrain_rng.choice(len(PROPERTY_NAMES), size=count, replace=False)
        properties = tuple(PROPERTY_NAMES[i] for i in sorted(chosen))
        key = (terrain.id, properties)
        if key not in self._variants:
            self._variants[key] = spoken_variant(terrain, properties)
        return self._variants[key]

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        """Step the inner env and append the episode's context."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._stepped = True
        views = self._walk[0]
        if len(views) > 1 and info["patch"] != self._segment:
            # The base crossed a boundary: this step's observation already carries the new context.
            self._tell(self._context_info["terrain_id"], views, int(info["patch"]))
        return self._augment(obs), reward, terminated, truncated, self._info(info)

    def _info(self, info: dict[str, Any]) -> dict[str, Any]:
        """Fresh dicts every call: users keep what an env returns to them."""
        return {
            **info,
            "terrain_id": self._context_info["terrain_id"],
            "context": dict(self._context_info["context"]),
            "segment": self._context_info["segment"],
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
    """``lancar_bench/Quadruped-v0`` limited to ``episode_steps``, wrapped with ``method``'s context.

    Training envs speak of the pack's ``training_spoken`` properties per episode.
    """
    import lancar_bench

    encoder = load_encoder(method, pack, **dict(encoder_options or {}))
    env = gym.make(lancar_bench.ENV_ID, max_episode_steps=episode_steps, **dict(env_options or {}))
    spoken = pack.training_spoken if phase == "train" else None
    return ContextObservationWrapper(
        env,
        encoder,
        terrains,
        phase,
        selector=selector,
        spoken=spoken,
        transitions=pack.training_transitions if phase == "train" else 0.0,
        boundary=pack.training_boundary,
    )
