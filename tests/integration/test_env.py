"""The Gymnasium contract of lancar_bench/Quadruped-v0, on the real PyBullet simulation."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import lancar_bench
from lancar_bench.envs.quadruped import ACTION_DIM, OBS_DIM, REWARD_TERMS
from lancar_bench.envs.robot_spec import available_robots


def run(env, steps, seed=0, terrain=None, action=None):
    obs, _ = env.reset(seed=seed, options={"terrain": terrain} if terrain else None)
    action = np.zeros(ACTION_DIM, np.float32) if action is None else action
    observations, rewards, infos = [obs], [], []
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        rewards.append(reward)
        infos.append(info)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards), infos


def test_id_is_registered_on_import_with_a_5000_step_limit():
    assert lancar_bench.ENV_ID == "lancar_bench/Quadruped-v0"
    spec = gym.spec("lancar_bench/Quadruped-v0")
    assert spec.max_episode_steps == 5000


def test_max_episode_steps_is_overridable(make_env):
    env = make_env(max_episode_steps=7)
    _, rewards, infos = run(env, 50)
    assert len(rewards) == 7


def test_spaces_match_the_contract(make_env):
    env = make_env()
    assert env.action_space.shape == (ACTION_DIM,) == (14,)
    assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    assert env.observation_space.shape == (OBS_DIM,) == (16,)


def test_gymnasium_check_env_passes_without_warnings():
    env = gym.make(lancar_bench.ENV_ID).unwrapped
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env, skip_render_check=True)
    finally:
        env.close()


def test_zero_action_walks_forward_on_nominal_ground(make_env):
    observations, rewards, infos = run(make_env(), 500)
    assert len(rewards) == 500 and not infos[-1]["fell"]
    assert infos[-1]["distance"] > 1.0  # about 0.3 m/s
    assert infos[-1]["drift"] < 0.3
    contacts = observations[:, 12:16]
    assert set(np.unique(contacts)) <= {0.0, 1.0}
    assert 0.2 < contacts.mean() < 1.0  # feet lift and land: a gait, not a stand
    phases = observations[:, 8:12]
    assert phases.min() >= 0.0 and phases.max() < 1.0


@pytest.mark.parametrize("robot", available_robots())
def test_every_shipped_robot_walks_forward_open_loop(make_env, robot):
    """A robot is a data file: each shipped spec must trot forward with the zero action."""
    _, _, infos = run(make_env(robot=robot), 400)
    assert len(infos) == 400 and not infos[-1]["fell"]
    assert infos[-1]["distance"] > 0.8


def test_info_reports_distance_drift_fell_and_reward_terms_that_sum_to_the_reward(make_env):
    for mode in ("paper", "progress"):
        _, rewards, infos = run(make_env(reward_mode=mode), 30)
        for reward, info in zip(rewards, infos, strict=True):
            assert {"distance", "drift", "fell", "terrain"} <= set(info)
            terms = [info[f"reward_{term}"] for term in REWARD_TERMS]
            assert reward == pytest.approx(sum(terms), abs=1e-9)


def test_paper_reward_sums_positions_along_x(make_env):
    _, rewards, infos = run(make_env(), 300)
    info = infos[-1]
    assert info["reward_distance"] == pytest.approx(info["distance"])
    assert info["reward_drift"] == 0.0 and info["reward_progress"] == 0.0
    # Tilt and rate penalties carry the paper's weights 10 and 0.03.
    assert all(i["reward_roll_pitch"] <= 0 and i["reward_body_rates"] <= 0 for i in infos)


def test_progress_reward_is_forward_speed_with_a_drift_penalty(make_env):
    _, _, infos = run(make_env(reward_mode="progress"), 300)
    speeds = [i["reward_progress"] for i in infos]
    assert 0.1 < np.mean(speeds) < 1.0  # m/s
    assert all(i["reward_distance"] == 0.0 and i["reward_drift"] <= 0.0 for i in infos)


def test_unknown_reward_mode_names_the_valid_ones():
    with pytest.raises(ValueError, match="'speed'.*paper, progress"):
        gym.make(lancar_bench.ENV_ID, reward_mode="speed")


def test_same_seed_terrain_and_actions_give_identical_trajectories(make_env):
    rng = np.random.default_rng(3)
    actions = rng.uniform(-0.5, 0.5, (200, ACTION_DIM)).astype(np.float32)
    terrain = {"lateral_friction": 0.4, "stiffness": 0.2, "damping": 0.3, "restitution": 0.1}

    def trajectory(env):
        obs, _ = env.reset(seed=11, options={"terrain": terrain})
        out = [obs]
        for action in actions:
            obs, reward, terminated, _, info = env.step(action)
            out.append(np.append(obs, [reward, info["distance"]]))
            if terminated:
                break
        return out

    first_env = make_env()
    first = trajectory(first_env)
    run(first_env, 50, seed=5, terrain={"lateral_friction": 0.1})  # another episode in between
    again = trajectory(first_env)
    fresh = trajectory(make_env())
    for a, b, c in zip(first, again, fresh, strict=True):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)


def test_different_seeds_start_differently(make_env):
    env = make_env()
    a, _, _ = run(env, 100, seed=0)
    b, _, _ = run(env, 100, seed=1)
    assert not np.array_equal(a, b)


def test_observation_noise_is_optional_and_seeded(make_env):
    quiet, _, _ = run(make_env(), 20, seed=2)
    noisy, _, _ = run(make_env(obs_noise_std=0.05), 20, seed=2)
    noisy_again, _, _ = run(make_env(obs_noise_std=0.05), 20, seed=2)
    np.testing.assert_array_equal(noisy, noisy_again)
    assert not np.allclose(quiet[:, :8], noisy[:, :8])
    np.testing.assert_array_equal(quiet[:, 8:], noisy[:, 8:])  # phases and contacts stay exact


@pytest.mark.parametrize(
    ("terrain", "message"),
    [
        ({"lateral_friction": 1.5}, r"lateral_friction=1.5 is outside its valid range \[0, 1\]"),
        ({"damping": -0.1}, r"damping=-0.1 is outside its valid range \[0, 0.5\]"),
        ({"ice": 1.0}, r"unknown terrain property 'ice'"),
    ],
)
def test_bad_terrain_raises_value_error_naming_it(make_env, terrain, message):
    env = make_env()
    with pytest.raises(ValueError, match=message):
        env.reset(seed=0, options={"terrain": terrain})


def test_terrain_is_applied_and_reported(make_env):
    env = make_env()
    _, info = env.reset(seed=0, options={"terrain": {"lateral_friction": 0.3}})
    assert info["terrain"]["lateral_friction"] == 0.3
    assert info["terrain"]["damping"] == 0.1  # nominal
    inner = env.unwrapped
    dynamics = inner._client.getDynamicsInfo(inner._ground, -1)
    assert dynamics[1] == pytest.approx(0.3)  # lateral friction of the ground


def test_rgb_array_render_gives_a_frame(make_env):
    env = make_env(render_mode="rgb_array", render_size=(64, 48))
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # not a blank image
