"""The four built-in encoders: ``none``, ``indexing``, ``embedding`` and ``oracle``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from lancar_bench.context import EMBEDDING_DIM, encode_levels
from lancar_bench.encoders.base import ContextEncoder, Phase, run_translator
from lancar_bench.language.translation import Translation, Translator
from lancar_bench.scenarios import ScenarioPack, ScenarioTerrain


class NoContextEncoder(ContextEncoder):
    """No-Context: the policy sees only its sensors (a zero-length context)."""

    name = "none"
    label = "No-Context"
    order = 0

    @property
    def dim(self) -> int:
        """Zero."""
        return 0

    def encode(self, terrain: ScenarioTerrain, phase: Phase) -> np.ndarray:
        """An empty vector."""
        return np.zeros(0, dtype=np.float32)


class IndexingEncoder(ContextEncoder):
    """LANCAR-Indexing: one-hot of the training terrain; all zeros at evaluation, as in the paper."""

    name = "indexing"
    label = "LANCAR (Indexing)"
    order = 1

    @property
    def dim(self) -> int:
        """The number of training terrains."""
        return len(self.pack.training)

    def encode(self, terrain: ScenarioTerrain, phase: Phase) -> np.ndarray:
        """One-hot of ``terrain.index`` in training; zeros in evaluation or for a non-training terrain."""
        vector = np.zeros(self.dim, dtype=np.float32)
        if phase == "train" and terrain.index is not None:
            vector[terrain.index] = 1.0
        return vector


class EmbeddingEncoder(ContextEncoder):
    """LANCAR-Embedding: the translator's levels for the terrain's sentence, as 25 one-hot floats.

    Args:
        pack: the scenario pack.
        translator: a translator instance or registered name (default ``lexicon``).
        translations: the levels of each sentence, as a run translated them once (its
            ``translations.json``); then ``translator`` reads only sentences the table lacks.
        translator_options: options for a translator given by name (e.g. the llm's model).
    """

    name = "embedding"
    label = "LANCAR (Embedding)"
    order = 2
    uses_translator = True

    def __init__(
        self,
        pack: ScenarioPack,
        translator: Translator | str = "lexicon",
        translations: Mapping[str, Mapping[str, str | None]] | None = None,
        translator_options: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(pack)
        self.translator = run_translator(translator, translations, translator_options)
        self._cache: dict[str, Translation] = {}

    @property
    def dim(self) -> int:
        """25: five properties times five levels."""
        return EMBEDDING_DIM

    def translation(self, terrain: ScenarioTerrain) -> Translation:
        """The (memoised) translation of the terrain's sentence."""
        if terrain.description not in self._cache:
            self._cache[terrain.description] = self.translator.translate(terrain.description)
        return self._cache[terrain.description]

    def encode(self, terrain: ScenarioTerrain, phase: Phase) -> np.ndarray:
        """The one-hot of the translated levels (zero blocks where the sentence is silent)."""
        return self.translation(terrain).embedding

    def told_levels(self, terrain: ScenarioTerrain, phase: Phase) -> dict[str, str | None]:
        """The translated levels."""
        return dict(self.translation(terrain).levels)


class OracleEncoder(ContextEncoder):
    """Oracle: a perfect translator, the upper bound of what the sentence can tell the policy.

    It encodes the true level of every property the episode's sentence speaks of (``informs``),
    and leaves the others unknown as a sentence leaves them unspoken. In training it therefore
    sees exactly what Embedding sees wherever the translator is exact (the lexicon is, on the
    describer's sentences), so Embedding − Oracle measures translation alone.
    """

    name = "oracle"
    label = "Oracle (upper bound)"
    order = 3

    @property
    def dim(self) -> int:
        """25."""
        return EMBEDDING_DIM

    def encode(self, terrain: ScenarioTerrain, phase: Phase) -> np.ndarray:
        """One-hot of the true levels of the properties the sentence speaks of."""
        return encode_levels(terrain.expected_levels)

    def told_levels(self, terrain: ScenarioTerrain, phase: Phase) -> dict[str, str | None]:
        """The true levels of the properties the sentence speaks of (None elsewhere)."""
        return dict(terrain.expected_levels)
