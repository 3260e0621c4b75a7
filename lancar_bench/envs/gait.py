"""Open-loop trot: Bezier swing curve and sinusoidal stance, per leg.

The foot trajectory is the MIT Cheetah one (Hyun et al., "High speed trot-running", 2014):
during stance the foot slides back from ``+L`` to ``-L`` along a shallow cosine that pushes
``delta`` below the nominal height; during swing it returns forward along a 12-point Bezier
curve whose apex is the clearance height. spot-mini-mini uses the same shape; this is our own
vectorised implementation (all four legs in a few NumPy operations, no Python loop).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

from lancar_bench.envs.robot_spec import GaitSpec

# Control points of the swing curve in units of step length (x) and clearance (z), from Hyun et
# al. 2014: the foot first pulls back a little, lifts, swings through and reaches down early.
SWING_X = np.array([-1.0, -1.4, -1.5, -1.5, -1.5, 0.0, 0.0, 0.0, 1.5, 1.5, 1.4, 1.0])
SWING_Z = np.array([0.0, 0.0, 0.9, 0.9, 0.9, 0.9, 0.9, 1.1, 1.1, 1.1, 0.0, 0.0])
_DEGREE = len(SWING_X) - 1
_BINOMIALS = np.array([comb(_DEGREE, k) for k in range(_DEGREE + 1)], dtype=float)
_POWERS = np.arange(_DEGREE + 1, dtype=float)


def bernstein(t: np.ndarray) -> np.ndarray:
    """Bernstein basis of the swing curve's degree at parameters ``t`` (shape ``(n, 12)``)."""
    t = t[:, None]
    return _BINOMIALS * t**_POWERS * (1.0 - t) ** (_DEGREE - _POWERS)


# Normalise the curve so that ``clearance_height`` is the true apex, not a control-point value.
_SWING_Z_PEAK = float((bernstein(np.linspace(0.0, 1.0, 1001)) @ SWING_Z).max())


@dataclass(frozen=True)
class GaitState:
    """Where each leg is in its cycle."""

    phases: np.ndarray  # (4,) cycle phase in [0, 1): [0, duty) stance, [duty, 1) swing
    in_stance: np.ndarray  # (4,) bool


@dataclass(frozen=True)
class GaitFrame:
    """The time-dependent part of the foot offsets at one instant, for the spec's step length.

    The clearance and penetration (policy-modulated every step) only scale ``swing_lift`` and
    ``stance_dip``, so a frame is computed once per control time and reused by every episode. Its
    numbers are Python floats: the control loop does its per-leg arithmetic on floats.
    """

    phases: tuple[float, ...]  # per leg, cycle phase in [0, 1)
    in_stance: tuple[bool, ...]
    x: tuple[float, ...]  # forward offsets
    stance_dip: tuple[float, ...]  # stance height profile per unit of penetration depth
    swing_lift: tuple[float, ...]  # swing height profile: the Bezier z before the clearance scaling

    def heights(self, clearance: float, penetration: float) -> list[float]:
        """Per leg, the foot's height offset at this clearance and penetration depth."""
        return [
            -penetration * dip if stance else clearance * lift / _SWING_Z_PEAK
            for stance, dip, lift in zip(self.in_stance, self.stance_dip, self.swing_lift, strict=True)
        ]


class TrotGait:
    """Foot offsets of a trot as a function of time.

    Example:
        >>> from lancar_bench.envs.robot_spec import load_robot_spec
        >>> gait = TrotGait(load_robot_spec("a1").gait)
        >>> gait.foot_offsets(0.0, clearance=0.06, penetration=0.005).shape
        (4, 3)
    """

    MAX_CACHED_FRAMES = 100_000
    """Bound on :meth:`frame`'s cache (a 5000-step episode at 100 Hz uses 5000)."""

    def __init__(self, spec: GaitSpec) -> None:
        self.spec = spec
        self.period = spec.stance_period + spec.swing_period
        self.duty = spec.stance_period / self.period
        self.offsets = np.asarray(spec.phase_offsets, dtype=float)
        self._frames: dict[float, GaitFrame] = {}

    def state(self, time: float) -> GaitState:
        """Phase of every leg at ``time`` seconds since the gait started."""
        phases = (time / self.period + self.offsets) % 1.0
        return GaitState(phases=phases, in_stance=phases < self.duty)

    def foot_offsets(
        self, time: float, clearance: float, penetration: float, step_length: float | None = None
    ) -> np.ndarray:
        """``(4, 3)`` foot displacements (x, y, z) from the nominal stance at ``time``."""
        return self.foot_offsets_at(self.state(time), clearance, penetration, step_length)

    def foot_offsets_at(
        self, state: GaitState, clearance: float, penetration: float, step_length: float | None = None
    ) -> np.ndarray:
        """Like :meth:`foot_offsets`, for an already computed :class:`GaitState`."""
        return self.offsets_of(self._frame_of(state, step_length), clearance, penetration)

    def frame(self, time: float) -> GaitFrame:
        """The :class:`GaitFrame` at ``time``, computed on first use and then cached.

        The control loop asks for the same few thousand instants in every episode, so the gait's
        Bezier basis and trigonometry run once per instant instead of once per step.
        """
        frame = self._frames.get(time)
        if frame is None:
            if len(self._frames) >= self.MAX_CACHED_FRAMES:
                self._frames.clear()
            frame = self._frames[time] = self._frame_of(self.state(time), None)
        return frame

    def _frame_of(self, state: GaitState, step_length: float | None) -> GaitFrame:
        length = self.spec.step_length if step_length is None else step_length
        stance_s = np.clip(state.phases / self.duty, 0.0, 1.0)
        swing_s = np.clip((state.phases - self.duty) / (1.0 - self.duty), 0.0, 1.0)
        # Stance: straight back from +L to -L, dipping by the penetration depth at mid-stance.
        stance_x = length * (1.0 - 2.0 * stance_s)
        dip = np.cos(np.pi * stance_x / (2.0 * length)) if length > 0 else np.ones_like(stance_x)
        # Swing: the Bezier curve from -L to +L.
        basis = bernstein(swing_s)
        swing_x = length * (basis @ SWING_X)
        return GaitFrame(
            phases=tuple(state.phases.tolist()),
            in_stance=tuple(state.in_stance.tolist()),
            x=tuple(np.where(state.in_stance, stance_x, swing_x).tolist()),
            stance_dip=tuple(dip.tolist()),
            swing_lift=tuple((basis @ SWING_Z).tolist()),
        )

    @staticmethod
    def offsets_of(frame: GaitFrame, clearance: float, penetration: float) -> np.ndarray:
        """``(4, 3)`` foot displacements of ``frame`` at this clearance and penetration depth."""
        offsets = np.zeros((len(frame.x), 3))
        offsets[:, 0] = frame.x
        offsets[:, 2] = frame.heights(clearance, penetration)
        return offsets
