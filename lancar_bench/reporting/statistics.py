"""Comparisons over training seeds with rliable's definitions (own code; rliable is archived).

A *score* is one training seed's mean episodic reward on one case (the mean of its evaluation
episodes). A method's *aggregate* on a set of cases is the mean over cases of the mean over seeds.
Uncertainty comes from the stratified bootstrap: each replicate resamples, independently for every
case (the stratum), the seeds with replacement. Two methods trained on the same seeds are resampled
with the same draw (paired by seed): a seed fixes the terrain order and, for Embedding and the
oracle where the translator is exact, even the agent, so an unpaired draw would invent variance
between identical agents; for independent agents pairing changes nothing in expectation. The
probability of improvement P(X > Y) is the mean over cases of the Mann-Whitney statistic: the
chance that a seed of X scores above a seed of Y on that case (ties count one half). Agarwal et
al., "Deep RL at the edge of the statistical precipice", NeurIPS 2021.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

BOOTSTRAP_REPS = 5_000
"""Replicates of a comparison's stratified bootstrap."""
CELL_BOOTSTRAP_REPS = 10_000
"""Replicates of one cell's interval over seeds (one method, backbone and case) in the tables."""
BOOTSTRAP_SEED = 0
CONFIDENCE = 0.95
TERRAIN_AGGREGATES = {"mean": "mean", "iqm": "IQM"}
"""How an evaluation curve's point aggregates the training terrains (:func:`evaluation_means`), and
the label tables and figures give each."""


def score_matrix(frame: pd.DataFrame, method: str, backbone: str, cases: list[str]) -> np.ndarray | None:
    """Scores of (method, backbone), shape (cases, seeds), from episode rows; None if incomplete.

    ``frame`` has ``method, backbone, case, seed, reward`` (one row per episode).
    """
    part = frame[(frame.method == method) & (frame.backbone == backbone) & (frame.case.isin(cases))]
    if part.empty:
        return None
    scores = part.groupby(["case", "seed"])["reward"].mean().unstack("seed")
    if set(scores.index) != set(cases) or scores.isna().any().any():
        return None
    return scores.loc[cases].to_numpy(dtype=float)


def aggregate_score(scores: np.ndarray) -> float:
    """Mean over cases of the mean over seeds."""
    return float(scores.mean(axis=1).mean())


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y): per case, the share of (seed of X, seed of Y) pairs where X wins, ties halved."""
    return float(_improvement(x, y))


def _improvement(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """P(X > Y) of score arrays shaped (..., cases, seeds): one value per leading index."""
    wins = (x[..., :, :, None] > y[..., :, None, :]).mean(axis=(-2, -1))
    ties = (x[..., :, :, None] == y[..., :, None, :]).mean(axis=(-2, -1))
    return (wins + 0.5 * ties).mean(axis=-1)


def resample_picks(shape: tuple[int, int], rng: np.random.Generator, reps: int) -> np.ndarray:
    """Seed indices of ``reps`` stratified replicates: (reps, cases, seeds), drawn within each case."""
    cases, seeds = shape
    return rng.integers(seeds, size=(reps, cases, seeds))


def stratified_resample(scores: np.ndarray, picks: np.ndarray) -> np.ndarray:
    """The replicates of ``scores`` (cases, seeds) that ``picks`` selects."""
    reps = picks.shape[0]
    return np.take_along_axis(np.broadcast_to(scores, (reps, *scores.shape)), picks, axis=2)


def interval(values: np.ndarray) -> tuple[float, float]:
    """The central ``CONFIDENCE`` percentile interval of bootstrap values."""
    tail = 100 * (1 - CONFIDENCE) / 2
    low, high = np.percentile(values, [tail, 100 - tail])
    return float(low), float(high)


@dataclass(frozen=True)
class Comparison:
    """Method X against method Y on one backbone and a set of cases."""

    x: str
    y: str
    backbone: str
    cases: tuple[str, ...]
    seeds_x: int
    seeds_y: int
    mean_x: float
    mean_y: float
    difference: float
    difference_ci: tuple[float, float] | None
    relative_percent: float
    relative_ci: tuple[float, float] | None
    improvement_probability: float
    improvement_ci: tuple[float, float] | None

    @property
    def distinguishable(self) -> bool | None:
        """Whether the difference's interval excludes 0 (None with a single seed: no interval)."""
        if self.difference_ci is None:
            return None
        low, high = self.difference_ci
        return low > 0 or high < 0


