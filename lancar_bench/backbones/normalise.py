"""Observation statistics for the sensor entries only (the context passes as it is), and their scaling."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.running_mean_std import RunningMeanStd


class SensorStatistics(RunningMeanStd):
    """VecNormalize's running mean and variance, with the last ``context`` entries pinned.

    The context entries keep mean 0 and a variance that makes VecNormalize's scaling exactly 1
    (``var + epsilon == 1``), so a context bit reaches the policy as 0 or 1 in training and in
    evaluation alike, and the saved ``normaliser.json`` holds those pinned values. Normalised with
    running statistics instead, a level that training rarely or never showed arrived as +10 (its
    variance ≈ 0), the largest input the policy ever received.
    """

    def __init__(self, shape: tuple[int, ...], context: int, epsilon: float = 1e-8) -> None:
        super().__init__(shape=shape)
        self.context, self.epsilon = int(context), float(epsilon)
        self._pin()

    def _pin(self) -> None:
        if self.context:
            self.mean[-self.context :] = 0.0
            self.var[-self.context :] = 1.0 - self.epsilon

    def update_from_moments(self, batch_mean: np.ndarray, batch_var: np.ndarray, batch_count: float) -> None:
        """Merge a batch's moments (``update`` and ``combine`` come here); the context stays pinned."""
        super().update_from_moments(batch_mean, batch_var, batch_count)
        self._pin()

    def copy(self) -> SensorStatistics:
        """A copy that stays pinned (sb3-contrib's AsyncEval syncs its workers with copies)."""
        twin = SensorStatistics(self.mean.shape, self.context, self.epsilon)
        twin.mean, twin.var, twin.count = self.mean.copy(), self.var.copy(), float(self.count)
        return twin


def scale(observation: np.ndarray, mean: np.ndarray, std: np.ndarray, clip: float) -> np.ndarray:
    """VecNormalize's ``clip((x - mean) / std)`` as float32; min/max give np.clip's values for less."""
    return np.minimum(np.maximum((observation - mean) / std, -clip), clip).astype(np.float32)


class ObservationScaler:
    """VecNormalize's observation scaling with fixed statistics: ``clip((x - mean) / sqrt(var + eps))``."""

    @classmethod
    def of_state(cls, state: dict) -> ObservationScaler:
        """From a saved ``normaliser.json`` (``mean``, ``var``, ``epsilon``, ``clip_obs``)."""
        return cls(state["mean"], state["var"], state["epsilon"], state["clip_obs"])

    def __init__(self, mean: np.ndarray, var: np.ndarray, epsilon: float, clip: float) -> None:
        self.mean = np.array(mean, dtype=np.float64)
        self.std = np.sqrt(np.asarray(var, dtype=np.float64) + epsilon)
        self.clip = float(clip)

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        """The scaled observation, float32."""
        return scale(observation, self.mean, self.std, self.clip)


class RunningScaler:
    """VecNormalize's observation path in training: update the statistics with ``x``, then scale ``x``.

    Bit for bit ``VecNormalize.step_wait`` with one env (``obs_rms.update`` of a batch of one is
    ``update_from_moments(x, 0, 1)``), without the VecEnv around it.
    """

    def __init__(self, statistics: RunningMeanStd, epsilon: float, clip: float) -> None:
        self.statistics, self.epsilon, self.clip = statistics, float(epsilon), float(clip)
        self._no_spread = np.zeros(statistics.mean.shape)

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        """Count ``observation`` in the statistics and return it scaled by them, float32."""
        stats = self.statistics
        stats.update_from_moments(observation, self._no_spread, 1)
        return scale(observation, stats.mean, np.sqrt(stats.var + self.epsilon), self.clip)
