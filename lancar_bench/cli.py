"""The ``lancar-bench`` command line. Commands parse arguments and call library functions."""

from __future__ import annotations

from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.table import Table

from lancar_bench import __version__
from lancar_bench.errors import LancarError

app = typer.Typer(
    name="lancar-bench",
    help="Language-guided, context-aware legged locomotion benchmark (LANCAR).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()
errors = Console(stderr=True)
USAGE_ERROR = 2  # as click does for a bad name or value the user typed

F = TypeVar("F", bound=Callable[..., Any])


def reports_errors(command: F) -> F:
    """Turn a :class:`LancarError` into one red line on stderr and exit code 2."""

    @wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except LancarError as error:
            errors.print(f"[red]error:[/red] {error}", highlight=False, soft_wrap=True)
            raise typer.Exit(USAGE_ERROR) from None

    return wrapper  # type: ignore[return-value]


def version_callback(value: bool) -> None:
    """Print the version and exit."""
    if value:
        console.print(f"lancar-bench {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: Annotated[
        bool, typer.Option("--version", callback=version_callback, is_eager=True, help="Show the version.")
    ] = False,
) -> None:
    """Language-guided, context-aware legged locomotion benchmark (LANCAR)."""


@app.command()
@reports_errors
def rollout(
    out: Annotated[Path, typer.Option("--out", help="GIF to write, e.g. walk.gif.")],
    terrain: Annotated[
        list[str] | None,
        typer.Option("--terrain", help="A terrain property as key=value; repeat for several."),
    ] = None,
    steps: Annotated[int, typer.Option("--steps", min=1, help="Control steps (100 per second).")] = 500,
    seed: Annotated[int, typer.Option("--seed", help="Reset seed.")] = 0,
    robot: Annotated[str, typer.Option("--robot", help="Robot spec name.")] = "a1",
    frame_every: Annotated[
        int, typer.Option("--frame-every", min=1, help="Render one frame every N steps.")
    ] = 4,
) -> None:
    """Walk the robot open-loop on a terrain and render it to a GIF (headless TinyRenderer)."""
    from lancar_bench.envs.quadruped import CONTROL_DT
    from lancar_bench.envs.robot_spec import load_robot_spec
    from lancar_bench.rollout import parse_terrain_assignments, write_gif
    from lancar_bench.rollout import rollout as run_rollout

    if out.suffix.lower() != ".gif":
        raise LancarError(f"--out {str(out)!r} must end in .gif")
    chosen = parse_terrain_assignments(terrain or [])
    load_robot_spec(robot)  # fail on a bad robot name before any simulation
    with console.status(f"walking {steps} steps on {robot} ..."):
        summary, frames = run_rollout(chosen, steps=steps, seed=seed, frame_every=frame_every, robot=robot)
        write_gif(frames, out, fps=1.0 / (CONTROL_DT * frame_every))
    table = Table(title=f"rollout -> {out}", show_header=False)
    for key, value in summary.terrain.items():
        table.add_row(key, f"{value:g}")
    table.add_row("steps", str(summary.steps))
    table.add_row("return", f"{summary.episode_return:.1f}")
    table.add_row("distance (m)", f"{summary.distance:.3f}")
    table.add_row("drift (m)", f"{summary.drift:.3f}")
    table.add_row("fell", str(summary.fell))
    table.add_row("frames", str(summary.frames))
    console.print(table)


if __name__ == "__main__":
    app()
