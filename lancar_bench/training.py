"""Training: domain randomisation over a scenario pack's training terrains, one agent per call.

Every training episode walks one of the pack's training terrains, and the context wrapper
attaches that terrain's context for the chosen method (encoder). What a trained agent leaves in
its folder: ``model.zip``, ``normaliser.json`` (observation statistics, when used),
``training_curve.csv`` (step, episodes, mean episode reward, wall seconds),
``evaluation_curve.csv`` (the policy itself at evenly spaced points, when ``curve_points`` asks
for it; :mod:`lancar_bench.evaluation_curve`) and ``config.json``
(the resolved configuration). The folder is written under a temporary name and renamed when
complete, so a killed run never leaves a half-written agent.
"""

from __future__ import annotations

import csv
import json
import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym

from lancar_bench.atomic import atomic_folder
from lancar_bench.backbones.base import merge_hyperparameters
from lancar_bench.encoders.wrapper import make_context_env
from lancar_bench.errors import LancarError
from lancar_bench.evaluation_curve import EvaluationCurve, write_evaluation_curve
from lancar_bench.layout import CONFIG_FILE, CURVE_FILE, EVALUATION_CURVE_FILE
from lancar_bench.presets import check_curve_points, check_preset
from lancar_bench.provenance import package_versions
from lancar_bench.registry import load_plugin, load_scenario, resolve
from lancar_bench.timing import timing_record

CURVE_COLUMNS = ("step", "episodes", "mean_episode_reward", "wall_seconds")


RETIRED_HYPERPARAMETERS = frozenset({"algorithm"})
"""Keys agents saved before 2026-12-15 may hold that no backbone table has any more (ignored on load)."""


@dataclass(frozen=True)
class TrainingConfig:
    """Everything that decides a trained agent; saved as ``config.json``."""

    backbone: str
    method: str
    scenario: str = "lancar-paper"
    preset: str = "quick"
    seed: int = 0
    train_steps: int = 0
    episode_steps: int = 0
    n_envs: int = 1
    curve_points: int = 0
    """Points of the evaluation curve (0: none); see :mod:`lancar_bench.evaluation_curve`."""
    hyperparameters: dict[str, Any] = field(default_factory=dict)
    encoder_options: dict[str, Any] = field(default_factory=dict)
    env_options: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)


def resolve_config(
    backbone: str,
    method: str,
    preset: str = "quick",
    seed: int = 0,
    scenario: str = "lancar-paper",
    train_steps: int | None = None,
    episode_steps: int | None = None,
    n_envs: int | None = None,
    hyperparameters: Mapping[str, Any] | None = None,
    encoder_options: Mapping[str, Any] | None = None,
    env_options: Mapping[str, Any] | None = None,
    curve_points: int | None = None,
) -> TrainingConfig:
    """Check every name and merge backbone defaults, the preset and explicit overrides.

    ``curve_points``: the evaluation curve's points (None: the preset's ``curve_points``, 0: none).
    """
    table = check_preset(preset)
    resolve("encoders", method)
    backbone_class = load_plugin("backbones", backbone)
    load_scenario(scenario)
    budget = table.get(backbone) or backbone_class.preset_budget(preset)
    if not budget and train_steps is None:
        raise LancarError(
            f"preset {preset!r} sets no budget for backbone {backbone!r}; give --train-steps, or add "
            f"[{preset}.{backbone}] to presets.toml or [presets.{preset}] to the backbone's TOML"
        )
    hp = merge_hyperparameters(
        backbone_class.default_hyperparameters(), budget.get("hyperparameters", {}), f"preset {preset}"
    )
    hp = merge_hyperparameters(hp, hyperparameters or {}, "--hp")
    backbone_class.check_hyperparameters(hp)
    steps = int(train_steps if train_steps is not None else budget.get("train_steps", 0))
    limit = int(episode_steps if episode_steps is not None else table["episode_steps"])
    workers = int(n_envs if n_envs is not None else budget.get("n_envs", 1))
    for name, value in (("train steps", steps), ("episode steps", limit), ("n_envs", workers)):
        if value < 1:
            raise LancarError(f"{name} must be at least 1, got {value}")
    points = check_curve_points(int(table.get("curve_points", 0) if curve_points is None else curve_points))
    return TrainingConfig(
        backbone=backbone,
        method=method,
        scenario=scenario,
        preset=preset,
        seed=int(seed),
        train_steps=steps,
        episode_steps=limit,
        n_envs=workers,
        curve_points=points,
        hyperparameters=hp,
        encoder_options=dict(encoder_options or {}),
        env_options=dict(env_options or {}),
    )


