"""The cem backbone: found as a plugin, learns, saves and loads, reproducible."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from lancar_bench_cem.backbone import CEMBackbone

from lancar_bench.registry import find_plugins, load_plugin
from lancar_bench.training import load_agent, resolve_config, train


class TargetEnv(gym.Env):
    """A stand-in env with a known optimum: reward is minus the squared distance to a target action."""

    observation_space = spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
    action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
    target = np.array([0.5, -0.3])

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return self.np_random.uniform(-1, 1, 3).astype(np.float32), {}

    def step(self, action):
        self.t += 1
        reward = -float(np.sum((np.asarray(action) - self.target) ** 2))
        return self.np_random.uniform(-1, 1, 3).astype(np.float32), reward, False, self.t >= 20, {}


def test_cem_is_registered_by_this_distribution():
    (info,) = [p for p in find_plugins("backbones") if p.name == "cem"]
    assert info.distribution == "lancar-bench-cem"
    assert load_plugin("backbones", "cem") is CEMBackbone


def test_cem_finds_the_optimum_of_the_stand_in_target_env():
    backbone = CEMBackbone({"initial_std": 0.3, "extra_std": 0.1})  # noise at the problem's scale
    backbone.build(lambda rank: TargetEnv, 1, seed=0)
    observation = np.zeros(3, dtype=np.float32)
    before = np.sum((backbone.predict(observation) - TargetEnv.target) ** 2)
    backbone.learn(16 * 20 * 60)
    after = np.sum((backbone.predict(observation) - TargetEnv.target) ** 2)
    assert before > 0.3 and after < 0.003 * before
    assert backbone.curve[-1].mean_episode_reward > backbone.curve[0].mean_episode_reward


def test_cem_budgets_come_from_its_own_toml():
    config = resolve_config("cem", "embedding", preset="smoke")
    assert config.train_steps == 1600
    assert config.hyperparameters["population"] == 16
    with pytest.raises(Exception, match="unknown hyper-parameter 'popsize'"):
        resolve_config("cem", "none", preset="smoke", hyperparameters={"popsize": 4})


def test_cem_on_the_quadruped_saves_loads_and_is_reproducible(tmp_path):
    config = resolve_config("cem", "embedding", preset="smoke", episode_steps=20, train_steps=640, seed=3)
    actions = []
    for run in ("a", "b"):
        train(config, tmp_path / run)
        agent, _ = load_agent(tmp_path / run)
        observation = np.linspace(-1, 1, agent.obs_dim).astype(np.float32)
        actions.append(agent.predict(observation))
    assert actions[0].shape == (agent.act_dim,)
    np.testing.assert_array_equal(actions[0], actions[1])
    assert (tmp_path / "a" / "training_curve.csv").read_text().count("\n") == 3  # header + 2 generations


def test_cem_offers_its_policy_between_generations_and_the_curve_changes_nothing(tmp_path):
    budget = {"preset": "smoke", "episode_steps": 20, "train_steps": 640, "seed": 3}
    curved = train(resolve_config("cem", "none", curve_points=5, **budget), tmp_path / "curve")
    plain = train(resolve_config("cem", "none", curve_points=0, **budget), tmp_path / "plain")
    steps = [line.split(",")[0] for line in (curved / "evaluation_curve.csv").read_text().splitlines()[1:]]
    assert sorted(set(map(int, steps))) == [0, 320, 640]  # two generations of 16 x 20 steps, then the end
    observation = np.linspace(-1, 1, 16).astype(np.float32)
    np.testing.assert_array_equal(
        load_agent(curved)[0].predict(observation), load_agent(plain)[0].predict(observation)
    )
