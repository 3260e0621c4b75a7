"""The ood-terrains pack, loaded through the installed entry point as lancar-bench users do."""

from lancar_bench.registry import find_plugins, load_scenario
from lancar_bench.terrain import PROPERTY_NAMES


def test_the_pack_is_registered_by_this_distribution():
    (info,) = [p for p in find_plugins("scenarios") if p.name == "ood-terrains"]
    assert info.distribution == "lancar-bench-terrains"


def test_training_terrains_are_borrowed_from_lancar_paper():
    pack, paper = load_scenario("ood-terrains"), load_scenario("lancar-paper")
    assert pack.training_from == "lancar-paper"
    assert pack.training == paper.training


def test_every_case_is_justified_and_its_stated_level_is_the_true_level():
    pack = load_scenario("ood-terrains")
    assert len(pack.cases) == 10
    for case in pack.cases:
        assert set(case.why) == set(PROPERTY_NAMES), case.id
        for prop, level in case.true_levels.items():
            # every justification ends with the level it argues for
            assert case.why[prop].rsplit(": ", 1)[-1] == level, (case.id, prop, case.why[prop], level)


def test_cases_are_new_scenes_not_the_papers():
    ood, paper = load_scenario("ood-terrains"), load_scenario("lancar-paper")
    assert not {c.description for c in ood.cases} & {c.description for c in paper.cases}
