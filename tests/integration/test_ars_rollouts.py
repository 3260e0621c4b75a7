"""ARS's own candidate loop, checked in real trainings: resets, normaliser contents, the NumPy actor."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch as th

from lancar_bench.backbones.actors import LinearActor, PolicyActor, policy_actor
from lancar_bench.encoders.wrapper import ContextObservationWrapper
from lancar_bench.training import load_agent, resolve_config, train


def test_each_candidate_episode_is_one_reset_and_the_normaliser_holds_what_the_policy_acted_on(
    tmp_path, monkeypatch
):
    resets, steps = [], []
    original_reset, original_step = ContextObservationWrapper.reset, ContextObservationWrapper.step
    monkeypatch.setattr(
        ContextObservationWrapper, "reset", lambda self, **kw: resets.append(1) or original_reset(self, **kw)
    )
    monkeypatch.setattr(
        ContextObservationWrapper, "step", lambda self, action: steps.append(1) or original_step(self, action)
    )
    config = resolve_config("ars", "embedding", preset="smoke", seed=1)  # 2 updates x 32 episodes x 50
    folder = train(config, tmp_path / "agent")
    episodes = 2 * 2 * config.hyperparameters["n_delta"]
    assert len(steps) == config.train_steps == episodes * config.episode_steps
    assert len(resets) == episodes + 1  # one per candidate episode, plus SB3's reset when learning starts
    saved = json.loads((folder / "normaliser.json").read_text())
    # RunningMeanStd starts at count 1e-4; SB3's first reset adds 1; each episode adds the
    # observations its actions were chosen from: the reset one and the 49 non-terminal ones.
    assert saved["count"] == 1e-4 + 1 + episodes * config.episode_steps


def test_the_running_scaler_is_vecnormalizes_training_path_to_the_last_bit():
    import gymnasium as gym
    from stable_baselines3.common.running_mean_std import RunningMeanStd
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from lancar_bench.backbones.normalise import RunningScaler

    vec = VecNormalize(DummyVecEnv([lambda: gym.make("Pendulum-v1")]), norm_reward=False)
    raw_env = gym.make("Pendulum-v1")
    vec.seed(5)
    scaler = RunningScaler(RunningMeanStd(shape=(3,)), vec.epsilon, vec.clip_obs)
    expected = [vec.reset()[0]]
    raw, _ = raw_env.reset(seed=5)
    got = [scaler(raw)]
    actions = np.random.default_rng(0).uniform(-2, 2, (150, 1)).astype(np.float32)
    for action in actions:
        expected.append(vec.step(action[None])[0][0])
        raw, *_ = raw_env.step(action)
        got.append(scaler(raw))
    np.testing.assert_array_equal(np.array(got), np.array(expected))


def test_the_fast_actor_gives_sb3s_actions_to_the_last_bit(tmp_path):
    folder = train(resolve_config("ars", "oracle", preset="smoke", seed=0), tmp_path / "agent")
    agent, _ = load_agent(folder)
    policy = agent.model.policy
    actor = LinearActor.of(policy)
    assert actor is not None
    rng = np.random.default_rng(0)
    for _ in range(50):
        observation = rng.normal(0.0, 3.0, policy.observation_space.shape).astype(np.float32)
        with th.no_grad():
            expected = policy.predict(observation, deterministic=True)[0]
        np.testing.assert_array_equal(actor(observation), expected)
        raw = rng.normal(0.0, 1.0, agent.model.policy.observation_space.shape).astype(np.float32)
        np.testing.assert_array_equal(agent.predict(raw), actor(agent.normalise(raw)))
        raw = rng.normal(0.0, 1.0, policy.observation_space.shape).astype(np.float32)
        np.testing.assert_array_equal(agent.predict(raw), actor(agent.normalise(raw)))


@pytest.mark.parametrize("backbone", ["sac", "td3", "ppo"])
def test_the_general_actor_gives_sb3s_predict_to_the_last_bit(tmp_path, backbone):
    config = resolve_config(backbone, "embedding", preset="smoke", seed=0)
    agent, _ = load_agent(train(config, tmp_path / "a"))
    actor = PolicyActor(agent.model.policy)
    assert isinstance(policy_actor(agent.model.policy), PolicyActor)  # not the ARS-only one
    rng = np.random.default_rng(1)
    for _ in range(20):
        observation = rng.normal(0.0, 2.0, agent.model.policy.observation_space.shape).astype(np.float32)
        expected = agent.model.predict(observation, deterministic=True)[0]
        np.testing.assert_array_equal(actor(observation), expected)
        raw = rng.normal(0.0, 1.0, agent.model.policy.observation_space.shape).astype(np.float32)
        np.testing.assert_array_equal(agent.predict(raw), actor(agent.normalise(raw)))
