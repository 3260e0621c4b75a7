"""What the files of a run folder and of an agent folder are called, and the row of ``episodes.csv``."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from lancar_bench.terrain import PROPERTY_NAMES

CONFIG_FILE = "config.json"
"""A run's record (configuration, provenance), and each agent's (its training configuration, timing)."""
EPISODES_FILE = "episodes.csv"
EPISODES_PARQUET = "episodes.parquet"
FAILED_FILE = "failed.json"
LOCK_FILE = ".lock"
AGENTS_DIR = "agents"
CELLS_DIR = "cells"
TIMING_SUFFIX = ".timing.json"
CURVE_FILE = "training_curve.csv"
EVALUATION_CURVE_FILE = "evaluation_curve.csv"
"""The policy itself evaluated at points of its training (:mod:`lancar_bench.evaluation_curve`)."""
TRANSLATIONS_FILE = "translations.json"
"""Every sentence a run's policies can be told, translated once by the run's translator."""


def level_column(prop: str) -> str:
    """The ``episodes.csv`` column of the level the policy was told for ``prop``."""
    return f"level_{prop}"


@dataclass(frozen=True)
class EpisodeRow:
    """One evaluation episode as ``episodes.csv`` holds it (``levels`` become ``level_<property>``)."""

    run_id: str
    scenario: str
    case: str
    context_level: str
    method: str
    backbone: str
    seed: int
    episode: int
    eval_seed: int
    reward: float
    distance: float
    steps: int
    fell: bool
    translator: str
    levels: Mapping[str, str | None]
    config_hash: str
    segment_distance: str = ""
    """Metres walked on each stretch of ground, as a JSON list ("[1.5, 0.62]"; one entry when the
    ground does not change)."""
    fell_segment: int | str = ""
    """The stretch the robot fell on (0 for the first), or "" when it did not fall."""

    def as_row(self) -> dict[str, Any]:
        """The row, its keys in :data:`EPISODE_COLUMNS` order ("" for a level the policy was not told)."""
        row: dict[str, Any] = {}
        for spec in fields(self):
            if spec.name == "levels":
                row.update({level_column(p): self.levels.get(p) or "" for p in PROPERTY_NAMES})
            else:
                row[spec.name] = getattr(self, spec.name)
        return row


EPISODE_COLUMNS: tuple[str, ...] = tuple(
    column
    for spec in fields(EpisodeRow)
    for column in ([level_column(p) for p in PROPERTY_NAMES] if spec.name == "levels" else [spec.name])
)
"""The columns of ``episodes.csv`` and of every cell file, in order."""
