"""``summary.md``: the paper's comparisons, then each with its interval over training seeds."""

from __future__ import annotations

import statistics

import pandas as pd

from lancar_bench.labels import BACKBONES, METHODS, backbone_label, method_label, ordered
from lancar_bench.reporting.statistics import (
    TERRAIN_AGGREGATES,
    aggregate_interval,
    aggregate_score,
    compare,
    evaluation_means,
    last_fifth_gain,
    last_fifth_points,
    mean_evaluation_curve,
    policy_last_fifth_gain,
    score_matrix,
)
from lancar_bench.reporting.tables import LEVEL_LABELS, Results, case_groups, in_order

COMPARISONS = (
    ("embedding", "none"),
    ("embedding", "indexing"),
    ("indexing", "none"),
    ("oracle", "none"),
    ("embedding", "oracle"),
)
"""The paper's three comparisons, then the oracle's headroom over No-Context and the cost of
translation (Embedding against the perfect translator)."""


def comparisons(frame: pd.DataFrame | Results) -> pd.DataFrame:
    """The paper's comparisons: relative difference of case-averaged rewards, in percent.

    For each backbone and context level: ``(mean_a - mean_b) / |mean_b| * 100``, where each mean
    is over that level's cases, for Embedding vs No-Context, Embedding vs Indexing and
    Indexing vs No-Context.
    """
    cells = Results.of(frame).cells
    means = cells.groupby(["backbone", "context_level", "method"])["mean_episodic_reward"].mean()
    rows = []
    for backbone in ordered(BACKBONES, cells["backbone"]):
        for level in in_order(cells["context_level"], ("low", "high")):
            for a, b in COMPARISONS:
                if (backbone, level, a) in means and (backbone, level, b) in means:
                    mean_a, mean_b = means[(backbone, level, a)], means[(backbone, level, b)]
                    rows.append(
                        {
                            "backbone": backbone,
                            "context_level": level,
                            "comparison": f"{method_label(a)} vs {method_label(b)}",
                            "mean_a": mean_a,
                            "mean_b": mean_b,
                            "relative_difference_percent": round(100.0 * (mean_a - mean_b) / abs(mean_b), 1),
                        }
                    )
    return pd.DataFrame(rows)


def summary_markdown(
    frame: pd.DataFrame | Results,
    curves: pd.DataFrame | None = None,
    evaluation_curves: pd.DataFrame | None = None,
) -> str:
    """``summary.md``: the comparisons as the paper states them, then with intervals over seeds.

    With episode rows from several training seeds, every comparison gets the difference of
    aggregates with its 95% stratified-bootstrap interval, the relative difference and P(X > Y)
    (:mod:`lancar_bench.reporting.statistics`), and a sentence saying whether the methods can be told apart
    at this budget. ``curves`` (the agents' training curves) adds how much the last fifth of
    training gained; ``evaluation_curves`` (their ``evaluation_curve.csv`` rows) adds the same for
    the policy's own return, the plateau criterion.
    """
    results = Results.of(frame)
    table = comparisons(results)
    if table.empty:
        return "# Summary\n\nNo pair of the methods none, indexing, embedding and oracle to compare.\n"
    lines = [
        "# Summary",
        "",
        "Relative difference of the case-averaged mean episodic rewards, as the paper computes it:",
        "(mean of method A over the level's cases − mean of method B) / |mean of B|, in percent.",
    ]
    for level in in_order(table["context_level"], ("low", "high")):
        part = table[table.context_level == level]
        title = LEVEL_LABELS.get(level, "All cases")
        lines += [
            "",
            f"## {title}",
            "",
            "| Backbone | Comparison | A | B | difference |",
            "|---|---|---|---|---|",
        ]
        for row in part.itertuples():
            lines.append(
                f"| {backbone_label(row.backbone)} | {row.comparison} | {row.mean_a:.1f} | "
                f"{row.mean_b:.1f} | {row.relative_difference_percent:+.1f}% |"
            )
    lines += _interval_sections(results)
    if curves is not None and not curves.empty:
        lines += _plateau_section(curves)
    if evaluation_curves is not None and not evaluation_curves.empty:
        lines += _policy_plateau_section(evaluation_curves)
    return "\n".join(lines) + "\n"


