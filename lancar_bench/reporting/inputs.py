"""Results from anywhere (a run's episodes, or a long CSV such as the paper's) in one form.

A results table has ``method, backbone, case`` and either ``reward`` per episode (with ``seed``) or
``mean_episodic_reward`` per cell; method names may be the paper's ("No-Context") or the registry's.
"""

from __future__ import annotations

import pandas as pd

from lancar_bench.errors import LancarError

REQUIRED_COLUMNS = ("method", "backbone", "case", "mean_episodic_reward")
METHOD_ALIASES = {
    "no-context": "none",
    "nocontext": "none",
    "no context": "none",
    "lancar-indexing": "indexing",
    "lancar (indexing)": "indexing",
    "lancar-embedding": "embedding",
    "lancar (embedding)": "embedding",
}


def canonical_method(name: str) -> str:
    """``"No-Context"`` -> ``"none"``; registry names pass unchanged."""
    key = str(name).strip().lower()
    return METHOD_ALIASES.get(key, key)


def normalise_results(frame: pd.DataFrame, source: str = "table") -> pd.DataFrame:
    """Check the columns and bring method and backbone names to registry form."""
    episode_level = "reward" in frame.columns and "mean_episodic_reward" not in frame.columns
    needed = [c for c in REQUIRED_COLUMNS if not (episode_level and c == "mean_episodic_reward")]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise LancarError(
            f"{source}: missing column {', '.join(map(repr, missing))}; "
            f"a results table needs {', '.join(REQUIRED_COLUMNS)}"
        )
    if frame.empty:
        raise LancarError(f"{source}: no rows")
    out = frame.copy()
    out["method"] = out["method"].map(canonical_method)
    out["backbone"] = out["backbone"].astype(str).str.strip().str.lower()
    out["case"] = out["case"].astype(str)
    value = "reward" if episode_level else "mean_episodic_reward"
    try:
        out[value] = pd.to_numeric(out[value], errors="raise")
    except (TypeError, ValueError) as error:
        raise LancarError(
            f"{source}: column {value!r} holds a value that is not a number ({error})"
        ) from None
    if "context_level" not in out.columns:
        out["context_level"] = ""
    return out