def compare(
    x_scores: np.ndarray,
    y_scores: np.ndarray,
    names: tuple[str, str, str, tuple[str, ...]],
    reps: int = BOOTSTRAP_REPS,
    seed: int = BOOTSTRAP_SEED,
    paired: bool = True,
) -> Comparison:
    """Difference of aggregates, relative difference and P(X > Y), each with a bootstrap interval.

    ``names`` is (x, y, backbone, cases). Intervals need at least two seeds of each method.
    ``paired``: the seeds' columns correspond (the same training seeds, in order), so both methods
    are resampled with the same draw; with unequal seed counts the draws are independent.
    """
    mean_x, mean_y = aggregate_score(x_scores), aggregate_score(y_scores)
    difference = mean_x - mean_y
    relative = 100.0 * difference / abs(mean_y) if mean_y else float("nan")
    improvement = probability_of_improvement(x_scores, y_scores)
    diff_ci = rel_ci = prob_ci = None
    if min(x_scores.shape[1], y_scores.shape[1]) >= 2:
        rng = np.random.default_rng(seed)
        picks_x = resample_picks(x_scores.shape, rng, reps)
        same = paired and x_scores.shape == y_scores.shape
        picks_y = picks_x if same else resample_picks(y_scores.shape, rng, reps)
        boot_x, boot_y = stratified_resample(x_scores, picks_x), stratified_resample(y_scores, picks_y)
        agg_x, agg_y = boot_x.mean(axis=(1, 2)), boot_y.mean(axis=(1, 2))
        diff_ci = interval(agg_x - agg_y)
        with np.errstate(divide="ignore", invalid="ignore"):
            rel_ci = interval(100.0 * (agg_x - agg_y) / np.abs(agg_y))
        prob_ci = interval(_improvement(boot_x, boot_y))
    x, y, backbone, cases = names
    return Comparison(
        x=x,
        y=y,
        backbone=backbone,
        cases=tuple(cases),
        seeds_x=int(x_scores.shape[1]),
        seeds_y=int(y_scores.shape[1]),
        mean_x=mean_x,
        mean_y=mean_y,
        difference=difference,
        difference_ci=diff_ci,
        relative_percent=relative,
        relative_ci=rel_ci,
        improvement_probability=improvement,
        improvement_ci=prob_ci,
    )


def aggregate_interval(
    scores: np.ndarray, reps: int = BOOTSTRAP_REPS, seed: int = BOOTSTRAP_SEED
) -> tuple[float, float] | None:
    """Stratified-bootstrap interval of one method's aggregate (None with a single seed)."""
    if scores.shape[1] < 2:
        return None
    picks = resample_picks(scores.shape, np.random.default_rng(seed), reps)
    return interval(stratified_resample(scores, picks).mean(axis=(1, 2)))


def mean_curve(curve: pd.DataFrame) -> pd.DataFrame:
    """The mean over seeds of training curves, aligned by logged point (index ``step``).

    Seeds log at the same points but not always at the same step (an episode that ends in a fall
    is short), so the k-th point of every seed is averaged, at the seeds' mean step. Columns:
    ``mean``, ``std`` (0 for one seed) and ``seeds``.
    """
    data = curve.dropna(subset=["mean_episode_reward"])
    if "seed" not in data.columns:
        data = data.assign(seed=0)
    data = data.sort_values(["seed", "step"]).assign(point=lambda d: d.groupby("seed").cumcount())
    grouped = data.groupby("point")
    frame = pd.DataFrame(
        {
            "step": grouped["step"].mean(),
            "mean": grouped["mean_episode_reward"].mean(),
            "std": grouped["mean_episode_reward"].std().fillna(0.0),
            "seeds": grouped["seed"].nunique(),
        }
    )
    return frame.set_index("step")


def last_fifth_gain(curve: pd.DataFrame) -> float | None:
    """Relative gain of a training curve over its last fifth of steps, in percent.

    ``curve`` has ``step`` and ``mean_episode_reward`` (several seeds are averaged per step). The
    gain compares the mean reward over the last tenth of training with the mean over the tenth
    that ends at 80% of the steps; under 2% is taken as a plateau.
    """
    if curve.dropna(subset=["mean_episode_reward"]).empty:
        return None
    mean = mean_curve(curve)["mean"]
    total = float(mean.index.max())
    late = mean[mean.index > 0.9 * total]
    before = mean[(mean.index > 0.7 * total) & (mean.index <= 0.8 * total)]
    if late.empty or before.empty or before.mean() == 0:
        return None
    return float(100.0 * (late.mean() - before.mean()) / abs(before.mean()))


