"""Running for hours, through the real CLI: the run folder's lock, progress lines in a log, timings
in the record, ``status`` and messages that keep their brackets."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from lancar_bench.errors import LancarError
from lancar_bench.executors import check_executor

TINY = [
    "--preset",
    "smoke",
    "--cases",
    "A,B",
    "--methods",
    "none,oracle",
    "--backbones",
    "ars",
    "--episodes",
    "2",
]


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("long") / "run"
    result = cli("run", *TINY, "--workers", "2", "--out", str(out))
    assert result.returncode == 0, result.stderr + result.stdout
    return out, result


def test_without_a_terminal_every_finished_task_is_one_plain_line_and_the_table_is_whole(finished_run):
    out, result = finished_run
    lines = result.stdout.splitlines()
    task_lines = [line for line in lines if line.startswith("[") and "] " in line and "ETA" in line]
    assert len(task_lines) == 2 + 4  # two trainings, four cells
    assert any(line.startswith("[1/6] trained ") and " in " in line for line in task_lines)
    assert task_lines[-1].startswith("[6/6] evaluated ") and task_lines[-1].endswith("ETA 0 s")
    assert "| Oracle (upper bound) | ARS |" in result.stdout  # the Markdown table, not a cut Rich one
    assert "…" not in result.stdout


def test_timings_and_where_the_run_ran_are_in_the_record(finished_run, cli):
    out, _ = finished_run
    record = json.loads((out / "config.json").read_text())
    assert record["executor"] == "local" and record["workers"] == 2
    assert record["host"]["cpu_count"] == os.cpu_count() and record["git_revision"]
    agent = json.loads((out / "agents" / "none__ars__s0" / "config.json").read_text())["timing"]
    assert agent["wall_seconds"] > 0 and agent["env_steps"] == 3200 and agent["steps_per_second"] > 0
    cell = json.loads((out / "cells" / "A__oracle__ars__s0.timing.json").read_text())
    assert cell["env_steps"] == 2 * 50 and cell["wall_seconds"] > 0 and cell["host"]["cpu_count"]
    table = cli("table", str(out))
    assert table.returncode == 0 and "cost: 2 agents in " in table.stdout and "4 cells in " in table.stdout


def test_status_of_a_finished_run(finished_run, cli):
    out, _ = finished_run
    result = cli("status", str(out))
    assert result.returncode == 0, result.stderr
    assert f"{out}: not running; 2 workers (local)" in result.stdout
    assert "agents: 2 done, 0 failed, 0 remaining" in result.stdout
    assert "cells: 4 done, 0 failed, 0 remaining" in result.stdout
    state = json.loads(cli("status", str(out), "--json").stdout)
    assert state["cells"]["done"] == 4 and state["eta_seconds"] == 0
    missing = cli("status", str(out / "nope"))
    assert missing.returncode == 2 and "not a lancar-bench run folder" in missing.stderr


def test_a_second_process_on_a_running_folder_is_refused_and_a_killed_ones_lock_does_not_block(tmp_path, cli):
    out = tmp_path / "locked"
    long = [*TINY, "--train-steps", "400000", "--workers", "1", "--out", str(out)]  # minutes: we kill it
    first = subprocess.Popen(
        [sys.executable, "-m", "lancar_bench.cli", "run", *long],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        deadline = time.time() + 300
        while time.time() < deadline and not (out / "config.json").is_file():
            time.sleep(0.2)
        before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
        second = cli("run", *long, "--resume")
        assert second.returncode == 2
        (line,) = second.stderr.strip().splitlines()
        assert (
            str(out) in line and f"PID {first.pid}" in line and "in use by another lancar-bench run" in line
        )
        assert (out / ".lock").read_text().startswith(f"PID {first.pid} ")  # the holder's record is intact
        status = cli("status", str(out))
        assert (
            f"running (PID {first.pid}" in status.stdout
            and "agents: 0 done, 0 failed, 2 remaining" in status.stdout
        )
        assert {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.name in before} == before
    finally:
        os.killpg(first.pid, signal.SIGKILL)
        first.wait()
    assert "not running" in cli("status", str(out)).stdout
    # The dead holder's lock is free: the next run gets past it (to the configuration check).
    after_kill = cli("run", *TINY, "--workers", "1", "--out", str(out), "--resume")
    assert after_kill.returncode == 2 and "different configuration" in after_kill.stderr
    assert "in use" not in after_kill.stderr


def cli_error(cli, *args: str) -> str:
    result = cli(*args)
    assert result.returncode == 2, (args, result.stdout, result.stderr)
    return result.stderr.strip()


def library_message(call) -> str:
    with pytest.raises(LancarError) as caught:
        call()
    return str(caught.value)


def test_messages_with_brackets_print_exactly_as_raised(tmp_path, cli):
    """Rich must not read user text such as [llm] or [ray] as markup."""
    cases = [
        (("rollout", "--out", "walk[llm].txt"), "--out 'walk[llm].txt' must end in .gif"),
        (
            ("run", "--executor", "dask[ray]", "--preset", "smoke", "--out", str(tmp_path / "x")),
            library_message(lambda: check_executor("dask[ray]")),
        ),
        (
            ("status", str(tmp_path / "[bold]run")),
            f"{tmp_path / '[bold]run'}: no config.json; not a lancar-bench run folder",
        ),
    ]
    for args, message in cases:
        assert cli_error(cli, *args) == f"error: {message}"
    assert not (tmp_path / "x").exists()


def test_tensorboard_gets_one_run_per_agent_named_like_its_folder(tmp_path, cli):
    pytest.importorskip("tensorboard")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    logs = tmp_path / "tb"
    result = cli("run", *TINY, "--workers", "2", "--out", str(tmp_path / "run"), "--tensorboard", str(logs))
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in logs.iterdir()) == ["none__ars__s0", "oracle__ars__s0"]
    events = EventAccumulator(str(logs / "oracle__ars__s0"))
    events.Reload()
    assert "rollout/ep_rew_mean" in events.Tags()["scalars"]
    record = json.loads((tmp_path / "run" / "config.json").read_text())
    assert "tensorboard" not in json.dumps(record["config"])  # logging does not change the numbers


def test_tensorboard_without_the_package_names_the_extra(monkeypatch):
    import importlib.util

    from lancar_bench.training import check_tensorboard

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "tensorboard" else real(name, *a)
    )
    with pytest.raises(LancarError, match=r'needs TensorBoard: pip install "lancar-bench\[tensorboard\]"'):
        check_tensorboard()
