"""Shared fixtures. Environments are made fresh per test and always closed."""

from __future__ import annotations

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
