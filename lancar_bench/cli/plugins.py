"""``list`` and ``scenarios``: what is installed."""

from __future__ import annotations

from typing import Annotated, Any

import typer
from rich.markup import escape
from rich.table import Table

from lancar_bench.cli.console import app, console, errors, reports_errors
from lancar_bench.errors import LancarError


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
        for number, (view, segment) in enumerate(zip(case.views(), case.segments or (None,), strict=True)):
            truth, values = view.true_levels, view.terrain.as_dict()
            lines = [
                f"{p}: {truth[p]} ({values[p]:g})" + ("" if p in view.informs else " [dim]unspoken[/dim]")
                for p in PROPERTY_NAMES
            ]
            where = (
                ""
                if segment is None
                else f"\nfrom {segment.start:g} m"
                + (f", rough {segment.roughness:g} cm" if segment.roughness else "")
            )
            heading = f"{case.id} ({case.context_level})\n{case.name}" if number == 0 else ""
            table.add_row(escape(heading + where), escape(view.description), "\n".join(lines))
    console.print(table)
    borrowed = f" (those of {pack.training_from})" if pack.training_from else ""
    changing = (
        f"; {pack.training_transitions:.0%} of training episodes change ground between "
        f"{pack.training_boundary[0]:g} and {pack.training_boundary[1]:g} m"
        if pack.training_transitions
        else ""
    )
    console.print(
        f"{len(pack.training)} training terrains{borrowed}, sampled with seed {pack.training_seed}{changing}",
        markup=False,
    )
