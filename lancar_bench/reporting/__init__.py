"""Reporting: a run's results as tables, summary and figures.

Results in (:mod:`.inputs`), statistics (:mod:`.statistics`), Table III in Markdown, LaTeX and the
terminal (:mod:`.tables`), ``summary.md`` (:mod:`.summary`), figures (:mod:`.figures`), and a run
folder's outputs written from its saved results (:mod:`.render`).
"""
