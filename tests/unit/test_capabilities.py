"""The core asks plugins what it needs to know, instead of knowing the built-ins' names.

The plugins here are stand-ins defined in this module and registered through faked entry points.
"""

import numpy as np

from lancar_bench import labels
from lancar_bench.context import EMBEDDING_DIM
from lancar_bench.encoders.base import ContextEncoder, run_translator
from lancar_bench.language.lexicon import LexiconTranslator
from lancar_bench.matrix import RunConfig, TrainCell
from lancar_bench.provenance import translator_provenance
from lancar_bench.registry import load_translator
from lancar_bench.run_translations import uses_translator
from lancar_bench.runner import training_config_for
from tests.conftest import fake_entry_point

HERE = "tests.unit.test_capabilities"


class SentenceLengthEncoder(ContextEncoder):
    """A third-party encoder that reads sentences through the run's translator."""

    name, label, order, uses_translator = "sentence-length", "Sentence length (ours)", 5, True

    def __init__(self, pack, translator="lexicon", translations=None):
        super().__init__(pack)
        self.translator = run_translator(translator, translations)

    @property
    def dim(self):
        return EMBEDDING_DIM

    def encode(self, terrain, phase):
        return self.translator.translate(terrain.description).embedding


class RecordedTranslator(LexiconTranslator):
    """A translator that reports its own provenance."""

    name = "recorded"

    @classmethod
    def run_provenance(cls):
        return {"name": cls.name, "cache": None, "model": "rules-v2"}


def register(fake_plugins):
    fake_plugins.append(
        fake_entry_point("sentence-length", f"{HERE}:SentenceLengthEncoder", "lancar_bench.encoders", "ours")
    )
    fake_plugins.append(
        fake_entry_point("recorded", f"{HERE}:RecordedTranslator", "lancar_bench.translators", "ours")
    )
    labels._plugin.cache_clear()


def test_a_third_party_encoder_that_reads_sentences_gets_the_runs_translator(fake_plugins):
    register(fake_plugins)
    config = RunConfig(
        methods=("sentence-length",), backbones=("ars",), preset="smoke", translator="recorded"
    )
    training = training_config_for(config, TrainCell("sentence-length", "ars", 0))
    assert uses_translator("sentence-length") and not uses_translator("oracle")
    assert training.encoder_options == {"translator": "recorded"}
    assert training_config_for(config, TrainCell("none", "ars", 0)).encoder_options == {}
    table = {"icy road": {"lateral_friction": "very low"}}
    with_table = training_config_for(config, TrainCell("sentence-length", "ars", 0), table)
    assert with_table.encoder_options == {"translator": "recorded", "translations": table}
    assert training_config_for(config, TrainCell("oracle", "ars", 0), table).encoder_options == {}


def test_tables_name_and_order_methods_and_backbones_as_the_plugins_say(fake_plugins):
    register(fake_plugins)
    assert labels.method_label("sentence-length") == "Sentence length (ours)"
    assert labels.method_label("embedding") == "LANCAR (Embedding)"
    assert labels.method_label("not-installed") == "not-installed"
    assert labels.backbone_label("td3") == "TD3" and labels.backbone_label("xyz") == "XYZ"
    methods = ["zzz", "sentence-length", "oracle", "none", "embedding", "none"]
    assert labels.ordered(labels.METHODS, methods) == [
        "none",
        "embedding",
        "oracle",
        "sentence-length",
        "zzz",
    ]
    assert labels.ordered(labels.BACKBONES, ["ppo", "ars", "cem", "td3"])[:3] == ["ars", "td3", "ppo"]
    labels._plugin.cache_clear()


def test_a_translator_reports_what_the_run_records_of_it(fake_plugins):
    register(fake_plugins)
    assert translator_provenance("recorded") == {"name": "recorded", "cache": None, "model": "rules-v2"}
    assert translator_provenance("lexicon") == {"name": "lexicon", "cache": None}
    assert translator_provenance("llm")["cache"].endswith("llm")
    assert np.asarray(load_translator("recorded").translate("icy road").embedding).shape == (EMBEDDING_DIM,)
