import pytest

from lancar_bench.context import LEVELS
from lancar_bench.language.lexicon import LexiconTranslator
from lancar_bench.language.translation import NO_GROUND_NOTICE
from lancar_bench.registry import load_scenario


@pytest.fixture(scope="module")
def lexicon():
    return LexiconTranslator()


def level(lexicon, text, prop):
    return lexicon.translate(text).levels[prop]


def rank(lexicon, text, prop):
    value = level(lexicon, text, prop)
    assert value is not None, (text, prop)
    return LEVELS.index(value)


@pytest.mark.parametrize(
    ("text", "prop", "expected"),
    [
        ("no damping", "damping", "very low"),
        ("zero restitution", "restitution", "very low"),
        ("Friction: very low.", "lateral_friction", "very low"),
        ("almost no friction", "lateral_friction", "very low"),
        ("extremely stiff", "stiffness", "very high"),
        ("very soft", "stiffness", "very low"),
        ("soft", "stiffness", "low"),
        ("The damping is high.", "damping", "high"),
        ("a moderate amount of rolling resistance", "rolling_friction", "medium"),
        ("rolling friction: very high", "rolling_friction", "very high"),
        ("the friction here is 0.05", "lateral_friction", "very low"),
        ("restitution coefficient of 0.15", "restitution", "high"),
        ("the ground is not slippery", "lateral_friction", "high"),
        ("it isn't bouncy at all", "restitution", "low"),
        ("very slippery", "lateral_friction", "very low"),
        ("high softness", "stiffness", "low"),
        ("grip is excellent", "lateral_friction", "very high"),
        ("FRICTION = LOW", "lateral_friction", "low"),
    ],
)
def test_low_level_phrasings(lexicon, text, prop, expected):
    assert level(lexicon, text, prop) == expected


def test_a_level_shared_by_two_properties():
    levels = LexiconTranslator().translate("high friction and damping").levels
    assert levels["lateral_friction"] == levels["damping"] == "high"


def test_unspoken_properties_stay_unknown_in_low_level_sentences(lexicon):
    levels = lexicon.translate("almost no friction and extremely stiff ground").levels
    assert levels == {
        "restitution": None,
        "lateral_friction": "very low",
        "rolling_friction": None,
        "stiffness": "very high",
        "damping": None,
    }


@pytest.mark.parametrize("text", ["Hello, how are you?", "Please send the report by Friday.", "", "42"])
def test_nothing_about_the_ground_gives_all_unknown_and_a_notice(lexicon, text):
    result = lexicon.translate(text)
    assert all(v is None for v in result.levels.values())
    assert result.notice == NO_GROUND_NOTICE
    assert result.embedding.sum() == 0


def test_paper_low_level_cases_are_read_exactly(lexicon):
    pack = load_scenario("lancar-paper")
    for case in pack.cases[:5]:
        assert lexicon.translate(case.description).levels == case.expected_levels, case.id


def test_scenes_follow_physics(lexicon):
    friction = "lateral_friction"
    assert rank(lexicon, "walking on ice", friction) < rank(lexicon, "walking on concrete", friction)
    assert rank(lexicon, "a concrete road under heavy rain", friction) < rank(
        lexicon, "a dry concrete road", friction
    )
    assert rank(lexicon, "a road in heavy rain", friction) <= rank(
        lexicon, "a road in a light drizzle", friction
    )
    assert rank(lexicon, "soft sand on a beach", "stiffness") < rank(
        lexicon, "an asphalt street", "stiffness"
    )
    assert rank(lexicon, "deep mud", "damping") > rank(lexicon, "a marble floor", "damping")
    assert rank(lexicon, "a rubber running track", "restitution") > rank(
        lexicon, "a sandy beach", "restitution"
    )
    assert rank(lexicon, "thick grass", "rolling_friction") > rank(
        lexicon, "a polished floor", "rolling_friction"
    )
    # Rain firms sand but softens soil.
    assert rank(lexicon, "wet sand", "stiffness") > rank(lexicon, "dry sand", "stiffness")
    assert rank(lexicon, "a soaked dirt trail", "stiffness") < rank(lexicon, "a dirt trail", "stiffness")
    # Frost hardens soil.
    assert rank(lexicon, "frozen soil", "stiffness") > rank(lexicon, "soil", "stiffness")


def test_a_cover_decides_over_what_it_covers(lexicon):
    assert level(lexicon, "a wooden deck covered with ice", "lateral_friction") == "very low"
    assert level(lexicon, "a road buried under deep snow", "stiffness") in ("very low", "low")


def test_statements_override_scene_reasoning_and_say_so(lexicon):
    result = lexicon.translate("sand, but the friction is very high")
    assert result.levels["lateral_friction"] == "very high"
    assert result.levels["stiffness"] == "very low"  # still reasoned from the sand
    assert "scene alone suggests" in result.rationale["lateral_friction"]


def test_weather_words_do_not_become_ground_adjectives(lexicon):
    assert level(lexicon, "soft rain on asphalt", "stiffness") == "very high"


def test_rationale_names_the_deciding_words(lexicon):
    result = lexicon.translate("The spot is walking on a concrete road under heavy rain.")
    assert "'concrete road'" in result.rationale["lateral_friction"]
    assert "'heavy rain'" in result.rationale["lateral_friction"]
    assert set(result.rationale) == set(result.known)


def test_negated_conditions_are_ignored(lexicon):
    assert lexicon.translate("a concrete road, no rain").levels == lexicon.translate("a concrete road").levels
