"""How commands show progress: Rich bars on a terminal (`train`, `run`), plain lines in a log (`run`)."""

from __future__ import annotations

import time
from pathlib import Path
from types import TracebackType

from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

from lancar_bench.errors import LancarError
from lancar_bench.run_status import duration, run_status

TASK_EVENTS = {"train": "trained", "eval": "evaluated", "failed": "failed", "retry": "retrying"}


def progress_bar(console: Console, field: str) -> Progress:
    """A bar with a description, done/total, one text field and the time remaining."""
    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn(field),
        TimeRemainingColumn(),
    )
    return Progress(*columns, console=console)


class TerminalProgress:
    """A Rich progress bar over the run's tasks (for a terminal)."""

    def __init__(self, console: Console) -> None:
        self.progress = progress_bar(console, "{task.fields[cell]}")
        self.task = self.progress.add_task("cells", total=None, cell="")

    def __enter__(self) -> TerminalProgress:
        self.progress.__enter__()
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None
    ) -> None:
        self.progress.__exit__(kind, error, trace)

    def update(self, event: str, done: int, total: int, cell: str, seconds: float | None) -> None:
        """The runner's progress hook."""
        self.progress.update(self.task, completed=done, total=total, cell=escape(f"{event} {cell}".strip()))


class LogProgress:
    """One plain line per finished task (what, how long, done/total, ETA): for nohup, CI, clusters.

    The ETA is :func:`~lancar_bench.run_status.run_status`'s, read from the run folder: the
    remaining agents and cells at the mean recorded time of each kind, over the workers.
    """

    def __init__(self, console: Console, root: Path) -> None:
        self.console, self.root = console, Path(root)
        self.start = time.perf_counter()

    def __enter__(self) -> LogProgress:
        return self

    def __exit__(self, *exc_info: object) -> None:
        return None

    def update(self, event: str, done: int, total: int, cell: str, seconds: float | None) -> None:
        """The runner's progress hook: print a line for every finished, failed or retried task."""
        elapsed = duration(time.perf_counter() - self.start)
        if event == "start":
            self._say(f"[{done}/{total}] started; {total} tasks to run")
            return
        took = f" in {duration(seconds)}" if seconds is not None else ""
        self._say(
            f"[{done}/{total}] {TASK_EVENTS.get(event, event)} {cell}{took}; "
            f"elapsed {elapsed}, ETA {self._eta()}"
        )

    def _eta(self) -> str:
        try:
            return duration(run_status(self.root).eta_seconds)
        except (LancarError, OSError, ValueError):
            return "unknown"

    def _say(self, line: str) -> None:
        self.console.print(line, markup=False, highlight=False, soft_wrap=True)
        self.console.file.flush()
