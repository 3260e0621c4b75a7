"""Terrain properties: the paper's five ground properties and how they become PyBullet contacts.

The five properties keep the names and ranges of the paper's table "Properties for Training
Terrains" (``../shared/paper/lancar.tex``); they are the language-facing context space.
How each one drives PyBullet is this project's decision, written down in
``docs/environment.md`` and summarised on :func:`contact_dynamics`:

=================== ================= ===============================================
property            paper range       PyBullet contact parameter (ground body)
=================== ================= ===============================================
restitution         [0, 0.2]          ``restitution`` = value (feet 1.0, Bullet multiplies)
lateral_friction    [0, 1]            ``lateralFriction`` = value (feet 1.0, Bullet multiplies)
rolling_friction    [2e4, 1.6e5]      ``rollingFriction`` = ``spinningFriction`` = value × 1e-7 m
stiffness           [0, 1]            ``contactStiffness`` = 2e3 · 100**value N/m (log-linear)
damping             [0, 0.5]          ``contactDamping`` = 2 ζ √(k · 6 kg), ζ = 0.1 + 3.8 · value
=================== ================= ===============================================

Every mapping is strictly increasing in its property, and every value inside the ranges gives
a stable simulation (tested in ``tests/unit/test_terrain.py`` and
``tests/integration/test_terrain_matters.py``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass

from lancar_bench.errors import TerrainError


@dataclass(frozen=True)
class PropertySpec:
    """One terrain property: its valid closed range, nominal value and meaning."""

    name: str
    lower: float
    upper: float
    nominal: float
    unit: str
    description: str

    def check(self, value: float) -> float:
        """Return ``value`` as a float, or raise :class:`TerrainError` naming the valid range."""
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise TerrainError(
                f"terrain property {self.name}={value!r} is not a number; "
                f"valid range is [{self.lower:g}, {self.upper:g}]"
            ) from None
        if not (self.lower <= number <= self.upper) or math.isnan(number):
            raise TerrainError(
                f"terrain property {self.name}={number:g} is outside its valid range "
                f"[{self.lower:g}, {self.upper:g}]"
            )
        return number


# Key order is the context order everywhere (one-hot blocks, tables, JSON).
PROPERTY_SPACE: dict[str, PropertySpec] = {
    spec.name: spec
    for spec in (
        PropertySpec("restitution", 0.0, 0.2, 0.0, "-", "bounciness of foot impacts"),
        PropertySpec("lateral_friction", 0.0, 1.0, 0.8, "-", "Coulomb friction against sliding"),
        PropertySpec(
            "rolling_friction", 2e4, 1.6e5, 2e4, "paper units", "resistance to feet rolling and spinning"
        ),
        PropertySpec("stiffness", 0.0, 1.0, 0.8, "-", "how hard the ground is (0 soft, 1 rigid)"),
        PropertySpec("damping", 0.0, 0.5, 0.1, "-", "how much energy the ground absorbs on contact"),
    )
}
PROPERTY_NAMES: tuple[str, ...] = tuple(PROPERTY_SPACE)

# Constants of the mapping to PyBullet; see the module docstring and docs/environment.md.
ROLLING_FRICTION_SCALE = 1e-7  # paper units -> metres of rolling-resistance arm
STIFFNESS_SOFT = 2e3  # N/m at stiffness=0: an A1 foot sinks ~3 cm under half the body weight
STIFFNESS_HARD = 2e5  # N/m at stiffness=1: sub-millimetre sinkage, as on concrete
DAMPING_RATIO_MIN = 0.1  # damping ratio at damping=0: a light, springy ground
DAMPING_RATIO_MAX = 2.0  # damping ratio at damping=0.5: strongly over-damped, mud-like
DAMPING_REFERENCE_MASS = 6.0  # kg, about half an A1: the mass a trotting foot pair carries


@dataclass(frozen=True)
class Terrain:
    """Validated values of the five terrain properties, with nominal values filled in.

    Example:
        >>> Terrain.from_mapping({"lateral_friction": 0.05}).lateral_friction
        0.05
    """

    restitution: float = PROPERTY_SPACE["restitution"].nominal
    lateral_friction: float = PROPERTY_SPACE["lateral_friction"].nominal
    rolling_friction: float = PROPERTY_SPACE["rolling_friction"].nominal
    stiffness: float = PROPERTY_SPACE["stiffness"].nominal
    damping: float = PROPERTY_SPACE["damping"].nominal

    def __post_init__(self) -> None:
        for name, spec in PROPERTY_SPACE.items():
            object.__setattr__(self, name, spec.check(getattr(self, name)))

    @classmethod
    def from_mapping(cls, values: Mapping[str, float] | None = None) -> Terrain:
        """Build a terrain from any subset of the five properties.

        Raises:
            TerrainError: a key is not one of the five properties, or a value is out of range.
        """
        values = dict(values or {})
        unknown = sorted(set(values) - set(PROPERTY_SPACE))
        if unknown:
            raise TerrainError(
                f"unknown terrain property {', '.join(map(repr, unknown))}; "
                f"valid properties are {', '.join(PROPERTY_NAMES)}"
            )
        return cls(**values)

    def as_dict(self) -> dict[str, float]:
        """The five values in context key order."""
        return asdict(self)


@dataclass(frozen=True)
class ContactDynamics:
    """PyBullet ``changeDynamics`` arguments for the ground body."""

    restitution: float
    lateralFriction: float  # noqa: N815 - PyBullet's own keyword names
    rollingFriction: float  # noqa: N815
    spinningFriction: float  # noqa: N815
    contactStiffness: float  # noqa: N815
    contactDamping: float  # noqa: N815

    def as_kwargs(self) -> dict[str, float]:
        """Keyword arguments for ``pybullet.changeDynamics``."""
        return asdict(self)


def contact_stiffness(stiffness: float) -> float:
    """Ground contact stiffness in N/m: log-linear from soft to hard ground."""
    return STIFFNESS_SOFT * (STIFFNESS_HARD / STIFFNESS_SOFT) ** stiffness


def damping_ratio(damping: float) -> float:
    """Damping ratio of the ground contact, linear in the paper's damping value."""
    upper = PROPERTY_SPACE["damping"].upper
    return DAMPING_RATIO_MIN + (DAMPING_RATIO_MAX - DAMPING_RATIO_MIN) * damping / upper


def contact_dynamics(terrain: Terrain) -> ContactDynamics:
    """Map a terrain onto the PyBullet contact parameters of the ground.

    The feet are given friction 1 and restitution 1 elsewhere, and Bullet combines the two
    bodies of a contact by multiplying these coefficients, so the ground's value is the
    contact's value. Stiffness and damping are the spring-damper of the contact (Bullet's
    soft-contact mode); the ground's values dominate because the feet keep Bullet's default
    (effectively rigid) contact stiffness.
    """
    stiffness = contact_stiffness(terrain.stiffness)
    damping = 2.0 * damping_ratio(terrain.damping) * math.sqrt(stiffness * DAMPING_REFERENCE_MASS)
    rolling = terrain.rolling_friction * ROLLING_FRICTION_SCALE
    return ContactDynamics(
        restitution=terrain.restitution,
        lateralFriction=terrain.lateral_friction,
        rollingFriction=rolling,
        spinningFriction=rolling,
        contactStiffness=stiffness,
        contactDamping=damping,
    )