class TrainingEnvFactory:
    """Picklable ``make_env(rank)``: builds the context-wrapped, Monitor-wrapped training env.

    It runs inside worker processes too, so it carries names, not objects.
    """

    def __init__(self, config: TrainingConfig, selector: str, phase: str = "train") -> None:
        self.scenario, self.method = config.scenario, config.method
        self.episode_steps, self.selector, self.phase = config.episode_steps, selector, phase
        self.encoder_options = dict(config.encoder_options)
        self.env_options = dict(config.env_options)

    def __call__(self, rank: int):
        """A no-argument builder of the env for worker ``rank``."""

        def build() -> gym.Env:
            from stable_baselines3.common.monitor import Monitor

            pack = load_scenario(self.scenario)
            env = make_context_env(
                pack,
                self.method,
                pack.training,
                self.phase,
                self.episode_steps,
                self.encoder_options,
                self.env_options,
                self.selector,
            )
            return Monitor(env)

        return build


def write_curve(path: Path, rows: list[Any]) -> None:
    """The training curve as CSV."""
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(CURVE_COLUMNS)
        for row in rows:
            writer.writerow([*curve_cells(row), f"{row.wall_seconds:.3f}"])


def curve_cells(row: Any) -> tuple[str, str, str]:
    """``step, episodes, mean_episode_reward`` of a training-curve row, as the CSV holds them."""
    reward = "" if row.mean_episode_reward is None else f"{row.mean_episode_reward:.6g}"
    return (str(row.steps), str(row.episodes), reward)


def build_backbone(config: TrainingConfig) -> Any:
    """An untrained backbone with the config's hyper-parameters."""
    return load_plugin("backbones", config.backbone)(config.hyperparameters)


def check_tensorboard() -> None:
    """Refuse ``--tensorboard`` without the TensorBoard package, naming the extra to install."""
    from importlib.util import find_spec

    if find_spec("tensorboard") is None:
        raise LancarError('--tensorboard needs TensorBoard: pip install "lancar-bench[tensorboard]"')


def train(
    config: TrainingConfig,
    out: Path,
    on_progress: Any = None,
    log_every: int | None = None,
    tensorboard: Path | None = None,
) -> Path:
    """Train one agent and write its folder ``out``; return ``out``.

    ``out`` must not exist yet (nothing is overwritten); it appears complete or not at all.
    ``tensorboard``: a folder for the backbone's TensorBoard logs, one run named like ``out``
    (SB3 backbones write them; a backbone without TensorBoard support ignores it).
    """
    out = Path(out)
    if out.exists():
        raise LancarError(f"output folder {str(out)!r} already exists; choose a new --out")
    backbone = build_backbone(config)
    curve = EvaluationCurve(config) if config.curve_points else None
    backbone.checkpoints = curve
    if tensorboard is not None:
        check_tensorboard()
        backbone.tensorboard_run = Path(tensorboard) / out.name
    try:
        with atomic_folder(out) as partial:
            start = time.perf_counter()
            backbone.build(TrainingEnvFactory(config, backbone.terrain_selector), config.n_envs, config.seed)
            every = log_every or max(config.train_steps // 100, config.episode_steps)
            backbone.learn(config.train_steps, on_progress=on_progress, log_every=every)
            seconds = time.perf_counter() - start
            backbone.save(partial)
            write_curve(partial / CURVE_FILE, backbone.curve)
            steps = backbone.curve[-1].steps if backbone.curve else config.train_steps
            timing = timing_record(seconds - (curve.seconds if curve else 0.0), steps)
            if curve is not None:
                curve.finish(steps, backbone.predict)
                write_evaluation_curve(partial / EVALUATION_CURVE_FILE, curve.points)
                timing["evaluation_curve"] = timing_record(curve.seconds, curve.env_steps)
            record = {
                "config": config.as_dict(),
                "versions": package_versions(),
                "timing": timing,
                "files": sorted(p.name for p in partial.iterdir()) + [CONFIG_FILE],
            }
            (partial / CONFIG_FILE).write_text(json.dumps(record, indent=2))
    finally:
        backbone.close()
        if curve is not None:
            curve.close()
    return out


def load_agent(folder: Path) -> tuple[Any, TrainingConfig]:
    """A trained agent's backbone (ready to predict) and its config."""
    folder = Path(folder)
    try:
        record = json.loads((folder / CONFIG_FILE).read_text())
    except FileNotFoundError:
        raise LancarError(f"{folder}: no {CONFIG_FILE}; not a trained agent folder") from None
    saved = dict(record["config"])
    saved["hyperparameters"] = {
        k: v for k, v in saved.get("hyperparameters", {}).items() if k not in RETIRED_HYPERPARAMETERS
    }
    config = TrainingConfig(**saved)

    backbone = load_plugin("backbones", config.backbone).load(folder, config.hyperparameters)
    return backbone, config
