"""The ``lancar-bench`` command line. Commands parse arguments and call library functions."""

from __future__ import annotations

from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.markup import escape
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
            errors.print(f"[red]error:[/red] {escape(str(error))}", highlight=False, soft_wrap=True)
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


def parse_assignments(items: list[str] | None, what: str) -> dict[str, str]:
    """``["a=1", "b=2"]`` -> ``{"a": "1", "b": "2"}``; a malformed item names itself."""
    parsed: dict[str, str] = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise LancarError(f"{what} {item!r} is not of the form key=value")
        parsed[key.strip()] = value.strip()
    return parsed


def translator_options(
    translator: str, base_url: str | None, model: str | None, cache_dir: Path | None
) -> dict:
    """Options for the chosen translator; LLM settings given to another translator are an error."""
    options = {k: v for k, v in {"base_url": base_url, "model": model, "cache_dir": cache_dir}.items() if v}
    if options and translator != "llm":
        raise LancarError(
            f"--base-url, --model and --cache-dir apply to the llm translator, not {translator!r}"
        )
    return options


@app.command()
@reports_errors
def translate(
    text: Annotated[
        str, typer.Argument(help="A sentence about the ground, or - to read one per line from stdin.")
    ],
    translator: Annotated[str, typer.Option("--translator", "-t", help="Translator plugin.")] = "lexicon",
    as_json: Annotated[bool, typer.Option("--json", help="One JSON object per sentence.")] = False,
    base_url: Annotated[
        str | None, typer.Option("--base-url", help="llm: OpenAI-compatible endpoint (else OPENAI_BASE_URL).")
    ] = None,
    model: Annotated[str | None, typer.Option("--model", help="llm: model name (else OPENAI_MODEL).")] = None,
    cache_dir: Annotated[Path | None, typer.Option("--cache-dir", help="llm: answer cache folder.")] = None,
) -> None:
    """Translate sentences into the five property levels and the 25-float context embedding.

    The llm translator reads its key from OPENAI_API_KEY; it is never printed or cached.
    """
    import json
    import sys

    from lancar_bench.registry import load_translator

    if text == "-":
        sentences = [line.strip() for line in sys.stdin if line.strip()]
    else:
        sentences = [text]
    if not sentences or not all(sentences):
        raise LancarError("no sentence to translate: give TEXT, or - with one sentence per line on stdin")
    engine = load_translator(translator, **translator_options(translator, base_url, model, cache_dir))
    for sentence in sentences:
        result = engine.translate(sentence)
        if as_json:
            record = {
                "text": sentence,
                "translator": translator,
                "levels": result.levels,
                "embedding": [float(x) for x in result.embedding],
                "rationale": result.rationale,
                "notice": result.notice,
            }
            sys.stdout.write(json.dumps(record) + "\n")
            continue
        table = Table(title=escape(sentence), title_justify="left", show_lines=False)
        table.add_column("property")
        table.add_column("level")
        table.add_column("why")
        for prop, level in result.levels.items():
            table.add_row(
                prop, escape(level) if level else "[dim]unknown[/dim]", escape(result.rationale.get(prop, ""))
            )
        console.print(table)
        if result.notice:
            console.print(f"[yellow]notice:[/yellow] {escape(result.notice)}")


