"""Adapters over stable-baselines3 (SAC, TD3, PPO) and sb3-contrib (ARS).

Parallelism, where the algorithm allows it: ARS evaluates its perturbations in ``n_envs``
worker processes (sb3-contrib's ``AsyncEval``, observation statistics synchronised after every
update); PPO collects rollouts from ``n_envs`` envs in subprocesses; SAC and TD3 learn from one
env (their gradient steps, not the simulation, are the cost). Torch runs on one thread per
process unless ``LANCAR_BENCH_TORCH_THREADS`` says otherwise: on a small machine, several
processes each with one thread beat one process with many.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from lancar_bench.backbones.base import Actor, Backbone, EnvFactory, ProgressCallback, TrainingProgress
from lancar_bench.errors import LancarError

MODEL_FILE = "model.zip"
NORMALISER_FILE = "normaliser.json"
TORCH_THREADS_ENV = "LANCAR_BENCH_TORCH_THREADS"
# Hyper-parameter keys that are ours, not the SB3 constructor's.
OWN_KEYS = {
    "policy",
    "net_arch",
    "normalize_observations",
    "normalize_rewards",
    "terrain_selector",
    "action_noise_std",
    "learning_rate_schedule",
}
# "linear": from learning_rate at the start of training to 0 at its end.
LEARNING_RATE_SCHEDULES = ("constant", "linear")


def set_torch_threads() -> int:
    """Set torch's intra-op threads for this process (default 1); return the number set."""
    import torch

    threads = int(os.environ.get(TORCH_THREADS_ENV, "1"))
    torch.set_num_threads(threads)
    return threads


def _worker_env(make_env: EnvFactory, rank: int, hyperparameters: Mapping[str, Any]):
    """A picklable thunk building a normalised one-env VecEnv inside a worker process."""

    def build():
        from stable_baselines3.common.vec_env import DummyVecEnv

        set_torch_threads()
        return _normalised(DummyVecEnv([make_env(rank)]), hyperparameters)

    return build


def _normalised(vec_env: Any, hyperparameters: Mapping[str, Any]) -> Any:
    from stable_baselines3.common.vec_env import VecNormalize

    if not (hyperparameters.get("normalize_observations") or hyperparameters.get("normalize_rewards")):
        return vec_env
    normalised = VecNormalize(
        vec_env,
        norm_obs=bool(hyperparameters.get("normalize_observations")),
        norm_reward=bool(hyperparameters.get("normalize_rewards")),
    )
    if normalised.norm_obs:
        from lancar_bench.backbones.normalise import SensorStatistics  # SB3: imported when training

        shape = normalised.obs_rms.mean.shape
        normalised.obs_rms = SensorStatistics(shape, context_dim(vec_env), normalised.epsilon)
    return normalised


def context_dim(vec_env: Any) -> int:
    """How many trailing observation entries are context (0 for an env without the wrapper)."""
    try:
        return int(vec_env.get_attr("context_dim")[0])
    except AttributeError:
        return 0


class ProgressRecorder:
    """Builds the training curve from SB3 callback events (wrapped in a BaseCallback below)."""

    def __init__(
        self, log_every: int, on_progress: ProgressCallback | None, episodes_from_buffer: bool
    ) -> None:
        self.log_every = max(1, log_every)
        self.on_progress = on_progress
        self.episodes_from_buffer = episodes_from_buffer
        self.start = time.perf_counter()
        self.rows: list[TrainingProgress] = []
        self.episodes = 0
        self._window: list[float] = []
        self._recent: list[float] = []
        self._last_logged = 0

    def episode_finished(self, reward: float) -> None:
        """Count one finished episode and its return."""
        self.episodes += 1
        self._window.append(float(reward))
        self._recent = (self._recent + [float(reward)])[-10:]

    def maybe_log(self, steps: int, force: bool = False) -> None:
        """Add a curve row when ``log_every`` steps have passed (or when forced, at the end)."""
        if not force and steps - self._last_logged < self.log_every:
            return
        if force and steps == self._last_logged and self.rows:
            return
        rewards = self._window or self._recent
        row = TrainingProgress(
            steps=int(steps),
            episodes=self.episodes,
            mean_episode_reward=float(np.mean(rewards)) if rewards else None,
            wall_seconds=time.perf_counter() - self.start,
        )
        self.rows.append(row)
        self._window = []
        self._last_logged = steps
        if self.on_progress is not None:
            self.on_progress(row)


