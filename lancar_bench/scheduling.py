"""How long the matrix's tasks will take, roughly: executors start the longest waiting task first.

Longest-processing-time-first keeps every worker busy to the end of a run: SAC and TD3 trainings
(a gradient step per env step) start before ARS's, and short evaluation cells fill the gaps. A
trained agent's cells are queued the moment it is trained, so partial tables appear while later
trainings still run.
"""

from __future__ import annotations

import tomllib
from functools import cache
from importlib import resources
from typing import Any


@cache
def throughput() -> dict[str, Any]:
    """The measured steps per second of ``throughput.toml``."""
    return tomllib.loads((resources.files("lancar_bench") / "throughput.toml").read_text())


def training_seconds(backbone: str, train_steps: int) -> float:
    """Estimated wall seconds to train ``backbone`` for ``train_steps`` env steps on one core."""
    rates = throughput()["training"]
    return train_steps / float(rates.get(backbone, min(rates.values())))


def evaluation_seconds(episodes: int, episode_steps: int) -> float:
    """Estimated wall seconds of an evaluation cell (at most ``episodes`` x ``episode_steps`` steps)."""
    return episodes * episode_steps / float(throughput()["evaluation"]["steps_per_second"])
