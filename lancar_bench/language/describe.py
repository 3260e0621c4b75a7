"""Describers: turn terrain parameters into a low-level sentence, as the paper's training data.

The paper asks an LLM to describe each sampled training terrain ("This environment has very low
restitution when collision, low friction, very high stiffness level, and very low damping.").
:class:`TemplateDescriber` does it offline and deterministically, with seeded variation in
phrasing; :class:`LLMDescriber` asks a chat endpoint.
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence

from lancar_bench.context import LEVELS, Levels, terrain_levels
from lancar_bench.errors import LancarError
from lancar_bench.terrain import PROPERTY_NAMES, PROPERTY_SPACE, Terrain

OPENINGS = (
    "This environment has",
    "This terrain has",
    "The ground here has",
    "This surface has",
    "The terrain shows",
)
PHRASES: dict[str, tuple[str, ...]] = {
    "restitution": ("{} restitution when collision", "{} restitution", "{} bounciness"),
    "lateral_friction": ("{} friction", "{} lateral friction", "{} surface friction"),
    "rolling_friction": ("{} rolling friction", "{} rolling resistance"),
    "stiffness": ("{} stiffness level", "{} stiffness", "{} ground stiffness"),
    "damping": ("{} damping", "{} damping coefficient", "{} damping level"),
}


def join_clauses(clauses: Sequence[str]) -> str:
    """``a, b, and c`` for three or more, ``a and b`` for two."""
    if len(clauses) <= 2:
        return " and ".join(clauses)
    return ", ".join(clauses[:-1]) + ", and " + clauses[-1]


class TemplateDescriber:
    """Deterministic describer: the same levels and seed always give the same sentence."""

    name = "template"

    def describe(
        self,
        subject: Terrain | Mapping[str, str | None],
        seed: int = 0,
        properties: Sequence[str] = PROPERTY_NAMES,
    ) -> str:
        """One sentence naming the level of each of ``properties`` (unknown levels are left out)."""
        levels: Levels = terrain_levels(subject) if isinstance(subject, Terrain) else dict(subject)
        rng = random.Random(seed)
        opening = rng.choice(OPENINGS)
        clauses = [
            rng.choice(PHRASES[name]).format(levels[name])
            for name in PROPERTY_NAMES
            if name in properties and levels.get(name) is not None
        ]
        if not clauses:
            raise ValueError("nothing to describe: every level is unknown")
        return f"{opening} {join_clauses(clauses)}."


def describe_prompt(levels: Levels) -> list[dict[str, str]]:
    """Chat messages asking a model for a low-level description of ``levels``."""
    lines = [
        f"- {name} (range {PROPERTY_SPACE[name].lower:g} to {PROPERTY_SPACE[name].upper:g}): {levels[name]}"
        for name in PROPERTY_NAMES
        if levels.get(name) is not None
    ]
    return [
        {
            "role": "system",
            "content": "You write one-sentence descriptions of terrain properties for a legged robot.",
        },
        {
            "role": "user",
            "content": (
                "Describe this terrain in one sentence, using for each property exactly one of the "
                f"levels {', '.join(LEVELS)}, like: 'This environment has very low restitution when "
                "collision, low friction, very high stiffness level, and very low damping.'\n"
                + "\n".join(lines)
                + "\nAnswer with the sentence only."
            ),
        },
    ]


class LLMDescriber:
    """Describer backed by an OpenAI-compatible chat endpoint (answers cached on disk)."""

    name = "llm"

    def __init__(self, client: object | None = None, **client_options: object) -> None:
        from lancar_bench.language.llm_client import ChatClient  # the openai client, only for the llm

        self.client = client if client is not None else ChatClient(**client_options)  # type: ignore[arg-type]

    def describe(self, subject: Terrain | Mapping[str, str | None], seed: int = 0) -> str:
        """One sentence from the model (``seed`` is unused: the model runs at temperature 0)."""
        levels: Levels = terrain_levels(subject) if isinstance(subject, Terrain) else dict(subject)
        answer = self.client.complete(describe_prompt(levels)).strip()  # type: ignore[attr-defined]
        if not answer:
            from lancar_bench.language.llm_client import LLMError  # as above

            raise LLMError("the model returned an empty description")
        return answer.splitlines()[0].strip()


DESCRIBERS = {"template": TemplateDescriber, "llm": LLMDescriber}
"""Describers by name: ``template`` (offline, the default) and ``llm``."""


def describer_class(name: str) -> type[TemplateDescriber] | type[LLMDescriber]:
    """The describer called ``name``; an unknown name lists the valid ones."""
    if name not in DESCRIBERS:
        raise LancarError(f"unknown describer {name!r}; valid describers are {', '.join(DESCRIBERS)}")
    return DESCRIBERS[name]
