"""The ``lexicon`` translator: offline, keyless, instant, and explainable.

It reads a sentence in two passes over a knowledge base kept as data (``lexicon.toml``):

1. **Statements** about properties, in any reasonable phrasing: a property noun with a level
   phrase nearby ("very low friction", "Friction: very low.", "no damping", "damping is high",
   "friction of 0.3"), or an adjective that names a level itself ("slippery", "extremely stiff",
   "very soft", "not bouncy").
2. **Scenes**: surfaces and materials ("ice", "sand", "running tracks", "a concrete road") give each
   property a level in dry, ordinary condition; conditions ("heavy rain", "frozen", "snowing",
   "polished", "deep") shift those levels, by the surface's material class (rain softens soil but
   firms sand); a surface "covered by" another takes the cover's properties.

Statements win over scene reasoning. Every level comes with a rationale naming the words that
decided it, and a sentence with nothing about the ground gives all-unknown levels and a notice.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Any

from lancar_bench.context import LEVELS, NUM_LEVELS, value_to_level
from lancar_bench.language.translation import NO_GROUND_NOTICE, Translation, Translator
from lancar_bench.terrain import PROPERTY_NAMES, PROPERTY_SPACE

MAX_PHRASE = 4  # longest phrase in the knowledge base, in words
CLAUSE_BREAK = re.compile(r"[,;!?()]|\.(?!\d)|\b(?:and|but|while|whereas|with|plus|although|though)\b")
WORD = re.compile(r"\d+(?:\.\d+)?(?:e[+-]?\d+)?|[a-z]+")
NEGATION_WINDOW = 2
INTENSITY_WINDOW = 3


def normalise(text: str) -> str:
    """Lower case, hyphens and slashes as spaces, apostrophes dropped ("isn't" -> "isnt")."""
    return re.sub(r"[-/]", " ", text.lower()).replace("'", "").replace("\u2019", "")


def words_of(text: str) -> list[str]:
    """The words (and numbers) of already normalised text."""
    return WORD.findall(text)


def plural_variants(phrase: str) -> set[tuple[str, ...]]:
    """The phrase and its plural forms (last word + s, es, or y -> ies)."""
    words = tuple(phrase.split())
    last = words[-1]
    forms = {last, last + "s", last + "es"}
    if last.endswith("y"):
        forms.add(last[:-1] + "ies")
    return {(*words[:-1], form) for form in forms}


class PhraseTable:
    """Longest-match lookup of multi-word phrases in a word list."""

    def __init__(self, entries: Iterable[tuple[str, Any]], plurals: bool = True) -> None:
        self.table: dict[tuple[str, ...], Any] = {}
        for phrase, value in entries:
            keys = plural_variants(phrase) if plurals else {tuple(phrase.split())}
            for key in keys:
                self.table.setdefault(key, value)
        self.table.update({tuple(p.split()): v for p, v in entries})  # exact forms win

    def scan(self, words: list[str]) -> list[tuple[int, int, Any]]:
        """Non-overlapping ``(start, end, value)`` matches, longest first from the left."""
        found, i = [], 0
        while i < len(words):
            for length in range(min(MAX_PHRASE, len(words) - i), 0, -1):
                key = tuple(words[i : i + length])
                if key in self.table:
                    found.append((i, i + length, self.table[key]))
                    i += length
                    break
            else:
                i += 1
        return found


@dataclass(frozen=True)
class Surface:
    """A material in dry, ordinary condition."""

    name: str
    material_class: str
    levels: tuple[int, ...]
    generic: bool
    layer: bool = False


@dataclass(frozen=True)
class Condition:
    """Weather or state that shifts a surface's levels."""

    name: str
    shift: tuple[float, ...]
    by_class: Mapping[str, tuple[float, ...]]

    def shift_for(self, material_class: str) -> list[float]:
        """The shift on a surface of ``material_class``: the general one plus the class's own."""
        extra = self.by_class.get(material_class, (0.0,) * len(PROPERTY_NAMES))
        return [a + b for a, b in zip(self.shift, extra, strict=True)]


@dataclass
class KnowledgeBase:
    """The lexicon's data, compiled into phrase tables."""

    property_nouns: PhraseTable
    level_phrases: PhraseTable
    adjectives: PhraseTable
    surfaces: PhraseTable
    conditions: PhraseTable
    intensity: dict[str, float]
    intensifiers: PhraseTable
    diminishers: PhraseTable
    negations: set[str]
    cover_words: PhraseTable
    partial_words: set[str]
    generic_names: set[str] = field(default_factory=set)


