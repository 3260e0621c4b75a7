import tomllib
from importlib import resources

import pytest

from lancar_bench.envs.robot_spec import available_robots, load_robot_spec, parse_robot_spec
from lancar_bench.errors import RobotSpecError


def a1_table():
    return tomllib.loads((resources.files("lancar_bench.envs.robots") / "a1.toml").read_text())


def test_a1_is_shipped_and_loads():
    assert "a1" in available_robots()
    spec = load_robot_spec("a1")
    assert spec.urdf == "a1/a1.urdf"
    assert len(spec.joint_names) == 12 and len(spec.foot_links) == 4


def test_unknown_robot_lists_the_available_ones():
    with pytest.raises(RobotSpecError, match=r"unknown robot 'spot'; available robots are .*a1"):
        load_robot_spec("spot")


def test_a_missing_field_is_named():
    table = a1_table()
    del table["geometry"]["thigh_length"]
    with pytest.raises(RobotSpecError, match="thigh_length"):
        parse_robot_spec(table, source="broken.toml")


def test_a_stance_height_beyond_reach_is_rejected():
    table = a1_table()
    table["stance"]["height"] = 0.9
    with pytest.raises(RobotSpecError, match="leg reach"):
        parse_robot_spec(table)


def test_a_spec_can_be_loaded_from_a_file(tmp_path):
    path = tmp_path / "my_a1.toml"
    path.write_text((resources.files("lancar_bench.envs.robots") / "a1.toml").read_text())
    assert load_robot_spec(str(path)).name == "a1"
