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
        table = Table(title=sentence, title_justify="left", show_lines=False)
        table.add_column("property")
        table.add_column("level")
        table.add_column("why")
        for prop, level in result.levels.items():
            table.add_row(prop, level or "[dim]unknown[/dim]", result.rationale.get(prop, ""))
        console.print(table)
        if result.notice:
            console.print(f"[yellow]notice:[/yellow] {result.notice}")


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
    describer: Annotated[str, typer.Option("--describer", help="template (offline) or llm.")] = "template",
) -> None:
    """Print low-level descriptions for given, or sampled, terrain parameters."""
    from lancar_bench.context import normalise_levels
    from lancar_bench.language.describe import LLMDescriber, TemplateDescriber
    from lancar_bench.rollout import parse_terrain_assignments
    from lancar_bench.scenarios import sample_training_terrains, training_toml

    describers = {"template": TemplateDescriber, "llm": LLMDescriber}
    if describer not in describers:
        raise LancarError(f"unknown describer {describer!r}; valid describers are {', '.join(describers)}")
    if sample:
        if terrain or levels:
            raise LancarError("give --sample, or --terrain/--level values, not both")
        sampled = sample_training_terrains(seed, sample)
        if toml:
            console.print(training_toml(sampled, seed), markup=False, highlight=False)
            return
        engine = describers[describer]()
        for entry in sampled:
            console.print(engine.describe(entry.terrain, seed=seed * 1000 + entry.index), highlight=False)
        return
    if toml:
        raise LancarError("--toml goes with --sample")
    engine = describers[describer]()
    if levels:
        if terrain:
            raise LancarError("give --terrain values or --level names, not both")
        subject = normalise_levels(parse_assignments(levels, "level setting"))
        console.print(engine.describe(subject, seed=seed), highlight=False)
        return
    console.print(engine.describe(parse_terrain_assignments(terrain or []), seed=seed), highlight=False)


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
            table.add_row(info.name, info.distribution, "-", "-", f"[red]broken: {error}[/red]")
            continue
        table.add_row(
            pack.name,
            f"{info.distribution} {info.version}",
            str(len(pack.training)),
            str(len(pack.cases)),
            pack.description,
        )
    console.print(table)


@scenarios_app.command("show")
@reports_errors
def scenarios_show(name: Annotated[str, typer.Argument(help="Pack name, e.g. lancar-paper.")]) -> None:
    """Show a pack's cases: sentence, context level and true property levels."""
    from lancar_bench.registry import load_scenario
    from lancar_bench.terrain import PROPERTY_NAMES

    pack = load_scenario(name)
    table = Table(title=f"{pack.name}: {pack.description}", show_lines=True)
    table.add_column("case", max_width=16)
    table.add_column("text", min_width=28, ratio=1)
    table.add_column("true levels (value)", no_wrap=True)
    for case in pack.cases:
        truth, values = case.true_levels, case.terrain.as_dict()
        lines = [
            f"{p}: {truth[p]} ({values[p]:g})" + ("" if p in case.informs else " [dim]unspoken[/dim]")
            for p in PROPERTY_NAMES
        ]
        table.add_row(f"{case.id} ({case.level})\n{case.name}", case.description, "\n".join(lines))
    console.print(table)
    console.print(f"{len(pack.training)} training terrains, sampled with seed {pack.training_seed}")


if __name__ == "__main__":
    app()
