"""The run folder's names and the episode row: one definition, and the contract users read."""

from lancar_bench.layout import EPISODE_COLUMNS, EpisodeRow
from lancar_bench.matrix import TrainCell

CONTRACT = (
    "run_id", "scenario", "case", "context_level", "method", "backbone", "seed", "episode", "eval_seed",
    "reward", "distance", "steps", "fell", "translator", "level_restitution", "level_lateral_friction",
    "level_rolling_friction", "level_stiffness", "level_damping", "config_hash", "segment_distance",
    "fell_segment",
)  # fmt: skip


def test_the_episode_columns_are_the_published_ones_in_order():
    assert EPISODE_COLUMNS == CONTRACT


def test_a_row_expands_the_levels_and_leaves_untold_ones_empty():
    row = EpisodeRow(
        run_id="r", scenario="lancar-paper", case="B", context_level="low", method="embedding",
        backbone="ars", seed=0, episode=3, eval_seed=1_000_003, reward=1.5, distance=2.0, steps=500,
        fell=False, translator="lexicon", levels={"lateral_friction": "very low", "damping": None},
        config_hash="abc",
    ).as_row()  # fmt: skip
    assert tuple(row) == CONTRACT
    assert (
        row["level_lateral_friction"] == "very low" and row["level_damping"] == "" == row["level_stiffness"]
    )


def test_agent_keys_read_back_and_other_names_are_not_agents():
    cell = TrainCell("oracle", "td3", 12)
    assert TrainCell.from_key(cell.key) == cell
    assert TrainCell.from_key("notes__ars") is None and TrainCell.from_key("a__b__seed1") is None
