"""``train`` and ``rollout``: one agent, or one open-loop walk."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table

from lancar_bench.cli.console import app, console, parse_hyperparameters, reports_errors
from lancar_bench.errors import LancarError


@app.command()
@reports_errors
def train(
    backbone: Annotated[str, typer.Option("--backbone", help="Backbone plugin: ars, sac, td3, ppo, ...")],
    method: Annotated[
        str, typer.Option("--method", help="Encoder plugin: none, indexing, embedding, oracle.")
    ],
    out: Annotated[Path, typer.Option("--out", help="Folder for the trained agent (must not exist).")],
    preset: Annotated[
        str, typer.Option("--preset", help="Budget: smoke, quick, standard or paper.")
    ] = "quick",
    seed: Annotated[int, typer.Option("--seed", help="Training seed.")] = 0,
    scenario: Annotated[str, typer.Option("--scenario", help="Scenario pack.")] = "lancar-paper",
    train_steps: Annotated[
        int | None, typer.Option("--train-steps", min=1, help="Override the preset.")
    ] = None,
    episode_steps: Annotated[
        int | None, typer.Option("--episode-steps", min=1, help="Override the preset's episode limit.")
    ] = None,
    n_envs: Annotated[
        int | None, typer.Option("--n-envs", min=1, help="Parallel envs or ARS workers.")
    ] = None,
    hp: Annotated[
        list[str] | None, typer.Option("--hp", help="Hyper-parameter override, key=value; repeatable.")
    ] = None,
    tensorboard: Annotated[
        Path | None,
        typer.Option("--tensorboard", help="TensorBoard log folder; the run is named like --out."),
    ] = None,
    curve_points: Annotated[
        int | None,
        typer.Option(
            "--curve-points",
            min=0,
            help="Evaluation-curve points: the policy on every training terrain at 0, T/p, ... and T "
            "(default: the preset's; 0: none).",
        ),
    ] = None,
) -> None:
    """Train one agent by domain randomisation over the scenario's training terrains."""
    from lancar_bench.cli.progress import progress_bar
    from lancar_bench.training import resolve_config
    from lancar_bench.training import train as run_training

    if out.exists():
        raise LancarError(f"output folder {str(out)!r} already exists; choose a new --out")
    if tensorboard is not None:
        from lancar_bench.training import check_tensorboard

        check_tensorboard()
    config = resolve_config(
        backbone,
        method,
        preset=preset,
        seed=seed,
        scenario=scenario,
        train_steps=train_steps,
        episode_steps=episode_steps,
        n_envs=n_envs,
        hyperparameters=parse_hyperparameters(hp),
        curve_points=curve_points,
    )
    with progress_bar(console, "reward {task.fields[reward]}") as progress:
        task = progress.add_task(f"{backbone}/{method}", total=config.train_steps, reward="-")

        def on_progress(row: Any) -> None:
            reward = "-" if row.mean_episode_reward is None else f"{row.mean_episode_reward:.1f}"
            progress.update(task, completed=min(row.steps, config.train_steps), reward=reward)

        run_training(config, out, on_progress=on_progress, tensorboard=tensorboard)
        progress.update(task, completed=config.train_steps)
    console.print(
        f"trained {backbone}/{method} ({config.train_steps} steps, preset {preset}) -> {out}", markup=False
    )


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
    case: Annotated[
        str | None,
        typer.Option(
            "--case", help="Walk a pack's case, PACK:ID (e.g. lancar-transitions:A), patch by patch."
        ),
    ] = None,
) -> None:
    """Walk the robot open-loop on a terrain and render it to a GIF (headless TinyRenderer).

    With --case, the ground is the case's (a patch per segment, each coloured by its terrain).
    """
    from lancar_bench.envs.quadruped import CONTROL_DT
    from lancar_bench.envs.robot_spec import load_robot_spec
    from lancar_bench.rollout import check_gif_path, parse_terrain_assignments, write_gif
    from lancar_bench.rollout import rollout as run_rollout

    check_gif_path(out, "--out")
    chosen = case_ground(case, terrain) if case is not None else parse_terrain_assignments(terrain or [])
    load_robot_spec(robot)  # fail on a bad robot name before any simulation
    with console.status(f"walking {steps} steps on {robot} ..."):
        summary, frames = run_rollout(chosen, steps=steps, seed=seed, frame_every=frame_every, robot=robot)
        write_gif(frames, out, fps=1.0 / (CONTROL_DT * frame_every))
    table = Table(title=f"rollout -> {out}", show_header=False)
    if len(summary.patches) > 1:
        for patch in summary.patches:
            values = ", ".join(f"{k} {v:g}" for k, v in patch.items() if k != "from")
            table.add_row(f"from {patch['from']:g} m", values)
    else:
        for key, value in summary.terrain.items():
            table.add_row(key, f"{value:g}")
    table.add_row("steps", str(summary.steps))
    table.add_row("return", f"{summary.episode_return:.1f}")
    table.add_row("distance (m)", f"{summary.distance:.3f}")
    table.add_row("drift (m)", f"{summary.drift:.3f}")
    table.add_row("fell", str(summary.fell))
    table.add_row("frames", str(summary.frames))
    console.print(table)


def case_ground(case: str, terrain: list[str] | None) -> Any:
    """The ground of ``PACK:ID``; an unknown pack or case names the valid ones."""
    from lancar_bench.registry import load_scenario

    if terrain:
        raise LancarError("give --case or --terrain values, not both")
    pack, sep, case_id = case.partition(":")
    if not sep or not pack or not case_id:
        raise LancarError(f"--case {case!r} must be PACK:ID, e.g. lancar-transitions:A")
    return load_scenario(pack).case(case_id).ground
