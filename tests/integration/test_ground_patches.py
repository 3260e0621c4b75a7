"""Ground that changes under the robot, through the real env and PyBullet's contact points."""

import numpy as np
import pytest

from tests.conftest import corner_terrains

ICE = {"lateral_friction": 0.05, "stiffness": 0.95, "damping": 0.02}
CONCRETE = {"lateral_friction": 0.8, "stiffness": 1.0}


def walk(env, ground, steps=500, seed=0):
    """Open-loop walk; per step the info and, per foot contact, (foot x, the ground's friction)."""
    inner = env.unwrapped
    env.reset(seed=seed, options={"terrain": ground})
    infos, touches = [], []
    for _ in range(steps):
        _, _, terminated, _, info = env.step(np.zeros(14, np.float32))
        infos.append(info)
        for point in inner._client.getContactPoints(bodyA=inner._robot):
            if point[3] in inner._foot_index:
                touches.append((point[5][0], inner._client.getDynamicsInfo(point[2], -1)[1]))
        if terminated:
            break
    return infos, touches


def test_a_foot_on_the_ice_patch_has_the_ices_friction(make_env):
    env = make_env()
    infos, touches = walk(env, [{"from": 0, **CONCRETE}, {"from": 0.5, **ICE}])
    assert infos[-1]["x"] > 0.8, "the robot should walk onto the ice"
    on_ice = [friction for x, friction in touches if x > 0.55]
    on_concrete = [friction for x, friction in touches if x < 0.45]
    assert on_ice and set(np.round(on_ice, 6)) == {0.05}
    assert on_concrete and set(np.round(on_concrete, 6)) == {0.8}
    assert [i["patch"] for i in infos if i["x"] > 0.5][0] == 1
    assert all(i["terrain"]["lateral_friction"] == (0.05 if i["patch"] else 0.8) for i in infos)
    env.close()


def test_the_same_seed_and_patches_give_the_same_walk_and_a_rough_field_is_seeded(make_env):
    env = make_env()
    ground = [{"from": 0, "roughness": 1.5}, {"from": 0.6, **ICE, "roughness": 1.0}]
    first = [i["x"] for i in walk(env, ground, 200, seed=3)[0]]
    again = [i["x"] for i in walk(env, ground, 200, seed=3)[0]]
    other = [i["x"] for i in walk(env, ground, 200, seed=4)[0]]
    assert first == again and first != other
    flat = [i["x"] for i in walk(env, None, 200, seed=3)[0]]
    assert flat == [i["x"] for i in walk(env, {}, 200, seed=3)[0]]  # back on the plane after patches
    env.close()


@pytest.mark.slow
def test_every_corner_of_the_property_box_is_stable_on_the_roughest_ground(make_env):
    """No NaN and no foot through the ground at the 32 corners, on 5 cm roughness after a boundary."""
    for terrain in corner_terrains():
        env = make_env()
        inner = env.unwrapped
        env.reset(
            seed=0, options={"terrain": [{"from": 0, **terrain}, {"from": 0.3, **terrain, "roughness": 5}]}
        )
        lowest = np.inf
        for _ in range(300):
            obs, _, terminated, _, _ = env.step(np.zeros(14, np.float32))
            assert np.all(np.isfinite(obs)), terrain
            for foot in inner._feet:
                lowest = min(lowest, inner._client.getLinkState(inner._robot, foot)[0][2])
            if terminated:
                break
        assert lowest > -0.10, (terrain, lowest)  # 5 cm bumps down, and the softest ground sinks a few cm
        env.close()
