"""The labelled examples of ``examples.toml``, expanded into (text, levels) pairs."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources

from lancar_bench.context import LEVELS
from lancar_bench.errors import LancarError
from lancar_bench.terrain import PROPERTY_NAMES


@dataclass(frozen=True)
class Example:
    """One labelled phrase: the levels of the properties it speaks of."""

    text: str
    levels: dict[str, str]
    kind: str  # "property" or "scene"


def load_examples(text: str | None = None) -> list[Example]:
    """Every example of ``examples.toml`` (or of the TOML ``text``), validated."""
    if text is None:
        text = (resources.files(__package__) / "examples.toml").read_text()
    data = tomllib.loads(text)
    examples: list[Example] = []
    degrees = data["degrees"]
    _check_levels(degrees, "degrees")
    for prop, table in data["properties"].items():
        if prop not in PROPERTY_NAMES:
            raise LancarError(
                f"examples.toml: unknown property {prop!r}; valid ones are {', '.join(PROPERTY_NAMES)}"
            )
        _check_levels(table["phrases"], f"properties.{prop}.phrases")
        for level, words in degrees.items():
            examples += [
                Example(f"{word} {noun}", {prop: level}, "property")
                for word in words
                for noun in table["nouns"]
            ]
        for level, phrases in table["phrases"].items():
            examples += [Example(phrase, {prop: level}, "property") for phrase in phrases]
    for scene in data["scenes"]:
        _check_levels({level: [] for level in scene["levels"].values()}, f"scene {scene['text']!r}")
        if set(scene["levels"]) != set(PROPERTY_NAMES):
            raise LancarError(
                f"examples.toml: scene {scene['text']!r} must give all of {', '.join(PROPERTY_NAMES)}"
            )
        examples.append(Example(scene["text"], dict(scene["levels"]), "scene"))
    return examples


def _check_levels(table: dict, where: str) -> None:
    unknown = [level for level in table if level not in LEVELS]
    if unknown:
        raise LancarError(
            f"examples.toml: {where}: unknown level {unknown[0]!r}; valid levels are {', '.join(LEVELS)}"
        )
