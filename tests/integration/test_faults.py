"""Faults end to end: a worker that dies is retried; one that keeps dying fails its cells only.

The dying worker is a stand-in backbone plugin, ``killer`` (tests/integration/stand_ins), that
SIGKILLs its own process when built; it is found through its entry point, as any plugin is.
"""

import importlib.util
import os
from pathlib import Path

import pandas as pd
import pytest

pytestmark = pytest.mark.slow

STAND_INS = Path(__file__).parent / "stand_ins" / "killer_plugin"
MATRIX = ["--preset", "smoke", "--cases", "A", "--methods", "none", "--episodes", "2", "--workers", "2"]
KEYS = ["case", "method", "backbone", "seed", "episode"]


@pytest.fixture
def lancar_bench(cli):
    """The CLI with the stand-in plugin on the path; keyword arguments add environment variables."""

    def run(*args, **env):
        return cli(*args, env={**os.environ, "PYTHONPATH": str(STAND_INS), **env})

    return run


def numbers(folder, backbone):
    frame = pd.read_csv(folder / "episodes.csv")
    frame = frame[frame["backbone"] == backbone].sort_values(KEYS)
    return frame[[*KEYS, "reward", "distance", "steps"]].reset_index(drop=True)


RAY = pytest.param(
    "ray",
    marks=pytest.mark.skipif(
        importlib.util.find_spec("ray") is None and os.environ.get("LANCAR_BENCH_REQUIRE_PLUGINS") != "1",
        reason='needs pip install "lancar-bench[ray]"',
    ),
)


@pytest.mark.parametrize("executor", ["local", RAY])
def test_a_task_whose_worker_dies_once_is_retried_and_gives_the_same_numbers(
    tmp_path, executor, lancar_bench
):
    killed = lancar_bench(
        "run", *MATRIX, "--backbones", "killer", "--executor", executor, "--out", str(tmp_path / "killed"),
        LANCAR_BENCH_KILL_ONCE=str(tmp_path / "killed-once"),
    )  # fmt: skip
    assert killed.returncode == 0, killed.stderr + killed.stdout
    assert (tmp_path / "killed-once").exists()  # the first worker really died
    assert "retried: none__killer__s0: its worker died 1 time(s)" in " ".join(killed.stderr.split())
    # the retried agent is the agent an uninterrupted run trains (killer is ARS once it survives)
    plain = lancar_bench("run", *MATRIX, "--backbones", "ars", "--out", str(tmp_path / "plain"))
    assert plain.returncode == 0, plain.stderr
    retried, reference = numbers(tmp_path / "killed", "killer"), numbers(tmp_path / "plain", "ars")
    pd.testing.assert_frame_equal(retried.drop(columns="backbone"), reference.drop(columns="backbone"))


def test_a_worker_that_keeps_dying_fails_its_cells_which_resume_retries(tmp_path, lancar_bench):
    out = tmp_path / "run"
    first = lancar_bench("run", *MATRIX, "--backbones", "ars,killer", "--retries", "1", "--out", str(out))
    assert first.returncode == 1
    stderr = " ".join(first.stderr.split())
    assert "failed: A__none__killer__s0: not evaluated: agent none__killer__s0 failed to train" in stderr
    assert "failed: none__killer__s0: worker died (killed by SIGKILL) (after 2 attempts)" in stderr
    assert "2 cells failed; rerun with --resume" in stderr
    assert set(pd.read_csv(out / "episodes.csv")["backbone"]) == {"ars"}  # the rest is committed
    assert not [p for p in (out / "agents").iterdir() if p.name.startswith(".")]  # nothing half-written
    resumed = lancar_bench(
        "run", *MATRIX, "--backbones", "ars,killer", "--resume", "--out", str(out),
        LANCAR_BENCH_KILL_ONCE=str(tmp_path / "marker"),
    )  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr
    assert "1 agents trained, 1 cells evaluated, 2 already done" in " ".join(resumed.stdout.split())
    assert set(pd.read_csv(out / "episodes.csv")["backbone"]) == {"ars", "killer"}
