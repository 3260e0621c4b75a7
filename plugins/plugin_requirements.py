"""Which example plugins are installed, and whether the tests must have them.

``LANCAR_BENCH_REQUIRE_PLUGINS=1`` (CI sets it): a missing plugin (or the Ray extra) fails the
tests instead of skipping them.
"""

from __future__ import annotations

import importlib.util
import os

PACKAGES = {
    "lancar-bench-cem": "lancar_bench_cem",
    "lancar-bench-minilm": "lancar_bench_minilm",
    "lancar-bench-terrains": "lancar_bench_terrains",
}
REQUIRED = os.environ.get("LANCAR_BENCH_REQUIRE_PLUGINS") == "1"


def missing(*folders: str) -> list[str]:
    """The plugin folders among ``folders`` whose package is not importable."""
    return [folder for folder in folders if importlib.util.find_spec(PACKAGES[folder]) is None]
