"""End-to-end: a smoke matrix that uses every example plugin through the real CLI.

The ood-terrains pack (lancar-bench-terrains), the cem backbone (lancar-bench-cem) beside the
built-in ars, and the minilm translator (lancar-bench-minilm) for the embedding method.
"""

import json
import subprocess
import sys

import pandas as pd
import pytest
from plugin_requirements import PACKAGES, REQUIRED, missing

pytestmark = pytest.mark.slow
if missing(*PACKAGES) and not REQUIRED:
    pytest.skip(f"example plugins not installed: {', '.join(missing(*PACKAGES))}", allow_module_level=True)


def lancar_bench(*args):
    return subprocess.run(
        [sys.executable, "-m", "lancar_bench.cli", *args], capture_output=True, text=True, timeout=900
    )


def test_list_shows_every_example_plugin_with_its_distribution():
    result = lancar_bench("list", "--json")
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    found = {
        (kind, p["name"]): p["distribution"] for kind in document if kind != "errors" for p in document[kind]
    }
    assert found[("backbones", "cem")] == "lancar-bench-cem"
    assert found[("translators", "minilm")] == "lancar-bench-minilm"
    assert found[("scenarios", "ood-terrains")] == "lancar-bench-terrains"
    assert document["errors"] == []


def test_a_smoke_matrix_runs_on_the_plugin_pack_with_the_plugin_backbone_and_translator(tmp_path):
    out = tmp_path / "run"
    result = lancar_bench(
        "run", "--scenario", "ood-terrains", "--cases", "frozen-lake,slippery-soft",
        "--methods", "none,embedding", "--backbones", "cem,ars", "--translator", "minilm",
        "--preset", "smoke", "--episodes", "2", "--workers", "2", "--out", str(out),
    )  # fmt: skip
    assert result.returncode == 0, result.stderr + result.stdout
    episodes = pd.read_csv(out / "episodes.csv")
    assert len(episodes) == 2 * 2 * 2 * 2  # cases x methods x backbones x episodes
    assert set(episodes["scenario"]) == {"ood-terrains"}
    assert set(episodes["backbone"]) == {"cem", "ars"}
    assert set(episodes["translator"].dropna()) <= {"minilm", ""}
    from lancar_bench.registry import load_scenario, load_translator

    # the embedding agents saw what minilm reads from each case's sentence
    minilm, pack = load_translator("minilm"), load_scenario("ood-terrains")
    for case in ("frozen-lake", "slippery-soft"):
        levels = minilm.translate(pack.case(case).description).levels
        seen = episodes[(episodes["method"] == "embedding") & (episodes["case"] == case)]
        for prop, level in levels.items():
            assert set(seen[f"level_{prop}"].fillna("unknown")) == {level or "unknown"}, (case, prop)
    assert "frozen-lake" in (out / "table.md").read_text()
