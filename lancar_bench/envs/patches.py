"""The static bodies of a ground made of patches: a box per flat patch, a height field per rough one.

The paper's ground (one flat patch) stays the env's plane. For any other ground the plane is moved
out of reach and each patch becomes its own body with its own contact dynamics, its top surface at
z = 0, so a foot takes the values of the patch it touches. Each patch is coloured by its terrain,
so a rendered rollout shows where the ground changes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from lancar_bench.envs.bullet import pybullet
from lancar_bench.ground import Ground, Patch
from lancar_bench.terrain import Terrain, contact_dynamics

BEHIND = 5.0  # m of the first patch behind the start
AHEAD = 60.0  # m of the last patch beyond its start
HALF_WIDTH = 2.0  # m either side of the walking line
THICKNESS = 0.1  # m of a flat patch's box
ROUGH_CELL = 0.04  # m between the points of a rough patch's height field
ROUGH_HALF_WIDTH = 1.0  # m: rough fields are narrower, the robot drifts centimetres
ROUGH_MAX_LENGTH = 12.0  # m: a rough last patch stops here (an episode walks a few metres)
PLANE_AWAY = (0.0, 0.0, -50.0)


def patch_colour(terrain: Terrain) -> list[float]:
    """RGBA by terrain: slippery is pale blue, soft is sandy, grippy hard ground is grey-brown."""
    slip = 1.0 - terrain.lateral_friction
    soft = 1.0 - terrain.stiffness
    red = 0.45 + 0.4 * soft - 0.15 * slip
    green = 0.42 + 0.25 * soft + 0.3 * slip
    blue = 0.38 - 0.1 * soft + 0.55 * slip
    return [min(1.0, max(0.0, c)) for c in (red, green, blue)] + [1.0]


class PatchBodies:
    """Builds and removes one episode's patch bodies in a PyBullet world."""

    def __init__(self, client: Any) -> None:
        self.client = client
        self.bodies: tuple[int, ...] = ()
        self._plane: int | None = None

    def clear(self) -> None:
        """Remove the patch bodies and bring the plane back (before the world's state is restored)."""
        for body in self.bodies:
            self.client.removeBody(body)
        self.bodies = ()
        if self._plane is not None:
            self.client.resetBasePositionAndOrientation(self._plane, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
            self._plane = None

    def build(self, ground: Ground, rng: np.random.Generator, plane: int) -> float:
        """Make a body per patch; return the height of the highest bump under the start (m)."""
        self.client.resetBasePositionAndOrientation(plane, PLANE_AWAY, (0.0, 0.0, 0.0, 1.0))
        self._plane = plane
        bodies, lift = [], 0.0
        for number, patch in enumerate(ground.patches):
            start = patch.start - BEHIND if number == 0 else patch.start
            last = number + 1 == len(ground.patches)
            end = patch.start + AHEAD if last else ground.patches[number + 1].start
            made = []
            if patch.roughness > 0:
                body, top = self._rough(patch, start, min(end, patch.start + ROUGH_MAX_LENGTH), rng)
                made.append(body)
                lift = top if number == 0 else lift
                # A box just under the lowest bump: a foot pressed through a height-field triangle
                # (they are one-sided, and soft ground lets feet sink) stands on the same ground.
                made.append(self._flat(start, end, top=-patch.roughness / 100.0))
            else:
                made.append(self._flat(start, end))
            for body in made:
                self.client.changeDynamics(body, -1, **contact_dynamics(patch.terrain).as_kwargs())
                self.client.changeVisualShape(body, -1, rgbaColor=patch_colour(patch.terrain))
            bodies += made
        self.bodies = tuple(bodies)
        return lift

    def _flat(self, start: float, end: float, top: float = 0.0) -> int:
        """A box from ``start`` to ``end`` along x whose top face is at height ``top``."""
        half = [(end - start) / 2.0, HALF_WIDTH, THICKNESS / 2.0]
        shape = self.client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
        visual = self.client.createVisualShape(pybullet.GEOM_BOX, halfExtents=half)
        centre = [(start + end) / 2.0, 0.0, top - THICKNESS / 2.0]
        return self.client.createMultiBody(0, shape, visual, centre)

    def _rough(self, patch: Patch, start: float, end: float, rng: np.random.Generator) -> tuple[int, float]:
        """A height field of uniform random heights within ± roughness, seeded by the episode."""
        columns = max(2, int(round((end - start) / ROUGH_CELL)) + 1)
        rows = max(2, int(round(2 * ROUGH_HALF_WIDTH / ROUGH_CELL)) + 1)
        amplitude = patch.roughness / 100.0
        heights = rng.uniform(-amplitude, amplitude, size=(rows, columns))
        heights[:, 0] = heights[:, -1] = 0.0  # level with its neighbours at both ends
        shape = self.client.createCollisionShape(
            pybullet.GEOM_HEIGHTFIELD,
            meshScale=[(end - start) / (columns - 1), 2 * ROUGH_HALF_WIDTH / (rows - 1), 1.0],
            heightfieldData=heights.ravel().tolist(),
            numHeightfieldRows=columns,
            numHeightfieldColumns=rows,
        )
        # PyBullet centres a height field on the middle of its height range.
        middle = (float(heights.max()) + float(heights.min())) / 2.0
        body = self.client.createMultiBody(0, shape, -1, [(start + end) / 2.0, 0.0, middle])
        near_start = heights[:, : max(1, int(0.4 / ROUGH_CELL))]
        return body, max(0.0, float(near_start.max()))
