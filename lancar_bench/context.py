"""The context schema: five property levels per terrain property, and their one-hot encoding.

Each property's paper range is cut into five equal intervals, the levels ``very low`` …
``very high``. The context embedding of a set of levels is the concatenation, in
:data:`~lancar_bench.terrain.PROPERTY_NAMES` order, of one one-hot block of five floats per
property; a property whose level is unknown contributes an all-zero block (the paper's
"very low friction and very high damping" example).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from lancar_bench.errors import LancarError
from lancar_bench.terrain import PROPERTY_NAMES, PROPERTY_SPACE, Terrain

LEVELS: tuple[str, ...] = ("very low", "low", "medium", "high", "very high")
NUM_LEVELS = len(LEVELS)
EMBEDDING_DIM = NUM_LEVELS * len(PROPERTY_NAMES)  # 25

Levels = dict[str, str | None]
"""Property name -> level name, or None where the level is unknown."""


class ContextError(LancarError, ValueError):
    """An unknown property or level name."""


def check_level(prop: str, level: str | None) -> str | None:
    """Return ``level`` if it is one of :data:`LEVELS` (or None), else raise naming the valid ones."""
    if level is None or level in LEVELS:
        return level
    raise ContextError(f"{prop}: unknown level {level!r}; valid levels are {', '.join(LEVELS)}")


def value_to_level(prop: str, value: float) -> str:
    """The level of a physical value: which fifth of the property's range it falls in."""
    spec = PROPERTY_SPACE[prop]
    fraction = (spec.check(value) - spec.lower) / (spec.upper - spec.lower)
    return LEVELS[min(int(fraction * NUM_LEVELS), NUM_LEVELS - 1)]


def level_to_value(prop: str, level: str) -> float:
    """A representative physical value of a level: the middle of its interval."""
    index = LEVELS.index(check_level(prop, level))
    spec = PROPERTY_SPACE[prop]
    return spec.lower + (index + 0.5) * (spec.upper - spec.lower) / NUM_LEVELS


def level_interval(prop: str, level: str) -> tuple[float, float]:
    """The closed-open physical interval ``[low, high)`` of a level (the top one is closed)."""
    index = LEVELS.index(check_level(prop, level))
    spec = PROPERTY_SPACE[prop]
    width = (spec.upper - spec.lower) / NUM_LEVELS
    return spec.lower + index * width, spec.lower + (index + 1) * width


def terrain_levels(terrain: Terrain) -> Levels:
    """The true level of each property of a terrain."""
    return {name: value_to_level(name, value) for name, value in terrain.as_dict().items()}


def normalise_levels(levels: Mapping[str, str | None]) -> Levels:
    """Validate a partial levels mapping and fill the missing properties with None."""
    unknown = sorted(set(levels) - set(PROPERTY_NAMES))
    if unknown:
        raise ContextError(
            f"unknown property {', '.join(map(repr, unknown))}; "
            f"valid properties are {', '.join(PROPERTY_NAMES)}"
        )
    return {name: check_level(name, levels.get(name)) for name in PROPERTY_NAMES}


def encode_levels(levels: Mapping[str, str | None]) -> np.ndarray:
    """Concatenated one-hot blocks (25 float32); unknown properties give zero blocks.

    Example:
        >>> encode_levels({"lateral_friction": "very low", "damping": "very high"}).reshape(5, 5)[[1, 4]]
        array([[1., 0., 0., 0., 0.],
               [0., 0., 0., 0., 1.]], dtype=float32)
    """
    full = normalise_levels(levels)
    embedding = np.zeros(EMBEDDING_DIM, dtype=np.float32)
    for block, name in enumerate(PROPERTY_NAMES):
        level = full[name]
        if level is not None:
            embedding[block * NUM_LEVELS + LEVELS.index(level)] = 1.0
    return embedding


def decode_embedding(embedding: np.ndarray) -> Levels:
    """Inverse of :func:`encode_levels` for valid embeddings."""
    blocks = np.asarray(embedding, dtype=float).reshape(len(PROPERTY_NAMES), NUM_LEVELS)
    return {
        name: (LEVELS[int(block.argmax())] if block.max() > 0 else None)
        for name, block in zip(PROPERTY_NAMES, blocks, strict=True)
    }
