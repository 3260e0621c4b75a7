"""A run translates every sentence once, in the driver; its workers and a resumed run read
``translations.json`` instead. The translators here are stand-ins: the lexicon, counting its calls
or refusing every call, registered through faked entry points."""

import importlib
import json

import pytest

from lancar_bench.errors import LancarError
from lancar_bench.language.lexicon import LexiconTranslator
from lancar_bench.language.translation import TranslationTable
from lancar_bench.matrix import EvalCell, RunConfig, TrainCell
from lancar_bench.run_translations import prepare_translations, run_sentences, translate
from lancar_bench.runner import eval_task, train_task
from lancar_bench.store import RunStore
from tests.conftest import fake_entry_point

HERE = "tests.integration.test_run_translations"
CALLS: list[str] = []
"""Sentences the counting translator was asked; read through :func:`calls` (pytest may import this
file under another module name than the entry point does)."""


def calls() -> list[str]:
    """The ``CALLS`` of this module as the faked entry point imported it."""
    return importlib.import_module(HERE).CALLS


class CountingTranslator(LexiconTranslator):
    """The lexicon, recording every sentence it is asked."""

    name = "counting"

    def translate(self, text):
        CALLS.append(text)
        return super().translate(text)


class RefusingTranslator(LexiconTranslator):
    """A translator that must never be called (as a worker's would be)."""

    name = "refusing"

    def translate(self, text):
        raise AssertionError(f"a worker translated {text!r}")


@pytest.fixture
def translators(fake_plugins):
    for name, cls in (("counting", "CountingTranslator"), ("refusing", "RefusingTranslator")):
        fake_plugins.append(fake_entry_point(name, f"{HERE}:{cls}", "lancar_bench.translators", "ours"))
    calls().clear()
    yield
    calls().clear()


def test_the_driver_translates_each_sentence_once_and_a_resume_reads_the_file(translators, tmp_path):
    config = RunConfig(
        cases=("A", "G"),
        methods=("none", "embedding"),
        backbones=("ars",),
        preset="smoke",
        translator="counting",
    )
    store = RunStore(tmp_path)
    table = prepare_translations(config, store)
    sentences = run_sentences(config)
    assert calls() == sentences  # each once, training sentences and cases
    assert list(table) == sentences and len(sentences) > 100
    record = json.loads((tmp_path / "translations.json").read_text())
    assert record["translator"]["name"] == "counting"
    lexicon = LexiconTranslator()
    for entry in record["translations"]:
        assert entry["levels"] == dict(lexicon.translate(entry["sentence"]).levels)
        assert set(entry) == {"sentence", "levels", "rationale", "notice", "notes"}
    calls().clear()
    assert prepare_translations(config, store) == table
    assert calls() == []  # resumed: read, not translated again


def test_a_resume_translates_only_the_sentences_the_file_lacks(translators, tmp_path):
    config = RunConfig(
        cases=("A",), methods=("embedding",), backbones=("ars",), preset="smoke", translator="counting"
    )
    store = RunStore(tmp_path)
    prepare_translations(config, store)
    calls().clear()
    wider = RunConfig(
        cases=("A", "J"), methods=("embedding",), backbones=("ars",), preset="smoke", translator="counting"
    )
    table = prepare_translations(wider, store)
    assert calls() == [run_sentences(wider)[-1]]
    assert len(table) == len(run_sentences(wider))


def test_a_run_without_a_method_that_reads_sentences_writes_no_translations(tmp_path):
    config = RunConfig(methods=("none", "indexing", "oracle"), backbones=("ars",), preset="smoke")
    assert prepare_translations(config, RunStore(tmp_path)) is None
    assert not (tmp_path / "translations.json").exists()


def test_workers_read_the_runs_table_and_never_call_the_translator(translators):
    """Train and evaluate an Embedding agent in this process with a translator that refuses every
    call: the table made by the lexicon is all the worker reads."""
    config = RunConfig(
        cases=("G",),
        methods=("embedding",),
        backbones=("ars",),
        episodes=1,
        preset="smoke",
        translator="refusing",
    )
    table = {entry["sentence"]: entry["levels"] for entry in translate("lexicon", run_sentences(config))}
    trained = train_task(config, TrainCell("embedding", "ars", 0), None, table)
    saved = json.loads(trained.value["config.json"])["config"]
    assert saved["encoder_options"] == {"translator": "refusing", "translations": table}
    rows = eval_task(config, EvalCell("G", "embedding", "ars", 0), "run", trained.value, table).value
    assert [row["level_lateral_friction"] for row in rows] == ["very low"]  # the icy road, from the table
    assert rows[0]["translator"] == "refusing"


def test_a_table_refuses_a_sentence_it_lacks_unless_it_has_a_fallback():
    table = TranslationTable({"icy road": {"lateral_friction": "very low"}})
    assert table.translate("icy road").levels["lateral_friction"] == "very low"
    with pytest.raises(LancarError, match="'dry sand' is not among the 1 sentences the run translated"):
        table.translate("dry sand")
    made = []
    lazy = TranslationTable({}, fallback=lambda: made.append(1) or LexiconTranslator())
    assert made == []  # not loaded until a sentence is missing
    assert lazy.translate("very low friction").levels["lateral_friction"] == "very low"
    lazy.translate("very high friction")
    assert made == [1]
