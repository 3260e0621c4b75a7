"""The matrix starts its longest tasks first, with the real runner and local workers."""

from lancar_bench.matrix import RunConfig
from lancar_bench.runner import run_matrix
from lancar_bench.scheduling import training_seconds
from lancar_bench.training import resolve_config


def test_one_worker_trains_the_costliest_agents_first_then_evaluates(tmp_path):
    config = RunConfig(
        cases=("A",),
        methods=("none",),
        backbones=("ppo", "ars", "td3"),
        preset="smoke",
        episodes=1,
        episode_steps=50,
    )
    order = []
    run_matrix(
        config, tmp_path / "run", workers=1, on_progress=lambda kind, *rest: order.append((kind, rest[2]))
    )
    finished = [(kind, key) for kind, key in order if kind in ("train", "eval")]
    trainings = [key.split("__")[1] for kind, key in finished if kind == "train"]
    cost = {b: training_seconds(b, resolve_config(b, "none", preset="smoke").train_steps) for b in trainings}
    assert trainings == sorted(cost, key=cost.get, reverse=True)
    assert [kind for kind, _ in finished] == ["train"] * 3 + [
        "eval"
    ] * 3  # a cell is shorter than any training
