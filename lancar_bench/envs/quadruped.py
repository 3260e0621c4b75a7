"""``lancar_bench/Quadruped-v0``: a 12-DOF quadruped trotting over terrain-dependent ground."""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from importlib import resources
from typing import Any

import gymnasium as gym
import numpy as np
import pybullet_data
from gymnasium import spaces

from lancar_bench.envs.bullet import BulletWorld, pybullet
from lancar_bench.envs.gait import TrotGait
from lancar_bench.envs.kinematics import LegIK, inverse_kinematics
from lancar_bench.envs.patches import PatchBodies
from lancar_bench.envs.robot_spec import NUM_LEGS, RobotSpec, load_robot_spec
from lancar_bench.ground import Ground
from lancar_bench.terrain import Terrain, contact_dynamics

CONTROL_DT = 0.01  # s: the policy and the gait run at 100 Hz
GRAVITY = 9.81
ACTION_DIM = 14
OBS_DIM = 16
REWARD_TERMS = ("distance", "progress", "roll_pitch", "body_rates", "drift")
_REWARD_KEYS = tuple(f"reward_{term}" for term in REWARD_TERMS)  # their names in ``info``
REWARD_MODES: dict[str, dict[str, float]] = tomllib.loads(
    (resources.files("lancar_bench.envs") / "rewards.toml").read_text()
)
# Index ranges of the observation vector, for readers and wrappers.
OBS_SLICES = {
    "roll_pitch": slice(0, 2),
    "angular_velocity": slice(2, 5),
    "linear_acceleration": slice(5, 8),
    "leg_phases": slice(8, 12),
    "foot_contacts": slice(12, 16),
}
_IMU = slice(0, 8)  # the noisy sensor readings; phases and contacts are exact
_BELOW_ONE = np.float32(1.0) - np.finfo(np.float32).epsneg  # phases stay in [0, 1) in float32
# Sensor ranges of a typical legged-robot IMU; readings saturate there, as real ones do.
GYRO_RANGE = math.radians(2000.0)  # rad/s
ACCEL_RANGE = 16 * GRAVITY  # m/s^2


