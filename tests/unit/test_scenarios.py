import copy
import tomllib
from collections import Counter
from importlib import resources

import pytest

from lancar_bench.context import LEVELS, value_to_level
from lancar_bench.language.training_sentences import sample_training_terrains, spoken_variant
from lancar_bench.registry import load_scenario
from lancar_bench.scenarios import ScenarioError, parse_pack
from lancar_bench.terrain import PROPERTY_NAMES

PAPER_SENTENCES = {
    "A": "This environment has no restitution when collision, very high friction, and no damping.",
    "B": "This environment has no restitution when collision, very low friction, and no damping.",
    "C": "This environment has high restitution when collision, very high friction, and very high damping.",
    "D": "This environment has medium restitution when collision, low friction, and very high damping.",
    "E": "This environment has high restitution when collision, very high friction, and low stiffness.",
    "F": "The spot is walking on a grassland under a drizzle.",
    "G": "The spot is walking on a mountain road covered by ice. It's snowy now.",
    "H": "The spot is walking on the beach near the sea under the sun.",
    "I": "The spot is walking on a concrete road under heavy rain.",
    "J": "The spot is walking on running tracks on a sunny day.",
}


def paper_table():
    return tomllib.loads((resources.files("lancar_bench.packs") / "lancar-paper.toml").read_text())


def test_paper_pack_has_the_papers_exact_sentences_and_context_levels():
    pack = load_scenario("lancar-paper")
    assert {case.id: case.description for case in pack.cases} == PAPER_SENTENCES
    assert [c.context_level for c in pack.cases] == ["low"] * 5 + ["high"] * 5
    for case in pack.cases:
        assert set(case.why) == set(PROPERTY_NAMES), case.id  # every ground-truth value is justified


def test_paper_pack_training_terrains_are_the_seeded_sample_with_generated_descriptions():
    pack = load_scenario("lancar-paper")
    assert len(pack.training) == 8 and pack.training_seed is not None
    regenerated = sample_training_terrains(pack.training_seed, 8)
    for stored, fresh in zip(pack.training, regenerated, strict=True):
        assert stored.terrain == fresh.terrain
        assert stored.description == fresh.description
        assert stored.index == fresh.index


def test_low_level_cases_inform_only_what_they_say():
    pack = load_scenario("lancar-paper")
    assert pack.case("A").informs == ("restitution", "lateral_friction", "damping")
    assert pack.case("E").expected_levels["stiffness"] == "low"
    assert pack.case("E").expected_levels["damping"] is None
    assert all(c.informs == PROPERTY_NAMES for c in pack.cases if c.context_level == "high")


def test_unknown_case_names_the_valid_ones():
    with pytest.raises(ScenarioError, match="unknown case 'K'.*A, B, C"):
        load_scenario("lancar-paper").case("K")


def test_missing_field_names_the_file_case_and_field():
    table = paper_table()
    del table["cases"][3]["text"]
    with pytest.raises(ScenarioError, match=r"pack.toml: case 'D': missing field 'text'"):
        parse_pack(table, source="pack.toml")


def test_out_of_range_value_names_the_file_case_and_field():
    table = paper_table()
    table["cases"][6]["terrain"]["damping"] = 0.9
    with pytest.raises(
        ScenarioError, match=r"pack.toml: case 'G': field 'terrain': .*damping=0.9.*\[0, 0.5\]"
    ):
        parse_pack(table, source="pack.toml")


def test_duplicate_case_id_is_rejected():
    table = paper_table()
    table["cases"].append(copy.deepcopy(table["cases"][0]))
    with pytest.raises(ScenarioError, match="duplicate case id 'A'"):
        parse_pack(table, source="pack.toml")


def test_missing_property_and_bad_level_and_informs_are_named():
    table = paper_table()
    del table["cases"][0]["terrain"]["stiffness"]
    with pytest.raises(ScenarioError, match="case 'A': field 'terrain' is missing stiffness"):
        parse_pack(table, source="p")
    table = paper_table()
    table["cases"][1]["context_level"] = "medium"
    with pytest.raises(
        ScenarioError, match="case 'B': field 'context_level' is 'medium'; valid context levels"
    ):
        parse_pack(table, source="p")
    table = paper_table()
    table["cases"][1]["informs"] = ["friction"]
    with pytest.raises(ScenarioError, match="case 'B': field 'informs' names unknown 'friction'"):
        parse_pack(table, source="p")


