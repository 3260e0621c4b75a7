"""Tests of the example plugins run when the plugins are installed.

``pip install -e plugins/NAME`` for each (the README's test command does). A plugin that is not
installed has its tests skipped, unless ``LANCAR_BENCH_REQUIRE_PLUGINS=1`` (CI sets it), where a
missing plugin fails the run instead of hiding it.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

PACKAGES = {
    "lancar-bench-cem": "lancar_bench_cem",
    "lancar-bench-minilm": "lancar_bench_minilm",
    "lancar-bench-terrains": "lancar_bench_terrains",
}
REQUIRED = os.environ.get("LANCAR_BENCH_REQUIRE_PLUGINS") == "1"


def missing(*folders: str) -> list[str]:
    """The plugin folders among ``folders`` whose package is not importable."""
    return [folder for folder in folders if importlib.util.find_spec(PACKAGES[folder]) is None]


def pytest_ignore_collect(collection_path: Path, config: pytest.Config) -> bool | None:
    """Skip the tests of a plugin that is not installed (unless plugins are required)."""
    for folder, _ in PACKAGES.items():
        if folder in collection_path.parts and missing(folder) and not REQUIRED:
            return True
    return None
