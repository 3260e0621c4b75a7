"""Executors: values, errors and dead workers told apart; bad names refused before any work."""

import os
import signal

import pytest

from lancar_bench.errors import LancarError
from lancar_bench.executors import Task, make_executor
from lancar_bench.executors.base import TaskQueue
from lancar_bench.executors.local import LocalExecutor, exit_description


def double(x):
    return 2 * x


def fail(message):
    raise ValueError(message)


def die():
    os.kill(os.getpid(), signal.SIGKILL)


def drain(executor):
    finished = {}
    while executor.pending:
        for result in executor.wait():
            finished[result.task.key] = result
    return finished


def test_the_local_executor_returns_values_errors_and_dead_workers_apart():
    with LocalExecutor(2) as executor:
        executor.submit(Task("value", double, (21,)))
        executor.submit(Task("error", fail, ("bad input",)))
        executor.submit(Task("death", die))
        executor.submit(Task("after", double, (1,)))  # a death does not take others down
        finished = drain(executor)
    assert finished["value"].ok and finished["value"].value == 42
    assert finished["error"].error == "ValueError: bad input" and not finished["error"].worker_died
    assert finished["death"].worker_died and finished["death"].error == "worker died (killed by SIGKILL)"
    assert finished["after"].value == 2


def test_the_local_executor_runs_at_most_workers_tasks_at_once():
    executor = LocalExecutor(2)
    for i in range(5):
        executor.submit(Task(f"t{i}", double, (i,)))
    executor._launch()
    assert len(executor.running) == 2 and executor.pending == 5
    assert {r.value for r in drain(executor).values()} == {0, 2, 4, 6, 8}
    executor.stop()


def test_the_queue_gives_the_costliest_task_first_and_equal_costs_in_order():
    queue = TaskQueue()
    for key, cost in [("eval-a", 60.0), ("ars", 1800.0), ("eval-b", 60.0), ("sac", 9000.0), ("free", 0.0)]:
        queue.push(Task(key, double, (1,), cost=cost))
    assert [queue.pop().key for _ in range(len(queue))] == ["sac", "ars", "eval-a", "eval-b", "free"]


def test_the_local_executor_starts_the_longest_waiting_task_first():
    executor = LocalExecutor(1)
    for key, cost in [("short", 1.0), ("long", 100.0), ("middle", 10.0)]:
        executor.submit(Task(key, double, (1,), cost=cost))
    started = []
    while executor.pending:
        executor._launch()
        started += [task.key for task, _ in executor.running.values() if task.key not in started]
        executor.wait()
    assert started == ["long", "middle", "short"]


def test_exit_descriptions_name_the_signal():
    assert exit_description(-9) == "killed by SIGKILL"
    assert exit_description(3) == "exit code 3"


def test_unknown_executor_and_a_ray_address_without_ray_are_refused(tmp_path):
    with pytest.raises(LancarError, match="unknown executor 'dask'; valid executors are local, ray"):
        make_executor("dask", 2, tmp_path)
    with pytest.raises(LancarError, match="--ray-address '10.0.0.1:6379' needs --executor ray"):
        make_executor("local", 2, tmp_path, ray_address="10.0.0.1:6379")
    assert not any(tmp_path.iterdir())


def test_run_refuses_a_bad_executor_in_one_line_and_writes_nothing(tmp_path, cli):
    result = cli("run", "--executor", "dask", "--preset", "smoke", "--out", str(tmp_path / "run"))
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "error: unknown executor 'dask'; valid executors are local, ray"
    ]
    assert not (tmp_path / "run").exists()


def test_the_ray_executor_without_ray_names_the_extra_to_install(tmp_path, monkeypatch):
    import importlib.util

    from lancar_bench.executors import ray_executor

    real_find_spec = importlib.util.find_spec
    monkeypatch.setattr(
        ray_executor.importlib.util,
        "find_spec",
        lambda name, *a: None if name == "ray" else real_find_spec(name, *a),
    )
    with pytest.raises(LancarError, match=r'--executor ray needs Ray: pip install "lancar-bench\[ray\]"'):
        make_executor("ray", 2, tmp_path)
    assert not any(tmp_path.iterdir())


def test_an_executor_that_fails_to_start_leaves_no_run_folder(tmp_path, monkeypatch):
    """A stand-in for a Ray that cannot start: ``ray.init`` raises, after the local setup ran."""
    ray = pytest.importorskip("ray")
    from lancar_bench.matrix import resolve_run_config
    from lancar_bench.runner import run_matrix

    def unreachable(*args, **kwargs):
        raise ConnectionError("timed out waiting for GCS")

    monkeypatch.setattr(ray, "init", unreachable)
    config = resolve_run_config("lancar-paper", "A", "none", "ars", episodes=1, preset="smoke")
    home = os.environ.get("HOME")
    with pytest.raises(ConnectionError, match="timed out"):
        run_matrix(config, tmp_path / "run", 1, executor="ray")
    assert not (tmp_path / "run").exists()  # no config.json, no session folder, no logs
    assert os.environ.get("HOME") == home  # the instance's environment is undone
    with pytest.raises(LancarError, match="cannot connect to the Ray cluster at '127.0.0.1:1'"):
        run_matrix(config, tmp_path / "run", 1, executor="ray", ray_address="127.0.0.1:1")
    assert not (tmp_path / "run").exists()
