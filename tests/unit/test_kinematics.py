import numpy as np
import pybullet_data
import pytest

from lancar_bench.envs.bullet import BulletWorld
from lancar_bench.envs.kinematics import LegIK, forward_kinematics, inverse_kinematics
from lancar_bench.envs.robot_spec import available_robots, load_robot_spec


def random_angles(rng, n=64):
    columns = [rng.uniform(-0.6, 0.6, n), rng.uniform(-0.5, 1.8, n), rng.uniform(-2.6, -0.95, n)]
    return np.stack(columns, axis=1)


@pytest.mark.parametrize("robot", available_robots())
def test_inverse_kinematics_inverts_forward_kinematics(robot):
    spec = load_robot_spec(robot)
    rng = np.random.default_rng(0)
    angles = random_angles(rng)
    offsets = np.resize(spec.lateral_signs * spec.hip_offset, len(angles))
    feet = forward_kinematics(angles, offsets, spec.thigh_length, spec.calf_length)
    recovered = inverse_kinematics(feet, offsets, spec.thigh_length, spec.calf_length)
    np.testing.assert_allclose(recovered, angles, atol=1e-9)


def test_unreachable_targets_give_finite_angles_that_reach_towards_them():
    spec = load_robot_spec("a1")
    offsets = spec.lateral_signs * spec.hip_offset
    far = np.array([[0.0, -0.085, -1.0], [0.5, 0.085, -0.1], [0.0, 0.0, 0.0], [0.0, 0.085, -0.25]])
    angles = inverse_kinematics(far, offsets, spec.thigh_length, spec.calf_length)
    assert np.all(np.isfinite(angles))
    # A target below the reach: the knee straightens and the foot sits at full reach.
    assert angles[0, 2] == pytest.approx(0.0, abs=1e-9)
    stretched = forward_kinematics(angles[:1], offsets[:1], spec.thigh_length, spec.calf_length)
    full_reach = np.hypot(spec.hip_offset, spec.thigh_length + spec.calf_length)
    assert np.linalg.norm(stretched[0]) == pytest.approx(full_reach, abs=1e-9)


@pytest.mark.parametrize("robot", available_robots())
def test_spec_geometry_matches_pybullets_own_forward_kinematics(robot):
    """The numbers in the robot spec must describe the URDF: compare with PyBullet's link poses."""
    spec = load_robot_spec(robot)
    world = BulletWorld()
    try:
        world.setAdditionalSearchPath(pybullet_data.getDataPath())
        body = world.loadURDF(spec.urdf, [0, 0, 1], useFixedBase=True)
        index = {}
        for j in range(world.getNumJoints(body)):
            info = world.getJointInfo(body, j)
            index[info[1].decode()] = j
            index[info[12].decode()] = j
        angles = random_angles(np.random.default_rng(1), n=4)
        for name, angle in zip(spec.joint_names, angles.ravel(), strict=True):
            world.resetJointState(body, index[name], angle)
        # PyBullet reports the base's centre of mass; the URDF frame is offset from it.
        com, _ = world.getBasePositionAndOrientation(body)
        inertial_offset = np.array(world.getDynamicsInfo(body, -1)[3])
        origin = np.array(com) - inertial_offset
        offsets = spec.lateral_signs * spec.hip_offset
        predicted = forward_kinematics(angles, offsets, spec.thigh_length, spec.calf_length)
        for leg, link in enumerate(spec.foot_links):
            actual = np.array(world.getLinkState(body, index[link], computeForwardKinematics=True)[4])
            np.testing.assert_allclose(actual - origin - spec.hip_positions[leg], predicted[leg], atol=1e-4)
    finally:
        world.disconnect()


@pytest.mark.parametrize("robot", available_robots())
def test_leg_ik_on_floats_gives_exactly_the_array_versions_angles(robot):
    """The control loop's float IK must not change a walk: equal to the last bit, reachable or not."""
    spec = load_robot_spec(robot)
    offsets = spec.lateral_signs * spec.hip_offset
    solver = LegIK(offsets, spec.thigh_length, spec.calf_length)
    rng = np.random.default_rng(3)
    nominal = spec.nominal_feet()
    for spread in (0.01, 0.08, 0.5):  # near the stance, across the workspace, far out of reach
        for _ in range(300):
            feet = nominal + rng.normal(0.0, spread, nominal.shape)
            expected = inverse_kinematics(feet, offsets, spec.thigh_length, spec.calf_length).ravel()
            assert solver.angles(feet.ravel().tolist()) == expected.tolist()
