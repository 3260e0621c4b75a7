"""The ground must change what the robot does, or context cannot help any policy."""

import numpy as np
import pytest

from tests.conftest import corner_terrains

SEEDS = (0, 1, 2)


def walk(make_env, terrain, steps=1000, seed=0):
    env = make_env()
    env.reset(seed=seed, options={"terrain": terrain})
    total = 0.0
    zero = np.zeros(14, np.float32)
    for _ in range(steps):
        _, reward, terminated, _, info = env.step(zero)
        total += reward
        if terminated:
            break
    return total, info["distance"]


def test_low_friction_walks_clearly_less_far_than_high_friction(make_env):
    slippery = [walk(make_env, {"lateral_friction": 0.05}, seed=s)[1] for s in SEEDS]
    grippy = [walk(make_env, {"lateral_friction": 0.9}, seed=s)[1] for s in SEEDS]
    assert max(slippery) < 0.5 * min(grippy), (slippery, grippy)


@pytest.mark.slow
def test_soft_damped_ground_rewards_differ_clearly_from_stiff_undamped(make_env):
    soft = np.array([walk(make_env, {"stiffness": 0.0, "damping": 0.5}, seed=s)[0] for s in SEEDS])
    stiff = np.array([walk(make_env, {"stiffness": 1.0, "damping": 0.0}, seed=s)[0] for s in SEEDS])
    gap = abs(soft.mean() - stiff.mean())
    spread = max(soft.std(), stiff.std(), 1.0)
    assert gap > 5 * spread and gap > 0.05 * abs(stiff.mean()), (soft, stiff)


@pytest.mark.slow
def test_every_corner_of_the_property_box_simulates_stably(make_env):
    """No NaN and no foot sinking through the ground anywhere in the paper's ranges."""
    for terrain in corner_terrains():
        env = make_env()
        inner = env.unwrapped
        obs, _ = env.reset(seed=0, options={"terrain": terrain})
        lowest = np.inf
        for _ in range(300):
            obs, _, terminated, _, _ = env.step(np.zeros(14, np.float32))
            assert np.all(np.isfinite(obs)), terrain
            for foot in inner._feet:
                lowest = min(lowest, inner._client.getLinkState(inner._robot, foot)[0][2])
            if terminated:
                break
        # Foot centres are 0.02 m above a rigid floor; the softest ground may sink them a few cm.
        assert lowest > -0.05, (terrain, lowest)
        env.close()
