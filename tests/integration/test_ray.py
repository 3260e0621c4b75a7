"""The Ray executor end to end: same numbers as local, loopback only, on a local 2-CPU cluster."""

import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd
import pytest

if os.environ.get("LANCAR_BENCH_REQUIRE_PLUGINS") != "1":  # CI requires the optional parts
    pytest.importorskip("ray")
pytestmark = pytest.mark.slow

MATRIX = [
    "--preset", "smoke", "--cases", "A,G", "--methods", "none,embedding", "--backbones", "ars,sac",
    "--episodes", "2", "--workers", "2",
]  # fmt: skip
KEYS = ["case", "method", "backbone", "seed", "episode"]
IPV4 = re.compile(r"(?<![\d.])(\d{1,3}\.\d{1,3}\.\d{1,3}\.\d{1,3})(?![\d.])")


def numbers(folder):
    frame = pd.read_csv(folder / "episodes.csv")
    return frame.sort_values(KEYS)[[*KEYS, "reward", "distance", "steps", "fell"]].reset_index(drop=True)


@pytest.fixture(scope="module")
def local_run(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("local") / "run"
    result = cli("run", *MATRIX, "--out", str(out))
    assert result.returncode == 0, result.stderr
    return out


@pytest.fixture(scope="module")
def ray_run(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("ray") / "run"
    default_sessions = set(Path(tempfile.gettempdir(), "ray").glob("session_*"))
    result = cli("run", *MATRIX, "--executor", "ray", "--out", str(out))
    assert result.returncode == 0, result.stderr + result.stdout
    return out, default_sessions


def test_ray_gives_the_numbers_of_the_local_executor(local_run, ray_run):
    pd.testing.assert_frame_equal(numbers(ray_run[0]), numbers(local_run))


def test_the_local_ray_instance_keeps_its_session_in_the_run_folder_and_cleans_up(ray_run):
    out, default_sessions = ray_run
    assert not (out / ".tmp").exists()  # the session's temporary folder is gone
    (session,) = (out / "logs" / "ray").iterdir()  # its logs are kept with the run
    assert (session / "raylet.out").is_file()
    assert set(Path(tempfile.gettempdir(), "ray").glob("session_*")) == default_sessions
    assert not list(Path(tempfile.gettempdir()).glob("lb-ray-*"))  # the short symlink is removed


def test_the_local_ray_instance_names_only_loopback_addresses_in_its_logs(ray_run):
    """Bound to 127.0.0.1, Ray never learns (by probing a public DNS server) any other address."""
    out, _ = ray_run
    found: dict[str, str] = {}
    for path in (out / "logs" / "ray").rglob("*"):
        if path.is_file():
            for address in IPV4.findall(path.read_text(errors="ignore")):
                found.setdefault(address, path.name)
    assert "127.0.0.1" in found  # the node's address is in the logs, so the check can see one
    assert {a for a in found if not a.startswith("127.") and a != "0.0.0.0"} == set(), found


@pytest.mark.skipif(shutil.which("strace") is None, reason="needs strace")
def test_the_local_ray_instance_connects_to_loopback_only(tmp_path, cli):
    """Every connect() of the run and of every Ray process goes to loopback (or a Unix socket)."""
    trace = tmp_path / "connect.trace"
    result = cli(
        "run", *MATRIX[:2], "--cases", "A", "--methods", "none", "--backbones", "ars", "--episodes", "1",
        "--executor", "ray", "--workers", "2", "--out", str(tmp_path / "run"), prefix=tracing(trace),
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert outside_connects(trace) == []


def tracing(trace: Path) -> tuple[str, ...]:
    """A command prefix that records every connect() of a process tree (empty without strace)."""
    return ("strace", "-f", "-e", "trace=connect", "-o", str(trace)) if shutil.which("strace") else ()


def outside_connects(trace: Path) -> list[str]:
    """The inet connect() calls of a trace that go anywhere but loopback."""
    calls = [line for line in trace.read_text().splitlines() if "connect(" in line and "AF_INET" in line]
    assert calls, "strace saw no inet connect at all; the check would prove nothing"
    return [line for line in calls if "127.0.0.1" not in line and '"::1"' not in line]


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture
def ray_cluster(tmp_path):
    """A 2-CPU Ray cluster on loopback, started with ``ray start --head`` and stopped after."""
    home = Path(tempfile.mkdtemp(prefix="lb-home-"))
    (home / "ray_bootstrap_config.yaml").write_text("provider:\n  type: local\n")
    env = {
        **os.environ,
        "HOME": str(home),
        "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
        "RAY_USAGE_STATS_ENABLED": "0",
    }
    ray = [sys.executable, "-m", "ray.scripts.scripts"]
    # Ray 2.61 clusters authenticate by token: the head and the driver read ~/.ray/auth_token
    token = subprocess.run([*ray, "get-auth-token", "--generate"], capture_output=True, env=env, timeout=60)
    assert token.returncode == 0, token.stderr
    port = free_port()
    started = subprocess.run(
        [*ray, "start", "--head", "--num-cpus", "2", "--node-ip-address", "127.0.0.1", "--port", str(port),
         "--include-dashboard", "false", "--disable-usage-stats", "--temp-dir", str(home / "r")],
        capture_output=True, text=True, env=env, timeout=120,
    )  # fmt: skip
    assert started.returncode == 0, started.stderr + started.stdout
    try:
        # the run gets the token but not the single-machine switch: it must set that itself
        yield f"127.0.0.1:{port}", {k: v for k, v in env.items() if k != "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"}
    finally:
        subprocess.run([*ray, "stop", "--force"], capture_output=True, env=env, timeout=120)
        shutil.rmtree(home, ignore_errors=True)


def test_a_run_killed_locally_resumes_on_a_running_cluster_with_the_same_numbers(
    tmp_path, ray_cluster, local_run, cli, kill_run
):
    address, env = ray_cluster
    out = tmp_path / "run"
    kill_run(out, *MATRIX, env=env)
    assert not (out / "episodes.csv").exists()  # it died mid-run
    trace = tmp_path / "connect.trace"
    rest = cli(
        "run", *MATRIX, "--executor", "ray", "--ray-address", address, "--resume", "--out", str(out),
        env=env, prefix=tracing(trace), timeout=300,  # probing for its address, it used to hang
    )  # fmt: skip
    assert rest.returncode == 0, rest.stderr + rest.stdout
    assert "already done" in rest.stdout and " 0 already done" not in rest.stdout
    pd.testing.assert_frame_equal(numbers(out), numbers(local_run))
    if trace.exists():  # joining a loopback cluster, the driver does not probe for its address
        assert outside_connects(trace) == []
