"""Roll the quadruped out on a terrain and record what it does, as numbers and as a GIF."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lancar_bench.atomic import atomic_path
from lancar_bench.errors import LancarError
from lancar_bench.ground import Ground
from lancar_bench.terrain import PROPERTY_NAMES, Terrain

Policy = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class RolloutSummary:
    """What one rollout did."""

    steps: int
    episode_return: float
    distance: float
    drift: float
    fell: bool
    frames: int
    terrain: dict[str, float]
    """The first patch's values (the only one for a flat, single ground)."""
    patches: tuple[dict[str, float], ...] = ()
    """Every patch of the ground (``from``, the five values, ``roughness``)."""


def parse_terrain_assignments(assignments: Sequence[str]) -> Terrain:
    """Turn ``["lateral_friction=0.05", "damping=0.5"]`` into a validated :class:`Terrain`."""
    values: dict[str, float] = {}
    for item in assignments:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise LancarError(
                f"terrain setting {item!r} is not of the form key=value; "
                f"valid keys are {', '.join(PROPERTY_NAMES)}"
            )
        try:
            values[key] = float(raw)
        except ValueError:
            raise LancarError(f"terrain setting {item!r}: {raw!r} is not a number") from None
    return Terrain.from_mapping(values)


def rollout(
    terrain: Terrain | Mapping[str, float] | Ground | Sequence[Mapping[str, float]] | None = None,
    steps: int = 500,
    seed: int = 0,
    policy: Policy | None = None,
    frame_every: int = 0,
    robot: str = "a1",
    render_size: tuple[int, int] = (320, 240),
) -> tuple[RolloutSummary, list[np.ndarray]]:
    """Run one episode of at most ``steps`` steps; the zero action when ``policy`` is None.

    Returns the summary and, when ``frame_every`` > 0, an RGB frame every that many steps. A
    ground of patches is rendered with each patch coloured by its terrain.
    """
    from lancar_bench.envs.quadruped import QuadrupedEnv  # PyBullet only when rolling out

    if steps < 1:
        raise LancarError(f"steps must be at least 1, got {steps}")
    env = QuadrupedEnv(robot=robot, render_mode="rgb_array" if frame_every else None, render_size=render_size)
    frames: list[np.ndarray] = []
    try:
        ground = Ground.of(terrain)
        obs, info = env.reset(seed=seed, options={"terrain": ground})
        if frame_every:
            frames.append(env.render())
        total, done = 0.0, 0
        zero = np.zeros(env.action_space.shape, dtype=np.float32)
        for done in range(1, steps + 1):
            action = zero if policy is None else policy(obs)
            obs, reward, terminated, _, info = env.step(action)
            total += reward
            if frame_every and done % frame_every == 0:
                frames.append(env.render())
            if terminated:
                break
    finally:
        env.close()
    summary = RolloutSummary(
        steps=done,
        episode_return=total,
        distance=info["distance"],
        drift=info["drift"],
        fell=info["fell"],
        frames=len(frames),
        terrain=ground.patches[0].terrain.as_dict(),
        patches=tuple(ground.as_list()),
    )
    return summary, frames


def check_gif_path(path: Path, what: str = "output") -> Path:
    """``path`` if it names a GIF; otherwise a :class:`LancarError` naming it."""
    if Path(path).suffix.lower() != ".gif":
        raise LancarError(f"{what} {str(path)!r} must end in .gif")
    return Path(path)


def write_gif(frames: Sequence[np.ndarray], path: Path, fps: float) -> None:
    """Write ``frames`` as a looping GIF, atomically: a partial file never appears at ``path``."""
    from PIL import Image

    if not frames:
        raise LancarError("no frames to write")
    path = check_gif_path(Path(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    images = [Image.fromarray(frame) for frame in frames]
    with atomic_path(path, suffix=".gif") as temporary:
        images[0].save(temporary, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
