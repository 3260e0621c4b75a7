"""Tables and summaries in the layout of the paper's Table III, from a tidy long table.

Everything here is a pure function of a pandas DataFrame with (at least) the columns
``method, backbone, case, mean_episodic_reward`` (and ``context_level`` where known). Raw episodes
are aggregated at report time; with several seeds, cells carry a 95% bootstrap confidence
interval over seeds and the interquartile mean (rliable's recommendations).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from lancar_bench.errors import LancarError
from lancar_bench.labels import BACKBONES, METHODS, backbone_label, method_label, ordered

REQUIRED_COLUMNS = ("method", "backbone", "case", "mean_episodic_reward")
METHOD_ALIASES = {
    "no-context": "none",
    "nocontext": "none",
    "no context": "none",
    "lancar-indexing": "indexing",
    "lancar (indexing)": "indexing",
    "lancar-embedding": "embedding",
    "lancar (embedding)": "embedding",
}
LEVEL_LABELS = {"low": "Low-Level Context", "high": "High-Level Context"}
COMPARISONS = (
    ("embedding", "none"),
    ("embedding", "indexing"),
    ("indexing", "none"),
    ("oracle", "none"),
    ("embedding", "oracle"),
)
"""The paper's three comparisons, then the oracle's headroom over No-Context and the cost of
translation (Embedding against the perfect translator)."""
BOOTSTRAP_REPS = 10_000
BOOTSTRAP_SEED = 0


def canonical_method(name: str) -> str:
    """``"No-Context"`` -> ``"none"``; registry names pass unchanged."""
    key = str(name).strip().lower()
    return METHOD_ALIASES.get(key, key)


def normalise_results(frame: pd.DataFrame, source: str = "table") -> pd.DataFrame:
    """Check the columns and bring method and backbone names to registry form."""
    episode_level = "reward" in frame.columns and "mean_episodic_reward" not in frame.columns
    needed = [c for c in REQUIRED_COLUMNS if not (episode_level and c == "mean_episodic_reward")]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise LancarError(
            f"{source}: missing column {', '.join(map(repr, missing))}; "
            f"a results table needs {', '.join(REQUIRED_COLUMNS)}"
        )
    if frame.empty:
        raise LancarError(f"{source}: no rows")
    out = frame.copy()
    out["method"] = out["method"].map(canonical_method)
    out["backbone"] = out["backbone"].astype(str).str.strip().str.lower()
    out["case"] = out["case"].astype(str)
    value = "reward" if episode_level else "mean_episodic_reward"
    try:
        out[value] = pd.to_numeric(out[value], errors="raise")
    except (TypeError, ValueError) as error:
        raise LancarError(
            f"{source}: column {value!r} holds a value that is not a number ({error})"
        ) from None
    if "context_level" not in out.columns:
        out["context_level"] = ""
    return out


def in_order(values: Sequence[str], preferred: Sequence[str]) -> list[str]:
    """The distinct ``values``: those in ``preferred`` in its order, then the rest sorted."""
    seen = list(dict.fromkeys(values))
    return [v for v in preferred if v in seen] + sorted(v for v in seen if v not in preferred)


def case_groups(frame: pd.DataFrame) -> list[tuple[str, list[str]]]:
    """Column groups: ("Low-Level Context", [A..E]), ("High-Level Context", [F..J])."""
    levels = frame.drop_duplicates("case").set_index("case")["context_level"].to_dict()
    cases = sorted(levels)
    groups: list[tuple[str, list[str]]] = []
    for level in ("low", "high"):
        members = [c for c in cases if levels[c] == level]
        if members:
            groups.append((LEVEL_LABELS[level], members))
    rest = [c for c in cases if levels[c] not in ("low", "high")]
    if rest:
        groups.append(("Cases", rest))
    return groups


def bootstrap_ci(
    values: np.ndarray, reps: int = BOOTSTRAP_REPS, seed: int = BOOTSTRAP_SEED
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


def paper_table(frame: pd.DataFrame) -> pd.DataFrame:
    """The Table III pivot: rows (method, backbone), columns cases, values mean reward."""
    cells = aggregate(normalise_results(frame))
    pivot = cells.pivot_table(
        index=["method", "backbone"], columns="case", values="mean_episodic_reward", aggfunc="mean"
    )
    methods = ordered(METHODS, cells["method"])
    backbones = ordered(BACKBONES, cells["backbone"])
    index = [(m, b) for m in methods for b in backbones if (m, b) in pivot.index]
    return pivot.reindex(index)


def _cell_text(
    cells: pd.DataFrame, method: str, backbone: str, case: str, scale: float, statistic: str
) -> tuple[str, float]:
    match = cells[(cells.method == method) & (cells.backbone == backbone) & (cells.case == case)]
    if match.empty:
        return "-", float("nan")
    row = match.iloc[0]
    if statistic == "iqm":
        return f"{row.iqm / scale:.3f}", float(row.iqm)
    text = f"{row.mean_episodic_reward / scale:.3f}"
    if row.seeds > 1:
        half = (row.ci_high - row.ci_low) / 2 / scale
        text += f" ± {half:.3f}"
    return text, float(row.mean_episodic_reward)


def _table_rows(
    frame: pd.DataFrame, scale: float, statistic: str = "mean"
) -> tuple[list[tuple[str, list[str]]], list[tuple[str, str, list[str], list[bool]]], bool]:
    data = normalise_results(frame)
    cells = aggregate(data)
    groups = case_groups(data)
    cases = [c for _, members in groups for c in members]
    pivot = paper_table(data)
    column = "iqm" if statistic == "iqm" else "mean_episodic_reward"
    best = cells.groupby("case")[column].max().to_dict()
    rows = []
    for method, backbone in pivot.index:
        texts, bold = [], []
        for case in cases:
            text, value = _cell_text(cells, method, backbone, case, scale, statistic)
            texts.append(text)
            bold.append(bool(np.isfinite(value) and value == best.get(case)))
        rows.append((method, backbone, texts, bold))
    multi_seed = bool((cells["seeds"] > 1).any())
    return groups, rows, multi_seed


def to_markdown(frame: pd.DataFrame, scale: float = 1e3, statistic: str = "mean") -> str:
    """Table III as Markdown: mean episodic reward ×10³, best per column in bold.

    With several seeds the mean carries its 95% bootstrap CI, and a second table gives the
    interquartile mean over seeds.
    """
    groups, rows, multi_seed = _table_rows(frame, scale, statistic)
    cases = [c for _, members in groups for c in members]
    group_row = (
        "| | | "
        + " | ".join((label if i == 0 else "") for label, members in groups for i, _ in enumerate(members))
        + " |"
    )
    header = "| Method | Backbone | " + " | ".join(cases) + " |"
    lines = [group_row, "|" + "---|" * (len(cases) + 2), header]
    for method, backbone, texts, bold in rows:
        shown = [f"**{t}**" if b else t for t, b in zip(texts, bold, strict=True)]
        lines.append(f"| {method_label(method)} | {backbone_label(backbone)} | " + " | ".join(shown) + " |")
    label = "Interquartile mean over seeds of the" if statistic == "iqm" else "Mean"
    note = f"{label} episodic reward (×10^{int(np.log10(scale))}); best per column in bold."
    if multi_seed and statistic == "mean":
        note += " With several seeds: mean ± half-width of the 95% bootstrap CI over seeds."
    text = "\n".join(lines) + f"\n\n{note}\n"
    if multi_seed and statistic == "mean":
        text += "\n" + to_markdown(frame, scale, statistic="iqm")
    return text


def to_latex(frame: pd.DataFrame, scale: float = 1e3) -> str:
    r"""Table III as a booktabs ``tabular``, ready to ``\input`` (with seeds, an IQM table follows)."""
    text, multi_seed = _latex(frame, scale, "mean")
    if multi_seed:
        text += "\n" + _latex(frame, scale, "iqm")[0]
    return text


def _latex(frame: pd.DataFrame, scale: float, statistic: str) -> tuple[str, bool]:
    """One booktabs table of ``statistic``, and whether the results have several seeds."""
    groups, rows, multi_seed = _table_rows(frame, scale, statistic)
    cases = [c for _, members in groups for c in members]
    lines = [
        "% Generated by lancar-bench; needs \\usepackage{booktabs}.",
        "\\begin{tabular}{ll" + "c" * len(cases) + "}",
        "\\toprule",
    ]
    spans, rules, column = [], [], 3
    for label, members in groups:
        spans.append(f"\\multicolumn{{{len(members)}}}{{c}}{{{label}}}")
        rules.append(f"\\cmidrule(lr){{{column}-{column + len(members) - 1}}}")
        column += len(members)
    lines.append(" & & " + " & ".join(spans) + " \\\\")
    lines.append(" ".join(rules))
    lines.append("Method & Backbone & " + " & ".join(cases) + " \\\\")
    lines.append("\\midrule")
    previous = None
    for method, backbone, texts, bold in rows:
        if previous is not None and method != previous:
            lines.append("\\midrule")
        label = method_label(method) if method != previous else ""
        shown = [
            (f"\\textbf{{{t}}}" if b else t).replace("±", "$\\pm$") for t, b in zip(texts, bold, strict=True)
        ]
        lines.append(f"{label} & {backbone_label(backbone)} & " + " & ".join(shown) + " \\\\")
        previous = method
    lines += ["\\bottomrule", "\\end{tabular}"]
    label = "Interquartile mean over seeds of the" if statistic == "iqm" else "Mean"
    caption = f"% {label} episodic reward ($\\times 10^{int(np.log10(scale))}$); best per column in bold."
    if multi_seed and statistic == "mean":
        caption += " Mean $\\pm$ half-width of the 95\\% bootstrap CI over seeds."
    return "\n".join(lines) + "\n" + caption + "\n", multi_seed


def comparisons(frame: pd.DataFrame) -> pd.DataFrame:
    """The paper's comparisons: relative difference of case-averaged rewards, in percent.

    For each backbone and context level: ``(mean_a - mean_b) / |mean_b| * 100``, where each mean
    is over that level's cases, for Embedding vs No-Context, Embedding vs Indexing and
    Indexing vs No-Context.
    """
    cells = aggregate(normalise_results(frame))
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


def summary_markdown(frame: pd.DataFrame, curves: pd.DataFrame | None = None) -> str:
    """``summary.md``: the comparisons as the paper states them, then with intervals over seeds.

    With episode rows from several training seeds, every comparison gets the difference of
    aggregates with its 95% stratified-bootstrap interval, the relative difference and P(X > Y)
    (:mod:`lancar_bench.statistics`), and a sentence saying whether the methods can be told apart
    at this budget. ``curves`` (the agents' training curves) adds how much the last fifth of
    training gained.
    """
    table = comparisons(frame)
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
    lines += _interval_sections(frame)
    if curves is not None and not curves.empty:
        lines += _plateau_section(curves)
    return "\n".join(lines) + "\n"


def _fmt_interval(values: tuple[float, float] | None, digits: int = 1, suffix: str = "") -> str:
    if values is None:
        return "–"
    return f"[{values[0]:+.{digits}f}{suffix}, {values[1]:+.{digits}f}{suffix}]"


def _interval_sections(frame: pd.DataFrame) -> list[str]:
    """The comparisons over training seeds with intervals (episode rows with a seed column only)."""
    from lancar_bench.statistics import aggregate_interval, aggregate_score, compare, score_matrix

    if "reward" not in frame.columns or "seed" not in frame.columns:
        return []
    data = normalise_results(frame)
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
        "cases (rliable's probability of improvement). Definitions: lancar_bench/statistics.py.",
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
    """How much each (backbone, method)'s mean training curve gained in its last fifth."""
    from lancar_bench.statistics import last_fifth_gain

    lines = [
        "",
        "# Training",
        "",
        "Gain of the mean training curve (over seeds) in the last fifth of training: the mean reward",
        "over the last tenth of the steps against the tenth ending at 80%. Under 2% is a plateau.",
        "",
        "| Backbone | Method | seeds | last-fifth gain |",
        "|---|---|---|---|",
    ]
    for backbone in ordered(BACKBONES, curves["backbone"]):
        for method in ordered(METHODS, curves["method"]):
            part = curves[(curves.backbone == backbone) & (curves.method == method)]
            if part.empty:
                continue
            gain = last_fifth_gain(part)
            shown = "–" if gain is None else f"{gain:+.1f}%"
            lines.append(
                f"| {backbone_label(backbone)} | {method_label(method)} | {part.seed.nunique()} | {shown} |"
            )
    return lines