def _fmt_interval(values: tuple[float, float] | None, digits: int = 1, suffix: str = "") -> str:
    if values is None:
        return "–"
    return f"[{values[0]:+.{digits}f}{suffix}, {values[1]:+.{digits}f}{suffix}]"


def _interval_sections(results: Results) -> list[str]:
    """The comparisons over training seeds with intervals (episode rows with a seed column only)."""
    data = results.data
    if "reward" not in data.columns or "seed" not in data.columns:
        return []
    if data["seed"].nunique() < 2:
        return ["", "One training seed: no intervals. Run with `--seeds 5` to tell methods from seed noise."]
    lines = [
        "",
        "# Over training seeds",
        "",
        "Score: a training seed's mean episodic reward on a case. Aggregate: the mean over the level's",
        "cases of the mean over seeds. Intervals: 95% stratified bootstrap (seeds resampled within",
        "each case, the same draw for both methods of a comparison, 5000 replicates, seeded).",
        "P(A > B): the chance that a seed of A scores above a seed of B on a case, averaged over",
        "cases (rliable's probability of improvement). Definitions: lancar_bench/reporting/statistics.py.",
    ]
    methods = ordered(METHODS, data["method"])
    for backbone in ordered(BACKBONES, data["backbone"]):
        for title, cases in case_groups(data):
            matrices = {m: score_matrix(data, m, backbone, cases) for m in methods}
            present = {m: v for m, v in matrices.items() if v is not None}
            if not present:
                continue
            lines += [
                "",
                f"## {backbone_label(backbone)}, {title} ({', '.join(cases)})",
                "",
                "| Method | seeds | aggregate | 95% CI |",
                "|---|---|---|---|",
            ]
            for method, scores in present.items():
                lines.append(
                    f"| {method_label(method)} | {scores.shape[1]} | "
                    f"{aggregate_score(scores):.1f} | {_fmt_interval(aggregate_interval(scores))} |"
                )
            rows, sentences = [], []
            for a, b in COMPARISONS:
                if a not in present or b not in present:
                    continue
                result = compare(present[a], present[b], (a, b, backbone, tuple(cases)))
                label = f"{method_label(a)} vs {method_label(b)}"
                rows.append(
                    f"| {label} | {result.difference:+.1f} | {_fmt_interval(result.difference_ci)} | "
                    f"{result.relative_percent:+.1f}% | {_fmt_interval(result.relative_ci, suffix='%')} | "
                    f"{result.improvement_probability:.2f} | {_fmt_interval(result.improvement_ci, 2)} |"
                )
                sentences.append(_verdict(label, result))
            if rows:
                lines += [
                    "",
                    "| Comparison (A vs B) | A − B | 95% CI | relative | 95% CI | P(A > B) | 95% CI |",
                    "|---|---|---|---|---|---|---|",
                    *rows,
                    "",
                    *[f"- {sentence}" for sentence in sentences],
                ]
    return lines


def _verdict(label: str, result) -> str:
    """One sentence per comparison: better, worse, or not distinguishable at this budget."""
    if result.distinguishable is None:
        return f"{label}: {result.relative_percent:+.1f}% (one seed, no interval)."
    ci = _fmt_interval(result.relative_ci, suffix="%")
    if not result.distinguishable:
        return (
            f"{label}: {result.relative_percent:+.1f}% {ci}; the interval of the difference covers 0, so the "
            "methods are not distinguishable at this budget."
        )
    direction = "better" if result.difference > 0 else "worse"
    return (
        f"{label}: {result.relative_percent:+.1f}% {ci}; A is {direction} than B, the interval excludes 0 "
        f"(P(A > B) = {result.improvement_probability:.2f})."
    )


