"""lancar-bench: a benchmark for language-guided, context-aware legged locomotion.

Importing the package registers the Gymnasium environment ``lancar_bench/Quadruped-v0``.
Nothing heavier (PyBullet, torch, plugins) is imported until it is used.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from lancar_bench.envs.registration import ENV_ID, register_envs

try:
    __version__ = version("lancar-bench")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

register_envs()

__all__ = ["ENV_ID", "__version__"]
