import pytest

from lancar_bench.errors import LancarError
from lancar_bench.matrix import eval_cells, resolve_run_config, train_cells
from lancar_bench.registry import PluginError
from lancar_bench.scenarios import ScenarioError


def test_defaults_are_the_papers_matrix_with_the_oracle_as_upper_bound():
    config = resolve_run_config()
    assert config.cases == tuple("ABCDEFGHIJ")
    assert config.methods == ("none", "indexing", "embedding", "oracle")
    assert config.backbones == ("ars", "sac", "td3", "ppo")
    assert config.episodes == 16 and config.seeds == (0,)
    assert len(train_cells(config)) == 16 and len(eval_cells(config)) == 160


def test_selected_names_keep_their_order():
    config = resolve_run_config(cases="G, A", methods="embedding,none", backbones="sac")
    assert config.cases == ("G", "A") and config.methods == ("embedding", "none")
    assert [c.key for c in eval_cells(config)][:2] == ["G__embedding__sac__s0", "A__embedding__sac__s0"]


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"cases": "A,K"}, ScenarioError, "unknown case 'K'.*valid cases are A, B"),
        ({"methods": "none,embeding"}, PluginError, "unknown encoder 'embeding'.*Did you mean \"embedding\""),
        ({"backbones": "ars,dqn"}, PluginError, "unknown backbone 'dqn'; valid backbones are ars"),
        ({"scenario": "paper"}, PluginError, "unknown scenario 'paper'"),
        ({"preset": "huge"}, LancarError, "unknown preset 'huge'"),
        ({"cases": "A,A"}, LancarError, "case A given more than once"),
        ({"seeds": 0}, LancarError, "at least 1"),
        ({"curve_points": -1}, LancarError, "curve points must be 0 .* got -1"),
    ],
)
def test_bad_names_are_refused_with_the_valid_ones(kwargs, error, message):
    with pytest.raises(error, match=message):
        resolve_run_config(**kwargs)


def test_config_hash_is_stable_and_names_what_differs():
    a, b = resolve_run_config(), resolve_run_config()
    assert a.config_hash == b.config_hash
    c = resolve_run_config(episodes=8)
    assert c.config_hash != a.config_hash
    assert c.differences(a) == ["episodes: 16 (saved) vs 8 (now)"]


def test_curve_points_join_the_configuration_only_when_given_so_earlier_runs_keep_their_hash():
    preset = resolve_run_config()
    assert "curve_points" not in preset.as_dict() and preset.curve_points is None
    asked = resolve_run_config(curve_points=3)
    assert asked.as_dict()["curve_points"] == 3 and asked.config_hash != preset.config_hash
    assert asked.differences(resolve_run_config(curve_points=0)) == ["curve_points: 0 (saved) vs 3 (now)"]
