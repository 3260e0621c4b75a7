"""One process per run folder: an advisory lock held for the run's life.

The lock is ``<run>/.lock``, locked with ``flock``. The kernel releases it when the holder exits,
however it exits, so a run killed with SIGKILL leaves no stale lock: ``--resume`` takes it again.
The file itself stays (it records the last holder's PID); deleting it could let two processes
lock two different files of the same name.
"""

from __future__ import annotations

import fcntl
import os
import socket
from pathlib import Path
from types import TracebackType

from lancar_bench.errors import LancarError
from lancar_bench.layout import CONFIG_FILE, LOCK_FILE


def lock_holder(root: Path) -> str | None:
    """What the lock file says of its holder (``PID n on host``), or None without one."""
    try:
        text = (Path(root) / LOCK_FILE).read_text().strip()
    except OSError:
        return None
    return text or None


def is_locked(root: Path) -> bool:
    """Whether a live process holds the run folder's lock (reading only)."""
    path = Path(root) / LOCK_FILE
    try:
        descriptor = os.open(path, os.O_RDONLY)
    except OSError:
        return False
    try:
        fcntl.flock(descriptor, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(descriptor)
    return False


class RunLock:
    """Hold ``<root>/.lock`` exclusively; a second holder gets one clear error, and nothing is written.

    A folder this lock created is removed again on exit if the run never wrote its ``config.json``
    (an executor that failed to start leaves nothing behind).
    """

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self.path = self.root / LOCK_FILE
        self._descriptor: int | None = None
        self._created_root = False

    def __enter__(self) -> RunLock:
        if self.path.is_file():
            descriptor = os.open(self.path, os.O_RDWR)
        else:
            self._created_root = not self.root.exists()
            self.root.mkdir(parents=True, exist_ok=True)
            descriptor = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(descriptor)
            holder = lock_holder(self.root) or "another process"
            raise LancarError(
                f"{self.root} is in use by another lancar-bench run ({holder}); wait for it to end or "
                "stop it, then --resume"
            ) from None
        os.ftruncate(descriptor, 0)
        os.write(descriptor, f"PID {os.getpid()} on {socket.gethostname()}\n".encode())
        self._descriptor = descriptor
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None
    ) -> None:
        if self._descriptor is None:
            return
        if self._created_root and not (self.root / CONFIG_FILE).exists():
            self.path.unlink(missing_ok=True)
            try:
                self.root.rmdir()
            except OSError:
                pass  # something else is in it: leave it
        fcntl.flock(self._descriptor, fcntl.LOCK_UN)
        os.close(self._descriptor)
        self._descriptor = None
