"""Table III in Markdown, LaTeX and the terminal, all from one set of rows.

Rows are method × backbone, columns the cases grouped by context level.
Raw episodes are aggregated once per table (:class:`Results`); with several seeds, cells carry a
95% bootstrap interval over seeds and the interquartile mean (rliable's recommendations).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from lancar_bench.labels import BACKBONES, METHODS, backbone_label, method_label, ordered
from lancar_bench.reporting.inputs import normalise_results
from lancar_bench.reporting.statistics import aggregate

LEVEL_LABELS = {"low": "Low-Level Context", "high": "High-Level Context"}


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


@dataclass(frozen=True)
class Results:
    """A results table checked and aggregated once: what every table and summary is made from."""

    data: pd.DataFrame
    """The rows in registry form (:func:`~lancar_bench.reporting.inputs.normalise_results`)."""
    cells: pd.DataFrame
    """One row per (method, backbone, case): :func:`~lancar_bench.reporting.statistics.aggregate`."""

    @classmethod
    def of(cls, frame: pd.DataFrame | Results, source: str = "table") -> Results:
        """``frame`` (episodes or cells) checked and aggregated; a :class:`Results` as it is."""
        if isinstance(frame, Results):
            return frame
        data = normalise_results(frame, source)
        return cls(data, aggregate(data))

    @property
    def groups(self) -> list[tuple[str, list[str]]]:
        """The case columns, grouped by context level."""
        return case_groups(self.data)

    @property
    def multi_seed(self) -> bool:
        """Whether some cell has several training seeds (then cells carry intervals)."""
        return bool((self.cells["seeds"] > 1).any())


@dataclass(frozen=True)
class Row:
    """One row of Table III: a (method, backbone) and its cells' texts, best per column marked."""

    method: str
    backbone: str
    texts: list[str]
    best: list[bool]


def paper_table(frame: pd.DataFrame | Results) -> pd.DataFrame:
    """The Table III pivot: rows (method, backbone), columns cases, values mean reward."""
    cells = Results.of(frame).cells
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


def table_rows(results: Results, scale: float = 1e3, statistic: str = "mean") -> list[Row]:
    """The rows of Table III of ``statistic`` ("mean" or "iqm"), in the tables' order."""
    cases = [c for _, members in results.groups for c in members]
    column = "iqm" if statistic == "iqm" else "mean_episodic_reward"
    best = results.cells.groupby("case")[column].max().to_dict()
    rows = []
    for method, backbone in paper_table(results).index:
        texts, bold = [], []
        for case in cases:
            text, value = _cell_text(results.cells, method, backbone, case, scale, statistic)
            texts.append(text)
            bold.append(bool(np.isfinite(value) and value == best.get(case)))
        rows.append(Row(method, backbone, texts, bold))
    return rows


def _note(results: Results, scale: float, statistic: str) -> str:
    label = "Interquartile mean over seeds of the" if statistic == "iqm" else "Mean"
    return f"{label} episodic reward (×10^{int(np.log10(scale))}); best per column in bold."


def to_markdown(frame: pd.DataFrame | Results, scale: float = 1e3, statistic: str = "mean") -> str:
    """Table III as Markdown: mean episodic reward ×10³, best per column in bold.

    With several seeds the mean carries its 95% bootstrap CI, and a second table gives the
    interquartile mean over seeds.
    """
    results = Results.of(frame)
    groups = results.groups
    cases = [c for _, members in groups for c in members]
    group_row = (
        "| | | "
        + " | ".join((label if i == 0 else "") for label, members in groups for i, _ in enumerate(members))
        + " |"
    )
    header = "| Method | Backbone | " + " | ".join(cases) + " |"
    lines = [group_row, "|" + "---|" * (len(cases) + 2), header]
    for row in table_rows(results, scale, statistic):
        shown = [f"**{t}**" if b else t for t, b in zip(row.texts, row.best, strict=True)]
        lines.append(
            f"| {method_label(row.method)} | {backbone_label(row.backbone)} | " + " | ".join(shown) + " |"
        )
    note = _note(results, scale, statistic)
    if results.multi_seed and statistic == "mean":
        note += " With several seeds: mean ± half-width of the 95% bootstrap CI over seeds."
    text = "\n".join(lines) + f"\n\n{note}\n"
    if results.multi_seed and statistic == "mean":
        text += "\n" + to_markdown(results, scale, statistic="iqm")
    return text


def to_latex(frame: pd.DataFrame | Results, scale: float = 1e3) -> str:
    r"""Table III as a booktabs ``tabular``, ready to ``\input`` (with seeds, an IQM table follows)."""
    results = Results.of(frame)
    text = _latex(results, scale, "mean")
    if results.multi_seed:
        text += "\n" + _latex(results, scale, "iqm")
    return text


def _latex(results: Results, scale: float, statistic: str) -> str:
    """One booktabs table of ``statistic``."""
    groups = results.groups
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
    for row in table_rows(results, scale, statistic):
        method, backbone, texts, bold = row.method, row.backbone, row.texts, row.best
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
    if results.multi_seed and statistic == "mean":
        caption += " Mean $\\pm$ half-width of the 95\\% bootstrap CI over seeds."
    return "\n".join(lines) + "\n" + caption + "\n"


def terminal_table(frame: pd.DataFrame | Results, title: str, scale: float = 1e3) -> Any:
    """Table III as a Rich table for the terminal (the same rows as the Markdown and LaTeX ones)."""
    from rich.table import Table

    results = Results.of(frame)
    table = Table(title=title, caption=_note(results, scale, "mean"))
    table.add_column("method")
    table.add_column("backbone")
    for case in (c for _, members in results.groups for c in members):
        table.add_column(str(case), justify="right")
    for row in table_rows(results, scale):
        cells = [f"[bold]{t}[/bold]" if b else t for t, b in zip(row.texts, row.best, strict=True)]
        table.add_row(method_label(row.method), backbone_label(row.backbone), *cells)
    return table
