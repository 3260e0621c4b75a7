import numpy as np
import pytest

from lancar_bench.context import (
    EMBEDDING_DIM,
    LEVELS,
    ContextError,
    decode_embedding,
    encode_levels,
    level_interval,
    level_to_value,
    terrain_levels,
    value_to_level,
)
from lancar_bench.terrain import PROPERTY_NAMES, PROPERTY_SPACE, Terrain


def test_the_papers_example_embedding():
    """'very low friction and very high damping' -> [1,0,0,0,0] for friction, [0,0,0,0,1] for damping."""
    embedding = encode_levels({"lateral_friction": "very low", "damping": "very high"})
    blocks = embedding.reshape(5, 5)
    assert embedding.shape == (EMBEDDING_DIM,) == (25,)
    np.testing.assert_array_equal(blocks[PROPERTY_NAMES.index("lateral_friction")], [1, 0, 0, 0, 0])
    np.testing.assert_array_equal(blocks[PROPERTY_NAMES.index("damping")], [0, 0, 0, 0, 1])
    for unknown in ("restitution", "rolling_friction", "stiffness"):
        np.testing.assert_array_equal(blocks[PROPERTY_NAMES.index(unknown)], 0)


def test_levels_are_five_equal_intervals_of_each_range():
    assert LEVELS == ("very low", "low", "medium", "high", "very high")
    for name, spec in PROPERTY_SPACE.items():
        width = (spec.upper - spec.lower) / 5
        for index, level in enumerate(LEVELS):
            low, high = level_interval(name, level)
            assert low == pytest.approx(spec.lower + index * width)
            assert high == pytest.approx(spec.lower + (index + 1) * width)
            assert value_to_level(name, low + width * 0.01) == level
            assert value_to_level(name, level_to_value(name, level)) == level
        assert value_to_level(name, spec.upper) == "very high"
        assert value_to_level(name, spec.lower) == "very low"


def test_boundaries_belong_to_the_upper_level():
    assert value_to_level("lateral_friction", 0.2) == "low"
    assert value_to_level("damping", 0.1) == "low"
    assert value_to_level("rolling_friction", 48000) == "low"


def test_value_out_of_range_is_rejected():
    with pytest.raises(ValueError, match=r"\[0, 0.2\]"):
        value_to_level("restitution", 0.3)


def test_unknown_level_and_property_name_the_valid_ones():
    with pytest.raises(ContextError, match="very low, low, medium, high, very high"):
        encode_levels({"damping": "wet"})
    with pytest.raises(ContextError, match="'friction'"):
        encode_levels({"friction": "low"})


def test_decode_inverts_encode():
    levels = {
        "restitution": "high",
        "lateral_friction": None,
        "rolling_friction": "low",
        "stiffness": "medium",
        "damping": None,
    }
    assert decode_embedding(encode_levels(levels)) == levels


def test_terrain_levels_cover_all_five():
    assert terrain_levels(Terrain()) == {
        "restitution": "very low",
        "lateral_friction": "very high",
        "rolling_friction": "very low",
        "stiffness": "very high",
        "damping": "low",
    }
