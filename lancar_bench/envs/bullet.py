"""PyBullet access: a quiet import and a thin handle on one DIRECT-mode physics server."""

from __future__ import annotations

import functools
import os
import sys
from typing import Any


def _import_pybullet_quietly() -> Any:
    """Import pybullet without the "pybullet build time" banner it prints on every import.

    The C extension writes the banner straight to file descriptor 2, so it is dropped by
    pointing fd 2 at /dev/null for the import only; an import failure is still raised normally.
    """
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
            import pybullet as module
    finally:
        os.dup2(saved, 2)
        os.close(saved)
    return module


pybullet = _import_pybullet_quietly()


class BulletWorld:
    """Calls ``pybullet.<name>(..., physicsClientId=id)`` as ``world.<name>(...)``.

    Unlike ``pybullet_utils.bullet_client.BulletClient`` it prints nothing on connect and binds
    each function once, so the per-call overhead on the control loop's hot path stays small.
    """

    def __init__(self) -> None:
        self.client_id = pybullet.connect(pybullet.DIRECT)

    def __getattr__(self, name: str) -> Any:
        function = getattr(pybullet, name)
        bound = functools.partial(function, physicsClientId=self.client_id)
        self.__dict__[name] = bound  # later lookups skip __getattr__ entirely
        return bound

    def disconnect(self) -> None:
        """Shut the physics server down."""
        pybullet.disconnect(physicsClientId=self.client_id)
