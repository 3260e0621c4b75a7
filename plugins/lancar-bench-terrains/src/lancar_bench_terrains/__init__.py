"""Out-of-distribution scenes for lancar-bench, registered as the scenario pack ``ood-terrains``."""

from __future__ import annotations

from lancar_bench.scenarios import ScenarioPack, packaged_pack


def ood_terrains() -> ScenarioPack:
    """New scenes (frozen lake, muddy trail, wet floor, deep snow, ...) for agents trained on lancar-paper."""
    return packaged_pack(__name__, "ood-terrains.toml")
