"""Scenario packs: training terrains and evaluation cases, as validated data.

A pack is a TOML file (the paper's is ``scenarios/lancar-paper.toml``)::

    name = "lancar-paper"
    description = "..."

    [training]
    seed = 7                      # the seed the terrains were sampled with
    spoken = [3, 4, 5]            # properties named per training episode (default: all five)
    [[training.terrains]]
    id = "train-0"
    description = "This environment has ..."
    terrain = { restitution = 0.1, lateral_friction = 0.4, ... }   # all five properties

    # or, to evaluate new cases on agents trained on another pack's terrains:
    # [training]
    # from = "lancar-paper"

    [[cases]]
    id = "A"
    context_level = "low"         # "low" (property words) or "high" (a scene); formerly "level"
    name = "..."
    text = "This environment has no restitution when collision, ..."
    terrain = { ... }             # all five properties: the physical ground truth
    informs = ["restitution", "lateral_friction", "damping"]   # what the text speaks of
    [cases.why]                   # one sentence per property justifying its value
    restitution = "..."

A case whose ground changes along the way has segments instead of one ``text`` and ``terrain``
(``scenarios/lancar-transitions.toml``)::

    [[cases.segments]]
    from = 0.0                    # metres along x where this stretch begins
    text = "The path is dry concrete,"
    terrain = { ... }
    [[cases.segments]]
    from = 0.7
    roughness = 1.5               # cm, optional
    text = "but after the bridge it is covered in ice."
    terrain = { ... }

and ``[training]`` may ask for training episodes that change ground: ``transitions = 0.5`` (their
share) and ``boundary = [0.5, 1.0]`` (where, in metres).

A malformed pack fails to load with a :class:`ScenarioError` naming the file, the case and the
field.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from lancar_bench.context import Levels, terrain_levels
from lancar_bench.errors import LancarError
from lancar_bench.ground import MAX_START, Ground, Patch
from lancar_bench.terrain import PROPERTY_NAMES, Terrain

CONTEXT_LEVELS = ("low", "high")


def check_spoken(spoken: Sequence[int] | None, where: str = "spoken") -> tuple[int, ...] | None:
    """Validate a list of property counts (1 to 5) a training sentence may name; None passes."""
    if spoken is None:
        return None
    counts = tuple(spoken) if isinstance(spoken, (list, tuple)) else (spoken,)
    valid = range(1, len(PROPERTY_NAMES) + 1)
    if not counts or any(isinstance(c, bool) or not isinstance(c, int) or c not in valid for c in counts):
        raise ScenarioError(
            f"{where} must be a non-empty list of property counts from 1 to {len(PROPERTY_NAMES)}, "
            f"got {spoken!r}"
        )
    return counts


class ScenarioError(LancarError, ValueError):
    """A scenario pack is malformed, or a name in it is unknown."""


@dataclass(frozen=True)
class Segment:
    """One stretch of a case whose ground changes: where it begins, what is said of it, its ground."""

    start: float
    description: str
    terrain: Terrain
    informs: tuple[str, ...] = PROPERTY_NAMES
    why: Mapping[str, str] = field(default_factory=dict)
    roughness: float = 0.0


@dataclass(frozen=True)
class ScenarioTerrain:
    """One ground the robot walks on: its physics and the sentence a person says about it.

    ``index`` is its position among the pack's training terrains, or None for an evaluation case.
    """

    id: str
    terrain: Terrain
    description: str
    index: int | None = None
    context_level: str = "low"
    """How the sentence speaks: "low" (property words, cases A–E) or "high" (a scene, F–J)."""
    name: str = ""
    informs: tuple[str, ...] = PROPERTY_NAMES
    why: Mapping[str, str] = field(default_factory=dict)
    segments: tuple[Segment, ...] = ()
    """For ground that changes along the way: its stretches, each with its own sentence (the
    first one's terrain is :attr:`terrain`); empty for one ground per episode."""

    @property
    def ground(self) -> Ground:
        """The ground the robot walks: one flat patch, or a patch per segment."""
        if not self.segments:
            return Ground.flat(self.terrain)
        return Ground(tuple(Patch(s.start, s.terrain, s.roughness) for s in self.segments))

    def views(self) -> tuple[ScenarioTerrain, ...]:
        """Each segment as a terrain of its own (its sentence, ground truth and ``informs``).

        In order; the terrain itself when it has no segments. Encoders read these one at a time.
        """
        if not self.segments:
            return (self,)
        return tuple(
            ScenarioTerrain(
                id=f"{self.id}.{number}",
                terrain=segment.terrain,
                description=segment.description,
                index=self.index,
                context_level=self.context_level,
                name=self.name,
                informs=segment.informs,
                why=dict(segment.why),
            )
            for number, segment in enumerate(self.segments)
        )

    @property
    def true_levels(self) -> Levels:
        """The level of every property of the physical ground truth."""
        return terrain_levels(self.terrain)

    @property
    def expected_levels(self) -> Levels:
        """What a perfect translator should answer: true levels of what the text informs, else None."""
        truth = self.true_levels
        return {name: truth[name] if name in self.informs else None for name in PROPERTY_NAMES}


@dataclass(frozen=True)
class ScenarioPack:
    """A named set of training terrains and evaluation cases."""

    name: str
    description: str
    training: tuple[ScenarioTerrain, ...]
    cases: tuple[ScenarioTerrain, ...]
    training_seed: int | None = None
    source: str = "<data>"
    training_from: str | None = None
    """The pack whose training terrains this one borrows (``[training] from = "..."``)."""
    training_spoken: tuple[int, ...] | None = None
    """How many properties each training episode's sentence names (``[training] spoken``), one
    count drawn per episode; None: every episode uses the terrain's own (five-property) sentence."""
    training_transitions: float = 0.0
    """The share of training episodes whose ground changes (``[training] transitions``): a second
    training terrain, with its own sentence, from a boundary drawn in :attr:`training_boundary`."""
    training_boundary: tuple[float, float] = (0.5, 2.0)
    """Where (m along x) a training episode's ground changes (``[training] boundary``)."""

    def case(self, case_id: str) -> ScenarioTerrain:
        """The evaluation case ``case_id``; an unknown id names the valid ones."""
        for case in self.cases:
            if case.id == case_id:
                return case
        raise ScenarioError(
            f"unknown case {case_id!r} in scenario {self.name!r}; valid cases are "
            f"{', '.join(c.id for c in self.cases)}"
        )


def parse_pack(data: Mapping[str, Any], source: str = "<data>") -> ScenarioPack:
    """Validate a pack's table; every error names the source, the entry and the field."""
    name = _required(data, "name", source, "pack")
    training_table = data.get("training", {})
    training_from = training_table.get("from")
    if training_from is not None and (not isinstance(training_from, str) or "terrains" in training_table):
        raise ScenarioError(
            f"{source}: training.from must be the name of another pack, and then training.terrains "
            "must be left out"
        )
    training = tuple(
        _terrain_entry(entry, source, f"training terrain #{i}", index=i, default_level="low")
        for i, entry in enumerate(_list(training_table.get("terrains", []), source, "training.terrains"))
    )
    cases = tuple(
        _terrain_entry(entry, source, f"case #{i}", index=None, default_level=None)
        for i, entry in enumerate(_list(data.get("cases", []), source, "cases"))
    )
    if not cases:
        raise ScenarioError(f"{source}: pack {name!r} has no [[cases]]")
    for kind, entries in (("training terrain", training), ("case", cases)):
        seen: set[str] = set()
        for entry in entries:
            if entry.id in seen:
                raise ScenarioError(f"{source}: duplicate {kind} id {entry.id!r}")
            seen.add(entry.id)
    seed = training_table.get("seed")
    spoken = check_spoken(training_table.get("spoken"), f"{source}: training.spoken")
    transitions, boundary = _transitions(training_table, source)
    return ScenarioPack(
        name=str(name),
        description=str(data.get("description", "")),
        training=training,
        cases=cases,
        training_seed=int(seed) if seed is not None else None,
        source=source,
        training_from=training_from,
        training_spoken=spoken,
        training_transitions=transitions,
        training_boundary=boundary,
    )


def _transitions(training: Mapping[str, Any], source: str) -> tuple[float, tuple[float, float]]:
    """``[training] transitions`` (a share in [0, 1]) and ``boundary`` ([low, high] metres)."""
    share = training.get("transitions", 0.0)
    if isinstance(share, bool) or not isinstance(share, (int, float)) or not 0.0 <= share <= 1.0:
        raise ScenarioError(f"{source}: training.transitions must be a share in [0, 1], got {share!r}")
    boundary = training.get("boundary", [0.5, 2.0])
    if (
        not isinstance(boundary, list)
        or len(boundary) != 2
        or not all(isinstance(b, (int, float)) and not isinstance(b, bool) for b in boundary)
        or not 0.0 < boundary[0] <= boundary[1] <= MAX_START
    ):
        raise ScenarioError(
            f"{source}: training.boundary must be [low, high] metres with 0 < low <= high <= {MAX_START:g}, "
            f"got {boundary!r}"
        )
    return float(share), (float(boundary[0]), float(boundary[1]))


def _required(table: Mapping[str, Any], key: str, source: str, where: str) -> Any:
    if key not in table:
        raise ScenarioError(f"{source}: {where}: missing field {key!r}")
    return table[key]


def _list(value: Any, source: str, where: str) -> list[Any]:
    if not isinstance(value, list):
        raise ScenarioError(f"{source}: {where} must be an array of tables")
    return value


def _terrain_entry(
    entry: Mapping[str, Any], source: str, position: str, index: int | None, default_level: str | None
) -> ScenarioTerrain:
    where = f"{position}"
    entry_id = str(_required(entry, "id", source, where))
    where = f"{'case' if index is None else 'training terrain'} {entry_id!r}"
    text_key = "text" if index is None else "description"
    segments = _segments(entry, source, where) if index is None and "segments" in entry else ()
    if segments and text_key not in entry:
        text = " ".join(segment.description for segment in segments)
    else:
        text = str(_required(entry, text_key, source, where)).strip()
    if not text:
        raise ScenarioError(f"{source}: {where}: field {text_key!r} is empty")
    if segments and "terrain" not in entry:
        terrain = segments[0].terrain
    else:
        terrain = _terrain_of(_required(entry, "terrain", source, where), source, where)
    if "context_level" in entry and "level" in entry:
        raise ScenarioError(f"{source}: {where}: give 'context_level' or its former name 'level', not both")
    key = "level" if "level" in entry else "context_level"  # "level": the field's former name
    level = entry.get(key, default_level)
    if level not in CONTEXT_LEVELS:
        raise ScenarioError(
            f"{source}: {where}: field '{key}' is {level!r}; valid context levels are "
            f"{', '.join(CONTEXT_LEVELS)}"
        )
    informs = tuple(entry.get("informs", PROPERTY_NAMES))
    unknown = [p for p in informs if p not in PROPERTY_NAMES]
    if unknown:
        raise ScenarioError(
            f"{source}: {where}: field 'informs' names unknown {', '.join(map(repr, unknown))}; "
            f"valid properties are {', '.join(PROPERTY_NAMES)}"
        )
    return ScenarioTerrain(
        id=entry_id,
        terrain=terrain,
        description=text,
        index=index,
        context_level=level,
        name=str(entry.get("name", "")),
        informs=informs,
        why=dict(entry.get("why", {})),
        segments=segments,
    )


def _terrain_of(values: Any, source: str, where: str) -> Terrain:
    """A ``terrain`` table: all five properties, each in range."""
    if not isinstance(values, Mapping):
        raise ScenarioError(f"{source}: {where}: field 'terrain' must be a table of the five properties")
    missing = [p for p in PROPERTY_NAMES if p not in values]
    if missing:
        raise ScenarioError(f"{source}: {where}: field 'terrain' is missing {', '.join(missing)}")
    try:
        return Terrain.from_mapping(values)
    except LancarError as error:
        raise ScenarioError(f"{source}: {where}: field 'terrain': {error}") from None


def _segments(entry: Mapping[str, Any], source: str, where: str) -> tuple[Segment, ...]:
    """A case's ``[[cases.segments]]``: from, text, terrain, informs, why, roughness."""
    segments = []
    for number, item in enumerate(_list(entry["segments"], source, f"{where}: segments")):
        at = f"{where}: segment #{number}"
        text = str(_required(item, "text", source, at)).strip()
        if not text:
            raise ScenarioError(f"{source}: {at}: field 'text' is empty")
        informs = tuple(item.get("informs", PROPERTY_NAMES))
        unknown = [p for p in informs if p not in PROPERTY_NAMES]
        if unknown:
            raise ScenarioError(
                f"{source}: {at}: field 'informs' names unknown {', '.join(map(repr, unknown))}"
            )
        segment = Segment(
            start=float(item.get("from", 0.0)),
            description=text,
            terrain=_terrain_of(_required(item, "terrain", source, at), source, at),
            informs=informs,
            why=dict(item.get("why", {})),
            roughness=float(item.get("roughness", 0.0)),
        )
        segments.append(segment)
    try:
        Ground.of([{"from": s.start, **s.terrain.as_dict(), "roughness": s.roughness} for s in segments])
    except LancarError as error:
        raise ScenarioError(f"{source}: {where}: segments: {error}") from None
    return tuple(segments)


def packaged_pack(package: str, filename: str) -> ScenarioPack:
    """Load a pack shipped as package data (what a scenario entry point usually calls)."""
    from importlib import resources

    entry = resources.files(package) / filename
    if not entry.is_file():
        raise ScenarioError(f"{package}/{filename}: no such scenario pack file")
    try:
        data = tomllib.loads(entry.read_text())
    except tomllib.TOMLDecodeError as error:
        raise ScenarioError(f"{package}/{filename}: not valid TOML: {error}") from None
    return parse_pack(data, source=f"{package}/{filename}")
