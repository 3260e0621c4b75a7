"""Analytic 3-DOF leg kinematics for quadrupeds with the Unitree joint layout.

Each leg has an abduction joint about the body x axis, then a hip and a knee joint about the
(abducted) y axis. Foot positions are given relative to the abduction joint, in the body frame:
x forward, y left, z up. Positive hip angles swing the foot backwards; the knee bends with
negative angles. All functions work on arrays of shape ``(legs, 3)`` at once.
"""

from __future__ import annotations

import math

import numpy as np


def forward_kinematics(
    angles: np.ndarray, lateral_offsets: np.ndarray, thigh: float, calf: float
) -> np.ndarray:
    """Foot positions ``(n, 3)`` for joint angles ``(n, 3)``.

    Args:
        angles: abduction, hip, knee angle per leg (radians).
        lateral_offsets: signed distance from abduction axis to hip joint per leg (+ left).
        thigh: hip-to-knee length (m).
        calf: knee-to-foot length (m).
    """
    q0, q1, q2 = angles[:, 0], angles[:, 1], angles[:, 2]
    x = -thigh * np.sin(q1) - calf * np.sin(q1 + q2)
    z_leg = -thigh * np.cos(q1) - calf * np.cos(q1 + q2)
    y = lateral_offsets * np.cos(q0) - z_leg * np.sin(q0)
    z = lateral_offsets * np.sin(q0) + z_leg * np.cos(q0)
    return np.stack([x, y, z], axis=1)


def inverse_kinematics(
    feet: np.ndarray, lateral_offsets: np.ndarray, thigh: float, calf: float
) -> np.ndarray:
    """Joint angles ``(n, 3)`` that put each foot at ``feet`` ``(n, 3)``.

    Targets out of reach are projected onto the reachable workspace (the leg stretches towards
    them) instead of producing NaN, so a policy's residuals can never break the simulation.
    """
    x, y, z = feet[:, 0], feet[:, 1], feet[:, 2]
    # Abduction: rotating about x keeps y^2 + z^2; the leg plane sits lateral_offset from the axis.
    plane_sq = np.maximum(y * y + z * z - lateral_offsets**2, 1e-8)
    z_leg = -np.sqrt(plane_sq)
    q0 = np.arctan2(z, y) - np.arctan2(z_leg, lateral_offsets)
    q0 = (q0 + np.pi) % (2 * np.pi) - np.pi
    # Two-link planar leg in (x, z_leg); clamp the reach so arccos stays defined.
    reach_sq = x * x + z_leg * z_leg
    cos_knee = (reach_sq - thigh**2 - calf**2) / (2 * thigh * calf)
    # min/max rather than np.clip: the same values, at a fraction of clip's call overhead.
    q2 = -np.arccos(np.minimum(np.maximum(cos_knee, -1.0), 1.0))
    k1 = thigh + calf * np.cos(q2)
    k2 = calf * np.sin(q2)
    q1 = np.arctan2(-x, -z_leg) - np.arctan2(k2, k1)
    angles = np.empty((len(q0), 3))
    angles[:, 0], angles[:, 1], angles[:, 2] = q0, q1, q2
    return angles


class LegIK:
    """:func:`inverse_kinematics` for one robot's legs, on flat lists of Python floats.

    The control loop solves four legs 100 times a simulated second, where NumPy's per-call cost on
    (4, 3) arrays was a fifth of the non-physics time. This does the arithmetic on floats and calls
    NumPy only for ``arctan2`` and ``arccos``, in two batches: NumPy's versions of those two differ
    from ``math``'s in the last bit for about 8% of inputs, and this must give exactly the angles
    :func:`inverse_kinematics` gives (``tests/unit/test_kinematics.py``), so that a speed-up never
    changes a simulated walk. Every other operation is the same IEEE operation in the same order.
    """

    def __init__(self, lateral_offsets: np.ndarray, thigh: float, calf: float) -> None:
        self.lateral = [float(v) for v in lateral_offsets]
        self.lateral_sq = [float(v) for v in np.asarray(lateral_offsets, dtype=float) ** 2]
        self.thigh, self.calf = float(thigh), float(calf)
        self._thigh_sq = self.thigh**2
        self._calf_sq = self.calf**2
        self._two_thigh_calf = 2 * self.thigh * self.calf

    def angles(self, feet: list[float]) -> list[float]:
        """Joint angles ``[q0, q1, q2]`` per leg, flat, for foot positions ``[x, y, z]`` per leg, flat."""
        xs, ys, zs = feet[0::3], feet[1::3], feet[2::3]
        # Comparisons, not min/max calls: the same values as np.maximum/np.clip, NaN included.
        plane_sq = [y * y + z * z - sq for y, z, sq in zip(ys, zs, self.lateral_sq, strict=True)]
        z_legs = [-math.sqrt(1e-8 if v < 1e-8 else v) for v in plane_sq]
        cos_knee = [
            (x * x + zl * zl - self._thigh_sq - self._calf_sq) / self._two_thigh_calf
            for x, zl in zip(xs, z_legs, strict=True)
        ]
        cos_knee = [-1.0 if c < -1.0 else 1.0 if c > 1.0 else c for c in cos_knee]
        q2 = (-np.arccos(cos_knee)).tolist()
        first = np.arctan2(
            [*zs, *z_legs, *(-x for x in xs)], [*ys, *self.lateral, *(-zl for zl in z_legs)]
        ).tolist()
        knee = np.arctan2(
            [self.calf * math.sin(q) for q in q2], [self.thigh + self.calf * math.cos(q) for q in q2]
        ).tolist()
        n = len(self.lateral)
        out: list[float] = []
        for leg in range(n):
            q0 = first[leg] - first[n + leg]
            out += ((q0 + math.pi) % (2 * math.pi) - math.pi, first[2 * n + leg] - knee[leg], q2[leg])
        return out