class QuadrupedEnv(gym.Env):
    """A quadruped trotting forward in PyBullet over ground whose contacts come from a terrain.

    ## Description
    A trot generator (Bezier swing, sinusoidal stance) sets each foot's target 100 times a
    second and an analytic leg IK turns the targets into 12 joint position commands. The policy
    modulates the gait; with the zero action the robot walks forward open-loop. This plays the
    role of spot-mini-mini v2.1.0 in the LANCAR paper, on a real robot model from
    ``pybullet_data`` (Unitree A1 by default).

    ## Action space
    ``Box(-1, 1, (14,))``: ``[0]`` clearance-height modulation (× ``clearance_scale`` m),
    ``[1]`` penetration-depth modulation (× ``penetration_scale`` m), ``[2:14]`` per-leg
    (x, y, z) foot-position residuals in leg order FR, FL, RR, RL (× ``residual_scale`` m).
    The scales are in the robot spec (``lancar_bench/envs/robots/a1.toml``). Actions pass a
    first-order low-pass filter, ``a_t = α·action + (1 − α)·a_{t−1}`` with ``α = action_filter``
    (0.2: a 40 ms time constant, about 4 Hz): unfiltered, white action noise of σ = 0.3 takes the
    open-loop trot's 500-step return from 98 to −744 (106 filtered; ``benchmarks/action_noise.py``).

    ## Observation space
    ``Box((16,))``: roll, pitch (rad, ±π); body angular velocity (3, rad/s, body frame,
    saturating at ±2000 °/s); body linear acceleration as an accelerometer reads it (3, m/s²,
    body frame, gravity included, saturating at ±16 g); the four leg phases in [0, 1) (stance
    first, then swing); the four foot contacts (0 or 1).

    ## Rewards
    Per step, the weighted terms of ``rewards.toml`` for ``reward_mode``: ``"paper"`` (default)
    is the paper's J: x distance from the start at this step − 10·(|roll|+|pitch|) −
    0.03·(|ω_x|+|ω_y|); ``"progress"`` uses forward speed in place of distance and adds a
    lateral-drift penalty. Each weighted term is in ``info["reward_<term>"]``.

    ## Episode end
    Terminates when the robot falls (tilt over ``max_tilt`` or base under ``min_height``, from
    the robot spec). Truncation at ``max_episode_steps`` (5000) is the registry's TimeLimit.

    ## Terrain
    ``reset(options={"terrain": {...}})`` with any subset of the five properties of
    :data:`lancar_bench.terrain.PROPERTY_SPACE`; missing ones take their nominal value.
    Unknown keys or out-of-range values raise ``ValueError``. Ground that changes along the way
    is a list of patches, ``[{"from": 0, ...properties}, {"from": 1.5, ..., "roughness": 2}]``
    (:mod:`lancar_bench.ground`): each patch is its own static body with its own contact dynamics,
    optionally rough (a seeded height field, amplitude in cm). Unsorted, overlapping or
    out-of-range patches raise ``ValueError`` naming the patch. ``info["patch"]`` is the index of
    the patch under the base and ``info["terrain"]`` its values.

    ## Arguments
    ======================= ======== ==========================================================
    argument                default  meaning
    ======================= ======== ==========================================================
    ``robot``               "a1"     robot spec name (or path to a spec TOML)
    ``terrain``             None     default terrain when ``reset`` gets none (None: nominal)
    ``reward_mode``         "paper"  ``"paper"`` or ``"progress"``
    ``physics_substeps``    8        physics steps per 0.01 s control step
    ``solver_iterations``   20       PyBullet constraint-solver iterations per physics step
    ``obs_noise_std``       0.0      std of Gaussian noise on the 8 IMU readings
    ``reset_noise_scale``   0.02     uniform noise (rad) on the initial joint angles
    ``action_filter``       0.2      low-pass factor α on actions (1: no filter)
    ``render_mode``         None     ``"rgb_array"`` renders with TinyRenderer (no GPU)
    ``render_size``         (320,    width, height of rendered frames
                            240)
    ======================= ======== ==========================================================

    ## Version History
    * v0: initial version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": int(1 / CONTROL_DT)}

    def __init__(
        self,
        robot: str = "a1",
        terrain: Mapping[str, float] | None = None,
        reward_mode: str = "paper",
        physics_substeps: int = 8,
        solver_iterations: int = 20,
        obs_noise_std: float = 0.0,
        reset_noise_scale: float = 0.02,
        action_filter: float = 0.2,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (320, 240),
    ) -> None:
        if reward_mode not in REWARD_MODES:
            raise ValueError(
                f"unknown reward_mode {reward_mode!r}; valid modes are {', '.join(REWARD_MODES)}"
            )
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"unknown render_mode {render_mode!r}; valid: rgb_array or None")
        if physics_substeps < 1 or solver_iterations < 1:
            raise ValueError("physics_substeps and solver_iterations must be at least 1")
        if not 0.0 < action_filter <= 1.0:
            raise ValueError(f"action_filter={action_filter} must be in (0, 1] (1 means no filtering)")
        self.spec_robot: RobotSpec = load_robot_spec(robot)
        self.default_terrain = Terrain.from_mapping(terrain)
        self.reward_mode = reward_mode
        weights = REWARD_MODES[reward_mode]
        self.reward_weights = {term: float(weights.get(term, 0.0)) for term in REWARD_TERMS}
        self._weights = tuple(self.reward_weights.values())  # in REWARD_TERMS order
        self.physics_substeps = int(physics_substeps)
        self.solver_iterations = int(solver_iterations)
        self.obs_noise_std = float(obs_noise_std)
        self.reset_noise_scale = float(reset_noise_scale)
        self.action_filter = float(action_filter)
        self.render_mode = render_mode
        self.render_size = render_size

        self.action_space = spaces.Box(-1.0, 1.0, (ACTION_DIM,), dtype=np.float32)
        high = np.empty(OBS_DIM, dtype=np.float32)
        high[OBS_SLICES["roll_pitch"]] = math.pi
        high[OBS_SLICES["angular_velocity"]] = GYRO_RANGE
        high[OBS_SLICES["linear_acceleration"]] = ACCEL_RANGE
        low = -high
        low[OBS_SLICES["leg_phases"]] = 0.0
        high[OBS_SLICES["leg_phases"]] = 1.0
        low[OBS_SLICES["foot_contacts"]] = 0.0
        high[OBS_SLICES["foot_contacts"]] = 1.0
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        # Readings are clipped to these: the IMU saturates, phases stay below 1 in float32.
        self._clip_low = np.full(OBS_DIM, -np.inf, dtype=np.float32)
        self._clip_high = np.full(OBS_DIM, np.inf, dtype=np.float32)
        self._clip_low[_IMU], self._clip_high[_IMU] = low[_IMU], high[_IMU]
        self._clip_high[OBS_SLICES["leg_phases"]] = _BELOW_ONE
        self._filter_keep = 1.0 - self.action_filter
        self._cos_max_tilt = math.cos(self.spec_robot.max_tilt)

        self.gait = TrotGait(self.spec_robot.gait)
        self._lateral_offsets = self.spec_robot.lateral_signs * self.spec_robot.hip_offset
        self._nominal_feet = self.spec_robot.nominal_feet()
        self._nominal_rows = [tuple(row) for row in self._nominal_feet.tolist()]
        spec = self.spec_robot
        self._ik = LegIK(self._lateral_offsets, spec.thigh_length, spec.calf_length)
        self._client: BulletWorld | None = None
        self.terrain = self.default_terrain
        self.ground = Ground.flat(self.default_terrain)
        self._patch_bodies: PatchBodies | None = None

    # ------------------------------------------------------------------ simulation set-up
    def _build_world(self) -> None:
        """Connect PyBullet, load ground and robot once, and snapshot the initial state."""
        client = BulletWorld()
        client.setAdditionalSearchPath(pybullet_data.getDataPath())
        client.setGravity(0, 0, -GRAVITY)
        client.setPhysicsEngineParameter(
            fixedTimeStep=CONTROL_DT / self.physics_substeps,
            numSolverIterations=self.solver_iterations,
            numSubSteps=0,
            deterministicOverlappingPairs=1,
        )
        spec = self.spec_robot
        self._ground = client.loadURDF("plane.urdf")
        standing = self._stand_angles()
        self._robot = client.loadURDF(
            spec.urdf,
            [0.0, 0.0, spec.stance_height + 0.01],
            flags=pybullet.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS,
        )
        by_name = {}
        for j in range(client.getNumJoints(self._robot)):
            info = client.getJointInfo(self._robot, j)
            by_name[info[1].decode()] = j
            by_name[info[12].decode()] = j  # child link name -> its joint index = link index
        try:
            self._joints = [by_name[n] for n in spec.joint_names]
            self._feet = [by_name[n] for n in spec.foot_links]
        except KeyError as missing:
            raise ValueError(f"robot {spec.name}: {missing.args[0]!r} is not in {spec.urdf}") from None
        limits = np.array([client.getJointInfo(self._robot, j)[8:10] for j in self._joints])
        unlimited = limits[:, 0] > limits[:, 1]  # PyBullet's way of saying "continuous joint"
        limits[unlimited] = (-np.inf, np.inf)
        self._joint_low, self._joint_high = limits[:, 0].tolist(), limits[:, 1].tolist()
        self._foot_index = {link: leg for leg, link in enumerate(self._feet)}
        for joint, angle in zip(self._joints, standing.ravel(), strict=True):
            client.resetJointState(self._robot, joint, angle)
        for link in self._feet:
            # Bullet multiplies friction and restitution of the two bodies in a contact: feet at 1
            # make the ground's value the contact's value (see lancar_bench/terrain.py).
            client.changeDynamics(self._robot, link, lateralFriction=1.0, restitution=1.0)
        self._forces = [spec.max_torque] * len(self._joints)
        self._kp = [spec.position_gain] * len(self._joints)
        self._kd = [spec.velocity_gain] * len(self._joints)
        self._initial_state = client.saveState()
        self._client = client
        self._ground_bodies = (self._ground,)
        self._patch_bodies = PatchBodies(client)

    def _leg_angles(self, feet: np.ndarray) -> np.ndarray:
        """Joint angles (4, 3) putting each foot at ``feet`` (relative to its abduction joint)."""
        spec = self.spec_robot
        return inverse_kinematics(feet, self._lateral_offsets, spec.thigh_length, spec.calf_length)

    def _stand_angles(self) -> np.ndarray:
        return self._leg_angles(self._nominal_feet)

    def _command(self, angles: list[float]) -> None:
        """Send the 12 joint angles (leg by leg), clipped to the joint limits, as position targets."""
        # Comparisons, not min/max calls: the same values (NaN passes, as np.clip lets it) for less.
        self.joint_targets = [
            low if angle < low else high if angle > high else angle
            for angle, low, high in zip(angles, self._joint_low, self._joint_high, strict=True)
        ]
        self._client.setJointMotorControlArray(
            self._robot,
            self._joints,
            pybullet.POSITION_CONTROL,
            targetPositions=self.joint_targets,
            forces=self._forces,
            positionGains=self._kp,
            velocityGains=self._kd,
        )

    # ------------------------------------------------------------------ gymnasium API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode on ``options["terrain"]`` (or the default terrain)."""
        super().reset(seed=seed)
        options = options or {}
        terrain = options.get("terrain")
        if isinstance(terrain, Terrain):
            self.ground = Ground.flat(terrain)
        elif terrain is not None:
            self.ground = Ground.of(terrain)
        else:
            self.ground = Ground.flat(self.default_terrain)
        self.terrain = self.ground.patches[0].terrain
        if self._client is None:
            self._build_world()
        client = self._client
        self._patch_bodies.clear()  # bodies of the last episode's patches, before the restore
        client.restoreState(self._initial_state)
        if self.ground.is_flat_single:  # the paper's ground: the plane, exactly as always
            client.changeDynamics(self._ground, -1, **contact_dynamics(self.terrain).as_kwargs())
            self._ground_bodies = (self._ground,)
        else:
            lift = self._patch_bodies.build(self.ground, self.np_random, self._ground)
            self._ground_bodies = self._patch_bodies.bodies
            if lift > 0:  # rough ground under the start: set the robot down above its bumps
                pos, orn = client.getBasePositionAndOrientation(self._robot)
                client.resetBasePositionAndOrientation(self._robot, (pos[0], pos[1], pos[2] + lift), orn)
        standing = self._stand_angles()
        if self.reset_noise_scale > 0:
            noise = self.np_random.uniform(-self.reset_noise_scale, self.reset_noise_scale, standing.shape)
            standing = standing + noise
            for joint, angle in zip(self._joints, standing.ravel(), strict=True):
                client.resetJointState(self._robot, joint, angle)
        # Let the robot settle onto this ground before the gait starts.
        self._command(standing.ravel().tolist())
        for _ in range(int(0.2 / CONTROL_DT) * self.physics_substeps):
            client.stepSimulation()
        self._steps = 0
        self._filtered_action = [0.0] * ACTION_DIM
        self._gait_frame = self.gait.frame(0.0)
        self._patch_values = [patch.terrain.as_dict() for patch in self.ground.patches]
        pos, _ = client.getBasePositionAndOrientation(self._robot)
        self._origin = self._last_pos = pos
        self._last_velocity, _ = client.getBaseVelocity(self._robot)
        obs, _ = self._observe()
        return obs, self._info(pos, fell=False, weighted=[0.0] * len(REWARD_TERMS))

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Advance 0.01 s: modulate the gait with ``action``, run the physics, score the step."""
        if self._client is None:
            raise RuntimeError("call reset() before step()")
        # The loop works on Python floats, not small arrays: NumPy's per-call cost on (4, 3)
        # arrays was most of the non-physics time. Each float operation is the IEEE operation
        # the array version did, in the same order, so the walk is the same to the last bit.
        if isinstance(action, np.ndarray) and action.shape == (ACTION_DIM,):
            values = action.tolist()  # the float64 values np.asarray(action, float) would hold
        else:
            values = np.asarray(action, dtype=float).reshape(ACTION_DIM).tolist()
        alpha, keep = self.action_filter, self._filter_keep
        # First-order low-pass on the commands, as the actuators' bandwidth would be (see docstring).
        a = self._filtered_action = [
            alpha * (-1.0 if v < -1.0 else 1.0 if v > 1.0 else v) + keep * last
            for v, last in zip(values, self._filtered_action, strict=True)
        ]
        self._command(self._ik.angles(self._foot_targets(a)))
        client = self._client
        for _ in range(self.physics_substeps):
            client.stepSimulation()
        self._steps += 1
        self._gait_frame = self.gait.frame(self._steps * CONTROL_DT)  # no accumulated rounding

        obs, (pos, rotation, body_rates) = self._observe()
        roll, pitch = obs[:2].tolist()
        last = self._last_pos
        terms = (  # in REWARD_TERMS order
            pos[0] - self._origin[0],
            (pos[0] - last[0]) / CONTROL_DT,
            -(abs(roll) + abs(pitch)),
            -(abs(body_rates[0]) + abs(body_rates[1])),
            -abs(pos[1] - last[1]) / CONTROL_DT,
        )
        weighted = [weight * value for weight, value in zip(self._weights, terms, strict=True)]
        reward = float(sum(weighted))
        self._last_pos = pos
        # rotation[8] is the world-z component of the body's up axis: cos(tilt).
        fell = rotation[8] < self._cos_max_tilt or pos[2] < self.spec_robot.min_height
        if not math.isfinite(obs.sum()):  # bounded readings: the float32 sum is finite unless one is NaN
            raise FloatingPointError(f"simulation diverged on terrain {self.terrain}")
        return obs, reward, fell, False, self._info(pos, fell, weighted)

    def _foot_targets(self, a: list[float]) -> list[float]:
        """Foot positions (x, y, z per leg, flat): the gait's at this step, modulated by action ``a``."""
        gait, scale, frame = self.spec_robot.gait, self.spec_robot.action, self._gait_frame
        clearance = max(0.0, gait.clearance_height + a[0] * scale.clearance_scale)
        penetration = max(0.0, gait.penetration_depth + a[1] * scale.penetration_scale)
        heights = frame.heights(clearance, penetration)
        sx, sy, sz = scale.residual_scale
        feet: list[float] = []
        for leg, (nx, ny, nz) in enumerate(self._nominal_rows):
            r = 2 + 3 * leg  # this leg's (x, y, z) residuals in the action
            feet += (
                (nx + frame.x[leg]) + a[r] * sx,
                (ny + 0.0) + a[r + 1] * sy,
                (nz + heights[leg]) + a[r + 2] * sz,
            )
        return feet

    def _observe(self) -> tuple[np.ndarray, tuple[Any, tuple[float, ...], list[float]]]:
        client = self._client
        pos, orn = client.getBasePositionAndOrientation(self._robot)
        lin, ang = client.getBaseVelocity(self._robot)
        rotation = client.getMatrixFromQuaternion(orn)
        world_to_body = np.array(rotation).reshape(3, 3).T
        roll, pitch, _ = client.getEulerFromQuaternion(orn)
        last = self._last_velocity
        specific_force = [
            (lin[0] - last[0]) / CONTROL_DT + 0.0,
            (lin[1] - last[1]) / CONTROL_DT + 0.0,
            (lin[2] - last[2]) / CONTROL_DT + GRAVITY,
        ]
        self._last_velocity = lin
        body_rates = (world_to_body @ np.array(ang)).tolist()
        contacts = [0.0] * NUM_LEGS
        if len(self._ground_bodies) == 1:
            points = client.getContactPoints(bodyA=self._robot, bodyB=self._ground_bodies[0])
        else:
            points = [p for p in client.getContactPoints(bodyA=self._robot) if p[2] in self._ground_bodies]
        for point in points:
            leg = self._foot_index.get(point[3])
            if leg is not None:
                contacts[leg] = 1.0
        obs = np.array(
            [
                roll,
                pitch,
                *body_rates,
                *(world_to_body @ specific_force).tolist(),
                *self._gait_frame.phases,
                *contacts,
            ],
            dtype=np.float32,
        )
        if self.obs_noise_std > 0:
            obs[_IMU] += self.np_random.normal(0.0, self.obs_noise_std, 8).astype(np.float32)
        np.maximum(obs, self._clip_low, out=obs)
        np.minimum(obs, self._clip_high, out=obs)
        return obs, (pos, rotation, body_rates)

    def _info(self, pos: Any, fell: bool, weighted: list[float]) -> dict[str, Any]:
        """The step's info; ``weighted``: the weighted reward terms in REWARD_TERMS order."""
        patch = self.ground.index_at(pos[0]) if len(self._patch_values) > 1 else 0
        info: dict[str, Any] = {
            "distance": pos[0] - self._origin[0],
            "drift": abs(pos[1] - self._origin[1]),
            "fell": fell,
            "terrain": dict(self._patch_values[patch]),
            "patch": patch,
            "x": pos[0],
        }
        info.update(zip(_REWARD_KEYS, weighted, strict=True))
        return info

    def render(self) -> np.ndarray | None:
        """An RGB frame following the robot from the side, rendered on the CPU."""
        if self.render_mode != "rgb_array" or self._client is None:
            return None
        client = self._client
        pos, _ = client.getBasePositionAndOrientation(self._robot)
        width, height = self.render_size
        view = client.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=[pos[0], pos[1], 0.2], distance=1.1, yaw=30, pitch=-25, roll=0, upAxisIndex=2
        )
        projection = client.computeProjectionMatrixFOV(fov=60, aspect=width / height, nearVal=0.05, farVal=20)
        _, _, rgba, _, _ = client.getCameraImage(
            width, height, view, projection, renderer=pybullet.ER_TINY_RENDERER
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]

    def close(self) -> None:
        """Disconnect from PyBullet."""
        if self._client is not None:
            self._client.disconnect()
            self._client = None
