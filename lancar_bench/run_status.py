"""Where a run stands, read from its folder only, so it is safe while the run goes on.

Done, failed and remaining agents and cells, an ETA from the recorded timings, and what the run cost.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from lancar_bench.layout import CONFIG_FILE
from lancar_bench.matrix import eval_cells, train_cells
from lancar_bench.run_lock import is_locked, lock_holder
from lancar_bench.store import RunStore, config_from_record
from lancar_bench.timing import curve_seconds


@dataclass(frozen=True)
class Progress:
    """Counts of one kind of task."""

    done: int
    failed: int
    remaining: int
    wall_seconds: float
    """Summed wall time of the done tasks that recorded one."""
    env_steps: int
    timed: int
    """How many of the done tasks recorded a timing."""
    curve_seconds: float = 0.0
    """Summed wall time the done agents spent walking their evaluation curves, beside ``wall_seconds``."""

    @property
    def mean_seconds(self) -> float | None:
        """Mean wall time of a timed task, its evaluation curve included."""
        return (self.wall_seconds + self.curve_seconds) / self.timed if self.timed else None

    @property
    def steps_per_second(self) -> float | None:
        """Env steps per wall second over the timed tasks."""
        return self.env_steps / self.wall_seconds if self.wall_seconds else None


@dataclass(frozen=True)
class RunStatus:
    """A run folder's state."""

    root: str
    running: bool
    holder: str | None
    workers: int
    executor: str
    agents: Progress
    cells: Progress
    eta_seconds: float | None
    """Remaining work over the workers, at the mean recorded times (None before any timing)."""
    failures: dict[str, str]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)


def _timing(path: Path, key: str | None = None) -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None  # missing, or being written: not counted
    return data.get(key) if key else data


def run_status(root: Path) -> RunStatus:
    """Read ``root`` and say what is done, failed and left, and when it should end."""
    store = RunStore(Path(root))
    record = store.read_record()
    config = config_from_record(record)
    failures = store.read_failures()
    agents, cells = train_cells(config), eval_cells(config)

    agent_times = [_timing(store.agent_dir(a) / CONFIG_FILE, "timing") for a in agents if store.agent_done(a)]
    cell_times = [_timing(store.cell_timing_path(c)) for c in cells if store.cell_done(c)]
    agent_progress = task_progress(
        agent_times, len(agents), sum(a.key in failures for a in agents if not store.agent_done(a))
    )
    cell_progress = task_progress(
        cell_times, len(cells), sum(c.key in failures for c in cells if not store.cell_done(c))
    )
    workers = int(record.get("workers", 1)) or 1
    eta = _eta(agent_progress, cell_progress, workers)
    running = is_locked(store.root)
    return RunStatus(
        root=str(store.root),
        running=running,
        holder=lock_holder(store.root) if running else None,
        workers=workers,
        executor=str(record.get("executor", "local")),
        agents=agent_progress,
        cells=cell_progress,
        eta_seconds=eta,
        failures=failures,
    )


def task_progress(times: list[dict[str, Any] | None], total: int, failed: int) -> Progress:
    """Counts and summed timings of ``total`` tasks from the timing records of the done ones.

    ``times`` holds one record per done task (None where it recorded none); an agent's record may
    nest its evaluation curve's timing under ``evaluation_curve``.
    """
    timed = [t for t in times if t and t.get("wall_seconds")]
    return Progress(
        done=len(times),
        failed=failed,
        remaining=total - len(times) - failed,
        wall_seconds=float(sum(t["wall_seconds"] for t in timed)),
        env_steps=int(sum(t.get("env_steps", 0) for t in timed)),
        timed=len(timed),
        curve_seconds=sum(curve_seconds(t) for t in timed),
    )


def _eta(agents: Progress, cells: Progress, workers: int) -> float | None:
    left = 0.0
    for progress in (agents, cells):
        if progress.remaining:
            if progress.mean_seconds is None:
                return None
            left += progress.remaining * progress.mean_seconds
    return left / workers


def duration(seconds: float | None) -> str:
    """``1 h 05 min``, ``4 min 10 s`` or ``12 s``; ``unknown`` for None."""
    if seconds is None:
        return "unknown"
    seconds = int(round(seconds))
    if seconds >= 3600:
        return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"
    if seconds >= 60:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds} s"


def status_lines(status: RunStatus) -> list[str]:
    """The plain-text report of ``lancar-bench status``."""
    state = f"running ({status.holder})" if status.running else "not running"
    lines = [f"{status.root}: {state}; {status.workers} workers ({status.executor})"]
    for name, progress in (("agents", status.agents), ("cells", status.cells)):
        mean = "" if progress.mean_seconds is None else f", {duration(progress.mean_seconds)} each"
        lines.append(
            f"{name}: {progress.done} done, {progress.failed} failed, {progress.remaining} remaining{mean}"
        )
    if status.agents.remaining or status.cells.remaining:
        lines.append(f"ETA: {duration(status.eta_seconds)} at {status.workers} workers")
    for key, error in sorted(status.failures.items()):
        lines.append(f"failed: {key}: {error}")
    return lines


def cost_line(root: Path) -> str:
    """What a run cost: core-hours and env steps/s of training and evaluation, where it ran."""
    status = run_status(root)
    record = RunStore(Path(root)).read_record()
    host = record.get("host") or {}
    parts = []
    for name, progress in (("agents", status.agents), ("cells", status.cells)):
        if progress.timed:
            rate = progress.steps_per_second
            curve_hours = progress.curve_seconds / 3600
            curves = f" + {curve_hours:.2f} on their evaluation curves" if progress.curve_seconds else ""
            parts.append(
                f"{progress.timed} {name} in {progress.wall_seconds / 3600:.2f} core-hours"
                + (f" ({rate:.0f} env steps/s)" if rate else "")
                + curves
            )
    if not parts:
        return "cost: no timings recorded (a run made before they were)"
    where = f"{status.workers} workers ({status.executor})"
    if host.get("cpu_count"):
        where += f" on a {host['cpu_count']}-CPU host"
    revision = record.get("git_revision", "unknown")
    return f"cost: {', '.join(parts)}; {where}; git {revision[:12]}"
