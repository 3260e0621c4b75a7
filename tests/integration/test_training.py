"""Real training at the smoke budget: every backbone learns a few hundred steps and saves itself."""

import csv
import json

import numpy as np
import pytest

from lancar_bench.training import load_agent, resolve_config, train


def curve_rows(folder):
    with (folder / "training_curve.csv").open() as stream:
        return list(csv.DictReader(stream))


@pytest.mark.parametrize("backbone", ["ars", "sac", "td3", "ppo"])
def test_each_backbone_trains_and_leaves_model_curve_and_config(tmp_path, backbone):
    config = resolve_config(backbone, "embedding", preset="smoke", seed=1)
    folder = train(config, tmp_path / backbone)
    files = {p.name for p in folder.iterdir()}
    assert {"model.zip", "training_curve.csv", "config.json", "normaliser.json"} <= files
    rows = curve_rows(folder)
    assert rows and list(rows[0]) == ["step", "episodes", "mean_episode_reward", "wall_seconds"]
    assert int(rows[-1]["step"]) >= config.train_steps
    record = json.loads((folder / "config.json").read_text())
    assert record["config"]["backbone"] == backbone and record["config"]["train_steps"] == config.train_steps
    assert record["versions"]["stable-baselines3"] != "not installed"
    agent, loaded = load_agent(folder)
    assert loaded == config
    action = agent.predict(np.zeros(16 + 25, np.float32))
    assert action.shape == (14,) and np.all(np.abs(action) <= 1.0 + 1e-6)


@pytest.mark.parametrize("backbone", ["ars", "ppo"])
def test_same_config_and_seed_give_the_same_agent(tmp_path, backbone):
    config = resolve_config(backbone, "indexing", preset="smoke", seed=7)
    first, second = train(config, tmp_path / "a"), train(config, tmp_path / "b")
    agent_a, _ = load_agent(first)
    agent_b, _ = load_agent(second)
    probe = np.random.default_rng(0).normal(size=(5, 16 + 8)).astype(np.float32)
    for obs in probe:
        np.testing.assert_array_equal(agent_a.predict(obs), agent_b.predict(obs))
    rewards = [[r["mean_episode_reward"] for r in curve_rows(folder)] for folder in (first, second)]
    assert rewards[0] == rewards[1]


@pytest.mark.slow
def test_ars_evaluates_perturbations_in_parallel_workers(tmp_path):
    config = resolve_config("ars", "none", preset="smoke", n_envs=2)
    folder = train(config, tmp_path / "ars2")
    assert int(curve_rows(folder)[-1]["episodes"]) >= 32  # both workers' candidates were counted


def test_an_existing_output_folder_is_never_overwritten(tmp_path):
    (tmp_path / "taken").mkdir()
    with pytest.raises(Exception, match="already exists"):
        train(resolve_config("ars", "none", preset="smoke"), tmp_path / "taken")


def test_cli_train_at_the_smoke_preset(tmp_path, cli):
    out = tmp_path / "agent"
    result = cli(
        "train",
        "--backbone",
        "ars",
        "--method",
        "oracle",
        "--preset",
        "smoke",
        "--seed",
        "3",
        "--out",
        str(out),
    )
    assert result.returncode == 0, result.stderr
    assert (out / "model.zip").is_file() and "trained ars/oracle" in result.stdout


def test_cli_train_bad_names_exit_2_with_one_line_and_write_nothing(tmp_path, cli):
    out = tmp_path / "agent"
    for args, expected in [
        (("--backbone", "dqn", "--method", "none"), "unknown backbone 'dqn'; valid backbones are ars"),
        (("--backbone", "ars", "--method", "context"), "unknown encoder 'context'; valid encoders are"),
        (("--backbone", "ars", "--method", "none", "--preset", "huge"), "unknown preset 'huge'"),
        (
            ("--backbone", "ars", "--method", "none", "--hp", "n_deltas=3"),
            "unknown hyper-parameter 'n_deltas'",
        ),
    ]:
        result = cli("train", *args, "--out", str(out))
        assert result.returncode == 2, (args, result.stderr)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], (args, result.stderr)
    assert list(tmp_path.iterdir()) == []
