"""ARS with its candidates rolled out in a plain loop: sb3-contrib's update, at the env's own pace.

sb3-contrib evaluates each candidate with ``evaluate_policy`` through the VecNormalize and
DummyVecEnv stack: per step a torch ``predict``, a running-statistics update and a deep copy of the
step's info dict, and two resets per candidate (the VecEnv's auto-reset, then ``evaluate_policy``'s
own). That cost ARS about 40% of its training time next to the bare env loop
(``benchmarks/training_throughput.py``). Here a candidate episode is one reset and a loop of env
steps calling the linear policy directly; the update itself (directions, top-b selection, step size) is
sb3-contrib's, untouched.

Observation statistics are VecNormalize's, step by step and to the last bit: each observation the
policy acts on first updates the running mean and variance, then is scaled by them. (A snapshot
per update, tried first, scaled the whole first update by the statistics of one observation: every
sensor arrived at ±10 and the first candidates fell.) What differs from ``evaluate_policy`` is the
single reset per episode, so the statistics no longer count a second reset observation per
candidate, nor the auto-reset observation that replaced each terminal one. Only the
single-process path runs here; with evaluation workers (``n_envs`` > 1) sb3-contrib's
``AsyncEval`` rolls out as before.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th
from sb3_contrib import ARS
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor

from lancar_bench.backbones.actors import Actor, policy_actor
from lancar_bench.backbones.normalise import RunningScaler


class LoopARS(ARS):
    """sb3-contrib's ARS whose single-process candidate evaluation is :func:`roll_out`."""

    def evaluate_candidates(
        self, candidate_weights: th.Tensor, callback: BaseCallback, async_eval: Any
    ) -> th.Tensor:
        """Each candidate's return over ``n_eval_episodes`` episodes (sb3-contrib's contract)."""
        if async_eval is not None:
            return super().evaluate_candidates(candidate_weights, callback, async_eval)
        env, scale = self._rollout_env()
        returns = th.zeros(self.pop_size, device=self.device)
        train_policy = copy.deepcopy(self.policy)
        self.ep_info_buffer = []
        callback.on_rollout_start()
        for index in range(self.pop_size):
            train_policy.load_from_vector(candidate_weights[index].cpu().numpy())
            actor = policy_actor(train_policy)
            rewards, lengths = [], []
            for _ in range(self.n_eval_episodes):
                episode_return, steps = self._roll_out(env, actor, scale, callback)
                rewards.append(episode_return)
                lengths.append(steps)
            returns[index] = sum(rewards) + self.alive_bonus_offset * sum(lengths)
            self._mimic_monitor_wrapper(rewards, lengths)
        callback.on_rollout_end()
        return returns

    def _rollout_env(self) -> tuple[Any, Callable[[np.ndarray], np.ndarray]]:
        """The one training env (below the Monitor) and the observation scaling of training."""
        normaliser = self.get_vec_normalize_env()
        vec_env = normaliser.venv if normaliser is not None else self.env
        env = vec_env.envs[0]
        env = env.env if isinstance(env, Monitor) else env  # returns are summed here
        if normaliser is None or not normaliser.norm_obs:
            return env, lambda observation: observation
        return env, RunningScaler(normaliser.obs_rms, normaliser.epsilon, normaliser.clip_obs)

    def _roll_out(
        self, env: Any, actor: Actor, scale: Callable[[np.ndarray], np.ndarray], callback: BaseCallback
    ) -> tuple[float, int]:
        """One episode: its return and its length."""
        observation, _ = env.reset()
        total, steps = 0.0, 0
        while True:
            observation, reward, terminated, truncated, _ = env.step(actor(scale(observation)))
            total += float(reward)
            steps += 1
            self.num_timesteps += 1
            callback.on_step()
            if terminated or truncated:
                break
        return total, steps
