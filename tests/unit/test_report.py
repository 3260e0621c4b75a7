from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from lancar_bench.errors import LancarError
from lancar_bench.reporting.statistics import aggregate, bootstrap_ci, interquartile_mean
from lancar_bench.reporting.summary import comparisons, summary_markdown
from lancar_bench.reporting.tables import paper_table, to_latex, to_markdown

PAPER_CSV = Path(__file__).resolve().parents[3] / "shared" / "reference" / "paper_table3.csv"


@pytest.fixture(scope="module")
def paper():
    if not PAPER_CSV.is_file():
        pytest.skip(f"{PAPER_CSV} not present")
    return pd.read_csv(PAPER_CSV)


def percent(table, backbone, level, comparison):
    row = table[
        (table.backbone == backbone) & (table.context_level == level) & (table.comparison == comparison)
    ]
    return float(row.relative_difference_percent.iloc[0])


def test_summary_of_the_papers_table_reproduces_its_low_level_percentages(paper):
    table = comparisons(paper)
    assert percent(table, "ars", "low", "LANCAR (Embedding) vs No-Context") == 7.3
    assert percent(table, "ars", "low", "LANCAR (Embedding) vs LANCAR (Indexing)") == 16.0
    assert percent(table, "ars", "low", "LANCAR (Indexing) vs No-Context") == -7.5


def test_high_level_percentages_are_the_papers_two_numbers_swapped(paper):
    """The paper's text has Embedding 9.3% over Indexing and 7.5% over No-Context; its table, the reverse."""
    table = comparisons(paper)
    assert percent(table, "ars", "high", "LANCAR (Embedding) vs No-Context") == 9.3
    assert percent(table, "ars", "high", "LANCAR (Embedding) vs LANCAR (Indexing)") == 7.5


def test_pivot_has_the_table_iii_layout(paper):
    pivot = paper_table(paper)
    assert list(pivot.columns) == list("ABCDEFGHIJ")
    assert [m for m, _ in pivot.index][::4] == ["none", "indexing", "embedding"]
    assert pivot.loc[("embedding", "ars"), "A"] == 41220


def test_markdown_and_latex_group_cases_and_bold_the_best_per_column(paper):
    markdown = to_markdown(paper)
    assert "Low-Level Context" in markdown and "High-Level Context" in markdown
    assert "**41.220**" in markdown and "**23.435**" in markdown  # best of A (Embedding) and B (Indexing)
    latex = to_latex(paper)
    assert "\\toprule" in latex and "\\bottomrule" in latex and "\\cmidrule(lr){3-7}" in latex
    assert "\\multicolumn{5}{c}{Low-Level Context}" in latex and "\\textbf{41.220}" in latex
    assert latex.count("\\midrule") == 3  # after the header and between the three methods


def test_summary_markdown_has_both_levels(paper):
    text = summary_markdown(paper)
    assert "## Low-Level Context" in text and "## High-Level Context" in text and "+16.0%" in text


def test_several_seeds_give_a_bootstrap_interval_and_iqm():
    rows = [
        {
            "method": "none",
            "backbone": "ars",
            "case": "A",
            "context_level": "low",
            "seed": s,
            "episode": e,
            "reward": 100.0 * s + e,
        }
        for s in range(5)
        for e in range(4)
    ]
    cells = aggregate(pd.DataFrame(rows))
    (row,) = cells.itertuples()
    assert row.seeds == 5 and row.mean_episodic_reward == pytest.approx(201.5)
    assert row.ci_low < row.mean_episodic_reward < row.ci_high
    assert [row.ci_low, row.ci_high] == aggregate(pd.DataFrame(rows)).iloc[0][["ci_low", "ci_high"]].tolist()
    markdown = to_markdown(pd.DataFrame(rows))
    assert "±" in markdown and "Interquartile mean over seeds" in markdown
    assert to_latex(pd.DataFrame(rows)).count("\\begin{tabular}") == 2  # the mean table, then the IQM one


def test_iqm_ignores_the_tails_and_bootstrap_is_seeded():
    assert interquartile_mean(np.array([0, 1, 2, 3, 4, 5, 6, 1000])) == pytest.approx(3.5)
    assert bootstrap_ci(np.arange(10.0)) == bootstrap_ci(np.arange(10.0))


def test_a_table_missing_a_column_is_named():
    with pytest.raises(LancarError, match="missing column 'case'"):
        paper_table(pd.DataFrame({"method": ["none"], "backbone": ["ars"], "mean_episodic_reward": [1.0]}))
