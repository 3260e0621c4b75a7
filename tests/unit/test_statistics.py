"""Comparisons over seeds: stratified bootstrap intervals, P(improvement), plateau, and what reports say."""

import matplotlib.figure
import numpy as np
import pandas as pd
import pytest

from lancar_bench.reporting.figures import plot_aggregates, plot_evaluation_curves, plot_training_curves
from lancar_bench.reporting.statistics import (
    compare,
    evaluation_means,
    last_fifth_gain,
    last_fifth_points,
    mean_evaluation_curve,
    policy_last_fifth_gain,
    probability_of_improvement,
    score_matrix,
)
from lancar_bench.reporting.summary import summary_markdown


def episodes(offsets: dict[str, float], seeds=range(5), cases="ABCDE", spread=10.0, level="low"):
    """Episode rows: reward = 100 + method offset + a per-(case, seed) effect + episode noise."""
    rng = np.random.default_rng(0)
    rows = []
    for method, offset in offsets.items():
        for case in cases:
            for seed in seeds:
                effect = rng.normal(0, spread)
                for episode in range(4):
                    rows.append(
                        {
                            "method": method,
                            "backbone": "ars",
                            "case": case,
                            "context_level": level,
                            "seed": seed,
                            "episode": episode,
                            "reward": 100 + offset + effect + rng.normal(0, 1),
                        }
                    )
    return pd.DataFrame(rows)


def test_probability_of_improvement_is_the_mann_whitney_share_with_ties_halved():
    x = np.array([[3.0, 4.0], [1.0, 1.0]])
    y = np.array([[1.0, 2.0], [1.0, 1.0]])
    assert probability_of_improvement(x, y) == pytest.approx((1.0 + 0.5) / 2)
    assert probability_of_improvement(y, y) == pytest.approx(0.5)


def test_identical_agents_compare_as_exactly_equal_with_a_paired_draw():
    data = episodes({"embedding": 0.0})
    scores = score_matrix(data, "embedding", "ars", list("ABCDE"))
    result = compare(scores, scores.copy(), ("embedding", "oracle", "ars", tuple("ABCDE")))
    assert result.difference == 0 and result.difference_ci == (0.0, 0.0)
    assert result.improvement_probability == 0.5 and result.distinguishable is False


def test_a_clear_gain_is_distinguishable_and_noise_is_not():
    data = episodes({"none": 0.0, "embedding": 30.0, "indexing": 1.0})
    cases = list("ABCDE")
    none, embedding, indexing = (
        score_matrix(data, m, "ars", cases) for m in ("none", "embedding", "indexing")
    )
    gain = compare(embedding, none, ("embedding", "none", "ars", tuple(cases)))
    assert gain.distinguishable and gain.difference_ci[0] > 0 and gain.improvement_probability > 0.9
    assert gain.relative_ci[0] < gain.relative_percent < gain.relative_ci[1]
    noise = compare(indexing, none, ("indexing", "none", "ars", tuple(cases)))
    assert noise.distinguishable is False and noise.difference_ci[0] < 0 < noise.difference_ci[1]
    assert compare(embedding, none, ("embedding", "none", "ars", tuple(cases))) == gain  # seeded


def test_one_seed_gives_no_interval():
    data = episodes({"none": 0.0, "embedding": 5.0}, seeds=[0])
    cases = list("ABCDE")
    result = compare(
        *(score_matrix(data, m, "ars", cases) for m in ("embedding", "none")), ("e", "n", "ars", ())
    )
    assert result.difference_ci is None and result.distinguishable is None


def test_summary_gives_intervals_probabilities_and_says_when_methods_cannot_be_told_apart():
    data = pd.concat(
        [
            episodes({"none": 0.0, "embedding": 30.0, "indexing": 1.0, "oracle": 30.0}),
            episodes(
                {"none": 0.0, "embedding": 30.0, "indexing": 1.0, "oracle": 30.0}, cases="FGHIJ", level="high"
            ),
        ]
    )
    text = summary_markdown(data)
    assert (
        "## ARS, Low-Level Context (A, B, C, D, E)" in text
        and "## ARS, High-Level Context (F, G, H, I, J)" in text
    )
    assert "| Comparison (A vs B) | A − B | 95% CI | relative | 95% CI | P(A > B) | 95% CI |" in text
    assert "LANCAR (Indexing) vs No-Context" in text and "not distinguishable at this budget" in text
    assert "A is better than B, the interval excludes 0" in text
    assert (
        "Oracle (upper bound) vs No-Context" in text and "LANCAR (Embedding) vs Oracle (upper bound)" in text
    )


def test_plateau_gain_of_a_flat_and_a_rising_curve():
    steps = np.arange(1, 101) * 1000
    flat = pd.DataFrame({"step": steps, "mean_episode_reward": 200.0})
    rising = pd.DataFrame({"step": steps, "mean_episode_reward": 100.0 + steps / 1000})
    assert last_fifth_gain(flat) == pytest.approx(0.0)
    assert last_fifth_gain(rising) > 2.0