def evaluation_means(points: pd.DataFrame, over_terrains: str = "mean") -> pd.DataFrame:
    """An evaluation curve per seed: the policy's return over the training terrains at each point.

    ``points`` holds rows of ``evaluation_curve.csv`` (``step, terrain_id, reward``, and ``seed``
    for several agents). ``over_terrains``: ``"mean"``, or ``"iqm"``, the interquartile mean
    (rliable's robust aggregate: with 8 terrains the middle 4), which one terrain whose return swings
    by hundreds between points cannot move alone. Columns ``seed, point, step, reward``; ``point``
    counts each seed's points from 0, so seeds whose points fall at slightly different steps (a fall
    ends an episode early) are compared point by point.
    """
    if over_terrains not in TERRAIN_AGGREGATES:
        raise ValueError(
            f"unknown aggregate {over_terrains!r}; valid ones are {', '.join(TERRAIN_AGGREGATES)}"
        )
    data = points.assign(seed=0) if "seed" not in points.columns else points
    grouped = data.groupby(["seed", "step"])["reward"]
    means = (grouped.mean() if over_terrains == "mean" else grouped.agg(interquartile_mean)).reset_index()
    means = means.sort_values(["seed", "step"])
    return means.assign(point=means.groupby("seed").cumcount())[["seed", "point", "step", "reward"]]


def last_fifth_points(curve: pd.DataFrame) -> tuple[pd.Series, pd.Series] | None:
    """The point of an evaluation curve nearest 80% of its steps, and its last point.

    ``curve`` has ``step`` and ``reward`` (one seed's :func:`evaluation_means`, or their mean);
    None with fewer than two points.
    """
    curve = curve.dropna(subset=["reward"]).sort_values("step")
    if len(curve) < 2:
        return None
    end, earlier = curve.iloc[-1], curve.iloc[:-1]
    nearest = int(np.argmin(np.abs(earlier["step"].to_numpy() - 0.8 * end["step"])))
    return earlier.iloc[nearest], end


def policy_last_fifth_gain(curve: pd.DataFrame) -> float | None:
    """Relative gain in percent of the policy's return over the last fifth of training.

    The return at the end against the point nearest 80% of the steps (:func:`last_fifth_points`).
    The policy is evaluated on the same terrains from the same reset seeds at every point, so the
    difference is what the last fifth of training changed; under 2% is a plateau.
    """
    points = last_fifth_points(curve)
    if points is None or points[0]["reward"] == 0:
        return None
    before, end = points
    return float(100.0 * (end["reward"] - before["reward"]) / abs(before["reward"]))


def mean_evaluation_curve(means: pd.DataFrame) -> pd.DataFrame:
    """The mean over seeds of :func:`evaluation_means`, point by point (``step`` is the seeds' mean).

    Columns ``point, step, reward, std, seeds``.
    """
    grouped = means.groupby("point")
    return pd.DataFrame(
        {
            "step": grouped["step"].mean(),
            "reward": grouped["reward"].mean(),
            "std": grouped["reward"].std().fillna(0.0),
            "seeds": grouped["seed"].nunique(),
        }
    ).reset_index()


# ---------------------------------------------------------------- cells of the tables
def bootstrap_ci(
    values: np.ndarray, reps: int = CELL_BOOTSTRAP_REPS, seed: int = BOOTSTRAP_SEED
) -> tuple[float, float]:
    """95% percentile-bootstrap interval of the mean (seeded, so it is the same every run)."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2:
        return float(values.mean()), float(values.mean())
    rng = np.random.default_rng(seed)
    means = rng.choice(values, size=(reps, len(values)), replace=True).mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(low), float(high)


def interquartile_mean(values: np.ndarray) -> float:
    """Mean of the middle 50% of the values (rliable's IQM)."""
    values = np.sort(np.asarray(values, dtype=float))
    n = len(values)
    cut = int(np.floor(0.25 * n))
    middle = values[cut : n - cut] if n - 2 * cut > 0 else values
    return float(middle.mean())


def aggregate(frame: pd.DataFrame) -> pd.DataFrame:
    """One row per (method, backbone, case): mean reward and, with seeds, CI and IQM.

    ``frame`` is either episode-level (``reward`` and ``seed`` columns) or already a cell table
    (``mean_episodic_reward``).
    """
    if "reward" in frame.columns and "seed" in frame.columns:
        per_seed = (
            frame.groupby(["method", "backbone", "case", "context_level", "seed"], as_index=False)["reward"]
            .mean()
            .rename(columns={"reward": "mean_episodic_reward"})
        )
    else:
        per_seed = frame.assign(seed=0)
    rows = []
    for key, group in per_seed.groupby(["method", "backbone", "case", "context_level"]):
        scores = group["mean_episodic_reward"].to_numpy()
        low, high = bootstrap_ci(scores)
        rows.append(
            {
                "method": key[0],
                "backbone": key[1],
                "case": key[2],
                "context_level": key[3],
                "mean_episodic_reward": float(scores.mean()),
                "seeds": len(scores),
                "ci_low": low,
                "ci_high": high,
                "iqm": interquartile_mean(scores),
            }
        )
    return pd.DataFrame(rows)
