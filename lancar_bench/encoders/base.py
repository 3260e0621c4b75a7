"""The encoder interface: a fixed-size context vector per (terrain, phase)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from functools import partial
from typing import Any, ClassVar, Literal

import numpy as np

from lancar_bench.language.translation import TranslationTable, Translator
from lancar_bench.registry import load_translator
from lancar_bench.scenarios import ScenarioPack, ScenarioTerrain

Phase = Literal["train", "eval"]
PHASES: tuple[str, ...] = ("train", "eval")


class ContextEncoder(ABC):
    """Encodes the context of an episode's terrain for the policy.

    An encoder is built for one scenario pack, so its dimension is known before training.
    Plugins subclass this and register under the ``lancar_bench.encoders`` entry-point group;
    the registry calls ``EncoderClass(pack, **options)``.

    Example:
        >>> from lancar_bench.registry import load_scenario
        >>> from lancar_bench.encoders.builtin import EmbeddingEncoder
        >>> pack = load_scenario("lancar-paper")
        >>> EmbeddingEncoder(pack).encode(pack.case("B"), "eval").shape
        (25,)
    """

    name: ClassVar[str] = "encoder"
    label: ClassVar[str] = ""
    """The method's name in tables and figures ("": the registry name)."""
    order: ClassVar[int] = 100
    """Where the method stands among the rows of a table (the built-ins are 0 to 3)."""
    uses_translator: ClassVar[bool] = False
    """Whether it reads sentences through a translator. Then it takes ``translator=<name>`` and
    ``translations=<sentence: levels>`` and reads sentences through :func:`run_translator`: a run
    translates every sentence once, before it starts (``translations.json``), passes the table, and
    records its ``--translator`` with the episodes."""

    def __init__(self, pack: ScenarioPack) -> None:
        self.pack = pack

    @property
    @abstractmethod
    def dim(self) -> int:
        """Length of the context vector (0: the policy sees no context)."""

    @abstractmethod
    def encode(self, terrain: ScenarioTerrain, phase: Phase) -> np.ndarray:
        """The context vector (float32, shape ``(dim,)``) for an episode on ``terrain``."""

    def told_levels(self, terrain: ScenarioTerrain, phase: Phase) -> dict[str, str | None]:
        """The property levels the policy was told, for results tables (None where it was told none)."""
        return {}


def run_translator(
    translator: Translator | str = "lexicon",
    translations: Mapping[str, Mapping[str, str | None]] | None = None,
    translator_options: Mapping[str, Any] | None = None,
) -> Translator:
    """The translator an encoder with ``uses_translator`` reads sentences through.

    With ``translations`` (a run's table), the table: sentences are never translated again, and only a
    sentence it lacks loads ``translator`` (options ``translator_options``). Without it, ``translator``
    itself (an instance, or a registered name).
    """
    if not isinstance(translator, str):
        return translator if translations is None else TranslationTable(translations, lambda: translator)
    named = partial(load_translator, translator, **(translator_options or {}))
    return named() if translations is None else TranslationTable(translations, named)