def _plateau_section(curves: pd.DataFrame) -> list[str]:
    """How much each (backbone, method)'s training gained in its last fifth.

    The mean curve's gain, and each seed's (their median, and the lowest and highest).
    """
    lines = [
        "",
        "# Training",
        "",
        "Gain in the last fifth of training: the mean reward over the last tenth of the steps against",
        "the tenth ending at 80%, of the mean training curve over seeds, and of each seed's own curve.",
        "Under 2% is a plateau. The curve is each update's mean over its candidates' episodes, so one",
        "perturbed candidate that falls drags an update down: a seed with such dips in the tenth",
        "ending at 80% shows a gain that is exploration noise; the median over seeds is robust to it.",
        "",
        "| Backbone | Method | seeds | last-fifth gain (mean curve) | per seed: median [lowest, highest] |",
        "|---|---|---|---|---|",
    ]
    for backbone, method, part in _by_backbone_and_method(curves):
        gain = last_fifth_gain(part)
        shown = "–" if gain is None else f"{gain:+.1f}%"
        seeds = [g for _, one in part.groupby("seed") if (g := last_fifth_gain(one)) is not None]
        lines.append(
            f"| {backbone_label(backbone)} | {method_label(method)} | {part.seed.nunique()} | {shown} "
            f"| {_median_range(seeds)} |"
        )
    return lines


def _by_backbone_and_method(frame: pd.DataFrame):
    """``(backbone, method, rows)`` for every pair present in ``frame``, in table order."""
    for backbone in ordered(BACKBONES, frame["backbone"]):
        for method in ordered(METHODS, frame["method"]):
            part = frame[(frame.backbone == backbone) & (frame.method == method)]
            if not part.empty:
                yield backbone, method, part


def _median_range(gains: list[float]) -> str:
    """Per-seed gains as ``median [lowest, highest]`` ("–" without any)."""
    if not gains:
        return "–"
    return f"{statistics.median(gains):+.1f}% [{min(gains):+.1f}%, {max(gains):+.1f}%]"


def _policy_plateau_section(points: pd.DataFrame) -> list[str]:
    """How much each (backbone, method)'s policy gained in the last fifth, on its evaluation curve."""
    lines = [
        "",
        "## The policy's own return (evaluation curves)",
        "",
        "At evenly spaced points of training the policy itself, deterministic, walks every training",
        "terrain once from the same reset seeds (each agent's `evaluation_curve.csv`). Gain in the last",
        "fifth: the return over the terrains at the end against the point nearest 80% of training, of",
        "the mean over seeds and of each seed. Two points differ only by what training changed in",
        "between, so this is the plateau criterion: under 2% is a plateau. Over the terrains both the",
        "mean and the interquartile mean (IQM, the middle half), which a single terrain whose return",
        "swings between points cannot move alone.",
        "",
        "| Backbone | Method | over terrains | seeds | return at 80% → end (mean over seeds) "
        "| last-fifth gain (mean over seeds) | per seed: median [lowest, highest] |",
        "|---|---|---|---|---|---|---|",
    ]
    for backbone, method, part in _by_backbone_and_method(points):
        lines += [_policy_plateau_row(backbone, method, part, aggregate) for aggregate in TERRAIN_AGGREGATES]
    return lines


def _policy_plateau_row(backbone: str, method: str, part: pd.DataFrame, aggregate: str) -> str:
    means = evaluation_means(part, aggregate)
    mean = mean_evaluation_curve(means)
    gain = policy_last_fifth_gain(mean)
    seeds = [g for _, one in means.groupby("seed") if (g := policy_last_fifth_gain(one)) is not None]
    ends = last_fifth_points(mean)
    label = TERRAIN_AGGREGATES[aggregate]
    shown_ends = "–" if ends is None else f"{ends[0].reward:.1f} → {ends[1].reward:.1f}"
    return (
        f"| {backbone_label(backbone)} | {method_label(method)} | {label} | {means.seed.nunique()} "
        f"| {shown_ends} | {'–' if gain is None else f'{gain:+.1f}%'} | {_median_range(seeds)} |"
    )
