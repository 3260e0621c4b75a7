"""How evaluation episodes are seeded: the same reset seeds for every method, backbone and run."""

from __future__ import annotations

EVALUATION_SEED_BASE = 1_000_000
"""Far from training seeds, so an evaluation never replays a training episode."""


def evaluation_seeds(episodes: int, base: int = EVALUATION_SEED_BASE) -> list[int]:
    """The reset seed of each evaluation episode: the same for every method and backbone."""
    return [base + episode for episode in range(episodes)]


CURVE_SEED = 2_000_000
"""The reset seed of every evaluation-curve episode (:mod:`lancar_bench.evaluation_curve`): the same at
every point of a training, so two points differ only by the policy; far from evaluation seeds."""
