"""End-to-end: ``lancar-bench run`` at the smoke budget, as a user runs it."""

import json
from pathlib import Path

import pandas as pd
import pytest

from lancar_bench.registry import load_scenario

SMALL = [
    "--preset",
    "smoke",
    "--cases",
    "A,G",
    "--methods",
    "none,embedding",
    "--backbones",
    "ars,sac",
    "--episodes",
    "2",
]
CONTRACT_COLUMNS = [
    "run_id",
    "scenario",
    "case",
    "context_level",
    "method",
    "backbone",
    "seed",
    "episode",
    "reward",
    "distance",
    "steps",
    "fell",
    "translator",
]
PAPER_CSV = Path(__file__).resolve().parents[3] / "shared" / "reference" / "paper_table3.csv"


def numbers(folder):
    frame = pd.read_csv(folder / "episodes.csv")
    keys = ["case", "method", "backbone", "seed", "episode"]
    return frame.sort_values(keys)[[*keys, "reward", "distance", "steps", "fell"]].reset_index(drop=True)


@pytest.fixture(scope="module")
def small_run(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("runs") / "small"
    result = cli("run", *SMALL, "--workers", "2", "--out", str(out))
    assert result.returncode == 0, result.stderr + result.stdout
    return out, result


def test_run_writes_episodes_tables_summary_figures_and_config(small_run):
    out, result = small_run
    episodes = pd.read_csv(out / "episodes.csv")
    assert len(episodes) == 2 * 2 * 2 * 2  # cases x methods x backbones x episodes
    assert set(CONTRACT_COLUMNS) <= set(episodes.columns)
    assert set(episodes.context_level) == {"low", "high"}
    assert set(episodes[episodes.method == "embedding"].translator) == {"lexicon"}
    embedded = episodes[(episodes.method == "embedding") & (episodes.case == "G")]
    assert set(embedded.level_lateral_friction) == {"very low"}  # what the agent saw for the icy road
    translations = json.loads((out / "translations.json").read_text())
    told = {entry["sentence"]: entry["levels"] for entry in translations["translations"]}
    assert translations["translator"]["name"] == "lexicon" and len(told) > 100  # training sentences too
    assert told[load_scenario("lancar-paper").case("G").description]["lateral_friction"] == "very low"
    for name in ("table.tex", "table.md", "summary.md", "training_curves.png", "config.json"):
        assert (out / name).is_file(), name
    assert (out / "agents" / "embedding__ars__s0" / "model.zip").is_file()
    record = json.loads((out / "config.json").read_text())
    assert {"config", "config_hash", "versions", "git_revision", "evaluation_seeds", "translator"} <= set(
        record
    )
    assert record["evaluation_seeds"] == [1_000_000, 1_000_001]
    assert "No-Context" in result.stdout and "agents trained" in result.stdout


@pytest.mark.slow
def test_one_worker_gives_exactly_the_numbers_of_two(small_run, tmp_path, cli):
    out, _ = small_run
    single = tmp_path / "single"
    result = cli("run", *SMALL, "--workers", "1", "--out", str(single))
    assert result.returncode == 0, result.stderr
    pd.testing.assert_frame_equal(numbers(single), numbers(out))


@pytest.mark.slow
def test_a_run_killed_with_sigkill_and_resumed_gives_exactly_the_uninterrupted_episodes(
    small_run, tmp_path, cli, kill_run
):
    out, _ = small_run
    killed = tmp_path / "killed"
    kill_run(killed, *SMALL, "--workers", "2")
    assert not (killed / "episodes.csv").exists()  # it died mid-run
    resumed = cli("run", *SMALL, "--workers", "2", "--out", str(killed), "--resume")
    assert resumed.returncode == 0, resumed.stderr
    assert "already done" in resumed.stdout
    pd.testing.assert_frame_equal(numbers(killed), numbers(out))
    leftovers = [p for p in killed.rglob(".*") if ".partial-" in p.name or p.name.endswith(".tmp")]
    assert leftovers == []


def test_resume_refuses_a_different_configuration_and_names_the_setting(small_run, cli):
    out, _ = small_run
    changed = [*SMALL]
    changed[changed.index("--episodes") + 1] = "3"
    result = cli("run", *changed, "--out", str(out), "--resume")
    assert result.returncode == 2
    assert "different configuration" in result.stderr and "episodes: 2 (saved) vs 3 (now)" in result.stderr


def test_rerunning_into_a_used_folder_without_resume_is_refused(small_run, cli):
    out, _ = small_run
    result = cli("run", *SMALL, "--out", str(out))
    assert result.returncode == 2 and "--resume" in result.stderr


def test_unknown_names_exit_2_with_one_line_and_write_nothing(tmp_path, cli):
    out = tmp_path / "never"
    for args, expected in [
        (("--cases", "A,Z"), "unknown case 'Z'"),
        (("--methods", "none,lancar"), "unknown encoder 'lancar'; valid encoders are"),
        (("--backbones", "ars,dqn"), "unknown backbone 'dqn'; valid backbones are ars"),
        (("--scenario", "moon"), "unknown scenario 'moon'; valid scenarios are lancar-paper"),
    ]:
        result = cli("run", *args, "--preset", "smoke", "--out", str(out))
        assert result.returncode == 2, (args, result.stderr)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], (args, result.stderr)
    assert not out.exists()


def test_table_re_renders_a_run(small_run, cli):
    out, _ = small_run
    (out / "table.md").unlink()
    result = cli("table", str(out))
    assert result.returncode == 0, result.stderr
    assert (out / "table.md").is_file()


def test_table_from_the_papers_csv_reproduces_its_summary(tmp_path, cli):
    if not PAPER_CSV.is_file():
        pytest.skip("paper table not present")
    result = cli("table", "--from-csv", str(PAPER_CSV), "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    summary = (tmp_path / "summary.md").read_text()
    assert "+7.3%" in summary and "+16.0%" in summary and "-7.5%" in summary
    assert (tmp_path / "table.tex").is_file() and (tmp_path / "table.md").is_file()


def test_table_from_a_bad_csv_is_one_clear_line(tmp_path, cli):
    bad = tmp_path / "bad.csv"
    bad.write_text("method,case\nnone,A\n")
    result = cli("table", "--from-csv", str(bad), "--out", str(tmp_path))
    assert result.returncode == 2 and "missing column 'backbone', 'mean_episodic_reward'" in result.stderr
