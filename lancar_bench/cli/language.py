"""``translate`` and ``describe``: the language layer from the command line."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from lancar_bench.cli.console import app, console, parse_assignments, reports_errors
from lancar_bench.errors import LancarError
from lancar_bench.language.translation import Translation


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


def explanation(sentence: str, result: Translation) -> list[str]:
    """Plain lines: each property's level, the words that gave it and why, then the reader's notes."""
    import re

    lines = [f"sentence: {sentence}"]
    width = max(map(len, result.levels))
    for prop, level in result.levels.items():
        why = result.rationale.get(prop, "")
        words = re.findall(r"'([^']+)'", why)
        if level is None:
            lines.append(f"  {prop:<{width}}  unknown    (no word of the sentence speaks of it)")
            continue
        lines.append(
            f"  {prop:<{width}}  {level:<9}  from {', '.join(map(repr, words)) or '(no quoted words)'}"
        )
        lines.append(f"  {'':<{width}}  {'':<9}  why: {why}")
    for note in result.notes:
        lines.append(f"  note: {note}")
    if result.notice:
        lines.append(f"  notice: {result.notice}")
    return lines


@app.command()
@reports_errors
def translate(
    text: Annotated[
        str, typer.Argument(help="A sentence about the ground, or - to read one per line from stdin.")
    ],
    translator: Annotated[str, typer.Option("--translator", "-t", help="Translator plugin.")] = "lexicon",
    as_json: Annotated[bool, typer.Option("--json", help="One JSON object per sentence.")] = False,
    explain: Annotated[
        bool,
        typer.Option("--explain", help="Which words gave each level, and what was corrected or set aside."),
    ] = False,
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
                "notes": list(result.notes),
            }
            sys.stdout.write(json.dumps(record) + "\n")
            continue
        if explain:
            for line in explanation(sentence, result):
                console.print(line, markup=False, highlight=False, soft_wrap=True)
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
    from lancar_bench.language.describe import describer_class
    from lancar_bench.language.training_sentences import sample_training_terrains, training_toml
    from lancar_bench.rollout import parse_terrain_assignments
    from lancar_bench.scenarios import check_spoken

    make_describer = describer_class(describer)  # an unknown name fails before anything else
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
        engine = make_describer()
        for entry in sampled:
            console.print(
                engine.describe(entry.terrain, seed=seed * 1000 + entry.index), markup=False, highlight=False
            )
        return
    if toml:
        raise LancarError("--toml goes with --sample")
    engine = make_describer()
    if levels:
        if terrain:
            raise LancarError("give --terrain values or --level names, not both")
        subject = normalise_levels(parse_assignments(levels, "level setting"))
        console.print(engine.describe(subject, seed=seed), markup=False, highlight=False)
        return
    console.print(
        engine.describe(parse_terrain_assignments(terrain or []), seed=seed), markup=False, highlight=False
    )
