"""A run translates each sentence once, in the driver, and keeps the result as ``translations.json``.

The sentences are every one a training episode of the pack can speak
(:func:`~lancar_bench.language.training_sentences.training_variants`) and the run's cases'. The
table travels to the workers with their tasks, so a worker never calls a translator (for an LLM
translator, the driver is the one place it is called), and a resumed run reads the file instead of
translating again, so its policies see what the first pass's saw. The file is also the record of
what each policy was told: sentence, levels, the translator's rationale and notice.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from lancar_bench.language.training_sentences import training_variants
from lancar_bench.matrix import RunConfig
from lancar_bench.provenance import translator_provenance
from lancar_bench.registry import load_plugin, load_scenario, load_translator
from lancar_bench.store import RunStore

Table = dict[str, dict[str, str | None]]
"""Sentence -> the levels its translation gave (None where it says nothing)."""


def uses_translator(method: str) -> bool:
    """Whether the encoder ``method`` reads sentences through the run's translator."""
    return bool(getattr(load_plugin("encoders", method), "uses_translator", False))


def run_sentences(config: RunConfig) -> list[str]:
    """Every sentence the run's policies can be told: training sentences first, then the cases'.

    A case whose ground changes contributes the sentence of each of its segments.
    """
    pack = load_scenario(config.scenario)
    sentences = [entry.description for entry in training_variants(pack)]
    sentences += [view.description for case in config.cases for view in pack.case(case).views()]
    return list(dict.fromkeys(sentences))


def translate(translator: str, sentences: Iterable[str]) -> list[dict[str, Any]]:
    """The entries of ``translations.json`` for ``sentences``, translated by ``translator``."""
    sentences = list(sentences)
    translations = load_translator(translator).translate_many(sentences)
    return [
        {
            "sentence": sentence,
            "levels": dict(translation.levels),
            "rationale": dict(translation.rationale),
            "notice": translation.notice,
            "notes": list(translation.notes),
        }
        for sentence, translation in zip(sentences, translations, strict=True)
    ]


def table(record: dict[str, Any]) -> Table:
    """The levels of each sentence of a ``translations.json`` record."""
    return {entry["sentence"]: dict(entry["levels"]) for entry in record["translations"]}


def prepare_translations(config: RunConfig, store: RunStore) -> Table | None:
    """The run's translations, written to its folder first (None when no method reads sentences).

    A resumed run keeps the translations it has and translates only sentences they lack.
    """
    if not any(uses_translator(method) for method in config.methods):
        return None
    sentences = run_sentences(config)
    record = store.read_translations()
    fresh = record is None or record.get("translator", {}).get("name") != config.translator
    if fresh:
        record = {"translator": translator_provenance(config.translator), "translations": []}
    known = table(record)
    missing = [sentence for sentence in sentences if sentence not in known]
    if fresh or missing:
        record["translations"] = record["translations"] + translate(config.translator, missing)
        store.write_translations(record)
    return table(record)
