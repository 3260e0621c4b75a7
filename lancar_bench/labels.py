"""How tables and figures name and order methods and backbones: each plugin says so itself.

A plugin class carries ``label`` and ``order`` (``ContextEncoder``, ``Backbone``). A name that is not
registered here (a CSV from elsewhere, a plugin that is not installed or does not load) keeps its
own name and sorts after the registered ones.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import cache
from typing import Any

from lancar_bench.registry import PluginError, load_plugin

METHODS, BACKBONES = "encoders", "backbones"
UNREGISTERED_ORDER = 1_000


@cache
def _plugin(kind: str, name: str) -> Any:
    try:
        return load_plugin(kind, name)
    except PluginError:
        return None


def method_label(name: str) -> str:
    """``"embedding"`` -> ``"LANCAR (Embedding)"``."""
    return getattr(_plugin(METHODS, name), "label", "") or name


def backbone_label(name: str) -> str:
    """``"ars"`` -> ``"ARS"``."""
    return getattr(_plugin(BACKBONES, name), "label", "") or name.upper()


def ordered(kind: str, names: Iterable[str]) -> list[str]:
    """The distinct ``names`` in table order: by each plugin's ``order``, then by name."""
    distinct = dict.fromkeys(str(n) for n in names)
    return sorted(distinct, key=lambda n: (getattr(_plugin(kind, n), "order", UNREGISTERED_ORDER), n))
