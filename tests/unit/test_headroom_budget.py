"""The headroom benchmark compares specialists and generalists at one training budget."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from lancar_bench.training import resolve_config

BENCHMARK = Path(__file__).resolve().parents[2] / "benchmarks" / "context_headroom.py"


@pytest.fixture(scope="module")
def headroom():
    spec = importlib.util.spec_from_file_location("context_headroom", BENCHMARK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_agent(run: Path, train_steps: int, **hyperparameters) -> None:
    config = resolve_config("ars", "none", preset="standard", seed=0)
    saved = {
        "train_steps": train_steps,
        "episode_steps": config.episode_steps,
        "hyperparameters": config.hyperparameters | hyperparameters,
    }
    folder = run / "agents" / "none__ars__s0"
    folder.mkdir(parents=True)
    (folder / "config.json").write_text(json.dumps({"config": saved}))


def test_cache_names_differ_when_a_preset_budget_differs(headroom, tmp_path):
    task = ("specialist", "lancar-paper", "{}", 0, 16, ("B",))
    quick = headroom.cache_path((*task[:2], "quick", *task[3:]), tmp_path)
    standard = headroom.cache_path((*task[:2], "standard", *task[3:]), tmp_path)
    assert quick != standard
    assert f"t{resolve_config('ars', 'none', preset='standard', seed=0).train_steps}-" in standard.name


def test_a_run_at_the_same_budget_passes(headroom, tmp_path):
    steps = resolve_config("ars", "none", preset="standard", seed=0).train_steps
    write_agent(tmp_path, steps)
    headroom.check_same_budget(tmp_path, headroom.training_budget("standard", "lancar-paper"))


def test_a_run_at_another_budget_is_refused_naming_what_differs(headroom, tmp_path):
    write_agent(tmp_path, 400_000, learning_rate_schedule="constant")
    differ = r"learning_rate_schedule 'constant' there, 'linear' here.*train_steps"
    with pytest.raises(SystemExit, match=differ):
        headroom.check_same_budget(tmp_path, headroom.training_budget("standard", "lancar-paper"))
