"""Training terrains and their sentences: the stratified draw, the ``[training]`` table, subsets.

The sentence of a training episode may speak of only some properties (:func:`spoken_variant`).
These need the template describer, so they live in the language layer, above the scenario model.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence
from dataclasses import replace

import numpy as np

from lancar_bench.context import LEVELS, level_interval, value_to_level
from lancar_bench.language.describe import TemplateDescriber
from lancar_bench.scenarios import ScenarioPack, ScenarioTerrain
from lancar_bench.terrain import PROPERTY_NAMES, Terrain


def spoken_variant(terrain: ScenarioTerrain, properties: Sequence[str]) -> ScenarioTerrain:
    """``terrain`` as a sentence naming only ``properties`` would describe it.

    The sentence comes from the template describer, its phrasing seeded by the terrain's index
    and the subset, so a variant is always the same sentence; naming all five properties keeps
    the terrain's own sentence.
    """
    chosen = tuple(name for name in PROPERTY_NAMES if name in properties)
    if chosen == PROPERTY_NAMES:
        return replace(terrain, informs=PROPERTY_NAMES)
    mask = sum(1 << PROPERTY_NAMES.index(name) for name in chosen)
    seed = (terrain.index or 0) * 100 + mask
    text = TemplateDescriber().describe(terrain.terrain, seed=seed, properties=chosen)
    return replace(terrain, description=text, informs=chosen)


def training_variants(pack: ScenarioPack) -> Iterator[ScenarioTerrain]:
    """Every sentence a training episode of ``pack`` can speak.

    Each terrain's own sentence, and with ``[training] spoken``, each terrain under every subset of
    properties of an allowed size (:func:`spoken_variant`).
    """
    yield from pack.training
    for count in pack.training_spoken or ():
        for properties in itertools.combinations(PROPERTY_NAMES, count):
            for entry in pack.training:
                yield spoken_variant(entry, properties)


def sample_training_terrains(seed: int, count: int) -> list[ScenarioTerrain]:
    """``count`` terrains drawn in the paper's ranges, each with its template description.

    The draw is stratified by level: for each property, every one of the five levels is taken
    once (in a seeded random order of terrains) before any is taken twice, and the value is
    uniform inside its level's interval. With ``count`` >= 5, every level of every property occurs
    in training, so no evaluation level is one training never showed. This is how the paper
    builds its training set (random parameters, then a generated low-level description), with
    coverage added; the pack stores the result, and a test checks it still matches this function.
    """
    rng = np.random.default_rng(seed)
    levels_of = {}
    for name in PROPERTY_NAMES:
        cover = np.resize(rng.permutation(len(LEVELS)), count)  # each level once, then repeats
        levels_of[name] = rng.permutation(cover)
    describer = TemplateDescriber()
    terrains = []
    for index in range(count):
        values = {}
        for name in PROPERTY_NAMES:
            level = LEVELS[int(levels_of[name][index])]
            low, high = level_interval(name, level)
            margin = 0.02 * (high - low)  # rounding below must not cross into the next level
            # Round to what a person would write in a data file.
            values[name] = float(f"{rng.uniform(low + margin, high - margin):.4g}")
            assert value_to_level(name, values[name]) == level
        terrain = Terrain.from_mapping(values)
        terrains.append(
            ScenarioTerrain(
                id=f"train-{index}",
                terrain=terrain,
                description=describer.describe(terrain, seed=seed * 1000 + index),
                index=index,
            )
        )
    return terrains


def training_toml(terrains: Sequence[ScenarioTerrain], seed: int, spoken: Sequence[int] | None = None) -> str:
    """The ``[training]`` section of a pack for sampled terrains."""
    lines = ["[training]", f"seed = {seed}"]
    if spoken is not None:
        lines.append(f"spoken = [{', '.join(str(int(c)) for c in spoken)}]")
    lines.append("")
    for entry in terrains:
        values = ", ".join(f"{name} = {value:g}" for name, value in entry.terrain.as_dict().items())
        lines += [
            "[[training.terrains]]",
            f'id = "{entry.id}"',
            f'description = "{entry.description}"',
            f"terrain = {{ {values} }}",
            "",
        ]
    return "\n".join(lines)
