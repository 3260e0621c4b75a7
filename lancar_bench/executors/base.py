"""The executor interface: submit tasks, wait for some to finish, tell a dead worker from an error."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Task:
    """A call to run somewhere: ``function(*args)``; ``function`` is module-level (picklable)."""

    key: str
    function: Callable[..., Any]
    args: tuple[Any, ...] = ()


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