def test_training_curves_draw_one_line_and_one_legend_entry_per_method(tmp_path, monkeypatch):
    saved = []
    original = matplotlib.figure.Figure.savefig

    def capture(self, *args, **kwargs):
        saved.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", capture)
    curves = pd.DataFrame(
        [
            {
                "step": step,
                "mean_episode_reward": float(step + seed),
                "method": method,
                "backbone": "ars",
                "seed": seed,
            }
            for method in ("none", "embedding", "oracle")
            for seed in range(3)
            for step in (100, 200, 300)
        ]
    )
    written = plot_training_curves(curves, tmp_path)
    assert written[0] == tmp_path / "training_curves.png" and written[0].is_file()
    combined = next(
        f for f in saved if f.axes and f.axes[0].get_title() == "ARS" and len(f.axes[0].lines) == 3
    )
    labels = [t.get_text() for t in combined.axes[0].get_legend().get_texts()]
    assert labels == [
        "No-Context (3 seeds)",
        "LANCAR (Embedding) (3 seeds)",
        "Oracle (upper bound) (3 seeds)",
    ]
    assert len(combined.axes[0].collections) == 3  # a band per method


def test_the_aggregates_figure_is_written(tmp_path):
    data = episodes({"none": 0.0, "embedding": 30.0})
    assert plot_aggregates(data, tmp_path) == [tmp_path / "aggregates.png"]
    assert (tmp_path / "aggregates.png").stat().st_size > 0


def evaluation_points(gains: dict[str, list[float]], steps=(0, 80, 160, 240, 320, 400)) -> pd.DataFrame:
    """``evaluation_curve.csv`` rows of several agents: two terrains, return rising to 100 at 320 steps,
    then changed by each seed's gain (percent) at the end. Seeds log slightly different steps."""
    rows = []
    for method, per_seed in gains.items():
        for seed, gain in enumerate(per_seed):
            for step in steps:
                level = 100.0 * min(step, 320) / 320 if step < steps[-1] else 100.0 * (1 + gain / 100)
                for terrain, offset in (("train-0", -10.0), ("train-1", 10.0)):
                    reward = level + offset * (step > 0)
                    rows.append(
                        {"step": step + seed, "terrain_id": terrain, "reward": reward, "method": method}
                        | {"backbone": "ars", "seed": seed}
                    )
    return pd.DataFrame(rows)


def test_policy_plateau_compares_the_end_with_the_point_nearest_80_percent():
    points = evaluation_points({"none": [1.0, 3.0, -2.0]})
    means = evaluation_means(points)
    assert list(means.columns) == ["seed", "point", "step", "reward"] and len(means) == 18
    one = means[means.seed == 1]
    before, end = last_fifth_points(one)
    assert (before.step, before.reward, end.step, end.reward) == (321, 100.0, 401, pytest.approx(103.0))
    assert policy_last_fifth_gain(one) == pytest.approx(3.0)
    assert policy_last_fifth_gain(mean_evaluation_curve(means)) == pytest.approx(2.0 / 3.0)
    assert policy_last_fifth_gain(one.head(1)) is None


def test_the_iqm_over_terrains_is_not_moved_by_one_terrain_alone():
    steps = (0, 80, 160, 240, 320, 400)
    rows = [
        {"step": step, "terrain_id": f"train-{t}", "reward": 300.0 + t, "seed": 0}
        for step in steps
        for t in range(8)
    ]
    frame = pd.DataFrame(rows)
    frame.loc[(frame.step == 320) & (frame.terrain_id == "train-5"), "reward"] = -600.0  # one swing
    assert policy_last_fifth_gain(evaluation_means(frame)) > 40.0
    assert policy_last_fifth_gain(evaluation_means(frame, "iqm")) == pytest.approx(
        1 / 3.025, rel=1e-3
    )  # 302.5 -> 303.5
    with pytest.raises(ValueError, match="unknown aggregate 'median'; valid ones are mean, iqm"):
        evaluation_means(frame, "median")


def test_summary_gives_the_policy_plateau_per_method_with_its_seeds():
    text = summary_markdown(
        episodes({"none": 0.0, "embedding": 5.0}),
        evaluation_curves=evaluation_points({"none": [1.0, 3.0, -2.0], "embedding": [0.5, 0.5, 0.5]}),
    )
    assert "## The policy's own return (evaluation curves)" in text
    assert "| ARS | No-Context | mean | 3 | 100.0 → 100.7 | +0.7% | +1.0% [-2.0%, +3.0%] |" in text
    assert "| ARS | LANCAR (Embedding) | mean | 3 | 100.0 → 100.5 | +0.5% | +0.5% [+0.5%, +0.5%] |" in text
    assert "| ARS | No-Context | IQM | 3 |" in text


def test_evaluation_curves_figure_draws_a_line_per_method(tmp_path):
    written = plot_evaluation_curves(evaluation_points({"none": [1.0, 2.0], "oracle": [0.0, 0.0]}), tmp_path)
    assert written == [tmp_path / "evaluation_curves.png"] and written[0].stat().st_size > 0
