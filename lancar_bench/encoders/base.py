"""The encoder interface: a fixed-size context vector per (terrain, phase)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar, Literal

import numpy as np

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
    """Whether it reads sentences through a translator: then it takes ``translator=<name>``, and a run
    passes its ``--translator`` to it and records the translator with its episodes."""

    def __init__(self, pack: ScenarioPack) -> None:
        self.pack = pack

    @property
    @abstractmethod
    def dim(self) -> int:
        """Length of the context vector (0: the policy sees no context)."""

    @abstractmethod
    def encode(self, terrain: ScenarioTerrain, phase: Phase) -> np.ndarray:
        """The context vector (float32, shape ``(dim,)``) for an episode on ``terrain``."""

    def describe(self, terrain: ScenarioTerrain, phase: Phase) -> dict[str, str | None]:
        """The context levels the agent saw, for results tables (None where it saw none)."""
        return {}
