"""A stand-in backbone whose worker process dies (SIGKILL) when it is built.

Used by the fault tests: put this folder on PYTHONPATH and ``killer`` is a backbone plugin. With
``LANCAR_BENCH_KILL_ONCE=<file>``, only the first build dies (it creates the file); otherwise
every build dies. Once it survives, it is ARS.
"""

import os
import signal
from pathlib import Path

from lancar_bench.backbones.sb3 import ARSBackbone


class KillerBackbone(ARSBackbone):
    """ARS whose worker is killed when it builds (a stand-in for a crashing worker)."""

    name = "killer"

    @classmethod
    def default_hyperparameters(cls):
        return ARSBackbone.default_hyperparameters()

    @classmethod
    def preset_budget(cls, preset):
        return {"train_steps": 3200}

    def build(self, make_env, n_envs, seed):
        marker = os.environ.get("LANCAR_BENCH_KILL_ONCE")
        if marker is None or not Path(marker).exists():
            if marker is not None:
                Path(marker).touch()
            os.kill(os.getpid(), signal.SIGKILL)
        super().build(make_env, n_envs, seed)
