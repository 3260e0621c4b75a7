"""Tests of the example plugins run when the plugins are installed.

``pip install -e plugins/NAME`` for each (the README's test command does). A plugin that is not
installed has its tests skipped, unless ``LANCAR_BENCH_REQUIRE_PLUGINS=1`` (CI sets it), where a
missing plugin fails the run instead of hiding it.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from plugin_requirements import PACKAGES, REQUIRED, missing


def pytest_ignore_collect(collection_path: Path, config: pytest.Config) -> bool | None:
    """Skip the tests of a plugin that is not installed (unless plugins are required)."""
    for folder in PACKAGES:
        if folder in collection_path.parts and missing(folder) and not REQUIRED:
            return True
    return None
