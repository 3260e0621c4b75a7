"""The local executor: each task in its own worker process, at most ``workers`` at a time.

A process per task (forked from a forkserver that has imported lancar-bench, SB3 and PyBullet
once) costs little next to a cell, and it makes faults exact: a task whose process dies without
answering is known to be the one that died, so it alone is retried. Workers die with the parent
(``PR_SET_PDEATHSIG`` on Linux), so a killed run leaves no orphan.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import signal
import sys
import traceback
from multiprocessing.connection import Connection, wait
from typing import Any

from lancar_bench.executors.base import Executor, Finished, Task, TaskQueue

PR_SET_PDEATHSIG = 1
# Imported once by the forkserver, so that each task starts with them loaded (torch alone is ~1 s).
PRELOAD = [
    "lancar_bench.runner",
    "lancar_bench.training",
    "lancar_bench.evaluation",
    "lancar_bench.envs.quadruped",
    "torch",
    "stable_baselines3",
    "sb3_contrib",
]


def die_with_parent() -> None:
    """On Linux, have the kernel kill this process when its parent dies."""
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        except OSError:
            pass


def _worker(connection: Connection, function: Any, args: tuple[Any, ...]) -> None:
    die_with_parent()
    try:
        answer = ("ok", function(*args))
    except BaseException as error:  # noqa: BLE001 - everything is reported to the parent
        traceback.print_exc()
        answer = ("error", f"{type(error).__name__}: {error}")
    connection.send(answer)
    connection.close()


def exit_description(code: int | None) -> str:
    """``killed by SIGKILL`` or ``exit code 3``."""
    if code is not None and code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit code {code}"


class LocalExecutor(Executor):
    """Worker processes on this machine (the default)."""

    name = "local"

    def __init__(self, workers: int) -> None:
        self.workers = max(1, int(workers))
        self.context = multiprocessing.get_context("forkserver")
        self.context.set_forkserver_preload(PRELOAD)
        self.queue = TaskQueue()
        self.running: dict[Connection, tuple[Task, Any]] = {}

    @property
    def pending(self) -> int:
        """Tasks queued or running."""
        return len(self.queue) + len(self.running)

    def submit(self, task: Task) -> None:
        """Queue ``task``; it starts when a worker is free (the costliest waiting task first)."""
        self.queue.push(task)

    def _launch(self) -> None:
        while self.queue and len(self.running) < self.workers:
            task = self.queue.pop()
            receiver, sender = self.context.Pipe(duplex=False)
            process = self.context.Process(
                target=_worker, args=(sender, task.function, task.args), name=f"lancar-bench {task.key}"
            )
            process.start()
            sender.close()
            self.running[receiver] = (task, process)

    def wait(self) -> list[Finished]:
        """Start what fits, then block until some task answers or its process ends."""
        self._launch()
        if not self.running:
            return []
        ready = wait(list(self.running))
        finished = []
        for receiver in ready:
            task, process = self.running.pop(receiver)
            try:
                status, payload = receiver.recv()
            except (EOFError, OSError):  # the process ended without answering
                status, payload = "died", None
            finally:
                receiver.close()
            process.join()
            if status == "ok":
                finished.append(Finished(task, value=payload))
            elif status == "error":
                finished.append(Finished(task, error=payload))
            else:
                reason = f"worker died ({exit_description(process.exitcode)})"
                finished.append(Finished(task, error=reason, worker_died=True))
        return finished

    def stop(self) -> None:
        """Kill the workers still running."""
        for receiver, (_, process) in list(self.running.items()):
            process.kill()
            process.join()
            receiver.close()
        self.running.clear()
        self.queue.clear()
