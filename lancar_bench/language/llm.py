"""The ``llm`` translator, the paper's method: multiple-choice questions to a chat model.

The prompt has the paper's five sections (its "An Example Prompt for LANCAR" figure): the task;
the property definitions with examples; in-context examples of low-level contexts answered as
multiple-choice questions; the input; the output format. Each property is one multiple-choice
question whose options are the five levels and ``unknown``. Answers are parsed strictly: a JSON
object whose five values are level names or ``unknown``. A malformed answer is sent back with a
correction, a bounded number of times, then the translation fails with :class:`LLMError`. It
never falls back to a silent zero vector.
"""

from __future__ import annotations

import json
import re
from typing import Any

from lancar_bench.context import LEVELS, Levels
from lancar_bench.language.describe import TemplateDescriber
from lancar_bench.language.llm_client import ChatClient, LLMError, Messages, default_cache_dir
from lancar_bench.language.translation import Translation, Translator
from lancar_bench.terrain import PROPERTY_NAMES, PROPERTY_SPACE

UNKNOWN = "unknown"
CHOICES = (*LEVELS, UNKNOWN)
OPTION_LETTERS = "ABCDEF"

DEFINITIONS = {
    "restitution": (
        "how much a foot bounces back on impact (coefficient of restitution)",
        "rubber and metal are bouncy; sand, mud and snow have none",
    ),
    "lateral_friction": (
        "how strongly the ground resists a foot sliding sideways or forwards (called 'friction')",
        "ice and oily floors are very low; dry rubber tracks and rough concrete are high",
    ),
    "rolling_friction": (
        "how strongly the ground resists a foot rolling or twisting on it",
        "sand, gravel and thick grass resist rolling; ice and polished floors hardly do",
    ),
    "stiffness": (
        "how hard the ground is: how little it gives under a foot",
        "concrete and ice are very stiff; sand, deep snow, mud and foam are soft",
    ),
    "damping": (
        "how much of a foot's impact energy the ground absorbs",
        "mud, sand and foam absorb a lot; concrete, ice and metal absorb almost none",
    ),
}

# In-context examples: low-level contexts with their answers (section three). Fixed and small,
# so that the prompt, and hence the cache key, is stable.
EXAMPLE_LEVELS: tuple[dict[str, str | None], ...] = (
    {"restitution": "very low", "lateral_friction": "low", "stiffness": "very high", "damping": "very low"},
    {"lateral_friction": "very high", "rolling_friction": "medium", "damping": "high"},
    {
        "restitution": "high",
        "lateral_friction": "medium",
        "rolling_friction": "low",
        "stiffness": "low",
        "damping": "medium",
    },
)


def question(prop: str, number: int) -> str:
    """One multiple-choice question about ``prop``."""
    options = " ".join(f"({letter}) {choice}" for letter, choice in zip(OPTION_LETTERS, CHOICES, strict=True))
    return f"Q{number}. What is the {prop} level of the terrain? {options}"


def answer_json(levels: dict[str, str | None]) -> str:
    """The required answer format for ``levels`` (missing properties are ``unknown``)."""
    return json.dumps({name: levels.get(name) or UNKNOWN for name in PROPERTY_NAMES})


def build_prompt(text: str) -> Messages:
    """Chat messages for translating ``text`` (system + the five-section user message)."""
    definitions = "\n".join(
        f"- {name} (range {PROPERTY_SPACE[name].lower:g} to {PROPERTY_SPACE[name].upper:g}): "
        f"{meaning}. Examples: {examples}."
        for name, (meaning, examples) in DEFINITIONS.items()
    )
    questions = "\n".join(question(name, i + 1) for i, name in enumerate(PROPERTY_NAMES))
    describer = TemplateDescriber()
    examples = "\n\n".join(
        f"Context: {describer.describe(levels, seed=i)}\n{questions}\nAnswer: {answer_json(levels)}"
        for i, levels in enumerate(EXAMPLE_LEVELS)
    )
    sections = [
        "## Task\nA human observer describes the terrain a four-legged robot walks on. The description "
        "may name terrain properties directly or only describe a scene (a place, a surface, the "
        "weather). Infer the level of each of five terrain properties by answering one multiple-choice "
        "question per property. Choose 'unknown' when the description gives no ground for a property.",
        "## Terrain properties\nEach property has five levels, equal fifths of its range: "
        f"{', '.join(LEVELS)}.\n{definitions}",
        f"## Examples\n{examples}",
        f"## Input\nContext: {text.strip()}\n{questions}",
        "## Output format\nAnswer with one JSON object and nothing else, with exactly the keys "
        f"{', '.join(PROPERTY_NAMES)}, each value one of: {', '.join(CHOICES)}. "
        f"For example: {answer_json(EXAMPLE_LEVELS[0])}",
    ]
    return [
        {"role": "system", "content": "You are the context translator of a legged robot."},
        {"role": "user", "content": "\n\n".join(sections)},
    ]


