"""Built-in scenario packs, shipped as package data ``lancar_bench.packs``.

Each pack is a TOML file here; the entry points in ``pyproject.toml``
(``lancar_bench.scenarios``) name the functions below.
"""

from __future__ import annotations

from lancar_bench.scenarios import ScenarioPack, packaged_pack


def lancar_paper() -> ScenarioPack:
    """The LANCAR paper's pack: 8 training terrains and the evaluation cases A-J."""
    return packaged_pack(__name__, "lancar-paper.toml")


def lancar_transitions() -> ScenarioPack:
    """Ground that changes under the robot: 7 walks over two stretches, a sentence for each."""
    return packaged_pack(__name__, "lancar-transitions.toml")