@lru_cache(maxsize=4)
def load_knowledge_base(text: str | None = None) -> KnowledgeBase:
    """Compile ``lexicon.toml`` (or the given TOML text)."""
    if text is None:
        text = (resources.files("lancar_bench.language") / "lexicon.toml").read_text()
    data = tomllib.loads(text)
    nouns: list[tuple[str, tuple[str, bool]]] = []
    for prop, entry in data["properties"].items():
        nouns += [(n, (prop, False)) for n in entry["nouns"]]
        nouns += [(n, (prop, True)) for n in entry.get("inverse", [])]
    levels = [(phrase, int(index)) for index, phrases in data["levels"].items() for phrase in phrases]
    adjectives = [(a, dict(v)) for a, v in data["adjectives"].items()]
    surfaces = []
    for name, entry in data["surfaces"].items():
        surface = Surface(
            name,
            entry["class"],
            tuple(entry["levels"]),
            generic=bool(entry.get("generic", False)),
            layer=bool(entry.get("layer", False)),
        )
        surfaces += [(w, surface) for w in entry["words"]]
    conditions = []
    for name, entry in data["conditions"].items():
        condition = Condition(
            name,
            tuple(entry["shift"]),
            {cls: tuple(v) for cls, v in entry.get("by_class", {}).items()},
        )
        conditions += [(w, (condition, float(weight))) for w, weight in entry["words"].items()]
    modifiers = data["modifiers"]
    return KnowledgeBase(
        property_nouns=PhraseTable(nouns, plurals=False),
        level_phrases=PhraseTable(levels, plurals=False),
        adjectives=PhraseTable(adjectives, plurals=False),
        surfaces=PhraseTable(surfaces),
        conditions=PhraseTable(conditions, plurals=False),
        intensity={k: float(v) for k, v in data["intensity"].items()},
        intensifiers=PhraseTable([(w, True) for w in modifiers["intensifiers"]], plurals=False),
        diminishers=PhraseTable([(w, True) for w in modifiers["diminishers"]], plurals=False),
        negations=set(modifiers["negations"]),
        cover_words=PhraseTable([(w, True) for w in data["cover"]["words"]], plurals=False),
        partial_words=set(data["cover"]["partial"]),
    )


def negate(level: int) -> int | None:
    """Negate a level: "not high" is low, "not very high" is medium, "not medium" says nothing."""
    return {0: 2, 1: 3, 2: None, 3: 1, 4: 2}[level]


def clamp_level(value: float) -> int:
    """Round half up and clamp to the five levels (Python's round() would round half to even)."""
    return max(0, min(NUM_LEVELS - 1, int(value + 0.5) if value >= 0 else -int(-value + 0.5)))


