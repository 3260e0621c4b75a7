"""What a translator returns, and the interface every translator plugin satisfies."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from lancar_bench.context import Levels, encode_levels, normalise_levels
from lancar_bench.errors import LancarError
from lancar_bench.terrain import PROPERTY_NAMES

NO_GROUND_NOTICE = "the sentence says nothing about the ground; every property is unknown"


@dataclass(frozen=True)
class Translation:
    """Levels read from a sentence, why each was chosen, and any notice for the user.

    ``levels`` has all five properties; None means the sentence does not say.
    """

    levels: Levels
    rationale: dict[str, str] = field(default_factory=dict)
    notice: str | None = None
    notes: tuple[str, ...] = ()
    """What the translator corrected or set aside while reading ("'stifness' read as 'stiffness'")."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "levels", normalise_levels(self.levels))

    @property
    def embedding(self) -> np.ndarray:
        """The 25-float concatenated one-hot of the levels."""
        return encode_levels(self.levels)

    @property
    def known(self) -> tuple[str, ...]:
        """Properties with a level."""
        return tuple(name for name in PROPERTY_NAMES if self.levels[name] is not None)


class Translator(ABC):
    """Turns a sentence about the ground into property levels.

    Plugins subclass this (or provide the same ``name`` and ``translate``) and register under the
    ``lancar_bench.translators`` entry-point group.

    Example:
        >>> from lancar_bench.language.lexicon import LexiconTranslator
        >>> LexiconTranslator().translate("very low friction and very high damping").levels["damping"]
        'very high'
    """

    name: ClassVar[str] = "translator"

    @classmethod
    def run_provenance(cls) -> dict[str, Any]:
        """What a run's ``config.json`` records about this translator (``name``, ``cache``)."""
        return {"name": cls.name, "cache": None}

    @abstractmethod
    def translate(self, text: str) -> Translation:
        """Levels for one sentence; never invents a level the sentence gives no ground for."""

    def translate_many(self, texts: list[str]) -> list[Translation]:
        """Translate several sentences (plugins may batch)."""
        return [self.translate(text) for text in texts]


class TranslationTable(Translator):
    """Translations made once, read back: a run's ``translations.json`` as a translator.

    Args:
        levels: the levels of each sentence, as the run's translator gave them.
        fallback: makes a translator for a sentence the table lacks (e.g. a case of another pack
            given to a run's agent); without it, such a sentence is an error.
    """

    name = "table"

    def __init__(
        self,
        levels: Mapping[str, Mapping[str, str | None]],
        fallback: Callable[[], Translator] | None = None,
    ) -> None:
        self.levels = dict(levels)
        self._fallback = fallback
        self._translator: Translator | None = None

    def translate(self, text: str) -> Translation:
        """The recorded levels of ``text``; the fallback translator's for a sentence not recorded."""
        if text in self.levels:
            return Translation(self.levels[text])
        if self._fallback is None:
            raise LancarError(
                f"{text!r} is not among the {len(self.levels)} sentences the run translated "
                "(translations.json)"
            )
        if self._translator is None:
            self._translator = self._fallback()
        return self._translator.translate(text)