def _sb3_callback(recorder: ProgressRecorder, backbone: Backbone) -> Any:
    from stable_baselines3.common.callbacks import BaseCallback

    class Callback(BaseCallback):
        def _on_rollout_start(self) -> None:
            # Between updates in every SB3 algorithm (ARS: before a new set of candidates).
            backbone.offer_checkpoint(self.num_timesteps)

        def _on_step(self) -> bool:
            if not recorder.episodes_from_buffer:
                for info in self.locals.get("infos", []):
                    episode = info.get("episode")
                    if episode is not None:
                        recorder.episode_finished(episode["r"])
                recorder.maybe_log(self.num_timesteps)
            return True

        def _on_rollout_end(self) -> None:
            if recorder.episodes_from_buffer:
                for episode in list(self.model.ep_info_buffer):
                    recorder.episode_finished(episode["r"])
                recorder.maybe_log(self.num_timesteps)

        def _on_training_end(self) -> None:
            recorder.maybe_log(self.num_timesteps, force=True)

    return Callback()


class Sb3Backbone(Backbone):
    """Shared plumbing of the four SB3 adapters."""

    algorithm_class_path: ClassVar[str] = ""
    episodes_per_rollout: ClassVar[bool] = False
    """True when SB3 reports finished episodes per rollout (ARS's ``ep_info_buffer`` of an update)
    rather than in each step's infos."""

    def __init__(self, hyperparameters: Mapping[str, Any] | None = None) -> None:
        super().__init__(hyperparameters)
        self.model: Any = None
        self.vec_env: Any = None
        self.normaliser: dict[str, Any] | None = None
        self._actor: Any = None  # the policy as a plain function, made on first predict
        self._scaler: tuple[dict[str, Any], Any] | None = None  # (the normaliser it was made of, scaler)

    # ------------------------------------------------------------------ construction
    @classmethod
    def algorithm_class(cls) -> Any:
        """The SB3 algorithm class, imported on first use."""
        module, _, name = cls.algorithm_class_path.rpartition(".")
        return getattr(__import__(module, fromlist=[name]), name)

    def model_kwargs(self) -> dict[str, Any]:
        """Constructor arguments for the SB3 algorithm from the hyper-parameter table."""
        kwargs = {k: v for k, v in self.hyperparameters.items() if k not in OWN_KEYS}
        schedule = self.hyperparameters.get("learning_rate_schedule", "constant")
        if schedule == "linear":
            from stable_baselines3.common.utils import LinearSchedule

            kwargs["learning_rate"] = LinearSchedule(float(kwargs["learning_rate"]), 0.0, end_fraction=1.0)
        if "net_arch" in self.hyperparameters:
            kwargs["policy_kwargs"] = {"net_arch": list(self.hyperparameters["net_arch"])}
        return kwargs

    @classmethod
    def check_hyperparameters(cls, hyperparameters: Mapping[str, Any]) -> None:
        """The step-size schedule must be one we know."""
        schedule = hyperparameters.get("learning_rate_schedule", "constant")
        if schedule not in LEARNING_RATE_SCHEDULES:
            raise LancarError(
                f"{cls.name}: unknown learning_rate_schedule {schedule!r}; "
                f"valid ones are {', '.join(LEARNING_RATE_SCHEDULES)}"
            )

    def make_vec_env(self, make_env: EnvFactory, n_envs: int) -> Any:
        """One env in this process (SAC, TD3 and the ARS master), normalised as configured."""
        from stable_baselines3.common.vec_env import DummyVecEnv

        return _normalised(DummyVecEnv([make_env(0)]), self.hyperparameters)

    def build(self, make_env: EnvFactory, n_envs: int, seed: int) -> None:
        """Create envs and the SB3 model, seeded."""
        set_torch_threads()
        self.vec_env = self.make_vec_env(make_env, n_envs)
        self.vec_env.seed(seed)
        self.model = self.algorithm_class()(
            self.hyperparameters["policy"],
            self.vec_env,
            seed=seed,
            device="cpu",
            verbose=0,
            **self.model_kwargs(),
        )
        if self.tensorboard_run is not None:
            from stable_baselines3.common.logger import configure

            # A logger of our own names the run exactly (SB3's tensorboard_log appends "_1").
            self.model.set_logger(configure(str(self.tensorboard_run), ["tensorboard"]))

    # ------------------------------------------------------------------ training
    def learn_kwargs(self) -> dict[str, Any]:
        """Extra arguments to the SB3 ``learn`` call."""
        return {}

    def learn(
        self, total_steps: int, on_progress: ProgressCallback | None = None, log_every: int = 1000
    ) -> None:
        """Train, recording the training curve in :attr:`curve`."""
        recorder = ProgressRecorder(log_every, on_progress, episodes_from_buffer=self.episodes_per_rollout)
        self.model.learn(
            total_timesteps=int(total_steps), callback=_sb3_callback(recorder, self), **self.learn_kwargs()
        )
        self.curve = recorder.rows
        self.normaliser = self._normaliser_state()
        self._actor = None  # the weights changed

    def _normaliser_state(self) -> dict[str, Any] | None:
        from stable_baselines3.common.vec_env import VecNormalize

        if not isinstance(self.vec_env, VecNormalize) or not self.vec_env.norm_obs:
            return None
        rms = self.vec_env.obs_rms
        return {
            "mean": rms.mean.tolist(),
            "var": rms.var.tolist(),
            "count": float(rms.count),
            "clip_obs": float(self.vec_env.clip_obs),
            "epsilon": float(self.vec_env.epsilon),
        }

    def current_actor(self) -> Actor:
        """The policy now, scaling observations by a frozen copy of the statistics so far."""
        from lancar_bench.backbones.actors import policy_actor  # torch, on first use

        actor = policy_actor(self.model.policy)
        state = self._normaliser_state()
        if state is None:
            return lambda observation: actor(np.asarray(observation, np.float32))
        from lancar_bench.backbones.normalise import ObservationScaler

        scale = ObservationScaler.of_state(state)
        return lambda observation: actor(scale(np.asarray(observation, np.float32)))

    # ------------------------------------------------------------------ inference
    def normalise(self, observation: np.ndarray) -> np.ndarray:
        """Apply the saved observation statistics (as VecNormalize does)."""
        if self.normaliser is None:
            return observation
        if self._scaler is None or self._scaler[0] is not self.normaliser:
            from lancar_bench.backbones.normalise import ObservationScaler  # SB3, on first use

            self._scaler = (self.normaliser, ObservationScaler.of_state(self.normaliser))
        return self._scaler[1](observation)

    def predict(self, observation: np.ndarray, deterministic: bool = True) -> np.ndarray:
        """The action for one raw observation: SB3's, through a direct actor when deterministic."""
        observation = self.normalise(np.asarray(observation, np.float32))
        if not deterministic:
            return self.model.predict(observation, deterministic=False)[0]
        if self._actor is None:
            from lancar_bench.backbones.actors import policy_actor  # torch, on first use

            self._actor = policy_actor(self.model.policy)
        return self._actor(observation)

    # ------------------------------------------------------------------ persistence
    def save(self, folder: Path) -> list[Path]:
        """``model.zip`` and, with observation normalisation, ``normaliser.json``."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        self.model.save(folder / MODEL_FILE)
        written = [folder / MODEL_FILE]
        if self.normaliser is not None:
            (folder / NORMALISER_FILE).write_text(json.dumps(self.normaliser))
            written.append(folder / NORMALISER_FILE)
        return written

    @classmethod
    def load(cls, folder: Path, hyperparameters: Mapping[str, Any] | None = None) -> Sb3Backbone:
        """Load for inference (no env needed)."""
        set_torch_threads()
        backbone = cls(hyperparameters)
        backbone.model = cls.algorithm_class().load(Path(folder) / MODEL_FILE, device="cpu")
        normaliser = Path(folder) / NORMALISER_FILE
        backbone.normaliser = json.loads(normaliser.read_text()) if normaliser.is_file() else None
        return backbone

    def close(self) -> None:
        """Close the envs (and their worker processes)."""
        if self.vec_env is not None:
            self.vec_env.close()
            self.vec_env = None


class ARSBackbone(Sb3Backbone):
    """Augmented Random Search with a linear policy (sb3-contrib), the paper's backbone."""

    name = "ars"
    label, order = "ARS", 0
    algorithm_class_path = "lancar_bench.backbones.ars_rollouts.LoopARS"
    episodes_per_rollout = True

    def __init__(self, hyperparameters: Mapping[str, Any] | None = None) -> None:
        super().__init__(hyperparameters)
        self.async_eval: Any = None

    def build(self, make_env: EnvFactory, n_envs: int, seed: int) -> None:
        """One env in this process; with ``n_envs`` > 1, that many evaluation workers."""
        super().build(make_env, 1, seed)
        if n_envs > 1:
            from sb3_contrib.common.vec_env import AsyncEval

            builders = [_worker_env(make_env, rank + 1, self.hyperparameters) for rank in range(n_envs)]
            self.async_eval = AsyncEval(builders, self.model.policy)
            self.async_eval.seed(seed)

    def learn_kwargs(self) -> dict[str, Any]:
        """The evaluation workers, when there are any."""
        return {"async_eval": self.async_eval} if self.async_eval is not None else {}

    def learn(
        self, total_steps: int, on_progress: ProgressCallback | None = None, log_every: int = 1000
    ) -> None:
        """Train; the evaluation workers are closed at the end, as sb3-contrib does."""
        try:
            super().learn(total_steps, on_progress, log_every)
        finally:
            self.async_eval = None  # sb3-contrib's learn() closes it

    def close(self) -> None:
        """Close envs and any evaluation workers."""
        if self.async_eval is not None:
            self.async_eval.close()
            self.async_eval = None
        super().close()


