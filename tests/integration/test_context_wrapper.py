"""The context wrapper on the real environment: every built-in encoder passes check_env."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import lancar_bench
from lancar_bench.encoders.wrapper import ContextObservationWrapper
from lancar_bench.errors import LancarError
from lancar_bench.registry import load_encoder, load_scenario


@pytest.fixture(scope="module")
def pack():
    return load_scenario("lancar-paper")


@pytest.mark.parametrize("method", ["none", "indexing", "embedding", "oracle"])
def test_wrapped_env_passes_check_env_and_appends_the_context(pack, method):
    encoder = load_encoder(method, pack)
    env = ContextObservationWrapper(gym.make(lancar_bench.ENV_ID).unwrapped, encoder, pack.training, "train")
    try:
        assert env.observation_space.shape == (16 + encoder.dim,)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            # Allow-list: the checker warns about any wrapper; checking the wrapper is the point here.
            warnings.filterwarnings("ignore", message=".*is different from the unwrapped version")
            check_env(env, skip_render_check=True)
        obs, info = env.reset(seed=0, options={"terrain_id": "train-1"})
        terrain = next(t for t in pack.training if t.id == "train-1")
        np.testing.assert_array_equal(obs[16:], encoder.encode(terrain, "train"))
        assert info["terrain_id"] == "train-1"
        assert info["terrain"]["lateral_friction"] == pytest.approx(terrain.terrain.lateral_friction)
        obs, *_, info = env.step(np.zeros(14, np.float32))
        np.testing.assert_array_equal(obs[16:], encoder.encode(terrain, "train"))  # fixed within the episode
    finally:
        env.close()


def test_terrains_are_drawn_reproducibly_from_the_seed(pack):
    def draws(seed):
        env = ContextObservationWrapper(
            gym.make(lancar_bench.ENV_ID).unwrapped, load_encoder("indexing", pack), pack.training, "train"
        )
        ids = [env.reset(seed=seed)[1]["terrain_id"]]
        for _ in range(7):
            env.step(np.zeros(14, np.float32))  # an episode that was walked
            ids.append(env.reset()[1]["terrain_id"])
        env.close()
        return ids

    assert draws(3) == draws(3)
    assert len(set(draws(3) + draws(4))) > 2


def test_unknown_terrain_id_names_the_valid_ones(pack):
    env = ContextObservationWrapper(
        gym.make(lancar_bench.ENV_ID).unwrapped, load_encoder("none", pack), pack.cases, "eval"
    )
    with pytest.raises(LancarError, match="unknown terrain_id 'Z'; valid ids are A, B"):
        env.reset(seed=0, options={"terrain_id": "Z"})
    env.close()


@pytest.mark.parametrize("selector", ["cycle", "random"])
def test_a_reset_without_a_step_keeps_the_terrain_it_chose(pack, selector):
    """sb3-contrib's ARS resets after the VecEnv's auto-reset: the unwalked episode is not skipped."""
    env = ContextObservationWrapper(
        gym.make(lancar_bench.ENV_ID).unwrapped,
        load_encoder("indexing", pack),
        pack.training,
        "train",
        selector,
    )
    try:
        walked = [env.reset(seed=1)[1]["terrain_id"]]
        for _ in range(15):
            env.step(np.zeros(14, np.float32))
            chosen = env.reset()[1]["terrain_id"]
            assert env.reset()[1]["terrain_id"] == chosen  # a second reset, nothing walked in between
            walked.append(chosen)
    finally:
        env.close()
    if selector == "cycle":
        assert walked[:8] == walked[8:] and sorted(walked[:8]) == sorted(t.id for t in pack.training)


def test_training_sentences_speak_of_the_packs_counts_and_evaluation_keeps_the_case_text(pack):
    assert pack.training_spoken == (3, 4, 5)
    encoder = load_encoder("embedding", pack)
    env = ContextObservationWrapper(
        gym.make(lancar_bench.ENV_ID).unwrapped, encoder, pack.training, "train", spoken=pack.training_spoken
    )
    counts = []
    try:
        env.reset(seed=2)
        for _ in range(60):
            env.step(np.zeros(14, np.float32))
            obs, info = env.reset()
            known = {p: level for p, level in info["context"].items() if level is not None}
            counts.append(len(known))
            truth = next(t for t in pack.training if t.id == info["terrain_id"]).true_levels
            assert known == {p: truth[p] for p in known}  # what is said is true
            assert obs[16:].sum() == len(known)  # one bit per spoken property, the rest all-zero
    finally:
        env.close()
    assert set(counts) == {3, 4, 5}
    evaluation = ContextObservationWrapper(
        gym.make(lancar_bench.ENV_ID).unwrapped, encoder, pack.cases, "eval", spoken=pack.training_spoken
    )
    try:
        _, info = evaluation.reset(seed=0, options={"terrain_id": "B"})
        assert info["context"] == pack.case("B").expected_levels
    finally:
        evaluation.close()
