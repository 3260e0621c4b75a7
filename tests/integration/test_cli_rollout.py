"""End-to-end: the real ``lancar-bench rollout`` command, run as a user runs it."""

from PIL import Image


def test_rollout_writes_a_gif_of_the_walk(tmp_path, cli):
    out = tmp_path / "walk.gif"
    result = cli(
        "rollout",
        "--terrain",
        "lateral_friction=0.3",
        "--terrain",
        "damping=0.4",
        "--steps",
        "40",
        "--out",
        str(out),
    )
    assert result.returncode == 0, result.stderr
    assert "distance" in result.stdout and "lateral_friction" in result.stdout
    with Image.open(out) as gif:
        assert gif.n_frames == 11  # the first frame, then one every 4 steps
        assert gif.size == (320, 240)


def test_bad_terrain_is_one_clear_line_exit_2_and_nothing_written(tmp_path, cli):
    out = tmp_path / "walk.gif"
    for bad, expected in [
        ("lateral_friction=1.7", "lateral_friction=1.7 is outside its valid range [0, 1]"),
        ("frictio=0.3", "unknown terrain property 'frictio'; valid properties are restitution"),
        ("damping", "is not of the form key=value"),
        ("damping=wet", "'wet' is not a number"),
    ]:
        result = cli("rollout", "--terrain", bad, "--out", str(out))
        assert result.returncode == 2, (bad, result)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], (bad, result.stderr)
        assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_bad_robot_steps_and_output_name_exit_2(tmp_path, cli):
    assert cli("rollout", "--robot", "spot", "--out", str(tmp_path / "w.gif")).returncode == 2
    assert cli("rollout", "--steps", "0", "--out", str(tmp_path / "w.gif")).returncode == 2
    result = cli("rollout", "--out", str(tmp_path / "w.png"))
    assert result.returncode == 2 and "must end in .gif" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_version(cli):
    result = cli("--version")
    assert result.returncode == 0 and result.stdout.startswith("lancar-bench ")