@app.command()
@reports_errors
def describe(
    terrain: Annotated[
        list[str] | None, typer.Option("--terrain", help="A physical value, key=value; repeatable.")
    ] = None,
    levels: Annotated[
        list[str] | None,
        typer.Option("--level", help="A level, key=level (e.g. damping='very high'); repeatable."),
    ] = None,
    sample: Annotated[
        int, typer.Option("--sample", min=0, help="Describe N terrains sampled in the ranges.")
    ] = 0,
    seed: Annotated[int, typer.Option("--seed", help="Seed for sampling and phrasing.")] = 0,
    toml: Annotated[
        bool, typer.Option("--toml", help="With --sample: print a pack's [training] section.")
    ] = False,
    spoken: Annotated[
        str | None,
        typer.Option(
            "--spoken",
            help="With --toml: property counts a training sentence names, e.g. 3,4,5 ([training] spoken).",
        ),
    ] = None,
    describer: Annotated[str, typer.Option("--describer", help="template (offline) or llm.")] = "template",
) -> None:
    """Print low-level descriptions for given, or sampled, terrain parameters."""
    from lancar_bench.context import normalise_levels
    from lancar_bench.language.describe import LLMDescriber, TemplateDescriber
    from lancar_bench.language.training_sentences import sample_training_terrains, training_toml
    from lancar_bench.rollout import parse_terrain_assignments
    from lancar_bench.scenarios import check_spoken

    describers = {"template": TemplateDescriber, "llm": LLMDescriber}
    if describer not in describers:
        raise LancarError(f"unknown describer {describer!r}; valid describers are {', '.join(describers)}")
    counts = None
    if spoken is not None:
        if not toml:
            raise LancarError("--spoken goes with --sample and --toml")
        try:
            counts = check_spoken([int(part) for part in spoken.split(",")], "--spoken")
        except ValueError:
            raise LancarError(
                f"--spoken must be comma-separated property counts from 1 to 5, got {spoken!r}"
            ) from None
    if sample:
        if terrain or levels:
            raise LancarError("give --sample, or --terrain/--level values, not both")
        sampled = sample_training_terrains(seed, sample)
        if toml:
            console.print(training_toml(sampled, seed, counts), markup=False, highlight=False, soft_wrap=True)
            return
        engine = describers[describer]()
        for entry in sampled:
            console.print(
                engine.describe(entry.terrain, seed=seed * 1000 + entry.index), markup=False, highlight=False
            )
        return
    if toml:
        raise LancarError("--toml goes with --sample")
    engine = describers[describer]()
    if levels:
        if terrain:
            raise LancarError("give --terrain values or --level names, not both")
        subject = normalise_levels(parse_assignments(levels, "level setting"))
        console.print(engine.describe(subject, seed=seed), markup=False, highlight=False)
        return
    console.print(
        engine.describe(parse_terrain_assignments(terrain or []), seed=seed), markup=False, highlight=False
    )


@app.command("list")
@reports_errors
def list_plugins(
    as_json: Annotated[bool, typer.Option("--json", help="One JSON object: groups, then errors.")] = False,
) -> None:
    """List installed plugins: backbones, encoders, translators and scenario packs."""
    import json
    from dataclasses import asdict

    from lancar_bench.registry import KIND_SINGULAR, inventory

    listed, faults = inventory()
    if as_json:
        document: dict[str, Any] = {kind: [asdict(p) for p in plugins] for kind, plugins in listed.items()}
        document["errors"] = [asdict(fault) for fault in faults]
        typer.echo(json.dumps(document, indent=2))
        return
    for kind, plugins in listed.items():
        table = Table(title=kind, title_justify="left")
        for column in ("name", "distribution", "version", "description"):
            table.add_column(column)
        for plugin in plugins:
            table.add_row(
                *(
                    escape(str(v))
                    for v in (plugin.name, plugin.distribution, plugin.version, plugin.description)
                )
            )
        console.print(table)
    for fault in faults:
        kind = KIND_SINGULAR[fault.kind]
        errors.print(
            f"[red]broken {kind} {escape(repr(fault.name))} ({escape(fault.distribution)}):[/red] "
            f"{escape(fault.message)}",
            soft_wrap=True,
        )


scenarios_app = typer.Typer(help="Scenario packs: list them, or show one's cases.", no_args_is_help=False)
app.add_typer(scenarios_app, name="scenarios")


@scenarios_app.callback(invoke_without_command=True)
@reports_errors
def scenarios_list(ctx: typer.Context) -> None:
    """List the installed scenario packs."""
    if ctx.invoked_subcommand is not None:
        return
    from lancar_bench.registry import find_plugins, load_scenario

    table = Table(title="scenario packs")
    for column in ("name", "distribution", "training", "cases", "description"):
        table.add_column(column)
    for info in find_plugins("scenarios"):
        try:
            pack = load_scenario(info.name)
        except LancarError as error:
            table.add_row(
                escape(info.name),
                escape(info.distribution),
                "-",
                "-",
                f"[red]broken: {escape(str(error))}[/red]",
            )
            continue
        table.add_row(
            escape(pack.name),
            escape(f"{info.distribution} {info.version}"),
            str(len(pack.training)),
            str(len(pack.cases)),
            escape(pack.description),
        )
    console.print(table)


