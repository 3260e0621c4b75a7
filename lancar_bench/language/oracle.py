"""The ``oracle`` translator: the true levels behind a known sentence (an ablation upper bound).

It knows every sentence of the installed scenario packs (training descriptions, the sentences a
pack's ``[training] spoken`` setting generates for its training episodes, and evaluation cases) and
answers with the true levels of that sentence's physical terrain, all five of them. A sentence from
no pack is an error, not a guess.
"""

from __future__ import annotations

from collections.abc import Iterable

from lancar_bench.context import terrain_levels
from lancar_bench.errors import LancarError
from lancar_bench.language.training_sentences import training_variants
from lancar_bench.language.translation import Translation, Translator
from lancar_bench.registry import load_all_scenarios
from lancar_bench.scenarios import ScenarioPack, ScenarioTerrain


class OracleTranslator(Translator):
    """Looks a sentence up among scenario terrains and returns its ground-truth levels."""

    name = "oracle"

    def __init__(self, packs: Iterable[ScenarioPack] | None = None) -> None:
        if packs is None:
            packs = load_all_scenarios()
        self._by_text: dict[str, tuple[str, ScenarioTerrain]] = {}
        for pack in packs:
            segments = [view for case in pack.cases if case.segments for view in case.views()]
            for entry in (*pack.training, *training_variants(pack), *pack.cases, *segments):
                self._by_text.setdefault(self._key(entry.description), (pack.name, entry))

    @staticmethod
    def _key(text: str) -> str:
        return " ".join(text.lower().split())

    def translate(self, text: str) -> Translation:
        """True levels of the scenario terrain described by exactly this sentence."""
        found = self._by_text.get(self._key(text))
        if found is None:
            raise LancarError(
                "the oracle translator only knows the sentences of installed scenario packs; "
                f"{text!r} is not one of them"
            )
        pack, entry = found
        levels = terrain_levels(entry.terrain)
        rationale = {
            name: f"true value {value:g} of {pack}/{entry.id}"
            for name, value in entry.terrain.as_dict().items()
        }
        return Translation(levels=levels, rationale=rationale)
