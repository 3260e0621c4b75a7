import math

import numpy as np
import pytest

from lancar_bench.terrain import (
    PROPERTY_NAMES,
    PROPERTY_SPACE,
    Terrain,
    TerrainError,
    contact_dynamics,
)


def test_property_space_has_the_papers_five_properties_and_ranges():
    assert PROPERTY_NAMES == ("restitution", "lateral_friction", "rolling_friction", "stiffness", "damping")
    ranges = {name: (spec.lower, spec.upper) for name, spec in PROPERTY_SPACE.items()}
    assert ranges == {
        "restitution": (0.0, 0.2),
        "lateral_friction": (0.0, 1.0),
        "rolling_friction": (2e4, 1.6e5),
        "stiffness": (0.0, 1.0),
        "damping": (0.0, 0.5),
    }
    for spec in PROPERTY_SPACE.values():
        assert spec.lower <= spec.nominal <= spec.upper


def test_missing_keys_take_nominal_values():
    terrain = Terrain.from_mapping({"lateral_friction": 0.05})
    assert terrain.lateral_friction == 0.05
    for name in PROPERTY_NAMES:
        if name != "lateral_friction":
            assert getattr(terrain, name) == PROPERTY_SPACE[name].nominal


def test_unknown_key_names_it_and_the_valid_keys():
    with pytest.raises(ValueError, match=r"'friction'.*restitution, lateral_friction, rolling_friction"):
        Terrain.from_mapping({"friction": 0.3})


@pytest.mark.parametrize("name", PROPERTY_NAMES)
def test_out_of_range_value_is_rejected_with_its_range_never_clamped(name):
    spec = PROPERTY_SPACE[name]
    for bad in (spec.lower - abs(spec.upper) * 0.01 - 1e-6, spec.upper * 1.01 + 1e-6, math.nan):
        with pytest.raises(TerrainError, match=name) as caught:
            Terrain.from_mapping({name: bad})
        assert f"[{spec.lower:g}, {spec.upper:g}]" in str(caught.value)
        assert isinstance(caught.value, ValueError)


def test_non_number_is_rejected():
    with pytest.raises(TerrainError, match="not a number"):
        Terrain.from_mapping({"damping": "wet"})


@pytest.mark.parametrize(
    ("name", "fields"),
    [
        ("restitution", ["restitution"]),
        ("lateral_friction", ["lateralFriction"]),
        ("rolling_friction", ["rollingFriction", "spinningFriction"]),
        ("stiffness", ["contactStiffness", "contactDamping"]),
        ("damping", ["contactDamping"]),
    ],
)
def test_each_mapping_is_strictly_increasing_in_its_property(name, fields):
    spec = PROPERTY_SPACE[name]
    values = np.linspace(spec.lower, spec.upper, 21)
    mapped = [contact_dynamics(Terrain.from_mapping({name: float(v)})).as_kwargs() for v in values]
    for field in fields:
        series = np.array([m[field] for m in mapped])
        assert np.all(np.diff(series) > 0), (name, field, series)


def test_mapping_stays_inside_pybullets_stable_range_at_every_corner():
    corners = np.array(np.meshgrid(*[[0, 1]] * 5)).T.reshape(-1, 5)
    for bits in corners:
        values = {
            name: PROPERTY_SPACE[name].upper if bit else PROPERTY_SPACE[name].lower
            for name, bit in zip(PROPERTY_NAMES, bits, strict=True)
        }
        dynamics = contact_dynamics(Terrain.from_mapping(values))
        # Soft-contact mode needs positive stiffness and damping; the rest are coefficients.
        assert 1e3 <= dynamics.contactStiffness <= 1e6
        assert dynamics.contactDamping > 0
        assert 0 <= dynamics.lateralFriction <= 1
        assert 0 <= dynamics.restitution <= 0.2
        assert 0 < dynamics.rollingFriction < 0.02  # under the A1 foot radius


def test_as_dict_keeps_the_context_key_order():
    assert list(Terrain().as_dict()) == list(PROPERTY_NAMES)
