"""The lexicon's grammar for how people really write (issue 15).

The sentences here are the development set, written for these rules; the held-out set
(``benchmarks/data/robustness_set.toml``) is measured by ``benchmarks/translator_accuracy.py``.
Each case lists the levels it must give; every property it does not list must come out unknown.
"""

import pytest

from lancar_bench.language.lexicon import LexiconTranslator, edit_distance

UNKNOWN: dict[str, str] = {}

CASES = {
    "negation": [
        ("It doesn't bounce at all.", {"restitution": "very low"}),
        ("It is no longer slippery.", {"lateral_friction": "high"}),
        ("Friction is not low.", {"lateral_friction": "high"}),
        ("The damping isn't very high.", {"damping": "medium"}),
        ("The ground is not soft.", {"stiffness": "high"}),
        ("It's not at all bouncy.", {"restitution": "low"}),
        (
            "The surface is not sticky but very bouncy.",
            {"lateral_friction": "low", "restitution": "very high"},
        ),
        ("Never slippery, this one.", {"lateral_friction": "high"}),
        ("Friction is not that high.", {"lateral_friction": "low"}),
        ("The stiffness is high but the damping is not.", {"stiffness": "high", "damping": "low"}),
    ],
    "degree": [
        ("Exceedingly grippy.", {"lateral_friction": "very high"}),
        ("A tad slippery.", {"lateral_friction": "low"}),
        ("Loads of grip.", {"lateral_friction": "high"}),
        ("A slightly slippery floor.", {"lateral_friction": "low"}),
        ("An incredibly slippery floor.", {"lateral_friction": "very low"}),
        ("The ground is slightly rigid.", {"stiffness": "high"}),
        ("Fairly soft ground.", {"stiffness": "low"}),
        ("Next to no bounce at all.", {"restitution": "very low"}),
        ("Barely any damping.", {"damping": "very low"}),
        ("Pretty high friction.", {"lateral_friction": "high"}),
        ("Insanely high restitution.", {"restitution": "very high"}),
        ("Mildly grippy.", {"lateral_friction": "high"}),
    ],
    "ellipsis": [
        ("Damping is low, and the same goes for stiffness.", {"damping": "low", "stiffness": "low"}),
        ("Restitution is high, so is damping.", {"restitution": "high", "damping": "high"}),
        (
            "Friction is very low, as is rolling friction.",
            {"lateral_friction": "very low", "rolling_friction": "very low"},
        ),
        ("Stiffness is medium; likewise for damping.", {"stiffness": "medium", "damping": "medium"}),
        ("The friction is high and the damping too.", {"lateral_friction": "high", "damping": "high"}),
        ("Stiffness is low. Damping as well.", {"stiffness": "low", "damping": "low"}),
    ],
    "typo": [
        ("Very low stifness.", {"stiffness": "very low"}),
        ("High restituion.", {"restitution": "high"}),
        ("Friction is medum.", {"lateral_friction": "medium"}),
        ("A slipery floor.", {"lateral_friction": "low"}),
        ("Damping is extremly high.", {"damping": "very high"}),
        ("Rolling fricton is low.", {"rolling_friction": "low"}),
    ],
    "key-value": [
        ("Friction: High / Damping: Low", {"lateral_friction": "high", "damping": "low"}),
        ("Friction: low. Damping: high.", {"lateral_friction": "low", "damping": "high"}),
        ("friction = low; damping = high", {"lateral_friction": "low", "damping": "high"}),
        ("stiffness: very high, restitution: none", {"stiffness": "very high", "restitution": "very low"}),
        ("friction=hi, damping=lo", {"lateral_friction": "high", "damping": "low"}),
        ("rolling friction -> medium", {"rolling_friction": "medium"}),
        ("Stiffness = v. high | friction = med", {"stiffness": "very high", "lateral_friction": "medium"}),
    ],
    "idiom": [
        ("The ground is hard as a rock.", {"stiffness": "very high"}),
        ("As slippery as an eel.", {"lateral_friction": "very low"}),
        ("It is soft as butter.", {"stiffness": "very low"}),
        ("Rock solid ground.", {"stiffness": "very high"}),
        ("Bouncy like a ball.", {"restitution": "very high"}),
    ],
    "not the ground": [
        ("It is a bright sunny day.", UNKNOWN),
        ("This is hard work.", UNKNOWN),
        ("The ceiling is very high.", UNKNOWN),
        ("The wind is strong today.", UNKNOWN),
        ("The robot's legs are stiff.", UNKNOWN),
        ("The motors have high friction.", UNKNOWN),
        ("Battery level is low.", UNKNOWN),
        ("My hands are soft.", UNKNOWN),
        ("The legs are stiff but the floor is slippery.", {"lateral_friction": "low"}),
        ("Friction in the joints is high.", UNKNOWN),
        ("It is a work of fiction.", UNKNOWN),
        ("They were dumping rubbish at the power station.", UNKNOWN),
    ],
}


@pytest.fixture(scope="module")
def lexicon():
    return LexiconTranslator()


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        pytest.param(text, expected, id=f"{kind}: {text}")
        for kind, cases in CASES.items()
        for text, expected in cases
    ],
)
def test_the_lexicon_reads_how_people_write(lexicon, text, expected):
    levels = lexicon.translate(text).levels
    assert {p: v for p, v in levels.items() if v is not None} == expected


def test_a_corrected_typo_and_an_ignored_phrase_are_said_in_the_notes(lexicon):
    fixed = lexicon.translate("Very low stifness.")
    assert any("'stifness' read as 'stiffness'" in note for note in fixed.notes)
    ignored = lexicon.translate("The robot's legs are stiff.")
    assert any("'stiff'" in note and "legs" in note for note in ignored.notes)


def test_fuzzy_matching_never_turns_a_short_or_real_word_into_a_property(lexicon):
    for text in ("the lower deck", "a tower", "hard work", "the diction is clear", "frigid air"):
        translation = lexicon.translate(text)
        assert not [n for n in translation.notes if "read as" in n], (text, translation.notes)


def test_edit_distance_counts_a_swap_as_one():
    assert edit_distance("stiffness", "stifness") == 1
    assert edit_distance("friction", "firction") == 1
    assert edit_distance("medium", "medum") == 1
    assert edit_distance("damping", "dumping") == 1
