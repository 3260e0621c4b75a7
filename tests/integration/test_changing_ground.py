"""Ground that changes under the robot, with the sentence that announces each stretch: the pack,
the context wrapper, training episodes with a boundary, results per stretch and the CLI."""

import json

import numpy as np
import pandas as pd
import pytest

from lancar_bench.context import value_to_level
from lancar_bench.encoders.wrapper import make_context_env
from lancar_bench.evaluation import evaluate
from lancar_bench.registry import load_scenario
from lancar_bench.terrain import PROPERTY_NAMES


@pytest.fixture(scope="module")
def pack():
    return load_scenario("lancar-transitions")


def test_the_pack_has_walks_over_two_stretches_each_value_justified(pack):
    assert len(pack.cases) >= 6
    for case in pack.cases:
        assert len(case.segments) == 2 and case.context_level == "high"
        assert 0.5 <= case.segments[1].start <= 0.9  # both stretches are walked in a 500-step episode
        for segment in case.segments:
            for prop in PROPERTY_NAMES:
                stated = segment.why[prop].rsplit(":", 1)[-1].strip()
                assert stated == value_to_level(prop, getattr(segment.terrain, prop)), (case.id, prop)
    assert pack.training_transitions == 0.5 and len(pack.training) == 8


def steps_until(env, condition, limit=500):
    infos = []
    for _ in range(limit):
        obs, _, terminated, truncated, info = env.step(np.zeros(14, np.float32))
        infos.append((obs, info))
        if condition(info) or terminated or truncated:
            break
    return infos


def test_the_context_changes_exactly_once_when_the_base_crosses_the_boundary(pack):
    env = make_context_env(pack, "oracle", pack.cases, "eval", 500)
    obs, info = env.reset(seed=0, options={"terrain_id": "A"})
    first = obs[-25:].copy()
    assert info["segment"] == 0 and info["context"]["lateral_friction"] == "high"  # dry concrete
    walk = [(obs, info)] + steps_until(env, lambda i: False, 500)
    segments = [i["segment"] for _, i in walk]
    assert segments == sorted(segments) and set(segments) == {0, 1}  # one change, forward
    crossing = segments.index(1)
    assert walk[crossing][1]["x"] >= 0.7 > walk[crossing - 1][1]["x"]
    contexts = [o[-25:] for o, _ in walk]
    changes = [k for k in range(1, len(contexts)) if not np.array_equal(contexts[k], contexts[k - 1])]
    assert changes == [crossing]
    assert np.array_equal(contexts[0], first)
    assert walk[-1][1]["context"]["lateral_friction"] == "very low"  # ice after the bridge
    assert walk[-1][1]["terrain"]["lateral_friction"] == 0.05
    env.close()


def test_an_evaluation_reports_the_distance_and_fall_of_each_stretch_and_seeds_reproduce(pack):
    run = lambda: evaluate(lambda o: np.zeros(14, np.float32), pack, "none", [pack.case("C")], "eval", 2, 400)  # noqa: E731
    first, again = run(), run()
    assert first == again
    for result in first:
        assert len(result.segment_distances) == 2
        assert result.segment_distances[0] == pytest.approx(0.6, abs=0.02)  # the meadow, walked to its end
        assert sum(result.segment_distances) == pytest.approx(result.distance, abs=0.02)
        assert result.fell_segment is None or result.fell_segment in (0, 1)


def test_training_episodes_change_ground_at_a_random_boundary_and_the_context_follows(pack):
    env = make_context_env(pack, "indexing", pack.training, "train", 500, selector="cycle")
    assert env.transitions == 0.5
    changed = 0
    for episode in range(6):
        obs, info = env.reset(seed=7 if episode == 0 else None)
        first_index = int(np.argmax(obs[-8:]))
        walk = steps_until(env, lambda i: i["segment"] == 1, 400)
        if walk[-1][1]["segment"] == 1:
            changed += 1
            second_index = int(np.argmax(walk[-1][0][-8:]))
            assert second_index != first_index  # another training terrain, told by its index
            assert 0.5 <= walk[-1][1]["x"] and walk[-2][1]["x"] < 1.0
    assert 0 < changed < 6
    env.close()


def test_a_run_on_the_pack_writes_per_stretch_columns_and_translations_of_each_sentence(cli, tmp_path, pack):
    out = tmp_path / "transitions"
    result = cli(
        "run", "--scenario", "lancar-transitions", "--cases", "A,B", "--methods", "none,embedding",
        "--backbones", "ars", "--preset", "smoke", "--episodes", "1", "--workers", "2", "--out", str(out),
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    episodes = pd.read_csv(out / "episodes.csv")
    assert len(episodes) == 4
    assert set(episodes.fell_segment.dropna().astype(int)) <= {0, 1}
    assert all(len(json.loads(d)) == 2 for d in episodes.segment_distance)
    told = {e["sentence"] for e in json.loads((out / "translations.json").read_text())["translations"]}
    assert {view.description for view in pack.case("A").views()} <= told
    assert (out / "table.md").is_file()


def test_rollout_walks_a_case_patch_by_patch(cli, tmp_path):
    gif = tmp_path / "walk.gif"
    result = cli(
        "rollout", "--out", str(gif), "--case", "lancar-transitions:A", "--steps", "40", "--frame-every", "20"
    )
    assert result.returncode == 0, result.stderr
    assert gif.is_file() and "from 0.7 m" in result.stdout
    bad = cli("rollout", "--out", str(tmp_path / "x.gif"), "--case", "lancar-transitions")
    assert bad.returncode == 2 and "must be PACK:ID" in bad.stderr
