"""The backbone interface: build from envs, config and seed; learn; predict; save; load."""

from __future__ import annotations

import tomllib
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, ClassVar, Protocol

import gymnasium as gym
import numpy as np

from lancar_bench.errors import LancarError

EnvFactory = Callable[[int], Callable[[], gym.Env]]
"""``make_env(rank)`` returns a no-argument function that builds one (Monitor-wrapped) env."""


@dataclass(frozen=True)
class TrainingProgress:
    """One point of a training curve."""

    steps: int
    episodes: int
    mean_episode_reward: float | None
    wall_seconds: float


ProgressCallback = Callable[[TrainingProgress], None]

Actor = Callable[[np.ndarray], np.ndarray]
"""A policy as a function of one raw observation."""


class CheckpointListener(Protocol):
    """What :meth:`Backbone.offer_checkpoint` hands the current policy to (the evaluation curve)."""

    def offer(self, steps: int, current_actor: Callable[[], Actor]) -> None:
        """Evaluate ``current_actor()`` if a point is due at ``steps``."""


PRESETS_KEY = "presets"
"""The table of a backbone's TOML that holds its own budgets per preset (plugins use it)."""


def backbone_table(package: str, name: str) -> dict[str, Any]:
    """The data file ``<name>.toml`` shipped in ``package`` (hyper-parameters, maybe ``[presets]``)."""
    entry = resources.files(package) / f"{name}.toml"
    return tomllib.loads(entry.read_text())


def default_hyperparameters(name: str, package: str = "lancar_bench.backbones") -> dict[str, Any]:
    """The hyper-parameters of ``<package>/<name>.toml``, without its ``[presets]`` table."""
    table = backbone_table(package, name)
    table.pop(PRESETS_KEY, None)
    return table


def merge_hyperparameters(
    defaults: Mapping[str, Any], overrides: Mapping[str, Any], source: str
) -> dict[str, Any]:
    """Defaults updated by overrides; an unknown key names the valid ones."""
    unknown = sorted(set(overrides) - set(defaults))
    if unknown:
        raise LancarError(
            f"{source}: unknown hyper-parameter {', '.join(map(repr, unknown))}; "
            f"valid ones are {', '.join(sorted(defaults))}"
        )
    merged = dict(defaults)
    for key, value in overrides.items():
        default = defaults[key]
        if isinstance(default, bool) and not isinstance(value, bool):
            raise LancarError(f"{source}: {key} must be true or false, got {value!r}")
        if isinstance(default, (int, float)) and not isinstance(default, bool):
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise LancarError(f"{source}: {key} must be a number, got {value!r}")
            value = type(default)(value) if isinstance(default, float) or float(value).is_integer() else value
        merged[key] = value
    return merged


class Backbone(ABC):
    """An RL algorithm behind one small interface, registered under ``lancar_bench.backbones``.

    The runner calls, in order: ``Backbone(hyperparameters)``, :meth:`build`, :meth:`learn`,
    :meth:`save`; evaluation uses :meth:`load` and :meth:`predict`. ``predict`` takes raw
    observations: a backbone that normalises observations does so itself.
    """

    name: ClassVar[str] = "backbone"
    label: ClassVar[str] = ""
    """The backbone's name in tables and figures ("": the registry name in capitals)."""
    order: ClassVar[int] = 100
    """Where the backbone stands among the rows of a table (the built-ins are 0 to 3)."""
    data_package: ClassVar[str] = "lancar_bench.backbones"
    """The package holding ``<name>.toml``; a plugin names its own."""

    def __init__(self, hyperparameters: Mapping[str, Any] | None = None) -> None:
        self.hyperparameters = merge_hyperparameters(
            self.default_hyperparameters(), hyperparameters or {}, source=f"backbone {self.name}"
        )
        self.curve: list[TrainingProgress] = []
        """The training curve :meth:`learn` records (written as ``training_curve.csv``)."""
        self.checkpoints: CheckpointListener | None = None
        """The evaluation curve, set before :meth:`learn` when the training asks for one; see
        :meth:`offer_checkpoint`."""
        self.tensorboard_run: Path | None = None
        """A folder for this training's TensorBoard run, set before :meth:`build` when the user asks
        for one (``--tensorboard``); a backbone without TensorBoard support ignores it."""

    @classmethod
    def default_hyperparameters(cls) -> dict[str, Any]:
        """This backbone's hyper-parameter table (data, overridable)."""
        return default_hyperparameters(cls.name, cls.data_package)

    @classmethod
    def preset_budget(cls, preset: str) -> dict[str, Any]:
        """This backbone's own budget for ``preset`` (``[presets.<preset>]`` of its TOML), or {}.

        ``presets.toml`` of the core wins where it names the backbone; a plugin backbone brings its
        budgets here (``train_steps``, ``n_envs``, ``hyperparameters``).
        """
        return dict(backbone_table(cls.data_package, cls.name).get(PRESETS_KEY, {}).get(preset, {}))

    @classmethod  # noqa: B027 - an optional hook
    def check_hyperparameters(cls, hyperparameters: Mapping[str, Any]) -> None:
        """Raise :class:`LancarError` naming a value this backbone cannot use.

        Called when a training is configured; types are checked by :func:`merge_hyperparameters`.
        """

    @property
    def terrain_selector(self) -> str:
        """How training episodes pick a terrain ("random" or "cycle")."""
        return str(self.hyperparameters.get("terrain_selector", "random"))

    @abstractmethod
    def build(self, make_env: EnvFactory, n_envs: int, seed: int) -> None:
        """Create the model on ``n_envs`` envs (processes where the algorithm can use them)."""

    @abstractmethod
    def learn(
        self, total_steps: int, on_progress: ProgressCallback | None = None, log_every: int = 1000
    ) -> None:
        """Train for ``total_steps`` env steps, reporting progress about every ``log_every`` steps."""

    @abstractmethod
    def predict(self, observation: np.ndarray, deterministic: bool = True) -> np.ndarray:
        """The action for one raw observation."""

    @abstractmethod
    def save(self, folder: Path) -> list[Path]:
        """Write the model (and normaliser state, if any) into ``folder``; return the files."""

    @classmethod
    @abstractmethod
    def load(cls, folder: Path, hyperparameters: Mapping[str, Any] | None = None) -> Backbone:
        """A backbone ready to :meth:`predict`, from what :meth:`save` wrote."""

    def offer_checkpoint(self, steps: int) -> None:
        """Offer the current policy to the evaluation curve, if there is one.

        A backbone calls this in :meth:`learn` between updates, with the env steps trained so far;
        one that never calls it gets an evaluation curve of its final policy only.
        """
        if self.checkpoints is not None:
            self.checkpoints.offer(steps, self.current_actor)

    def current_actor(self) -> Actor:
        """The policy as it is now, frozen: later training must not change what it returns.

        The default is :meth:`predict`, right for a backbone whose training does not touch the
        weights or statistics while the returned actor is used (it is used at once, between updates).
        """
        return self.predict

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release envs and worker processes."""
