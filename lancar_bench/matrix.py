"""The benchmark matrix: case × method × backbone × seed, expanded into cells.

A run trains one agent per (method, backbone, seed) and evaluates it on every case. The settings
that decide the numbers form the run's configuration; its hash guards ``--resume`` against mixing
results made differently.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

from lancar_bench.errors import LancarError
from lancar_bench.presets import check_curve_points, check_preset
from lancar_bench.registry import load_scenario, resolve
from lancar_bench.seeds import EVALUATION_SEED_BASE

DEFAULT_METHODS = ("none", "indexing", "embedding", "oracle")
DEFAULT_BACKBONES = ("ars", "sac", "td3", "ppo")


@dataclass(frozen=True)
class RunConfig:
    """Everything that decides a run's numbers (not where it is written or how many workers)."""

    scenario: str = "lancar-paper"
    cases: tuple[str, ...] = ()
    methods: tuple[str, ...] = DEFAULT_METHODS
    backbones: tuple[str, ...] = DEFAULT_BACKBONES
    seeds: tuple[int, ...] = (0,)
    episodes: int = 16
    preset: str = "quick"
    translator: str = "lexicon"
    train_steps: dict[str, int] = field(default_factory=dict)
    episode_steps: int = 0
    evaluation_seed_base: int = EVALUATION_SEED_BASE
    curve_points: int | None = None
    """Evaluation-curve points per agent; None: the preset's."""

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form (``curve_points`` only when set, so runs made before it keep their hash)."""
        data = asdict(self)
        if self.curve_points is None:
            del data["curve_points"]
        data["cases"], data["methods"] = list(self.cases), list(self.methods)
        data["backbones"], data["seeds"] = list(self.backbones), list(self.seeds)
        return data

    @property
    def config_hash(self) -> str:
        """SHA-256 (16 hex digits) of the canonical JSON of :meth:`as_dict`."""
        text = json.dumps(self.as_dict(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def differences(self, other: RunConfig) -> list[str]:
        """Human-readable settings that differ from ``other``."""
        mine, theirs = self.as_dict(), other.as_dict()
        return [
            f"{key}: {theirs.get(key)!r} (saved) vs {mine.get(key)!r} (now)"
            for key in mine
            if mine[key] != theirs.get(key)
        ]


@dataclass(frozen=True)
class TrainCell:
    """One agent to train."""

    method: str
    backbone: str
    seed: int

    @property
    def key(self) -> str:
        """Folder name under ``agents/``."""
        return f"{self.method}__{self.backbone}__s{self.seed}"

    @classmethod
    def from_key(cls, key: str) -> TrainCell | None:
        """The agent a folder name under ``agents/`` names, or None for another name."""
        parts = key.split("__")
        if len(parts) != 3 or not parts[2].startswith("s") or not parts[2][1:].isdigit():
            return None
        return cls(parts[0], parts[1], int(parts[2][1:]))


@dataclass(frozen=True)
class EvalCell:
    """One agent evaluated on one case."""

    case: str
    method: str
    backbone: str
    seed: int

    @property
    def agent(self) -> TrainCell:
        """The agent this cell evaluates."""
        return TrainCell(self.method, self.backbone, self.seed)

    @property
    def key(self) -> str:
        """File stem under ``cells/``."""
        return f"{self.case}__{self.method}__{self.backbone}__s{self.seed}"


def split_names(value: str | Sequence[str] | None) -> list[str]:
    """``"A,B, C"`` -> ``["A", "B", "C"]`` (empty items dropped)."""
    if value is None:
        return []
    items = value.split(",") if isinstance(value, str) else list(value)
    return [item.strip() for item in items if item.strip()]


def resolve_run_config(
    scenario: str = "lancar-paper",
    cases: str | Sequence[str] | None = None,
    methods: str | Sequence[str] | None = None,
    backbones: str | Sequence[str] | None = None,
    seeds: int = 1,
    episodes: int = 16,
    preset: str = "quick",
    translator: str = "lexicon",
    train_steps: int | None = None,
    episode_steps: int | None = None,
    curve_points: int | None = None,
) -> RunConfig:
    """Validate every name against the registry and the scenario; fill the defaults."""
    pack = load_scenario(scenario)
    chosen_cases = split_names(cases) or [case.id for case in pack.cases]
    for case_id in chosen_cases:
        pack.case(case_id)
    chosen_methods = split_names(methods) or list(DEFAULT_METHODS)
    chosen_backbones = split_names(backbones) or list(DEFAULT_BACKBONES)
    for name in chosen_methods:
        resolve("encoders", name)
    for name in chosen_backbones:
        resolve("backbones", name)
    resolve("translators", translator)
    table = check_preset(preset)
    for label, values in (("case", chosen_cases), ("method", chosen_methods), ("backbone", chosen_backbones)):
        duplicates = sorted({v for v in values if values.count(v) > 1})
        if duplicates:
            raise LancarError(f"{label} {', '.join(duplicates)} given more than once")
    if seeds < 1 or episodes < 1:
        raise LancarError(f"--seeds and --episodes must be at least 1, got {seeds} and {episodes}")
    limit = int(episode_steps) if episode_steps else int(table["episode_steps"])
    steps = {b: int(train_steps) for b in chosen_backbones} if train_steps else {}
    return RunConfig(
        scenario=scenario,
        cases=tuple(chosen_cases),
        methods=tuple(chosen_methods),
        backbones=tuple(chosen_backbones),
        seeds=tuple(range(seeds)),
        episodes=int(episodes),
        preset=preset,
        translator=translator,
        train_steps=steps,
        episode_steps=limit,
        curve_points=None if curve_points is None else check_curve_points(int(curve_points)),
    )


def train_cells(config: RunConfig) -> list[TrainCell]:
    """Every agent of the run, in matrix order."""
    return [TrainCell(m, b, s) for m in config.methods for b in config.backbones for s in config.seeds]


def eval_cells(config: RunConfig) -> list[EvalCell]:
    """Every (agent, case) of the run, in matrix order."""
    return [EvalCell(c, a.method, a.backbone, a.seed) for a in train_cells(config) for c in config.cases]
