"""The training budgets of ``presets.toml``, by name."""

from __future__ import annotations

import tomllib
from importlib import resources
from typing import Any

from lancar_bench.errors import LancarError

PRESETS: dict[str, Any] = tomllib.loads((resources.files("lancar_bench") / "presets.toml").read_text())


def check_preset(name: str) -> dict[str, Any]:
    """The preset table ``name``; an unknown name lists the valid ones."""
    if name not in PRESETS:
        raise LancarError(f"unknown preset {name!r}; valid presets are {', '.join(PRESETS)}")
    return PRESETS[name]


def check_curve_points(points: int) -> int:
    """An evaluation curve's point count (0: no curve); a negative count is refused."""
    if points < 0:
        raise LancarError(f"curve points must be 0 (no evaluation curve) or more, got {points}")
    return points
