"""``run``, ``table`` and ``status``: the benchmark matrix and its results."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from lancar_bench.cli.console import app, console, errors, reports_errors
from lancar_bench.errors import LancarError


@app.command()
@reports_errors
def run(
    scenario: Annotated[str, typer.Option("--scenario", help="Scenario pack.")] = "lancar-paper",
    cases: Annotated[
        str | None, typer.Option("--cases", help="Comma-separated case ids (default: all).")
    ] = None,
    methods: Annotated[
        str | None,
        typer.Option("--methods", help="Comma-separated encoders (default: none,indexing,embedding,oracle)."),
    ] = None,
    backbones: Annotated[
        str | None, typer.Option("--backbones", help="Comma-separated backbones (default: ars,sac,td3,ppo).")
    ] = None,
    seeds: Annotated[int, typer.Option("--seeds", help="Training seeds per (method, backbone).")] = 1,
    episodes: Annotated[int, typer.Option("--episodes", help="Evaluation episodes per cell.")] = 16,
    preset: Annotated[
        str, typer.Option("--preset", help="Budget: smoke, quick, standard or paper.")
    ] = "quick",
    workers: Annotated[
        int | None, typer.Option("--workers", min=1, help="Worker processes (default: cores).")
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", help="Run folder (default results/<timestamp>).")
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Continue the run in --out, skipping finished cells.")
    ] = False,
    translator: Annotated[
        str, typer.Option("--translator", help="Translator of the embedding method.")
    ] = "lexicon",
    train_steps: Annotated[
        int | None, typer.Option("--train-steps", min=1, help="Override the preset.")
    ] = None,
    episode_steps: Annotated[
        int | None, typer.Option("--episode-steps", min=1, help="Override the preset.")
    ] = None,
    curve_points: Annotated[
        int | None,
        typer.Option(
            "--curve-points",
            min=0,
            help="Each agent's evaluation-curve points (default: the preset's; 0: none).",
        ),
    ] = None,
    executor: Annotated[
        str, typer.Option("--executor", help="Where tasks run: local (worker processes) or ray.")
    ] = "local",
    ray_address: Annotated[
        str | None,
        typer.Option("--ray-address", help="ray: a running cluster (default: start a local instance)."),
    ] = None,
    retries: Annotated[
        int, typer.Option("--retries", min=0, help="Retries of a task whose worker died.")
    ] = 2,
    tensorboard: Annotated[
        Path | None,
        typer.Option("--tensorboard", help="TensorBoard log folder, a run per agent (tensorboard extra)."),
    ] = None,
) -> None:
    """Run the case × method × backbone (× seed) matrix and write results, tables and figures."""
    import os
    import time as clock

    from lancar_bench.executors import check_executor
    from lancar_bench.matrix import eval_cells, resolve_run_config, train_cells
    from lancar_bench.reporting.render import render_run
    from lancar_bench.reporting.tables import terminal_table
    from lancar_bench.runner import run_matrix

    config = resolve_run_config(
        scenario,
        cases,
        methods,
        backbones,
        seeds=seeds,
        episodes=episodes,
        preset=preset,
        translator=translator,
        train_steps=train_steps,
        episode_steps=episode_steps,
        curve_points=curve_points,
    )
    check_executor(executor, ray_address)  # before anything is printed or written
    if tensorboard is not None:
        from lancar_bench.training import check_tensorboard

        check_tensorboard()
    if resume and out is None:
        raise LancarError("--resume needs the --out of the run to continue")
    stamp = clock.strftime("%Y%m%d-%H%M%S")
    out = out or Path("results") / stamp
    workers = workers or os.cpu_count() or 1
    n_agents, n_cells = len(train_cells(config)), len(eval_cells(config))
    console.print(
        f"{scenario}: {len(config.cases)} cases × {len(config.methods)} methods × {len(config.backbones)} "
        f"backbones × {len(config.seeds)} seeds = {n_agents} agents, {n_cells} evaluation cells of "
        f"{episodes} episodes; preset {preset}, {workers} workers ({executor}) -> {out}",
        markup=False,
        soft_wrap=not console.is_terminal,
    )
    from lancar_bench.cli.progress import LogProgress, TerminalProgress

    view = TerminalProgress(console) if console.is_terminal else LogProgress(console, out)
    with view:
        outcome = run_matrix(
            config,
            out,
            workers,
            resume=resume,
            run_id=f"{scenario}__{stamp}",
            on_progress=view.update,
            executor=executor,
            ray_address=ray_address,
            retries=retries,
            tensorboard=tensorboard,
        )
    if outcome.evaluated or outcome.skipped:
        _, episodes = render_run(out)
        if console.is_terminal:
            console.print(terminal_table(episodes, f"{scenario} ({preset})"))
        else:  # a log is not 80 columns of Rich table: the Markdown table, whole
            console.print((out / "table.md").read_text(), markup=False, highlight=False, soft_wrap=True)
    console.print(
        f"{len(outcome.trained)} agents trained, {len(outcome.evaluated)} cells evaluated, "
        f"{outcome.skipped} already done, in {outcome.seconds:.0f} s -> {out}",
        markup=False,
        soft_wrap=True,
    )
    for key, attempts in sorted(outcome.retried.items()):
        errors.print(
            f"[yellow]retried:[/yellow] {escape(key)}: its worker died {attempts} time(s)", highlight=False
        )
    if outcome.failures:
        for key, error in sorted(outcome.failures.items()):
            errors.print(
                f"[red]failed:[/red] {escape(key)}: {escape(error)}", highlight=False, soft_wrap=True
            )
        errors.print(
            f"{len(outcome.failures)} cells failed; rerun with --resume --out {out} to retry them",
            markup=False,
        )
        raise typer.Exit(1)


@app.command()
@reports_errors
def table(
    run_dir: Annotated[Path | None, typer.Argument(help="A run folder to re-render.")] = None,
    from_csv: Annotated[
        Path | None,
        typer.Option("--from-csv", help="A long table: method, backbone, case, mean_episodic_reward."),
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", help="With --from-csv: where to write (default: .).")
    ] = None,
) -> None:
    """Re-render a run's tables, summary and figures, or render them from any long CSV."""
    import pandas as pd

    from lancar_bench.reporting.render import render_from_csv, render_run
    from lancar_bench.reporting.tables import terminal_table

    if (run_dir is None) == (from_csv is None):
        raise LancarError("give a RUN_DIR or --from-csv FILE (one of them)")
    if run_dir is not None:
        from lancar_bench.run_status import cost_line

        written, episodes = render_run(run_dir)
        console.print(terminal_table(episodes, str(run_dir)))
        console.print(cost_line(run_dir), markup=False, soft_wrap=True)
    else:
        written = render_from_csv(from_csv, out or Path("."))
        console.print(terminal_table(pd.read_csv(from_csv), str(from_csv)))
        console.print((out or Path(".")).joinpath("summary.md").read_text(), markup=False, highlight=False)
    console.print("wrote " + ", ".join(str(p) for p in written), markup=False, soft_wrap=True)


@app.command()
@reports_errors
def status(
    run_dir: Annotated[Path, typer.Argument(help="A run folder (it may be running).")],
    as_json: Annotated[bool, typer.Option("--json", help="One JSON object.")] = False,
) -> None:
    """Where a run stands: done, failed and remaining agents and cells, and an ETA (reads only)."""
    import json

    from lancar_bench.run_status import run_status, status_lines

    state = run_status(run_dir)
    if as_json:
        typer.echo(json.dumps(state.as_dict(), indent=2))
        return
    for line in status_lines(state):
        console.print(line, markup=False, highlight=False, soft_wrap=True)
