"""The ``cem`` backbone: a linear policy whose weights are searched by the cross-entropy method.

Each generation samples ``population`` weight vectors from a diagonal Gaussian, runs one episode
with each, and refits the Gaussian to the best ``elite_fraction`` of them. All candidates of a
generation walk the same training terrain from the same reset seed, so they are ranked on equal
ground; the terrain changes every generation. Sensor observations are normalised by running
statistics; the context entries pass as they are (0 or 1), as in the core's backbones.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from lancar_bench.backbones.base import Backbone, EnvFactory, ProgressCallback, TrainingProgress

POLICY_FILE = "cem_policy.npz"
SETTINGS_FILE = "cem_policy.json"
CLIP_OBS = 10.0


class RunningStatistics:
    """Mean and variance of observations, merged batch by batch (Chan et al.)."""

    def __init__(self, size: int) -> None:
        self.mean = np.zeros(size)
        self.var = np.ones(size)
        self.count = 1e-4

    def update(self, batch: np.ndarray) -> None:
        """Merge a batch of observations (rows)."""
        batch_mean, batch_var, n = batch.mean(axis=0), batch.var(axis=0), len(batch)
        total = self.count + n
        delta = batch_mean - self.mean
        self.mean = self.mean + delta * n / total
        self.var = (self.var * self.count + batch_var * n + delta**2 * self.count * n / total) / total
        self.count = total

    def normalise(self, observation: np.ndarray) -> np.ndarray:
        """Observation scaled to zero mean and unit variance, clipped to +-10."""
        return np.clip((observation - self.mean) / np.sqrt(self.var + 1e-8), -CLIP_OBS, CLIP_OBS)


class CEMBackbone(Backbone):
    """Cross-entropy method over a linear policy (NumPy), every generation on one shared terrain."""

    name: ClassVar[str] = "cem"
    data_package: ClassVar[str] = "lancar_bench_cem"

    def __init__(self, hyperparameters: Mapping[str, Any] | None = None) -> None:
        super().__init__(hyperparameters)
        self.env: Any = None
        self.rng = np.random.default_rng(0)
        self.mean: np.ndarray | None = None
        self.std: np.ndarray | None = None
        self.stats: RunningStatistics | None = None
        self.obs_dim = self.act_dim = self.sensor_dim = 0

    # ------------------------------------------------------------------ construction
    def build(self, make_env: EnvFactory, n_envs: int, seed: int) -> None:
        """One env in this process (candidates run one after another, whatever ``n_envs``)."""
        self.env = make_env(0)()
        self.rng = np.random.default_rng(seed)
        self.env.action_space.seed(seed)
        self.obs_dim = int(np.prod(self.env.observation_space.shape))
        self.act_dim = int(np.prod(self.env.action_space.shape))
        size = self.act_dim * self.inputs
        self.mean = np.zeros(size)
        self.std = np.full(size, float(self.hyperparameters["initial_std"]))
        try:
            self.sensor_dim = int(self.env.get_wrapper_attr("sensor_dim"))
        except AttributeError:  # an env without lancar-bench's context wrapper: all sensors
            self.sensor_dim = self.obs_dim
        self.stats = RunningStatistics(self.sensor_dim)
        try:
            self.terrain_ids: list[str | None] = [t.id for t in self.env.get_wrapper_attr("terrains")]
        except AttributeError:  # an env without lancar-bench's context wrapper: one "terrain"
            self.terrain_ids = [None]
        self.terrain_order = self.rng.permutation(len(self.terrain_ids))

    @property
    def inputs(self) -> int:
        """Policy inputs per action: the observation, plus one for the bias."""
        return self.obs_dim + int(bool(self.hyperparameters["with_bias"]))

    # ------------------------------------------------------------------ policy
    def act(self, weights: np.ndarray, observation: np.ndarray) -> np.ndarray:
        """The linear policy's action for one raw observation."""
        x = np.asarray(observation, dtype=np.float64).ravel()
        if self.hyperparameters["normalize_observations"]:
            x = np.concatenate([self.stats.normalise(x[: self.sensor_dim]), x[self.sensor_dim :]])
        if self.hyperparameters["with_bias"]:
            x = np.append(x, 1.0)
        action = weights.reshape(self.act_dim, self.inputs) @ x
        return np.clip(action, -1.0, 1.0).astype(np.float32)

    def episode(
        self, weights: np.ndarray, terrain_id: str | None, reset_seed: int
    ) -> tuple[float, np.ndarray]:
        """One episode's return and its observations."""
        options = {"terrain_id": terrain_id} if terrain_id is not None else None
        obs, _ = self.env.reset(seed=reset_seed, options=options)
        seen, total, done = [obs], 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = self.env.step(self.act(weights, obs))
            seen.append(obs)
            total += float(reward)
            done = terminated or truncated
        return total, np.asarray(seen, dtype=np.float64)

    # ------------------------------------------------------------------ training
    def learn(
        self, total_steps: int, on_progress: ProgressCallback | None = None, log_every: int = 1000
    ) -> None:
        """Generations until ``total_steps`` env steps are spent (the last generation completes)."""
        hp = self.hyperparameters
        population = int(hp["population"])
        n_elite = max(1, round(population * float(hp["elite_fraction"])))
        start, steps, episodes, generation = time.perf_counter(), 0, 0, 0
        while steps < total_steps:
            self.offer_checkpoint(steps)  # the evaluation curve, when the training asks for one
            terrain = self.terrain_ids[self.terrain_order[generation % len(self.terrain_ids)]]
            reset_seed = int(self.rng.integers(2**31))
            candidates = self.mean + self.std * self.rng.standard_normal((population, self.mean.size))
            returns, observed = np.empty(population), []
            for i, weights in enumerate(candidates):
                returns[i], seen = self.episode(weights, terrain, reset_seed)
                observed.append(seen)
                steps += len(seen) - 1
            episodes += population
            elite = candidates[np.argsort(returns)[::-1][:n_elite]]
            fade = max(0.0, 1.0 - generation / max(1, int(hp["extra_std_generations"])))
            self.mean = elite.mean(axis=0)
            self.std = np.sqrt(elite.var(axis=0) + (float(hp["extra_std"]) * fade) ** 2)
            if hp["normalize_observations"]:
                self.stats.update(np.concatenate(observed)[:, : self.sensor_dim])
            generation += 1
            row = TrainingProgress(steps, episodes, float(returns.mean()), time.perf_counter() - start)
            self.curve.append(row)
            if on_progress is not None:
                on_progress(row)

    def predict(self, observation: np.ndarray, deterministic: bool = True) -> np.ndarray:
        """The action of the distribution's mean (CEM's policy is deterministic)."""
        return self.act(self.mean, observation)

    # ------------------------------------------------------------------ persistence
    def save(self, folder: Path) -> list[Path]:
        """The mean and std of the weights and the observation statistics, plus the shapes."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        np.savez(
            folder / POLICY_FILE,
            mean=self.mean,
            std=self.std,
            obs_mean=self.stats.mean,
            obs_var=self.stats.var,
            obs_count=np.array(self.stats.count),
        )
        shapes = {"obs_dim": self.obs_dim, "act_dim": self.act_dim, "sensor_dim": self.sensor_dim}
        (folder / SETTINGS_FILE).write_text(json.dumps(shapes))
        return [folder / POLICY_FILE, folder / SETTINGS_FILE]

    @classmethod
    def load(cls, folder: Path, hyperparameters: Mapping[str, Any] | None = None) -> CEMBackbone:
        """A backbone ready to predict from what :meth:`save` wrote."""
        backbone = cls(hyperparameters)
        shapes = json.loads((Path(folder) / SETTINGS_FILE).read_text())
        backbone.obs_dim, backbone.act_dim = int(shapes["obs_dim"]), int(shapes["act_dim"])
        # Agents saved before the context passed unnormalised held statistics for every entry.
        backbone.sensor_dim = int(shapes.get("sensor_dim", shapes["obs_dim"]))
        with np.load(Path(folder) / POLICY_FILE) as data:
            backbone.mean, backbone.std = data["mean"], data["std"]
            backbone.stats = RunningStatistics(backbone.sensor_dim)
            backbone.stats.mean, backbone.stats.var = data["obs_mean"], data["obs_var"]
            backbone.stats.count = float(data["obs_count"])
        return backbone

    def close(self) -> None:
        """Close the env."""
        if self.env is not None:
            self.env.close()
            self.env = None
