import numpy as np
import pytest

from lancar_bench.context import encode_levels
from lancar_bench.encoders.builtin import EmbeddingEncoder, IndexingEncoder, NoContextEncoder, OracleEncoder
from lancar_bench.language.training_sentences import spoken_variant
from lancar_bench.language.translation import Translation, Translator
from lancar_bench.registry import load_encoder, load_scenario, plugin_names
from lancar_bench.terrain import PROPERTY_NAMES


@pytest.fixture(scope="module")
def pack():
    return load_scenario("lancar-paper")


def test_builtin_encoders_are_registered():
    assert {"none", "indexing", "embedding", "oracle"} <= set(plugin_names("encoders"))


@pytest.mark.parametrize(("name", "dim"), [("none", 0), ("indexing", 8), ("embedding", 25), ("oracle", 25)])
def test_dimension_is_known_before_training(pack, name, dim):
    encoder = load_encoder(name, pack)
    assert encoder.dim == dim
    for terrain in (*pack.training, *pack.cases):
        for phase in ("train", "eval"):
            vector = encoder.encode(terrain, phase)
            assert vector.shape == (dim,) and vector.dtype == np.float32


def test_indexing_is_one_hot_in_training_and_zeros_at_evaluation(pack):
    encoder = IndexingEncoder(pack)
    for terrain in pack.training:
        vector = encoder.encode(terrain, "train")
        assert vector.sum() == 1 and vector[terrain.index] == 1
        assert encoder.encode(terrain, "eval").sum() == 0
    assert all(encoder.encode(case, "eval").sum() == 0 for case in pack.cases)


def test_embedding_uses_the_translator_on_the_sentence(pack):
    class Recording(Translator):
        name = "recording"

        def __init__(self):
            self.seen = []

        def translate(self, text):
            self.seen.append(text)
            return Translation(levels={"damping": "very high"})

    translator = Recording()
    encoder = EmbeddingEncoder(pack, translator=translator)
    case = pack.case("C")
    np.testing.assert_array_equal(encoder.encode(case, "eval"), encode_levels({"damping": "very high"}))
    encoder.encode(case, "eval")
    assert translator.seen == [case.description]  # memoised


def test_embedding_defaults_to_lexicon_and_reads_low_level_cases(pack):
    encoder = EmbeddingEncoder(pack)
    case = pack.case("B")
    np.testing.assert_array_equal(encoder.encode(case, "eval"), encode_levels(case.expected_levels))


def test_oracle_is_the_true_levels_of_what_the_sentence_speaks_of(pack):
    encoder = OracleEncoder(pack)
    for case in pack.cases:
        np.testing.assert_array_equal(encoder.encode(case, "eval"), encode_levels(case.expected_levels))
    # A-E speak of three properties; the scenes F-J of all five.
    assert sum(level is not None for level in encoder.told_levels(pack.case("B"), "eval").values()) == 3
    assert encoder.told_levels(pack.case("H"), "eval") == pack.case("H").true_levels


def test_oracle_and_embedding_see_the_same_in_training(pack):
    oracle, embedding = OracleEncoder(pack), EmbeddingEncoder(pack)
    for terrain in pack.training:
        for properties in [("lateral_friction", "damping", "stiffness"), ("restitution",), PROPERTY_NAMES]:
            spoken = spoken_variant(terrain, properties)
            np.testing.assert_array_equal(oracle.encode(spoken, "train"), embedding.encode(spoken, "train"))


def test_no_context_is_empty(pack):
    assert NoContextEncoder(pack).encode(pack.case("A"), "eval").size == 0


def test_the_oracle_translator_knows_every_training_sentence_and_answers_all_five_true_levels(pack):
    """So ``--translator oracle`` works with training sentences that name 3 to 5 properties."""
    from lancar_bench.language.oracle import OracleTranslator

    translator = OracleTranslator([pack])
    terrain = pack.training[5]
    spoken = spoken_variant(terrain, ("restitution", "stiffness", "damping"))
    assert translator.translate(spoken.description).levels == terrain.true_levels
    assert translator.translate(pack.case("B").description).levels == pack.case("B").true_levels
