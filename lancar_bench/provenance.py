"""Provenance: what produced a run's numbers (code revision, package versions, host, settings)."""

from __future__ import annotations

import platform
import subprocess
import time
from importlib import metadata
from pathlib import Path
from typing import Any

from lancar_bench.matrix import RunConfig
from lancar_bench.presets import PRESETS
from lancar_bench.registry import load_plugin
from lancar_bench.seeds import evaluation_seeds
from lancar_bench.timing import host_description


def git_revision() -> str:
    """The source tree's git commit (with ``-dirty`` for uncommitted changes), or ``unknown``."""
    root = Path(__file__).resolve().parents[1]
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10
        )
        dirty = subprocess.run(
            ["git", "status", "--porcelain"], cwd=root, capture_output=True, text=True, timeout=10
        )
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    if head.returncode != 0:
        return "unknown"
    return head.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def package_versions() -> dict[str, str]:
    """Versions of the packages that decide the numbers."""
    versions = {"python": platform.python_version()}
    for name in (
        "lancar-bench",
        "gymnasium",
        "pybullet",
        "numpy",
        "torch",
        "stable-baselines3",
        "sb3-contrib",
    ):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def translator_provenance(name: str) -> dict[str, Any]:
    """What the translator ``name`` says a run should record of it (``Translator.run_provenance``)."""
    report = getattr(load_plugin("translators", name), "run_provenance", None)
    return dict(report()) if callable(report) else {"name": name, "cache": None}


def run_record(config: RunConfig, workers: int, run_id: str, executor: str = "local") -> dict[str, Any]:
    """What ``config.json`` holds: the configuration, its hash, and what produced it (and where)."""
    return {
        "run_id": run_id,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "config": config.as_dict(),
        "config_hash": config.config_hash,
        "preset": PRESETS[config.preset],
        "training_seeds": list(config.seeds),
        "evaluation_seeds": evaluation_seeds(config.episodes, config.evaluation_seed_base),
        "translator": translator_provenance(config.translator),
        "workers": workers,
        "executor": executor,
        "host": host_description(),
        "git_revision": git_revision(),
        "versions": package_versions(),
    }
