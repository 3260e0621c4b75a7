"""The executor interface: submit tasks, wait for some to finish, tell a dead worker from an error."""

from __future__ import annotations

import heapq
import itertools
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Task:
    """A call to run somewhere: ``function(*args)``; ``function`` is module-level (picklable).

    ``cost``: the estimated seconds it takes (:mod:`lancar_bench.scheduling`); executors start the
    costliest waiting task first.
    """

    key: str
    function: Callable[..., Any]
    args: tuple[Any, ...] = ()
    cost: float = 0.0


class TaskQueue:
    """Tasks waiting for a worker: the costliest first, equal costs in the order they came."""

    def __init__(self) -> None:
        self._heap: list[tuple[float, int, Task]] = []
        self._order = itertools.count()

    def __len__(self) -> int:
        return len(self._heap)

    def push(self, task: Task) -> None:
        """Add ``task``."""
        heapq.heappush(self._heap, (-task.cost, next(self._order), task))

    def pop(self) -> Task:
        """Remove and return the costliest task."""
        return heapq.heappop(self._heap)[2]

    def clear(self) -> None:
        """Drop every waiting task."""
        self._heap.clear()


@dataclass(frozen=True)
class Finished:
    """A task that ended: its value, or its error; ``worker_died`` when no answer came back."""

    task: Task
    value: Any = None
    error: str | None = None
    worker_died: bool = False

    @property
    def ok(self) -> bool:
        """Whether the task returned."""
        return self.error is None


class Executor(ABC):
    """Runs tasks in parallel. Use as a context manager: it starts and stops its workers."""

    name: str = "executor"

    def __enter__(self) -> Executor:
        try:
            self.start()
        except BaseException:
            self.stop()  # a half-started executor releases what it took
            raise
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.stop()

    def start(self) -> None:  # noqa: B027 - optional hook
        """Acquire workers (a cluster connection, a local instance)."""

    def stop(self) -> None:  # noqa: B027 - optional hook
        """Release workers; tasks still running are abandoned."""

    def share(self, value: Any) -> Any:
        """A handle to pass ``value`` to many tasks (Ray stores it once); locally the value itself."""
        return value

    @abstractmethod
    def submit(self, task: Task) -> None:
        """Queue ``task``."""

    @abstractmethod
    def wait(self) -> list[Finished]:
        """Block until at least one queued task has ended; return those that have."""

    @property
    @abstractmethod
    def pending(self) -> int:
        """Tasks queued or running."""
