"""Ground made of patches along x: each patch its own five properties and, optionally, roughness.

A :class:`Ground` of one flat patch is the paper's ground (one terrain per episode). More patches
give ground that changes under the robot: dry concrete for 0–1.5 m, ice from 1.5 m. The env builds
each patch as its own static body with its own contact dynamics, so a foot takes the values of
the patch it touches.

The user-facing form is a list of mappings, each with ``from`` (metres along x where the patch
begins; the first patch begins at 0, where the robot starts), any subset of the five properties
(the others nominal), and ``roughness`` (cm, the amplitude of a seeded random height field; 0, the
default, is flat)::

    [{"from": 0.0, "lateral_friction": 0.8}, {"from": 1.5, "lateral_friction": 0.05, "roughness": 2}]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from lancar_bench.errors import TerrainError
from lancar_bench.terrain import Terrain

MAX_START = 100.0  # m: no episode walks further than this
MAX_ROUGHNESS = 5.0  # cm: beyond this an A1's 4 cm swing clearance trips on every step
PATCH_KEYS = ("from", "roughness")


@dataclass(frozen=True)
class Patch:
    """One stretch of ground: where it begins, its properties, and its roughness (cm)."""

    start: float
    terrain: Terrain
    roughness: float = 0.0

    def as_dict(self) -> dict[str, float]:
        """The user-facing form: ``from``, the five values, ``roughness``."""
        return {"from": self.start, **self.terrain.as_dict(), "roughness": self.roughness}


@dataclass(frozen=True)
class Ground:
    """Patches in order along x; the last one goes on for ever."""

    patches: tuple[Patch, ...]

    @classmethod
    def flat(cls, terrain: Terrain) -> Ground:
        """One flat patch: the paper's ground."""
        return cls((Patch(0.0, terrain),))

    @classmethod
    def of(cls, value: Any) -> Ground:
        """A ground from a :class:`Terrain`, a mapping of properties, a list of patches or a Ground.

        Raises:
            TerrainError (a ``ValueError``): naming the patch that is unsorted, overlapping, out
            of range or has an unknown key.
        """
        if isinstance(value, Ground):
            return value
        if isinstance(value, Terrain):
            return cls.flat(value)
        if value is None or isinstance(value, Mapping):
            return cls.flat(Terrain.from_mapping(value))
        if isinstance(value, Sequence) and not isinstance(value, str):
            return cls(tuple(_patches(value)))
        raise TerrainError(f"a ground is a mapping of properties or a list of patches, got {value!r}")

    @property
    def is_flat_single(self) -> bool:
        """One patch and no roughness: the env uses its plain plane, as for the paper."""
        return len(self.patches) == 1 and self.patches[0].roughness == 0.0

    def index_at(self, x: float) -> int:
        """The patch under position ``x`` (before the first patch: the first)."""
        index = 0
        for i, patch in enumerate(self.patches):
            if x >= patch.start:
                index = i
        return index

    def as_list(self) -> list[dict[str, float]]:
        """The user-facing form of every patch."""
        return [patch.as_dict() for patch in self.patches]


def _patches(entries: Sequence[Any]) -> list[Patch]:
    if not entries:
        raise TerrainError("a ground needs at least one patch")
    patches: list[Patch] = []
    for number, entry in enumerate(entries):
        where = f"patch #{number}"
        if not isinstance(entry, Mapping):
            raise TerrainError(f"{where}: a patch is a mapping with 'from' and properties, got {entry!r}")
        values = dict(entry)
        start = _number(values.pop("from", 0.0 if number == 0 else None), f"{where}: 'from'")
        roughness = _number(values.pop("roughness", 0.0), f"{where}: 'roughness'")
        if number == 0 and start != 0.0:
            raise TerrainError(
                f"{where}: the first patch must start at 0 (where the robot starts), got {start:g}"
            )
        if not 0.0 <= start <= MAX_START:
            raise TerrainError(f"{where}: 'from' = {start:g} is outside [0, {MAX_START:g}] m")
        if patches and start < patches[-1].start:
            raise TerrainError(
                f"{where}: patches must be sorted by 'from'; {start:g} comes after {patches[-1].start:g}"
            )
        if patches and start == patches[-1].start:
            raise TerrainError(f"{where}: it overlaps patch #{number - 1}, which also starts at {start:g} m")
        if not 0.0 <= roughness <= MAX_ROUGHNESS:
            raise TerrainError(
                f"{where}: 'roughness' = {roughness:g} cm is outside [0, {MAX_ROUGHNESS:g}] cm"
            )
        try:
            terrain = Terrain.from_mapping(values)
        except TerrainError as error:
            raise TerrainError(f"{where}: {error}; a patch may also have {', '.join(PATCH_KEYS)}") from None
        patches.append(Patch(start, terrain, roughness))
    return patches


def _number(value: Any, what: str) -> float:
    if value is None:
        raise TerrainError(f"{what} is missing")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise TerrainError(f"{what} = {value!r} is not a number") from None
    if math.isnan(number):
        raise TerrainError(f"{what} is not a number (NaN)")
    return number