class PPOBackbone(Sb3Backbone):
    """Proximal Policy Optimization (stable-baselines3), rollouts from vectorised envs."""

    name = "ppo"
    label, order = "PPO", 3
    algorithm_class_path = "stable_baselines3.PPO"

    def make_vec_env(self, make_env: EnvFactory, n_envs: int) -> Any:
        """``n_envs`` envs in subprocesses (or one in this process), normalised as configured."""
        from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

        if n_envs > 1:
            vec_env = SubprocVecEnv([make_env(rank) for rank in range(n_envs)], start_method="forkserver")
        else:
            vec_env = DummyVecEnv([make_env(0)])
        return _normalised(vec_env, self.hyperparameters)


class SACBackbone(Sb3Backbone):
    """Soft Actor-Critic (stable-baselines3)."""

    name = "sac"
    label, order = "SAC", 1
    algorithm_class_path = "stable_baselines3.SAC"


class TD3Backbone(Sb3Backbone):
    """Twin Delayed DDPG (stable-baselines3) with Gaussian action noise."""

    name = "td3"
    label, order = "TD3", 2
    algorithm_class_path = "stable_baselines3.TD3"

    def model_kwargs(self) -> dict[str, Any]:
        """The shared arguments plus Gaussian action noise of ``action_noise_std``."""
        from stable_baselines3.common.noise import NormalActionNoise

        kwargs = super().model_kwargs()
        std = float(self.hyperparameters["action_noise_std"])
        size = self.vec_env.action_space.shape[0]
        kwargs["action_noise"] = NormalActionNoise(mean=np.zeros(size), sigma=np.full(size, std))
        return kwargs