class LexiconTranslator(Translator):
    """Offline rule-based translator: property words, degree words and scene vocabulary (lexicon.toml).

    The default translator; the module docstring says how it reads a sentence.
    """

    name = "lexicon"

    def __init__(self, knowledge_base: KnowledgeBase | None = None) -> None:
        self.kb = knowledge_base or load_knowledge_base()

    # ------------------------------------------------------------------ entry point
    def translate(self, text: str) -> Translation:
        """Levels, rationale and notice for one sentence."""
        normal = normalise(text)
        stated, stated_why = self._statements(normal)
        scene, scene_why = self._scene(words_of(normal))
        levels: dict[str, str | None] = dict.fromkeys(PROPERTY_NAMES)
        rationale: dict[str, str] = {}
        for prop in PROPERTY_NAMES:
            if prop in stated:
                levels[prop] = LEVELS[stated[prop]]
                rationale[prop] = stated_why[prop]
                if prop in scene and scene[prop] != stated[prop]:
                    rationale[prop] += f" (the scene alone suggests {LEVELS[scene[prop]]})"
            elif prop in scene:
                levels[prop] = LEVELS[scene[prop]]
                rationale[prop] = scene_why[prop]
        notice = None if any(levels.values()) else NO_GROUND_NOTICE
        return Translation(levels=levels, rationale=rationale, notice=notice)

    # ------------------------------------------------------------------ pass 1: statements
    def _statements(self, normal: str) -> tuple[dict[str, int], dict[str, str]]:
        stated: dict[str, int] = {}
        why: dict[str, str] = {}
        previous_level: tuple[int, str] | None = None
        for clause in CLAUSE_BREAK.split(normal):
            words = words_of(clause)
            if not words:
                continue
            nouns = self.kb.property_nouns.scan(words)
            levels = self._level_spans(words, nouns)
            if nouns and not levels and previous_level is not None and nouns[0][0] <= 1:
                # "high friction and damping": the second clause borrows the first one's level.
                levels = [(-1, -1, previous_level[0], previous_level[1])]
            for start, end, (prop, inverse) in nouns:
                chosen = self._nearest(levels, start, end)
                if chosen is None:
                    continue
                level, phrase = chosen
                if inverse:
                    level = NUM_LEVELS - 1 - level
                noun = " ".join(words[start:end])
                stated[prop] = level
                why[prop] = f"{LEVELS[level]}: '{phrase} {noun}'" if phrase else f"{LEVELS[level]}: '{noun}'"
            previous_level = (levels[0][2], levels[0][3]) if len(levels) == 1 else None
            self._adjectives(words, nouns, stated, why)
        return stated, why

    def _level_spans(
        self, words: list[str], nouns: list[tuple[int, int, Any]]
    ) -> list[tuple[int, int, int, str]]:
        """Level phrases and numbers in a clause: ``(start, end, level, text)``."""
        spans = [(s, e, lvl, " ".join(words[s:e])) for s, e, lvl in self.kb.level_phrases.scan(words)]
        for i, word in enumerate(words):
            if WORD.fullmatch(word) and word[0].isdigit():
                prop = self._nearest_noun(nouns, i)
                if prop is None:
                    continue
                spec = PROPERTY_SPACE[prop]
                value = float(word)
                if spec.lower <= value <= spec.upper:
                    spans.append((i, i + 1, LEVELS.index(value_to_level(prop, value)), word))
        return spans

    @staticmethod
    def _nearest_noun(nouns: list[tuple[int, int, Any]], index: int) -> str | None:
        best = min(nouns, key=lambda n: min(abs(n[0] - index), abs(n[1] - 1 - index)), default=None)
        return None if best is None else best[2][0]

    @staticmethod
    def _nearest(levels: list[tuple[int, int, int, str]], start: int, end: int) -> tuple[int, str] | None:
        """The level phrase closest to a noun; before it wins a tie ("low friction, high damping")."""
        if not levels:
            return None
        if levels[0][0] == -1:  # inherited from the previous clause
            return levels[0][2], levels[0][3]

        def distance(span: tuple[int, int, int, str]) -> tuple[int, int]:
            s, e, _, _ = span
            before = start - e if e <= start else None
            after = s - end if s >= end else None
            gap = before if before is not None else (after if after is not None else 0)
            return gap, 0 if before is not None else 1

        best = min(levels, key=distance)
        return best[2], best[3]

    def _adjectives(
        self,
        words: list[str],
        nouns: list[tuple[int, int, Any]],
        stated: dict[str, int],
        why: dict[str, str],
    ) -> None:
        """Adjectives such as "slippery" or "extremely stiff"; multi-word scene phrases take precedence."""
        taken = {i for s, e, _ in self.kb.surfaces.scan(words) if e - s > 1 for i in range(s, e)}
        taken |= {i for s, e, _ in self.kb.conditions.scan(words) if e - s > 1 for i in range(s, e)}
        taken |= {i for s, e, _ in nouns for i in range(s, e)}
        free = [w if i not in taken else "\0" for i, w in enumerate(words)]
        for start, end, properties in self.kb.adjectives.scan(free):
            following = words[end] if end < len(words) else ""
            if self.kb.conditions.scan([following]):
                continue  # "soft rain", "hard frost": the adjective is about the weather
            before = words[max(0, start - NEGATION_WINDOW) : start]
            negated = any(w in self.kb.negations for w in before)
            intense = bool(self.kb.intensifiers.scan(words[max(0, start - 2) : start]))
            phrase = (
                " ".join(words[max(0, start - 2) : end])
                if (negated or intense)
                else " ".join(words[start:end])
            )
            for prop, base in properties.items():
                level: int | None = int(base)
                if intense and level != 2:
                    level = 0 if level < 2 else NUM_LEVELS - 1
                if negated:
                    level = negate(level)
                if level is None or prop in stated:
                    continue
                stated[prop] = level
                why[prop] = f"{LEVELS[level]}: '{phrase}'"

    # ------------------------------------------------------------------ pass 2: scenes
    def _scene(self, words: list[str]) -> tuple[dict[str, int], dict[str, str]]:
        surfaces = self._surfaces(words)
        conditions = self._conditions(words)
        if not surfaces and not conditions:
            return {}, {}
        specific = [s for s in surfaces if not s[0].generic]
        if not specific and not conditions:
            return {}, {}  # "the ground is stiff": a generic place alone says nothing more
        chosen = specific or surfaces
        assumed = ""
        if not chosen:
            # Weather alone ("it is snowing heavily"): reason about ordinary outdoor ground.
            ground = self.kb.surfaces.table[("ground",)]
            chosen = [(ground, 1.0, "ground")]
            assumed = "no surface named, ordinary outdoor ground assumed; "
        covers = [s for s in chosen if s[1] >= 3.0]
        if covers:
            chosen = covers
        total = sum(weight for _, weight, _ in chosen)
        base = [sum(s.levels[p] * w for s, w, _ in chosen) / total for p in range(len(PROPERTY_NAMES))]
        material_class = max(chosen, key=lambda s: s[1])[0].material_class
        named = ", ".join(
            f"'{phrase}'" + (" (cover)" if w >= 3 else " (partial)" if w < 1 else "")
            for _, w, phrase in chosen
        )
        shifted = list(base)
        notes: list[list[str]] = [[] for _ in PROPERTY_NAMES]
        for condition, weight, phrase in conditions:
            for p, delta in enumerate(condition.shift_for(material_class)):
                if delta:
                    shifted[p] += delta * weight
                    notes[p].append(f"'{phrase}' {delta * weight:+.1f}")
            if not any(condition.shift_for(material_class)):
                for p in range(len(PROPERTY_NAMES)):
                    notes[p].append(f"'{phrase}' no change")
        levels: dict[str, int] = {}
        why: dict[str, str] = {}
        for p, prop in enumerate(PROPERTY_NAMES):
            level = clamp_level(shifted[p])
            levels[prop] = level
            start = LEVELS[clamp_level(base[p])]
            reasons = f"{assumed}{named} -> {start}"
            if notes[p]:
                reasons += "; " + ", ".join(notes[p])
            why[prop] = f"{LEVELS[level]}: {reasons}"
        return levels, why

    def _surfaces(self, words: list[str]) -> list[tuple[Surface, float, str]]:
        found = []
        covers = self.kb.cover_words.scan(words)
        for start, end, surface in self.kb.surfaces.scan(words):
            if self._negated(words, start):
                continue
            weight = 1.0
            window = words[max(0, start - INTENSITY_WINDOW) : start]
            if any(w in self.kb.partial_words for w in window):
                weight = 0.4
            elif (
                surface.layer
                or any(cs < start and start - ce <= INTENSITY_WINDOW for cs, ce, _ in covers)
                or self._compound_cover(words, end)
            ):
                weight = 3.0
            found.append((surface, weight, " ".join(words[start:end])))
        # One vote per surface kind: "sand ... beach" is one sand.
        best: dict[str, tuple[Surface, float, str]] = {}
        for surface, weight, phrase in found:
            if surface.name not in best or weight > best[surface.name][1]:
                best[surface.name] = (surface, weight, phrase)
        return list(best.values())

    @staticmethod
    def _compound_cover(words: list[str], end: int) -> bool:
        """Whether the surface ending at ``end`` is a compound cover ("snow covered road").

        Not when "covered with/by/in ..." follows: then the surface is what gets covered.
        """
        if end >= len(words) or words[end] != "covered":
            return False
        return end + 1 >= len(words) or words[end + 1] not in {"with", "by", "in", "under", "of"}

    def _conditions(self, words: list[str]) -> list[tuple[Condition, float, str]]:
        strongest: dict[str, tuple[Condition, float, str]] = {}
        for start, end, (condition, weight) in self.kb.conditions.scan(words):
            if self._negated(words, start):
                continue
            window = words[max(0, start - INTENSITY_WINDOW) : start]
            factor = 1.0
            for word in window:
                factor = self.kb.intensity.get(word, factor)
            phrase = " ".join([w for w in window if w in self.kb.intensity] + words[start:end])
            strength = weight * factor
            if condition.name not in strongest or strength > strongest[condition.name][1]:
                strongest[condition.name] = (condition, strength, phrase)
        return list(strongest.values())

    def _negated(self, words: list[str], start: int) -> bool:
        return any(w in self.kb.negations for w in words[max(0, start - NEGATION_WINDOW) : start])
