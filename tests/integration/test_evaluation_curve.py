"""The evaluation curve through real trainings: it measures the policy and changes nothing else."""

import csv
import json

import numpy as np
import pytest

from lancar_bench.evaluation import evaluate
from lancar_bench.registry import load_scenario
from lancar_bench.seeds import CURVE_SEED
from lancar_bench.training import load_agent, resolve_config, train


def read_csv(path):
    with path.open() as stream:
        return list(csv.DictReader(stream))


def model_parameters(folder):
    agent, _ = load_agent(folder)
    return {name: value.detach().numpy() for name, value in agent.model.policy.state_dict().items()}


@pytest.mark.parametrize("backbone", ["ars", "sac", "td3", "ppo"])
def test_the_curve_leaves_the_training_unchanged_to_the_last_bit(tmp_path, backbone):
    with_curve = resolve_config(backbone, "embedding", preset="smoke", seed=2, curve_points=5)
    without = resolve_config(backbone, "embedding", preset="smoke", seed=2, curve_points=0)
    curved, plain = train(with_curve, tmp_path / "curve"), train(without, tmp_path / "plain")
    assert (curved / "evaluation_curve.csv").is_file() and not (plain / "evaluation_curve.csv").exists()
    first, second = model_parameters(curved), model_parameters(plain)
    assert first.keys() == second.keys()
    for name in first:
        np.testing.assert_array_equal(first[name], second[name], err_msg=name)
    assert (curved / "normaliser.json").read_text() == (plain / "normaliser.json").read_text()
    rewards = [
        [row["mean_episode_reward"] for row in read_csv(f / "training_curve.csv")] for f in (curved, plain)
    ]
    assert rewards[0] == rewards[1]


def test_each_point_walks_every_training_terrain_and_the_last_is_the_saved_policy(tmp_path):
    config = resolve_config("ars", "oracle", preset="smoke", seed=4, curve_points=5)
    folder = train(config, tmp_path / "agent")
    rows = read_csv(folder / "evaluation_curve.csv")
    assert list(rows[0]) == ["step", "terrain_id", "seed", "reward", "distance", "steps", "fell"]
    pack = load_scenario("lancar-paper")
    terrains = [t.id for t in pack.training]
    steps = sorted({int(row["step"]) for row in rows})
    # smoke ARS: two updates of 1,600 steps; the points due at 640 and 1,280 are taken at 1,600.
    assert steps == [0, 1600, 3200]
    for step in steps:
        assert [row["terrain_id"] for row in rows if int(row["step"]) == step] == terrains
    assert {int(row["seed"]) for row in rows} == {CURVE_SEED}

    agent, saved = load_agent(folder)
    again = evaluate(
        agent.predict, pack, "oracle", pack.training, "train", 1, saved.episode_steps, seed_base=CURVE_SEED
    )
    last = [row for row in rows if int(row["step"]) == 3200]
    assert [float(row["reward"]) for row in last] == pytest.approx([r.reward for r in again], rel=1e-5)
    first = [float(row["reward"]) for row in rows if int(row["step"]) == 0]
    assert first != [float(row["reward"]) for row in last]  # training moved the policy
    timing = json.loads((folder / "config.json").read_text())["timing"]
    assert timing["env_steps"] == 3200 and timing["evaluation_curve"]["env_steps"] == 3 * 8 * 50


def test_the_same_seed_gives_the_same_curve(tmp_path):
    config = resolve_config("ppo", "indexing", preset="smoke", seed=5, curve_points=5)
    first, second = train(config, tmp_path / "a"), train(config, tmp_path / "b")
    assert (first / "evaluation_curve.csv").read_text() == (second / "evaluation_curve.csv").read_text()


def test_presets_set_the_points_and_a_negative_count_is_refused():
    assert resolve_config("ars", "none", preset="standard").curve_points == 10
    assert resolve_config("ars", "none", preset="smoke").curve_points == 0
    with pytest.raises(Exception, match="curve points must be 0 .* got -1"):
        resolve_config("ars", "none", preset="smoke", curve_points=-1)


