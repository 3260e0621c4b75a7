"""Embedding and Oracle train the same agent: the run trains it once and says so."""

import json

import torch as th

from lancar_bench.matrix import RunConfig, TrainCell
from lancar_bench.runner import run_matrix, training_config_for
from lancar_bench.shared_training import training_fingerprint
from lancar_bench.training import load_agent, resolve_config, train


def fingerprint(method, **kw):
    return training_fingerprint(resolve_config("ars", method, preset="smoke", **kw))


def test_the_fingerprint_tells_apart_what_trains_differently():
    assert fingerprint("embedding") == fingerprint(
        "oracle"
    )  # the lexicon reads every training sentence exactly
    assert len({fingerprint(m) for m in ("none", "indexing", "embedding")}) == 3
    assert fingerprint("embedding", seed=1) != fingerprint("embedding")
    assert fingerprint("embedding", train_steps=6400) != fingerprint("embedding")


def test_agents_with_one_fingerprint_come_out_identical_when_trained_apart(tmp_path):
    """The premise of sharing, checked: two separate trainings give the same weights and statistics."""
    agents = {}
    for method in ("embedding", "oracle"):
        folder = train(resolve_config("ars", method, preset="smoke", seed=4), tmp_path / method)
        agents[method] = load_agent(folder)[0]
    weights = [th.nn.utils.parameters_to_vector(a.model.policy.parameters()) for a in agents.values()]
    assert th.equal(*weights) and weights[0].abs().sum() > 0
    assert agents["embedding"].normaliser == agents["oracle"].normaliser


def test_a_run_trains_a_shared_agent_once_and_records_whose_training_it_is(tmp_path):
    config = RunConfig(
        cases=("A", "F"), methods=("embedding", "oracle", "none"), backbones=("ars",), preset="smoke",
        episodes=1, episode_steps=50,
    )  # fmt: skip
    events = []
    outcome = run_matrix(config, tmp_path / "run", workers=2, on_progress=lambda *e: events.append(e))
    trained = [e for e in events if e[0] == "train"]
    assert len(trained) == 3 and not outcome.failures
    assert sum(seconds is not None for *_, seconds in trained) == 2  # two trainings ran, not three
    oracle = tmp_path / "run" / "agents" / TrainCell("oracle", "ars", 0).key
    record = json.loads((oracle / "config.json").read_text())
    assert record["shared_training"]["trained_as"] == "embedding__ars__s0"
    assert record["config"] == training_config_for(config, TrainCell("oracle", "ars", 0)).as_dict()
    assert (oracle / "model.zip").read_bytes() == (
        oracle.parent / "embedding__ars__s0" / "model.zip"
    ).read_bytes()
    cells = sorted(p.name for p in (tmp_path / "run" / "cells").glob("*.csv"))
    assert len(cells) == 6 and any(name.startswith("A__oracle") for name in cells)