def borrowing_pack(lender: str, name: str = "borrower"):
    table = paper_table()
    table["name"] = name
    table["training"] = {"from": lender}
    return parse_pack(table, source="borrower.toml")


def test_a_pack_can_borrow_another_packs_training_terrains():
    from lancar_bench.registry import _borrow_training

    pack = _borrow_training(borrowing_pack("lancar-paper"))
    paper = load_scenario("lancar-paper")
    assert pack.training == paper.training and pack.training_seed == paper.training_seed
    assert pack.training_from == "lancar-paper"


def test_borrowing_from_an_unknown_pack_or_from_itself_or_with_terrains_is_refused():
    from lancar_bench.registry import PluginError, _borrow_training

    with pytest.raises(PluginError, match="unknown scenario 'lancar-papr'.*Did you mean \"lancar-paper\""):
        _borrow_training(borrowing_pack("lancar-papr"))
    with pytest.raises(PluginError, match="'borrower' borrows its training terrains from itself"):
        _borrow_training(borrowing_pack("borrower"))
    table = paper_table()
    table["training"]["from"] = "lancar-paper"
    with pytest.raises(ScenarioError, match="training.terrains must be left out"):
        parse_pack(table, source="both.toml")


@pytest.mark.parametrize("seed", [0, 1, 2024, 99])
def test_the_stratified_draw_covers_every_level_of_every_property(seed):
    terrains = sample_training_terrains(seed, 8)
    for prop in PROPERTY_NAMES:
        levels = Counter(value_to_level(prop, getattr(t.terrain, prop)) for t in terrains)
        assert set(levels) == set(LEVELS), (seed, prop, levels)
        assert max(levels.values()) <= 2  # each level once before any is taken twice
    assert sample_training_terrains(seed, 8) == terrains  # seeded


def test_the_paper_packs_training_terrains_cover_every_level_and_speak_of_three_to_five():
    pack = load_scenario("lancar-paper")
    for prop in PROPERTY_NAMES:
        assert {t.true_levels[prop] for t in pack.training} == set(LEVELS), prop
    assert pack.training_spoken == (3, 4, 5)
    assert {len(c.informs) for c in pack.cases if c.context_level == "low"} == {3}


def test_a_spoken_variant_names_only_its_properties_truthfully():
    pack = load_scenario("lancar-paper")
    terrain = pack.training[2]
    variant = spoken_variant(terrain, ("damping", "lateral_friction"))
    assert variant.informs == ("lateral_friction", "damping")
    assert variant.expected_levels["restitution"] is None
    assert variant.description == spoken_variant(terrain, ("lateral_friction", "damping")).description
    assert "friction" in variant.description and "damping" in variant.description
    assert "restitution" not in variant.description and "stiffness" not in variant.description
    assert spoken_variant(terrain, PROPERTY_NAMES).description == terrain.description


@pytest.mark.parametrize("spoken", [[], [0], [6], ["3"], [True], 3.5])
def test_a_bad_spoken_setting_names_the_field_and_the_valid_counts(spoken):
    data = {
        "name": "p",
        "training": {"spoken": spoken},
        "cases": [
            {
                "id": "A",
                "level": "low",
                "text": "t",
                "terrain": dict.fromkeys(PROPERTY_NAMES, 0.1) | {"rolling_friction": 3e4},
            }
        ],
    }
    with pytest.raises(
        ScenarioError, match="training.spoken must be a non-empty list of property counts from 1 to 5"
    ):
        parse_pack(data, source="p.toml")


def test_a_case_says_its_context_level_under_that_name_or_its_former_one():
    table = paper_table()
    assert parse_pack(table, source="p").case("G").context_level == "high"
    for case in table["cases"]:
        case["level"] = case.pop("context_level")
    assert parse_pack(table, source="p").case("G").context_level == "high"
    table["cases"][6]["context_level"] = "high"
    with pytest.raises(ScenarioError, match="case 'G': give 'context_level' or its former name 'level'"):
        parse_pack(table, source="p")
