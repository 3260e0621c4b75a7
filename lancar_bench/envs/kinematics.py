"""Analytic 3-DOF leg kinematics for quadrupeds with the Unitree joint layout.

Each leg has an abduction joint about the body x axis, then a hip and a knee joint about the
(abducted) y axis. Foot positions are given relative to the abduction joint, in the body frame:
x forward, y left, z up. Positive hip angles swing the foot backwards; the knee bends with
negative angles. All functions work on arrays of shape ``(legs, 3)`` at once.
"""

from __future__ import annotations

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
    q2 = -np.arccos(np.clip(cos_knee, -1.0, 1.0))
    k1 = thigh + calf * np.cos(q2)
    k2 = calf * np.sin(q2)
    q1 = np.arctan2(-x, -z_leg) - np.arctan2(k2, k1)
    return np.stack([q0, q1, q2], axis=1)
