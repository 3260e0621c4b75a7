"""Shared fixtures. Environments are made fresh per test and always closed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator, Sequence
from importlib import metadata
from pathlib import Path

import gymnasium as gym
import pytest

import lancar_bench
from lancar_bench import registry


@pytest.fixture
def make_env() -> Iterator:
    """A factory for ``lancar_bench/Quadruped-v0`` envs that closes them at the end of the test."""
    made: list[gym.Env] = []

    def factory(**kwargs):
        env = gym.make(lancar_bench.ENV_ID, **kwargs)
        made.append(env)
        return env

    yield factory
    for env in made:
        env.close()


def cli_command(*args: str) -> list[str]:
    """The argv of the real ``lancar-bench`` command line."""
    return [sys.executable, "-m", "lancar_bench.cli", *args]


def run_cli(
    *args: str,
    stdin: str | None = None,
    timeout: float = 900,
    env: dict[str, str] | None = None,
    prefix: Sequence[str] = (),
) -> subprocess.CompletedProcess:
    """Run the real ``lancar-bench`` command line in a subprocess, as a user would.

    ``prefix`` runs it under another command (e.g. strace); ``env`` replaces the environment.
    """
    return subprocess.run(
        [*prefix, *cli_command(*args)],
        capture_output=True,
        text=True,
        input=stdin,
        timeout=timeout,
        env=env,
    )


def kill_after_first_cell(out: Path, *args: str, env: dict[str, str] | None = None) -> None:
    """Start ``lancar-bench run ARGS --out OUT`` and SIGKILL it (and its workers) once a cell is committed."""
    process = subprocess.Popen(
        cli_command("run", *args, "--out", str(out)),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        env=env,
    )
    deadline = time.time() + 600
    while time.time() < deadline and not list((out / "cells").glob("*.csv")):
        time.sleep(0.2)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()


@pytest.fixture(scope="session")
def cli():
    """The :func:`run_cli` helper, for end-to-end tests."""
    return run_cli


@pytest.fixture(scope="session")
def kill_run():
    """The :func:`kill_after_first_cell` helper, for kill-and-resume tests."""
    return kill_after_first_cell


class FakeDist:
    def __init__(self, name, version="1.0"):
        self.name, self.version = name, version


def fake_entry_point(name, value, group, dist):
    entry_point = metadata.EntryPoint(name=name, value=value, group=group)
    return entry_point._for(FakeDist(dist)) if hasattr(entry_point, "_for") else entry_point


@pytest.fixture
def fake_plugins(monkeypatch):
    """Entry points added to the real ones for this test: append ``fake_entry_point(...)``."""
    real = metadata.entry_points
    extra = []

    def entry_points(group=None, **kw):
        if group is None:  # another library listing every group (fsspec does, on import)
            return real(**kw)
        return list(real(group=group, **kw)) + [ep for ep in extra if ep.group == group]

    monkeypatch.setattr(registry.metadata, "entry_points", entry_points)
    registry.load_scenario.cache_clear()
    yield extra
    registry.load_scenario.cache_clear()


def corner_terrains():
    """The 32 corners of the five-property box: every property at its lower or upper bound."""
    import itertools

    from lancar_bench.terrain import PROPERTY_NAMES, PROPERTY_SPACE

    for bits in itertools.product((0, 1), repeat=len(PROPERTY_NAMES)):
        yield {
            name: PROPERTY_SPACE[name].upper if bit else PROPERTY_SPACE[name].lower
            for name, bit in zip(PROPERTY_NAMES, bits, strict=True)
        }
