import pytest

from lancar_bench.backbones.base import default_hyperparameters, merge_hyperparameters
from lancar_bench.errors import LancarError
from lancar_bench.presets import PRESETS
from lancar_bench.registry import PluginError, load_plugin, plugin_names
from lancar_bench.training import resolve_config

BACKBONES = ("ars", "sac", "td3", "ppo")


def test_the_four_backbones_are_registered_plugins():
    assert set(BACKBONES) <= set(plugin_names("backbones"))
    for name in BACKBONES:
        assert load_plugin("backbones", name).name == name


def test_ars_has_the_papers_hyperparameters():
    hp = default_hyperparameters("ars")
    assert (hp["n_delta"], hp["learning_rate"], hp["delta_std"]) == (16, 0.03, 0.05)
    assert hp["policy"] == "LinearPolicy" and hp["normalize_observations"] is True


@pytest.mark.parametrize("preset", ["smoke", "quick", "paper"])
def test_every_preset_budgets_every_backbone(preset):
    assert PRESETS[preset]["episode_steps"] >= 1
    for name in BACKBONES:
        config = resolve_config(name, "embedding", preset=preset)
        assert config.train_steps >= 1 and config.n_envs >= 1
    assert resolve_config("sac", "none", preset="paper").train_steps == 2_000_000
    assert PRESETS["paper"]["episode_steps"] == 5000


def test_quick_gives_ars_and_ppo_far_more_steps_than_sac_and_td3():
    steps = {name: resolve_config(name, "none").train_steps for name in BACKBONES}
    assert min(steps["ars"], steps["ppo"]) > 5 * max(steps["sac"], steps["td3"])


def test_overrides_apply_in_order_defaults_preset_cli():
    config = resolve_config("sac", "none", preset="smoke", hyperparameters={"batch_size": 32})
    assert config.hyperparameters["learning_starts"] == 100  # from the preset
    assert config.hyperparameters["batch_size"] == 32  # from the command line
    assert resolve_config("ars", "none", train_steps=99, episode_steps=7).train_steps == 99


def test_unknown_names_and_keys_are_clear_errors():
    with pytest.raises(PluginError, match="unknown backbone 'dqn'; valid backbones are ars, .*ppo"):
        resolve_config("dqn", "none")
    with pytest.raises(PluginError, match="unknown encoder 'index'; valid encoders are .*indexing"):
        resolve_config("ars", "index")
    valid = "valid presets are smoke, quick, standard, paper"
    with pytest.raises(LancarError, match=f"unknown preset 'fast'; {valid}"):
        resolve_config("ars", "none", preset="fast")
    with pytest.raises(LancarError, match="unknown hyper-parameter 'n_deltas'; valid ones are .*n_delta"):
        resolve_config("ars", "none", hyperparameters={"n_deltas": 8})
    with pytest.raises(LancarError, match="n_top must be a number"):
        merge_hyperparameters({"n_top": 8}, {"n_top": "eight"}, "--hp")


def test_the_observation_scaler_is_vecnormalizes_formula_to_the_last_bit():
    import numpy as np
    from stable_baselines3.common.vec_env import VecNormalize

    from lancar_bench.backbones.normalise import ObservationScaler

    rng = np.random.default_rng(0)
    mean, var = rng.normal(size=41), rng.uniform(0.0, 4.0, 41)
    scaler = ObservationScaler(mean, var, epsilon=1e-8, clip=10.0)
    normaliser = VecNormalize.__new__(VecNormalize)  # only its formula is used
    normaliser.epsilon, normaliser.clip_obs = 1e-8, 10.0
    rms = type("Stats", (), {"mean": mean, "var": var})()
    for _ in range(100):
        observation = rng.normal(0.0, 30.0, 41).astype(np.float32)
        expected = normaliser._normalize_obs(observation, rms).astype(np.float32)
        np.testing.assert_array_equal(scaler(observation), expected)


def test_a_linear_step_size_schedule_falls_from_the_step_size_to_zero():
    from stable_baselines3.common.utils import LinearSchedule

    backbone = load_plugin("backbones", "ars")({"learning_rate_schedule": "linear"})
    schedule = backbone.model_kwargs()["learning_rate"]
    assert isinstance(schedule, LinearSchedule)
    assert (schedule(1.0), schedule(0.5), schedule(0.0)) == (0.03, 0.015, 0.0)
    assert load_plugin("backbones", "ars")().model_kwargs()["learning_rate"] == 0.03


def test_the_standard_preset_anneals_ars_and_an_unknown_schedule_names_the_valid_ones():
    standard = resolve_config("ars", "none", preset="standard")
    assert standard.hyperparameters["learning_rate_schedule"] == "linear"
    valid = "valid ones are constant, linear"
    with pytest.raises(LancarError, match=f"unknown learning_rate_schedule 'cosine'; {valid}"):
        resolve_config("ppo", "none", hyperparameters={"learning_rate_schedule": "cosine"})
