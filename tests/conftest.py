"""Shared fixtures. Environments are made fresh per test and always closed."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator

import gymnasium as gym
import pytest

import lancar_bench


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


def run_cli(*args: str, stdin: str | None = None, timeout: float = 900) -> subprocess.CompletedProcess:
    """Run the real ``lancar-bench`` command line in a subprocess, as a user would."""
    return subprocess.run(
        [sys.executable, "-m", "lancar_bench.cli", *args],
        capture_output=True,
        text=True,
        input=stdin,
        timeout=timeout,
    )


@pytest.fixture(scope="session")
def cli():
    """The :func:`run_cli` helper, for end-to-end tests."""
    return run_cli
