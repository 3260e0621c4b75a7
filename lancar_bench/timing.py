"""How long a piece of work took, and where: the timing records of agents, cells and runs."""

from __future__ import annotations

import os
import socket
from typing import Any


def host_description() -> dict[str, Any]:
    """The machine a piece of work ran on: its name and CPU count."""
    return {"name": socket.gethostname(), "cpu_count": os.cpu_count()}


def timing_record(seconds: float, env_steps: int) -> dict[str, Any]:
    """``wall_seconds, env_steps, steps_per_second, host`` of work that ran ``seconds`` here."""
    return {
        "wall_seconds": round(seconds, 3),
        "env_steps": int(env_steps),
        "steps_per_second": round(env_steps / seconds, 1) if seconds > 0 else None,
        "host": host_description(),
    }


def curve_seconds(timing: dict[str, Any]) -> float:
    """Seconds an agent's timing record spent on its evaluation curve (0 without one)."""
    return float((timing.get("evaluation_curve") or {}).get("wall_seconds") or 0.0)


def task_seconds(timing: dict[str, Any]) -> float | None:
    """How long a task took in all: its wall time and, for an agent, its evaluation curve's."""
    seconds = timing.get("wall_seconds")
    return None if seconds is None else float(seconds) + curve_seconds(timing)
