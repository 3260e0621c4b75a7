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

Before both passes the reader fixes typos (a word it does not know, one edit from a property,
level or adjective word), masks compound idioms ("rock solid") and the vehicle of a simile ("hard
as a rock" is very stiff, not a rock surface), and sets aside clauses about something other than
the ground ("the robot's legs are stiff"). Statements understand negation with its scope ("not
that high", "the damping is not"), degree words ("insanely high", "slightly rigid"), ellipsis
("so is damping", "the same goes for stiffness") and key-value notes ("friction = low"). What the
reader corrected or set aside is said in the translation's ``notes``.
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

MAX_PHRASE = 5  # longest phrase in the knowledge base, in words
WORD = re.compile(r"\d+(?:\.\d+)?(?:e[+-]?\d+)?|[a-z]+")
TOKEN = re.compile(r"(?P<brk>[,;!?()|]|\.(?!\d))|(?P<word>\d+(?:\.\d+)?(?:e[+-]?\d+)?|[a-z]+)")
CONJUNCTIONS = frozenset({"and", "but", "while", "whereas", "with", "plus", "although", "though"})
KEY_VALUE = re.compile(r"(?P<key>[a-z][a-z ]*?)\s*[=:]\s*(?P<value>[a-z0-9. ]+?)\s*(?=[;,|\n]|\.\s|\.?$)")
NEGATION_REACH = 3  # words a negation may stand before what it negates (fillers between)
INTENSITY_WINDOW = 3
ARTICLES = frozenset({"a", "an", "the", "some"})
MASK = "\0"
ELLIPSIS = -2  # the start of a level span borrowed by an ellipsis ("so is damping")


def normalise(text: str) -> str:
    """Lower case, hyphens and slashes as spaces, apostrophes dropped ("isn't" -> "isnt")."""
    return re.sub(r"[-/]", " ", text.lower()).replace("'", "").replace("\u2019", "")


def normalise_notes(text: str) -> str:
    """Lower case for key-value notes: arrows as "=", slashes as separators, "v. high" as "v high"."""
    text = re.sub(r"\s*(?:->|=>|→)\s*", "=", text.lower()).replace("/", "|")
    return re.sub(r"\bv\.\s*", "v ", text).replace("'", "").replace("\u2019", "")


def words_of(text: str) -> list[str]:
    """The words (and numbers) of already normalised text."""
    return WORD.findall(text)


def clauses_of(text: str) -> tuple[list[str], list[list[int]]]:
    """The words of normalised text, and its clauses as lists of word positions.

    Clauses break at punctuation and at conjunctions ("and", "but", "with", ...), which are words
    of the text but of no clause.
    """
    words: list[str] = []
    clauses: list[list[int]] = []
    current: list[int] = []
    for match in TOKEN.finditer(text):
        word = match.group("word")
        if word is not None:
            words.append(word)
            if word not in CONJUNCTIONS:
                current.append(len(words) - 1)
                continue
        if current:
            clauses.append(current)
            current = []
    if current:
        clauses.append(current)
    return words, clauses


def edit_distance(a: str, b: str) -> int:
    """Optimal-string-alignment distance: insertions, deletions, substitutions and adjacent swaps."""
    previous2: list[int] = []
    previous = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        current = [i] + [0] * len(b)
        for j in range(1, len(b) + 1):
            cost = 0 if a[i - 1] == b[j - 1] else 1
            current[j] = min(previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                current[j] = min(current[j], previous2[j - 2] + 1)
        previous2, previous = previous, current
    return previous[len(b)]


def fuzzy_bound(word: str) -> int:
    """How many edits a word of this length may be from the word it is read as (0: none)."""
    return 0 if len(word) < 5 else 1 if len(word) < 9 else 2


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
    negation_fillers: set[str] = field(default_factory=set)
    ellipsis: PhraseTable = field(default_factory=lambda: PhraseTable([]))
    not_similes: set[str] = field(default_factory=set)
    not_ground: PhraseTable = field(default_factory=lambda: PhraseTable([]))
    idioms: PhraseTable = field(default_factory=lambda: PhraseTable([]))
    key_value: dict[str, int] = field(default_factory=dict)
    known_words: frozenset[str] = frozenset()
    """Every word of the knowledge base: never corrected as a typo."""
    fuzzy_never: frozenset[str] = frozenset()
    fuzzy_targets: tuple[str, ...] = ()
    """Words a typo may be read as: property, level, modifier and adjective words of 6+ letters."""
    _corrections: dict[str, str | None] = field(default_factory=dict)

    def correction(self, word: str) -> str | None:
        """The word a typo stands for, or None (a known word, a real one, or no unique target)."""
        if word not in self._corrections:
            self._corrections[word] = self._nearest_target(word)
        return self._corrections[word]

    def _nearest_target(self, word: str) -> str | None:
        bound = fuzzy_bound(word)
        if not bound or not word.isalpha() or word in self.known_words or word in self.fuzzy_never:
            return None
        best: list[str] = []
        best_distance = bound + 1
        for target in self.fuzzy_targets:
            if target[0] != word[0] or abs(len(target) - len(word)) > bound:
                continue
            distance = edit_distance(word, target)
            if distance < best_distance:
                best, best_distance = [target], distance
            elif distance == best_distance:
                best.append(target)
        return best[0] if len(best) == 1 else None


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
    grammar = data.get("grammar", {})
    idioms = [(phrase, dict(levels)) for phrase, levels in data.get("idioms", {}).items()]
    statement_words = [*nouns, *levels, *adjectives, *((w, None) for w in modifiers["intensifiers"])]
    statement_words += [(w, None) for w in modifiers["diminishers"]]
    targets = sorted({w for phrase, _ in statement_words for w in phrase.split() if len(w) >= 6})
    known = {w for phrase, _ in [*statement_words, *surfaces, *conditions, *idioms] for w in phrase.split()}
    known |= set(modifiers["negations"]) | set(data["intensity"]) | set(data["cover"]["partial"])
    for key in ("negation_fillers", "ellipsis", "not_similes", "not_ground"):
        known |= {w for phrase in grammar.get(key, []) for w in phrase.split()}
    known |= {w for phrase in data["cover"]["words"] for w in phrase.split()}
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
        negation_fillers=set(grammar.get("negation_fillers", [])),
        ellipsis=PhraseTable([(w, True) for w in grammar.get("ellipsis", [])], plurals=False),
        not_similes=set(grammar.get("not_similes", [])),
        not_ground=PhraseTable([(w, w) for w in grammar.get("not_ground", [])]),
        idioms=PhraseTable(idioms, plurals=False),
        key_value={k: int(v) for k, v in data.get("key_value", {}).items()},
        known_words=frozenset(known),
        fuzzy_never=frozenset(data.get("fuzzy", {}).get("never", [])),
        fuzzy_targets=tuple(targets),
    )


@dataclass
class Reading:
    """One sentence as the passes read it: words, clauses (word positions), and what is masked."""

    words: list[str]
    clauses: list[list[int]]
    masked: set[int] = field(default_factory=set)
    """Positions no pass reads: idioms, a simile's comparison, clauses set aside."""
    pinned: set[int] = field(default_factory=set)
    """Adjectives pushed to their extreme by a simile."""
    set_aside: set[int] = field(default_factory=set)
    """Clauses about something that is not the ground."""
    idiom_levels: dict[str, tuple[int, str]] = field(default_factory=dict)

    def clause_words(self, clause: list[int]) -> list[str]:
        """A clause's words, masked ones blanked."""
        return [MASK if i in self.masked else self.words[i] for i in clause]

    def visible(self) -> list[str]:
        """The sentence's words, masked ones blanked."""
        return [MASK if i in self.masked else w for i, w in enumerate(self.words)]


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
        """Levels, rationale and notice for one sentence (and notes on what was corrected or set aside)."""
        notes: list[str] = []
        normal = self._correct_typos(normalise(text), notes)
        reading = Reading(*clauses_of(normal))
        self._idioms(reading)
        self._similes(reading)
        self._set_aside_other_things(reading, notes)
        stated, stated_why = self._statements(reading)
        for prop, (level, why) in self._key_values(self._correct_typos(normalise_notes(text), [])).items():
            stated[prop], stated_why[prop] = level, why
        scene, scene_why = self._scene(reading.visible())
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
        return Translation(levels=levels, rationale=rationale, notice=notice, notes=tuple(notes))

    # ------------------------------------------------------------------ before the passes
    def _correct_typos(self, normal: str, notes: list[str]) -> str:
        """Words one edit from a property, level or adjective word are read as that word."""

        def fix(match: re.Match[str]) -> str:
            word = match.group(0)
            corrected = self.kb.correction(word)
            if corrected is None:
                return word
            notes.append(f"'{word}' read as '{corrected}' (a typo?)")
            return corrected

        return re.sub(r"[a-z]+", fix, normal)

    def _idioms(self, reading: Reading) -> None:
        """Compound idioms ("rock solid", "ice cold") say their own levels, and mask their words."""
        for start, end, levels in self.kb.idioms.scan(reading.words):
            phrase = " ".join(reading.words[start:end])
            reading.masked.update(range(start, end))
            for prop, level in levels.items():
                said = (int(level), f"{LEVELS[int(level)]}: '{phrase}' (an idiom)")
                reading.idiom_levels.setdefault(prop, said)

    def _similes(self, reading: Reading) -> None:
        """Similes ("hard as a rock", "slippery like ice"): the adjective at its extreme, the rest masked."""
        words = reading.words
        for i, word in enumerate(words):
            if word not in ("as", "like") or i == 0 or (words[i - 1],) not in self.kb.adjectives.table:
                continue
            j = i + 1
            while j < len(words) and words[j] in ARTICLES:
                j += 1
            if j >= len(words) or words[j] in self.kb.not_similes or words[j] in CONJUNCTIONS:
                continue
            found = [end for start, end, _ in self.kb.surfaces.scan(words[j : j + MAX_PHRASE]) if start == 0]
            end = j + (found[0] if found else 1)
            reading.masked.update(range(i, end))
            reading.pinned.add(i - 1)

    def _set_aside_other_things(self, reading: Reading, notes: list[str]) -> None:
        """A clause about something that is not the ground (and about no ground) gives nothing."""
        for number, clause in enumerate(reading.clauses):
            words = reading.clause_words(clause)
            things = self.kb.not_ground.scan(words)
            if not things or self.kb.surfaces.scan(words):
                continue
            said = [
                " ".join(words[s:e])
                for table in (self.kb.property_nouns, self.kb.adjectives, self.kb.conditions)
                for s, e, _ in table.scan(words)
            ]
            reading.set_aside.add(number)
            reading.masked.update(clause)
            if said:
                thing = " ".join(words[things[0][0] : things[0][1]])
                notes.append(f"{', '.join(map(repr, said))}: about the {thing}, not the ground; set aside")

    def _key_values(self, normal: str) -> dict[str, tuple[int, str]]:
        """Notes written as ``property = level`` ("friction = low; damping: hi", "stiffness=0.8")."""
        found: dict[str, tuple[int, str]] = {}
        for match in KEY_VALUE.finditer(normal):
            key = words_of(match.group("key"))
            nouns = [n for n in self.kb.property_nouns.scan(key) if n[1] == len(key)]
            if not nouns:
                continue
            prop, inverse = nouns[-1][2]
            value = " ".join(words_of(match.group("value")))
            level = self._level_value(prop, value)
            if level is None:
                continue
            if inverse:
                level = NUM_LEVELS - 1 - level
            noun = " ".join(key[nouns[-1][0] :])
            found[prop] = (level, f"{LEVELS[level]}: '{noun} = {value}' (a key-value note)")
        return found

    def _level_value(self, prop: str, value: str) -> int | None:
        """The level a key-value note's value names: a level phrase, an abbreviation or a number."""
        key = tuple(value.split())
        if key in self.kb.level_phrases.table:
            return int(self.kb.level_phrases.table[key])
        if value in self.kb.key_value:
            return self.kb.key_value[value]
        try:
            number = float(value)
        except ValueError:
            return None
        spec = PROPERTY_SPACE[prop]
        return LEVELS.index(value_to_level(prop, number)) if spec.lower <= number <= spec.upper else None

    # ------------------------------------------------------------------ pass 1: statements
    def _statements(self, reading: Reading) -> tuple[dict[str, int], dict[str, str]]:
        stated: dict[str, int] = {}
        why: dict[str, str] = {}
        for prop, (level, reason) in reading.idiom_levels.items():
            stated[prop], why[prop] = level, reason
        previous_level: tuple[int, str] | None = None  # the one level of the clause before
        last_said: tuple[int, str] | None = None  # the level of the last statement, for ellipsis
        for number, clause in enumerate(reading.clauses):
            if number in reading.set_aside:
                previous_level = None
                continue
            words = reading.clause_words(clause)
            nouns = self.kb.property_nouns.scan(words)
            ellipsis = {i for s, e, _ in self.kb.ellipsis.scan(words) for i in range(s, e)}
            levels = self._level_spans([MASK if i in ellipsis else w for i, w in enumerate(words)], nouns)
            if nouns and not levels:
                levels = self._borrowed_level(words, nouns, previous_level, last_said)
            for start, end, (prop, inverse) in nouns:
                chosen = self._nearest(levels, start, end)
                if chosen is None:
                    continue
                level, phrase = chosen
                if inverse:
                    level = NUM_LEVELS - 1 - level
                noun = " ".join(words[start:end])
                stated[prop] = level
                if levels[0][0] == ELLIPSIS:
                    why[prop] = f"{LEVELS[level]}: '{noun}', {phrase}"
                else:
                    why[prop] = (
                        f"{LEVELS[level]}: '{phrase} {noun}'" if phrase else f"{LEVELS[level]}: '{noun}'"
                    )
                last_said = (chosen[0], LEVELS[chosen[0]]) if levels[0][0] == ELLIPSIS else chosen
            previous_level = (levels[0][2], levels[0][3]) if len(levels) == 1 else None
            pinned = {k for k, index in enumerate(clause) if index in reading.pinned}
            self._adjectives(words, nouns, stated, why, pinned)
        return stated, why

    def _borrowed_level(
        self,
        words: list[str],
        nouns: list[tuple[int, int, Any]],
        previous_level: tuple[int, str] | None,
        last_said: tuple[int, str] | None,
    ) -> list[tuple[int, int, int, str]]:
        """The level a clause with a property and no level of its own takes from before it.

        "so is damping", "the same goes for stiffness": the level said last; "but the damping is
        not": that level negated; "high friction and damping": the one level of the clause before.
        """
        if last_said is not None and self.kb.ellipsis.scan(words):
            return [(ELLIPSIS, -1, last_said[0], f"like '{last_said[1]}' before it")]
        if last_said is not None and any(w in self.kb.negations for w in words[nouns[-1][1] :]):
            negated = negate(last_said[0])
            return [] if negated is None else [(ELLIPSIS, -1, negated, f"unlike '{last_said[1]}' before it")]
        if previous_level is not None and nouns[0][0] <= 1:
            return [(-1, -1, previous_level[0], previous_level[1])]
        negation = self._negation_before(words, nouns[0][0])
        if negation is not None:  # "it doesn't bounce", "there isn't any grip": none of it
            return [(negation, nouns[0][0], 0, " ".join(words[negation : nouns[0][0]]))]
        return []

    def _level_spans(
        self, words: list[str], nouns: list[tuple[int, int, Any]]
    ) -> list[tuple[int, int, int, str]]:
        """Level phrases and numbers in a clause: ``(start, end, level, text)``.

        A negation before a level phrase negates it ("not low" is high, "not that high" low); an
        intensifier pushes low and high to their extremes ("insanely high").
        """
        spans = []
        for start, end, level in self.kb.level_phrases.scan(words):
            text = " ".join(words[start:end])
            if start > 0 and self.kb.intensifiers.scan(words[start - 1 : start]) and level in (1, 3):
                level, text = (0 if level == 1 else NUM_LEVELS - 1), f"{words[start - 1]} {text}"
            negation = self._negation_before(words, start)
            if negation is not None:
                negated = negate(level)
                if negated is None:
                    continue
                level, text = negated, f"{' '.join(words[negation:start])} {text}"
            spans.append((start, end, level, text))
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

    def _negation_before(self, words: list[str], start: int) -> int | None:
        """Where a negation of the words at ``start`` begins ("not at all", "isnt that"), or None."""
        j = start - 1
        while j >= 0 and start - j <= NEGATION_REACH:
            if words[j] in self.kb.negations:
                return j
            if words[j] not in self.kb.negation_fillers:
                return None
            j -= 1
        return None

    @staticmethod
    def _nearest_noun(nouns: list[tuple[int, int, Any]], index: int) -> str | None:
        best = min(nouns, key=lambda n: min(abs(n[0] - index), abs(n[1] - 1 - index)), default=None)
        return None if best is None else best[2][0]

    @staticmethod
    def _nearest(levels: list[tuple[int, int, int, str]], start: int, end: int) -> tuple[int, str] | None:
        """The level phrase closest to a noun; before it wins a tie ("low friction, high damping")."""
        if not levels:
            return None
        if levels[0][0] < 0:  # borrowed from before the clause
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
        pinned: set[int] = frozenset(),  # type: ignore[assignment]
    ) -> None:
        """Adjectives such as "slippery", "extremely stiff", "slightly rigid", "hard as a rock".

        Multi-word scene phrases take precedence. An intensifier (or a simile, ``pinned``) pushes
        the level to its extreme; a diminisher keeps an extreme one level short of it.
        """
        taken = {i for s, e, _ in self.kb.surfaces.scan(words) if e - s > 1 for i in range(s, e)}
        taken |= {i for s, e, _ in self.kb.conditions.scan(words) if e - s > 1 for i in range(s, e)}
        taken |= {i for s, e, _ in nouns for i in range(s, e)}
        free = [w if i not in taken else MASK for i, w in enumerate(words)]
        for start, end, properties in self.kb.adjectives.scan(free):
            following = words[end] if end < len(words) else ""
            if self.kb.conditions.scan([following]):
                continue  # "soft rain", "hard frost": the adjective is about the weather
            negation = self._negation_before(words, start)
            before = words[max(0, start - 2) : start]
            intense = bool(self.kb.intensifiers.scan(before)) or start in pinned
            diminished = bool(self.kb.diminishers.scan(before))
            first = negation if negation is not None else start - 2 if (intense or diminished) else start
            phrase = " ".join(words[max(0, first) : end]) + (" (a simile)" if start in pinned else "")
            for prop, base in properties.items():
                level: int | None = int(base)
                if intense and level != 2:
                    level = 0 if level < 2 else NUM_LEVELS - 1
                elif diminished and level in (0, NUM_LEVELS - 1):
                    level = 1 if level == 0 else NUM_LEVELS - 2
                if negation is not None:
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
        if not chosen and not any(any(c.shift_for("soil")) for c, _, _ in conditions):
            return {}, {}  # "a sunny day": weather that changes nothing says nothing of the ground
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
        return self._negation_before(words, start) is not None
