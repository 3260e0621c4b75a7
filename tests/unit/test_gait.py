import numpy as np
import pytest

from lancar_bench.envs.gait import TrotGait
from lancar_bench.envs.robot_spec import load_robot_spec


@pytest.fixture
def gait():
    return TrotGait(load_robot_spec("a1").gait)


def offsets_over_a_cycle(gait, clearance=0.06, penetration=0.005, n=2000):
    times = np.linspace(0.0, gait.period, n, endpoint=False)
    return times, np.stack([gait.foot_offsets(t, clearance, penetration) for t in times])


def test_trot_moves_diagonal_pairs_together(gait):
    _, offsets = offsets_over_a_cycle(gait)
    fr, fl, rr, rl = range(4)
    np.testing.assert_allclose(offsets[:, fr], offsets[:, rl])
    np.testing.assert_allclose(offsets[:, fl], offsets[:, rr])
    assert not np.allclose(offsets[:, fr], offsets[:, fl])


def test_swing_apex_is_the_clearance_height_and_stance_dips_by_the_penetration(gait):
    _, offsets = offsets_over_a_cycle(gait, clearance=0.07, penetration=0.01)
    z = offsets[:, 0, 2]
    assert z.max() == pytest.approx(0.07, rel=1e-3)
    assert z.min() == pytest.approx(-0.01, rel=1e-3)


def test_stance_sweeps_back_and_swing_returns_continuously(gait):
    length = gait.spec.step_length
    times, offsets = offsets_over_a_cycle(gait, n=4000)
    state = [gait.state(t) for t in times]
    x = offsets[:, 0, 0]
    stance = np.array([s.in_stance[0] for s in state])
    assert x[stance].max() == pytest.approx(length, abs=1e-3)
    assert x[stance].min() == pytest.approx(-length, abs=1e-3)
    # The foot path has no jumps: consecutive samples stay close in x and z.
    steps = np.abs(np.diff(offsets[:, 0, :], axis=0)).max()
    assert steps < 0.01
    assert gait.duty == pytest.approx(gait.spec.stance_period / gait.period)


def test_zero_clearance_and_penetration_keeps_the_foot_on_the_nominal_plane(gait):
    _, offsets = offsets_over_a_cycle(gait, clearance=0.0, penetration=0.0)
    np.testing.assert_allclose(offsets[:, :, 2], 0.0, atol=1e-12)


def array_offsets(gait, time, clearance, penetration):
    """The array formula the cached frames replaced, kept here as the reference."""
    from lancar_bench.envs.gait import _SWING_Z_PEAK, SWING_X, SWING_Z, bernstein

    state, length = gait.state(time), gait.spec.step_length
    stance_s = np.clip(state.phases / gait.duty, 0.0, 1.0)
    swing_s = np.clip((state.phases - gait.duty) / (1.0 - gait.duty), 0.0, 1.0)
    stance_x = length * (1.0 - 2.0 * stance_s)
    stance_z = -penetration * np.cos(np.pi * stance_x / (2.0 * length))
    basis = bernstein(swing_s)
    offsets = np.zeros((4, 3))
    offsets[:, 0] = np.where(state.in_stance, stance_x, length * (basis @ SWING_X))
    offsets[:, 2] = np.where(state.in_stance, stance_z, clearance * (basis @ SWING_Z) / _SWING_Z_PEAK)
    return offsets


def test_cached_frames_give_exactly_the_array_formulas_offsets(gait):
    rng = np.random.default_rng(0)
    for step in range(300):
        time = step * 0.01  # the control loop's instants
        clearance, penetration = rng.uniform(0.0, 0.1), rng.uniform(0.0, 0.02)
        for frame in (gait.frame(time), gait.frame(time)):  # computed, then from the cache
            cached = gait.offsets_of(frame, clearance, penetration)
            assert cached.tolist() == array_offsets(gait, time, clearance, penetration).tolist()
            assert list(frame.phases) == gait.state(time).phases.tolist()
