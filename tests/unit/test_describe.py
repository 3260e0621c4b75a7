import itertools
import random

import pytest

from lancar_bench.context import LEVELS
from lancar_bench.language.describe import TemplateDescriber
from lancar_bench.language.lexicon import LexiconTranslator
from lancar_bench.terrain import PROPERTY_NAMES, Terrain


def test_template_describer_matches_the_papers_style():
    levels = {
        "restitution": "very low",
        "lateral_friction": "low",
        "stiffness": "very high",
        "damping": "very low",
    }
    sentences = {TemplateDescriber().describe(levels, seed=s) for s in range(3000)}
    assert (
        "This environment has very low restitution when collision, low friction, very high stiffness level, "
        "and very low damping." in sentences
    )


def test_same_seed_same_sentence_different_seeds_vary():
    describer = TemplateDescriber()
    terrain = Terrain.from_mapping({"lateral_friction": 0.1, "damping": 0.45})
    assert describer.describe(terrain, seed=3) == describer.describe(terrain, seed=3)
    assert len({describer.describe(terrain, seed=s) for s in range(20)}) > 5


def test_nothing_to_describe_is_an_error():
    with pytest.raises(ValueError):
        TemplateDescriber().describe(dict.fromkeys(PROPERTY_NAMES), seed=0)


def test_lexicon_reads_back_every_generated_description_exactly():
    """Describer and translator agree: describe random levels, translate, get the same levels."""
    rng = random.Random(0)
    describer, translator = TemplateDescriber(), LexiconTranslator()
    for trial in range(300):
        chosen = rng.sample(PROPERTY_NAMES, rng.randint(1, 5))
        levels = {name: rng.choice(LEVELS) if name in chosen else None for name in PROPERTY_NAMES}
        sentence = describer.describe(levels, seed=trial)
        assert translator.translate(sentence).levels == levels, sentence


def test_every_single_property_level_pair_round_trips():
    describer, translator = TemplateDescriber(), LexiconTranslator()
    for name, level in itertools.product(PROPERTY_NAMES, LEVELS):
        sentence = describer.describe({name: level}, seed=1)
        assert translator.translate(sentence).levels[name] == level, sentence
