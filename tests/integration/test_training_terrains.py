"""What a training actually walks and what the policy actually receives, counted in real trainings.

A test of the terrain selector alone passed while ARS walked half the training terrains (the
selector was right; ARS reset twice per candidate). These tests count env steps per terrain inside
the context wrapper during real trainings, and read the saved normaliser.
"""

from __future__ import annotations

import json
from collections import Counter

import numpy as np
import pytest

from lancar_bench.context import EMBEDDING_DIM
from lancar_bench.encoders.wrapper import ContextObservationWrapper
from lancar_bench.registry import find_plugins, load_scenario
from lancar_bench.training import load_agent, resolve_config, train

TRAINING_IDS = sorted(t.id for t in load_scenario("lancar-paper").training)


@pytest.fixture
def walked(monkeypatch):
    """Every env step of the test, as the terrain id of the episode it belongs to (in order)."""
    steps: list[tuple[int, str]] = []  # (episode number of that wrapper, terrain id)
    episode_of: dict[int, int] = {}
    original_step, original_reset = ContextObservationWrapper.step, ContextObservationWrapper.reset

    def reset(self, **kwargs):
        episode_of[id(self)] = episode_of.get(id(self), -1) + 1
        return original_reset(self, **kwargs)

    def step(self, action):
        steps.append((episode_of[id(self)], self._context_info["terrain_id"]))
        return original_step(self, action)

    monkeypatch.setattr(ContextObservationWrapper, "reset", reset)
    monkeypatch.setattr(ContextObservationWrapper, "step", step)
    return steps


def walked_episodes(steps: list[tuple[int, str]]) -> list[str]:
    """The terrain of each episode that took at least one step, in order."""
    episodes: dict[int, str] = {}
    for episode, terrain in steps:
        episodes.setdefault(episode, terrain)
    return [episodes[e] for e in sorted(episodes)]


def test_ars_walks_every_training_terrain_equally_and_pairs_each_direction_on_one_terrain(tmp_path, walked):
    config = resolve_config("ars", "oracle", preset="smoke", seed=0)  # 2 updates x 32 episodes x 50
    train(config, tmp_path / "agent")
    per_terrain = Counter(terrain for _, terrain in walked)
    assert sorted(per_terrain) == TRAINING_IDS
    assert set(per_terrain.values()) == {config.train_steps // len(TRAINING_IDS)}  # 400 each
    episodes = walked_episodes(walked)
    assert len(episodes) == 64
    n_delta = config.hyperparameters["n_delta"]
    for update in range(2):  # candidates: +delta_0..+delta_15, then -delta_0..-delta_15
        batch = episodes[update * 2 * n_delta : (update + 1) * 2 * n_delta]
        assert batch[:n_delta] == batch[n_delta:]


@pytest.mark.parametrize("backbone", ["sac", "td3", "ppo", "cem"])
def test_every_backbone_walks_every_training_terrain_in_a_short_training(tmp_path, walked, backbone):
    if backbone == "cem" and "cem" not in {p.name for p in find_plugins("backbones")}:
        pytest.skip("the cem plugin is not installed")
    # Eight 50-step episodes (cem: eight generations of 16 candidates) cover the eight terrains.
    steps = 8 * 16 * 50 if backbone == "cem" else 8 * 50
    hyperparameters = {"n_steps": 64, "batch_size": 32} if backbone == "ppo" else {}
    config = resolve_config(
        backbone, "embedding", preset="smoke", seed=3, train_steps=steps, hyperparameters=hyperparameters
    )
    train(config, tmp_path / backbone)
    assert sorted({terrain for _, terrain in walked}) == TRAINING_IDS


def test_context_reaches_the_policy_as_it_is_whatever_training_saw(tmp_path):
    """A level training never showed changes no policy input by more than 1 (it is a 0/1 bit)."""
    config = resolve_config("ars", "oracle", preset="smoke", seed=0)
    folder = train(config, tmp_path / "agent")
    saved = json.loads((folder / "normaliser.json").read_text())
    assert np.allclose(saved["mean"][16:], 0.0) and np.allclose(
        np.add(saved["var"][16:], saved["epsilon"]), 1.0
    )
    assert np.std(saved["mean"][:16]) > 0  # the sensors are normalised
    agent, _ = load_agent(folder)
    sensors = np.random.default_rng(0).normal(size=16).astype(np.float32)
    silent = agent.normalise(np.concatenate([sensors, np.zeros(EMBEDDING_DIM, np.float32)]))
    for bit in range(EMBEDDING_DIM):  # every level of every property, seen in training or not
        context = np.zeros(EMBEDDING_DIM, np.float32)
        context[bit] = 1.0
        policy_input = agent.normalise(np.concatenate([sensors, context]))
        assert np.max(np.abs(policy_input - silent)) <= 1.0
        np.testing.assert_array_equal(policy_input[16:], context)