def test_cli_train_writes_the_curve_the_user_asks_for(tmp_path, cli):
    out = tmp_path / "agent"
    args = ("train", "--backbone", "ars", "--method", "none", "--preset", "smoke", "--out", str(out))
    result = cli(*args, "--curve-points", "5")
    assert result.returncode == 0, result.stderr
    assert len(read_csv(out / "evaluation_curve.csv")) == 3 * 8
    refused = cli(*args[:-1], str(tmp_path / "other"), "--curve-points", "-2")
    assert refused.returncode == 2 and "--curve-points" in refused.stderr
    assert not (tmp_path / "other").exists()


def test_cli_run_gives_every_agent_its_curve_and_reports_it(tmp_path, cli):
    """``run --curve-points``: curves for trained agents and their twins, the summary's section and
    figure, the curves' time in the cost; a resume asking for other points is refused."""
    out = tmp_path / "run"
    matrix = ("--preset", "smoke", "--backbones", "ars", "--cases", "A", "--methods", "none,embedding,oracle")
    made = cli("run", *matrix, "--episodes", "1", "--workers", "2", "--curve-points", "2", "--out", str(out))
    assert made.returncode == 0, made.stderr
    agents = out / "agents"
    for key in ("none__ars__s0", "embedding__ars__s0", "oracle__ars__s0"):
        rows = read_csv(agents / key / "evaluation_curve.csv")
        steps = sorted({int(row["step"]) for row in rows})
        assert len(rows) == 3 * 8 and len(steps) == 3 and steps[0] == 0 and steps[-1] == 3200
    twin = (agents / "oracle__ars__s0" / "evaluation_curve.csv").read_text()
    assert twin == (agents / "embedding__ars__s0" / "evaluation_curve.csv").read_text()
    assert "## The policy's own return (evaluation curves)" in (out / "summary.md").read_text()
    assert (out / "evaluation_curves.png").stat().st_size > 0
    assert " on their evaluation curves" in cli("table", str(out)).stdout
    again = cli("run", *matrix, "--episodes", "1", "--curve-points", "0", "--out", str(out), "--resume")
    assert again.returncode == 2 and "curve_points: 2 (saved) vs 0 (now)" in again.stderr


@pytest.mark.slow
def test_the_retrofit_trains_a_runs_agents_again_checks_them_and_writes_their_curves(tmp_path, cli):
    """benchmarks/evaluation_curves.py on a real smoke run: curves for agents made without them."""
    import subprocess
    import sys
    from pathlib import Path

    out = tmp_path / "run"
    matrix = ("--preset", "smoke", "--train-steps", "8000", "--backbones", "ars", "--cases", "A")
    made = cli(
        "run",
        *matrix,
        "--methods",
        "none,embedding,oracle",
        "--episodes",
        "1",
        "--workers",
        "1",
        "--out",
        str(out),
    )
    assert made.returncode == 0, made.stderr
    agents = out / "agents"
    assert not list(agents.glob("*/evaluation_curve.csv"))  # the smoke preset keeps no curve
    script = Path(__file__).parents[2] / "benchmarks" / "evaluation_curves.py"
    tampered = agents / "none__ars__s0" / "training_curve.csv"
    original = tampered.read_text()
    tampered.write_text(original.replace("\n3200,", "\n3200,1", 1))  # the row at 3,200 steps now differs

    def retrofit():
        command = [sys.executable, str(script), "--run", str(out), "--until", "0.8", "--workers", "1"]
        return subprocess.run(command, capture_output=True, text=True, timeout=900)

    refused = retrofit()
    assert refused.returncode != 0
    assert "error: none__ars__s0: the retraining is not the saved training" in refused.stderr
    assert not (agents / "none__ars__s0" / "evaluation_curve.csv").exists()
    assert "written to embedding__ars__s0, oracle__ars__s0" in refused.stdout  # the other agent's stands
    tampered.write_text(original)
    done = retrofit()
    assert done.returncode == 0, done.stderr
    assert "of their training: 1 (" in done.stdout and "none__ars__s0: 4 curve rows equal" in done.stdout
    twin = read_csv(agents / "oracle__ars__s0" / "evaluation_curve.csv")
    assert twin == read_csv(agents / "embedding__ars__s0" / "evaluation_curve.csv")
    # stopped after the point at 6,400 of 8,000 steps; the last point is the saved model
    assert sorted({int(row["step"]) for row in twin})[-2:] == [6400, 8000]
    again = retrofit()
    assert again.returncode == 0 and "of their training: 0 (" in again.stdout
