"""Where the matrix's tasks run: ``local`` (a process per task, the default) or ``ray``."""

from __future__ import annotations

from pathlib import Path

from lancar_bench.errors import LancarError
from lancar_bench.executors.base import Executor, Finished, Task

EXECUTORS = ("local", "ray")

__all__ = ["EXECUTORS", "Executor", "Finished", "Task", "check_executor", "make_executor"]


def check_executor(name: str, ray_address: str | None = None) -> None:
    """Refuse an unknown executor, a Ray address without Ray, or Ray not installed (naming the fix)."""
    if name not in EXECUTORS:
        raise LancarError(f"unknown executor {name!r}; valid executors are {', '.join(EXECUTORS)}")
    if ray_address is not None and name != "ray":
        raise LancarError(f"--ray-address {ray_address!r} needs --executor ray (got --executor {name})")
    if name == "ray":
        from lancar_bench.executors.ray_executor import check_ray_installed  # Ray is an extra

        check_ray_installed()


def make_executor(name: str, workers: int, run_folder: Path, ray_address: str | None = None) -> Executor:
    """The executor ``name`` for ``workers`` parallel tasks (checked by :func:`check_executor`)."""
    check_executor(name, ray_address)
    if name == "local":
        from lancar_bench.executors.local import LocalExecutor  # each executor on its own use

        return LocalExecutor(workers)
    from lancar_bench.executors.ray_executor import RayExecutor

    return RayExecutor(workers, run_folder, address=ray_address)
