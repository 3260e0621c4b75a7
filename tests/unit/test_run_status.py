"""What ``status`` and the cost line make of the timing records of done tasks."""

import pytest

from lancar_bench.run_status import task_progress
from lancar_bench.timing import curve_seconds, task_seconds


def test_an_agents_evaluation_curve_counts_in_its_time_but_not_in_its_training_rate():
    with_curve = {"wall_seconds": 100.0, "env_steps": 1000, "evaluation_curve": {"wall_seconds": 20.0}}
    without = {"wall_seconds": 60.0, "env_steps": 1000}
    progress = task_progress([with_curve, without, None], total=5, failed=1)
    assert (progress.done, progress.failed, progress.remaining, progress.timed) == (3, 1, 1, 2)
    assert progress.wall_seconds == 160.0 and progress.curve_seconds == 20.0
    assert progress.mean_seconds == pytest.approx(90.0)  # (160 + 20) / 2: what the ETA multiplies
    assert progress.steps_per_second == pytest.approx(2000 / 160)  # the training's own rate


def test_a_tasks_seconds_include_its_curve_and_a_task_without_a_timing_has_none():
    assert task_seconds({"wall_seconds": 3.5, "evaluation_curve": {"wall_seconds": 1.5}}) == 5.0
    assert task_seconds({"wall_seconds": 3.5}) == 3.5 and curve_seconds({"wall_seconds": 3.5}) == 0.0
    assert task_seconds({}) is None
    assert task_progress([], total=2, failed=0).mean_seconds is None
