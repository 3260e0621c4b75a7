"""Robot specs: the data that makes a quadruped URDF walk with our gait and IK.

A spec is a TOML file in ``lancar_bench/envs/robots/`` (see ``a1.toml``); another robot with
the same kinematic layout (abduction about x, hip and knee about y) is a new file, not new code.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from lancar_bench.errors import RobotSpecError

ROBOTS_PACKAGE = "lancar_bench.envs.robots"
NUM_LEGS = 4
JOINTS_PER_LEG = 3


@dataclass(frozen=True)
class GaitSpec:
    """Timing and shape of the open-loop trot (seconds and metres)."""

    stance_period: float
    swing_period: float
    phase_offsets: tuple[float, ...]
    step_length: float
    clearance_height: float
    penetration_depth: float


@dataclass(frozen=True)
class ActionSpec:
    """How the 14 normalised actions scale into metres."""

    clearance_scale: float
    penetration_scale: float
    residual_scale: tuple[float, float, float]


@dataclass(frozen=True)
class RobotSpec:
    """Everything the environment needs to know about one quadruped."""

    name: str
    urdf: str
    description: str
    legs: tuple[str, ...]
    joint_names: tuple[str, ...]  # 12 names, leg-major, (abduction, hip, knee) per leg
    foot_links: tuple[str, ...]
    hip_positions: np.ndarray  # (4, 3) abduction joint origins in the base frame
    hip_offset: float
    thigh_length: float
    calf_length: float
    foot_radius: float
    stance_height: float
    stance_foot_x: float
    position_gain: float
    velocity_gain: float
    max_torque: float
    gait: GaitSpec
    action: ActionSpec
    max_tilt: float
    min_height: float

    @property
    def lateral_signs(self) -> np.ndarray:
        """+1 for left legs, -1 for right legs (the side the hip offset points to)."""
        return np.sign(self.hip_positions[:, 1])

    def nominal_feet(self) -> np.ndarray:
        """(4, 3) foot centres relative to each abduction joint when standing at nominal height."""
        feet = np.zeros((NUM_LEGS, 3))
        feet[:, 0] = self.stance_foot_x
        feet[:, 1] = self.lateral_signs * self.hip_offset
        feet[:, 2] = -(self.stance_height - self.foot_radius) - self.hip_positions[:, 2]
        return feet


def available_robots() -> list[str]:
    """Names of the robot specs shipped with the package."""
    return sorted(
        Path(entry.name).stem
        for entry in resources.files(ROBOTS_PACKAGE).iterdir()
        if entry.name.endswith(".toml")
    )


def load_robot_spec(name: str) -> RobotSpec:
    """Load a shipped robot spec by name (``"a1"``) or from a path to a TOML file."""
    path = Path(name)
    if path.suffix == ".toml":
        if not path.is_file():
            raise RobotSpecError(f"robot spec file {name!r} does not exist")
        text = path.read_text()
    else:
        entry = resources.files(ROBOTS_PACKAGE) / f"{name}.toml"
        if not entry.is_file():
            raise RobotSpecError(
                f"unknown robot {name!r}; available robots are {', '.join(available_robots())}"
            )
        text = entry.read_text()
    return parse_robot_spec(tomllib.loads(text), source=name)


def parse_robot_spec(data: dict[str, Any], source: str = "<data>") -> RobotSpec:
    """Validate a robot spec table and build a :class:`RobotSpec`."""
    try:
        legs = tuple(data["legs"])
        if len(legs) != NUM_LEGS:
            raise RobotSpecError(f"{source}: 'legs' must name {NUM_LEGS} legs, got {legs}")
        joints = tuple(name for leg in legs for name in data["joints"][leg])
        if len(joints) != NUM_LEGS * JOINTS_PER_LEG:
            raise RobotSpecError(f"{source}: each leg needs {JOINTS_PER_LEG} joints")
        geometry, stance, control = data["geometry"], data["stance"], data["control"]
        hips = np.asarray(geometry["hip_positions"], dtype=float)
        if hips.shape != (NUM_LEGS, 3):
            raise RobotSpecError(f"{source}: geometry.hip_positions must be 4 rows of (x, y, z)")
        gait, action, fall = data["gait"], data["action"], data["fall"]
        spec = RobotSpec(
            name=str(data["name"]),
            urdf=str(data["urdf"]),
            description=str(data.get("description", "")),
            legs=legs,
            joint_names=joints,
            foot_links=tuple(data["feet"][leg] for leg in legs),
            hip_positions=hips,
            hip_offset=float(geometry["hip_offset"]),
            thigh_length=float(geometry["thigh_length"]),
            calf_length=float(geometry["calf_length"]),
            foot_radius=float(geometry["foot_radius"]),
            stance_height=float(stance["height"]),
            stance_foot_x=float(stance["foot_x"]),
            position_gain=float(control["position_gain"]),
            velocity_gain=float(control["velocity_gain"]),
            max_torque=float(control["max_torque"]),
            gait=GaitSpec(
                stance_period=float(gait["stance_period"]),
                swing_period=float(gait["swing_period"]),
                phase_offsets=tuple(float(x) for x in gait["phase_offsets"]),
                step_length=float(gait["step_length"]),
                clearance_height=float(gait["clearance_height"]),
                penetration_depth=float(gait["penetration_depth"]),
            ),
            action=ActionSpec(
                clearance_scale=float(action["clearance_scale"]),
                penetration_scale=float(action["penetration_scale"]),
                residual_scale=tuple(float(x) for x in action["residual_scale"]),  # type: ignore[arg-type]
            ),
            max_tilt=float(fall["max_tilt"]),
            min_height=float(fall["min_height"]),
        )
    except KeyError as missing:
        raise RobotSpecError(f"{source}: missing field {missing.args[0]!r}") from None
    if len(spec.gait.phase_offsets) != NUM_LEGS or len(spec.action.residual_scale) != 3:
        raise RobotSpecError(f"{source}: gait.phase_offsets needs 4 values, action.residual_scale 3")
    reach = spec.thigh_length + spec.calf_length
    if not 0 < spec.stance_height - spec.foot_radius < reach:
        raise RobotSpecError(f"{source}: stance.height must be below the leg reach {reach:g} m")
    return spec
