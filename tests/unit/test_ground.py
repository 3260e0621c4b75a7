"""Ground made of patches: the user-facing form and its validation."""

import pytest

from lancar_bench.ground import Ground
from lancar_bench.terrain import Terrain


def test_a_mapping_or_terrain_is_one_flat_patch_and_a_list_is_patches():
    assert Ground.of({"lateral_friction": 0.1}).is_flat_single
    assert Ground.of(Terrain()).patches[0].terrain == Terrain()
    ground = Ground.of(
        [{"from": 0, "stiffness": 0.9}, {"from": 1.5, "lateral_friction": 0.05, "roughness": 2}]
    )
    assert [p.start for p in ground.patches] == [0.0, 1.5] and not ground.is_flat_single
    assert ground.patches[1].terrain.lateral_friction == 0.05 and ground.patches[1].roughness == 2.0
    assert ground.patches[1].terrain.stiffness == Terrain().stiffness  # nominal where unsaid
    assert [ground.index_at(x) for x in (-0.2, 0.0, 1.49, 1.5, 30.0)] == [0, 0, 0, 1, 1]
    assert Ground.of(ground.as_list()) == ground


@pytest.mark.parametrize(
    ("patches", "message"),
    [
        (
            [{"from": 0}, {"from": 2.0}, {"from": 1.0}],
            r"patch #2: patches must be sorted by 'from'; 1 comes after 2",
        ),
        (
            [{"from": 0}, {"from": 1.0}, {"from": 1.0}],
            r"patch #2: it overlaps patch #1, which also starts at 1 m",
        ),
        (
            [{"from": 0}, {"from": 1.0, "lateral_friction": 3.0}],
            r"patch #1: terrain property lateral_friction=3",
        ),
        (
            [{"from": 0}, {"from": 1.0, "grip": 0.3}],
            r"patch #1: unknown terrain property 'grip'.*also have from, roughness",
        ),
        ([{"from": 0.5}], r"patch #0: the first patch must start at 0"),
        ([{"from": 0}, {"from": 500}], r"patch #1: 'from' = 500 is outside \[0, 100\] m"),
        ([{"from": 0, "roughness": 9}], r"patch #0: 'roughness' = 9 cm is outside \[0, 5\] cm"),
        ([{"from": 0}, {"lateral_friction": 0.1}], r"patch #1: 'from' is missing"),
        ([], r"at least one patch"),
    ],
)
def test_bad_patches_raise_a_value_error_naming_the_patch(patches, message):
    with pytest.raises(ValueError, match=message):
        Ground.of(patches)


def test_segment_distances_split_a_walk_at_the_boundaries():
    from lancar_bench.evaluation import segment_distances

    assert segment_distances([0.0], -0.01, 1.5) == (1.51,)
    assert segment_distances([0.0, 0.7], -0.01, 1.5) == pytest.approx((0.71, 0.8))
    assert segment_distances([0.0, 0.7], 0.0, 0.4) == (0.4, 0.0)
    assert segment_distances([0.0, 0.7], 0.0, -0.2) == (0.0, 0.0)  # walked backwards