def parse_answer(answer: str) -> Levels:
    """Strictly parse a model answer; raise ValueError saying what is wrong."""
    body = answer.strip()
    fenced = re.fullmatch(r"```(?:json)?\s*(.*?)\s*```", body, flags=re.DOTALL)
    if fenced:
        body = fenced.group(1)
    try:
        data: Any = json.loads(body)
    except json.JSONDecodeError:
        raise ValueError("the answer is not a JSON object") from None
    if not isinstance(data, dict):
        raise ValueError("the answer is not a JSON object")
    if set(data) != set(PROPERTY_NAMES):
        raise ValueError(f"the answer's keys must be exactly {', '.join(PROPERTY_NAMES)}")
    levels: Levels = {}
    for name in PROPERTY_NAMES:
        value = data[name]
        if not isinstance(value, str) or value.strip().lower() not in CHOICES:
            raise ValueError(f"{name}: {value!r} is not one of {', '.join(CHOICES)}")
        choice = value.strip().lower()
        levels[name] = None if choice == UNKNOWN else choice
    return levels


class LLMTranslator(Translator):
    """Sentence -> levels by asking an OpenAI-compatible chat model, as the paper does with GPT-4.

    Args:
        client: a :class:`ChatClient`; built from ``client_options`` (base_url, model, api_key,
            cache_dir, ...) when None.
        max_attempts: how many answers to ask for before giving up on a malformed one.
    """

    name = "llm"

    @classmethod
    def run_provenance(cls) -> dict[str, Any]:
        """The name and the answer cache (where the run's answers can be read again)."""
        return {"name": cls.name, "cache": str(default_cache_dir())}

    def __init__(
        self, client: ChatClient | None = None, max_attempts: int = 3, **client_options: Any
    ) -> None:
        if max_attempts < 1:
            raise ValueError("max_attempts must be at least 1")
        self.client = client if client is not None else ChatClient(**client_options)
        self.max_attempts = max_attempts

    def translate(self, text: str) -> Translation:
        """Ask the model; a cached answer makes no call."""
        prompt = build_prompt(text)
        cached = self.client.cached(prompt)
        if cached is not None:
            try:
                return self._translation(parse_answer(cached))
            except ValueError:
                pass  # a cache entry that no longer parses is asked again
        messages = list(prompt)
        problem = ""
        for _ in range(self.max_attempts):
            answer = self.client.complete(messages, use_cache=False)
            try:
                levels = parse_answer(answer)
            except ValueError as error:
                problem = str(error)
                messages = [
                    *messages,
                    {"role": "assistant", "content": answer},
                    {
                        "role": "user",
                        "content": f"That answer is not in the required format ({problem}). Answer again "
                        "with one JSON object only, in the output format above.",
                    },
                ]
                continue
            self.client.store(prompt, answer)  # keyed by the original prompt
            return self._translation(levels)
        raise LLMError(
            f"model {self.client.model!r} at {self.client.base_url} gave no well-formed answer in "
            f"{self.max_attempts} attempts; last problem: {problem}"
        )

    def _translation(self, levels: Levels) -> Translation:
        rationale = {
            name: f"{self.client.model} answered {level or UNKNOWN!r}" for name, level in levels.items()
        }
        notice = None if any(levels.values()) else "the model found nothing about the ground"
        return Translation(levels=levels, rationale=rationale, notice=notice)
