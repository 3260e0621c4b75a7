"""Policies as plain functions of one observation: SB3's deterministic actions, to the last bit.

SB3's ``predict`` converts and checks its input and switches the policy's mode on every call; for
one observation per env step that costs about as much as a small network. These call the same
torch operations directly (tests compare them with ``predict`` bit for bit).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th

Actor = Callable[[np.ndarray], np.ndarray]


class LinearActor:
    """SB3's deterministic ``predict`` of sb3-contrib's ``LinearPolicy``, without its per-call overhead.

    The same ``F.linear`` on a batch of one in float32 and the same clip to the action box, so the
    actions are SB3's to the last bit (a NumPy product differs in the last bit, and the simulation
    turns that into a different walk); it skips SB3's conversions and checks (about 0.2 ms a step).
    """

    def __init__(self, weight: th.Tensor, low: np.ndarray, high: np.ndarray) -> None:
        self.weight = weight.detach().clone()
        self.low, self.high = np.asarray(low, np.float32), np.asarray(high, np.float32)

    @classmethod
    def of(cls, policy: Any) -> LinearActor | None:
        """The actor of an ARS policy, or None when it is not a plain linear map (then use ``predict``)."""
        net = getattr(policy, "action_net", None)  # sb3-contrib's ARS: a Sequential; PPO's is a Linear
        layers = list(net) if isinstance(net, th.nn.Sequential) else []
        linear = layers[0] if len(layers) == 1 else None
        if not isinstance(linear, th.nn.Linear) or linear.bias is not None or policy.squash_output:
            return None
        space = policy.action_space
        return cls(linear.weight, space.low, space.high)

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        """The action for a normalised observation."""
        # The weight is a detached copy, so no graph is recorded without a no_grad block (which
        # costs as much as the product); min/max give np.clip's values for less.
        action = th.nn.functional.linear(th.from_numpy(observation)[None], self.weight)[0].numpy()
        return np.minimum(np.maximum(action, self.low), self.high)


class PolicyActor:
    """SB3's deterministic ``predict`` of any SB3 policy for one observation, without its overhead.

    The calls ``predict`` makes, in its order: ``_predict`` on a batch of one under ``no_grad``,
    then ``unscale_action`` for a squashing policy or a clip to the action box. So the actions are
    ``predict``'s to the last bit (tested), without its mode switch and input checks per call.
    """

    def __init__(self, policy: Any) -> None:
        self.policy = policy
        policy.set_training_mode(False)
        space = policy.action_space
        self.shape, self.low, self.high = space.shape, space.low, space.high

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        """The action for a (normalised) observation."""
        with th.no_grad():
            action = self.policy._predict(th.as_tensor(observation)[None], deterministic=True)
        action = action.cpu().numpy().reshape((-1, *self.shape))
        if self.policy.squash_output:
            return self.policy.unscale_action(action)[0]
        return np.clip(action, self.low, self.high)[0]


def policy_actor(policy: Any) -> Actor:
    """The fastest exact actor for ``policy``: :class:`LinearActor` where it applies, else the general one."""
    return LinearActor.of(policy) or PolicyActor(policy)