@scenarios_app.command("show")
@reports_errors
def scenarios_show(name: Annotated[str, typer.Argument(help="Pack name, e.g. lancar-paper.")]) -> None:
    """Show a pack's cases: sentence, context level and true property levels."""
    from lancar_bench.registry import load_scenario
    from lancar_bench.terrain import PROPERTY_NAMES

    pack = load_scenario(name)
    table = Table(title=escape(f"{pack.name}: {pack.description}"), show_lines=True)
    table.add_column("case", max_width=16)
    table.add_column("text", min_width=28, ratio=1)
    table.add_column("true levels (value)", no_wrap=True)
    for case in pack.cases:
        truth, values = case.true_levels, case.terrain.as_dict()
        lines = [
            f"{p}: {truth[p]} ({values[p]:g})" + ("" if p in case.informs else " [dim]unspoken[/dim]")
            for p in PROPERTY_NAMES
        ]
        table.add_row(
            escape(f"{case.id} ({case.level})\n{case.name}"), escape(case.description), "\n".join(lines)
        )
    console.print(table)
    borrowed = f" (those of {pack.training_from})" if pack.training_from else ""
    console.print(
        f"{len(pack.training)} training terrains{borrowed}, sampled with seed {pack.training_seed}",
        markup=False,
    )


def parse_hyperparameters(items: list[str] | None) -> dict[str, Any]:
    """``["n_top=4", "net_arch=[32, 32]"]`` -> values parsed as TOML literals."""
    import tomllib

    parsed: dict[str, Any] = {}
    for key, raw in parse_assignments(items, "hyper-parameter").items():
        try:
            parsed[key] = tomllib.loads(f"value = {raw}")["value"]
        except tomllib.TOMLDecodeError:
            parsed[key] = raw  # a bare word is a string
    return parsed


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
) -> None:
    """Train one agent by domain randomisation over the scenario's training terrains."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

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
    )
    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("reward {task.fields[reward]}"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=console, transient=False) as progress:
        task = progress.add_task(f"{backbone}/{method}", total=config.train_steps, reward="-")

        def on_progress(row: Any) -> None:
            reward = "-" if row.mean_episode_reward is None else f"{row.mean_episode_reward:.1f}"
            progress.update(task, completed=min(row.steps, config.train_steps), reward=reward)

        run_training(config, out, on_progress=on_progress, tensorboard=tensorboard)
        progress.update(task, completed=config.train_steps)
    console.print(
        f"trained {backbone}/{method} ({config.train_steps} steps, preset {preset}) -> {out}", markup=False
    )


def print_paper_table(frame: Any, title: str) -> None:
    """The Table III pivot as a Rich table in the terminal."""
    from lancar_bench.labels import backbone_label, method_label
    from lancar_bench.report import paper_table

    pivot = paper_table(frame)
    table = Table(title=title)
    table.add_column("method")
    table.add_column("backbone")
    for case in pivot.columns:
        table.add_column(str(case), justify="right")
    for (method, backbone), row in pivot.iterrows():
        best = [pivot[c].max() == row[c] for c in pivot.columns]
        cells = [
            f"[bold]{v / 1e3:.3f}[/bold]" if b else f"{v / 1e3:.3f}" for v, b in zip(row, best, strict=True)
        ]
        table.add_row(method_label(method), backbone_label(backbone), *cells)
    console.print(table)
    console.print("mean episodic reward ×10³, best per column in bold")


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
    from lancar_bench.render import render_run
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
    from lancar_bench.progress_view import LogProgress, TerminalProgress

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
            print_paper_table(episodes, f"{scenario} ({preset})")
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

    from lancar_bench.render import render_from_csv, render_run

    if (run_dir is None) == (from_csv is None):
        raise LancarError("give a RUN_DIR or --from-csv FILE (one of them)")
    if run_dir is not None:
        from lancar_bench.run_status import cost_line

        written, episodes = render_run(run_dir)
        print_paper_table(episodes, str(run_dir))
        console.print(cost_line(run_dir), markup=False, soft_wrap=True)
    else:
        written = render_from_csv(from_csv, out or Path("."))
        print_paper_table(pd.read_csv(from_csv), str(from_csv))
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


if __name__ == "__main__":
    app()
