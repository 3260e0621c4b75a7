"""The Ray executor: each task a Ray task with its resource request, on a cluster or a local instance.

With ``address``, it joins that cluster (``ray start --head`` on the head node); a cluster on
127.0.0.1 is joined in single-machine mode (below), so the driver does not probe for an address
either. Without ``address``, it starts
a local instance for the run and stops it at the end, kept to loopback and to the run's folder:

- node IP 127.0.0.1 and ``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0``. Ray 2.61 turns a node IP of
  127.0.0.1 into "the reachable address" by connecting a UDP socket to a public DNS server
  (8.8.8.8); in single-machine mode it keeps loopback instead;
- no dashboard, usage statistics off, and ``HOME`` pointed at a folder holding a
  ``ray_bootstrap_config.yaml`` of a local provider: Ray's usage module otherwise probes cloud
  metadata services (169.254.169.254, metadata.google.internal) even with statistics off. The
  instance's authentication token goes there too, not into the user's home;
- session files under ``<run>/.tmp/ray`` (Ray's temp-dir option; a short symlink in the system
  temp folder points there, because Ray's socket paths must stay under 108 bytes). Ray's logs
  are kept in ``<run>/logs/ray/`` afterwards; the rest of the session is deleted.

Workers that die are reported as such (``worker_died``) and retried by the runner; Ray's own
retries are off so that one policy holds for both executors. Tasks wait in the executor's own
queue, costliest first, and only as many run as there are CPUs (the local instance's ``workers``,
or the cluster's CPUs when it was joined): Ray would otherwise start them in submission order.
"""

from __future__ import annotations

import importlib.util
import os
import secrets
import shutil
import tempfile
from pathlib import Path
from typing import Any

from lancar_bench.errors import LancarError
from lancar_bench.executors.base import Executor, Finished, Task, TaskQueue

LOOPBACK = "127.0.0.1"
SOCKET_PATH_BUDGET = 40  # characters left for the temp dir before Ray's session/socket suffix
LOCAL_ENVIRONMENT = {
    "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
    "RAY_USAGE_STATS_ENABLED": "0",
    "RAY_DISABLE_IMPORT_WARNING": "1",
}
BOOTSTRAP_CONFIG = "provider:\n  type: local\n"
# One token per driver process: Ray's driver reads its token once and keeps it, so a second local
# instance in the same process must be given the same one.
INSTANCE_TOKEN = secrets.token_hex(32)


def _call(function: Any, *args: Any) -> Any:
    """The Ray task body (one remote function serves every task)."""
    return function(*args)


MISSING_RAY = '--executor ray needs Ray: pip install "lancar-bench[ray]"'


def check_ray_installed() -> None:
    """Fail with the extra to install when Ray is missing (without importing it)."""
    if importlib.util.find_spec("ray") is None:
        raise LancarError(MISSING_RAY)


def is_loopback(address: str) -> bool:
    """Whether a Ray address (``host:port``, ``ray://host:port``) names this machine's loopback."""
    host = address.split("://", 1)[-1].rsplit(":", 1)[0].strip("[]")
    return host in ("localhost", "::1") or host.startswith("127.")


class RayExecutor(Executor):
    """Ray tasks of one CPU each, on the cluster at ``address`` or on a local instance."""

    name = "ray"

    def __init__(self, workers: int, run_folder: Path, address: str | None = None) -> None:
        self.workers = max(1, int(workers))
        self.run_folder = Path(run_folder).resolve()
        self.address = address
        self.refs: dict[Any, Task] = {}
        self.waiting = TaskQueue()
        self.slots = self.workers
        self.ray: Any = None
        self._saved_environment: dict[str, str | None] = {}
        self._link: Path | None = None
        self._saved_cluster_flag: bool | None = None
        self._started = False
        self._folder_existed = True

    @property
    def temp_folder(self) -> Path:
        """Where a local instance keeps its session files."""
        return self.run_folder / ".tmp" / "ray"

    # ------------------------------------------------------------------ lifecycle
    def start(self) -> None:
        """Join the cluster, or start the local instance."""
        check_ray_installed()
        self._folder_existed = self.run_folder.exists()
        if self.address is None:
            self._set_environment(self._local_environment())
        import ray

        self.ray = ray
        self._remote = ray.remote(_call).options(num_cpus=1, max_retries=0)
        if self.address is None or is_loopback(self.address):
            # Ray reads RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER when first imported; it may have been
            # imported before the environment was set, so the driver's copy is set too. A
            # cluster on this machine's loopback gets the same: its driver has no address to find.
            from ray._private import ray_constants

            self._saved_cluster_flag = ray_constants.ENABLE_RAY_CLUSTER
            ray_constants.ENABLE_RAY_CLUSTER = False
        if self.address is not None:
            try:
                ray.init(address=self.address, log_to_driver=False, configure_logging=False)
            except Exception as error:  # Ray raises ConnectionError, ValueError, RuntimeError ...
                raise LancarError(f"cannot connect to the Ray cluster at {self.address!r}: {error}") from None
            self.slots = max(1, int(ray.cluster_resources().get("CPU", self.workers)))
            self._started = True
            return
        ray.init(
            num_cpus=self.workers,
            _node_ip_address=LOOPBACK,
            include_dashboard=False,
            _temp_dir=str(self._short_temp_dir()),
            log_to_driver=False,
            configure_logging=False,
        )
        self._started = True

    def _local_environment(self) -> dict[str, str]:
        home = self.run_folder / ".tmp" / "home"
        home.mkdir(parents=True, exist_ok=True)
        (home / "ray_bootstrap_config.yaml").write_text(BOOTSTRAP_CONFIG)
        token = home / ".ray" / "auth_token"  # this instance's own token (Ray would print that it made one)
        token.parent.mkdir(mode=0o700, exist_ok=True)
        token.write_text(INSTANCE_TOKEN)
        token.chmod(0o600)
        real_home = Path.home()
        caches = {  # caches stay where they were, not in the temporary home
            "LANCAR_BENCH_CACHE": os.environ.get("LANCAR_BENCH_CACHE")
            or str(real_home / ".cache" / "lancar-bench"),
            "XDG_CACHE_HOME": os.environ.get("XDG_CACHE_HOME") or str(real_home / ".cache"),
        }
        return {**LOCAL_ENVIRONMENT, **caches, "HOME": str(home)}

    def _short_temp_dir(self) -> Path:
        self.temp_folder.mkdir(parents=True, exist_ok=True)
        if len(str(self.temp_folder)) <= SOCKET_PATH_BUDGET:
            return self.temp_folder
        link = Path(tempfile.mkdtemp(prefix="lb-ray-"))
        link.rmdir()
        link.symlink_to(self.temp_folder, target_is_directory=True)
        self._link = link
        return link

    def _set_environment(self, values: dict[str, str]) -> None:
        for key, value in values.items():
            self._saved_environment[key] = os.environ.get(key)
            os.environ[key] = value

    def stop(self) -> None:
        """Disconnect (and stop a local instance); keep its logs in ``<run>/logs/ray``."""
        if self.ray is not None and self.ray.is_initialized():
            self.ray.shutdown()
        self.refs.clear()
        self.waiting.clear()
        for key, value in self._saved_environment.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
        self._saved_environment.clear()
        if self._saved_cluster_flag is not None:
            from ray._private import ray_constants

            ray_constants.ENABLE_RAY_CLUSTER = self._saved_cluster_flag
            self._saved_cluster_flag = None
        if self._link is not None:
            self._link.unlink(missing_ok=True)
            self._link = None
        if self.address is None and self.temp_folder.is_dir():
            if self._started:
                self._keep_logs()
            shutil.rmtree(self.run_folder / ".tmp", ignore_errors=True)
        if not self._started and not self._folder_existed:
            shutil.rmtree(self.run_folder, ignore_errors=True)  # a failed start leaves no run folder
        self._started = False

    def _keep_logs(self) -> None:
        for session in sorted(self.temp_folder.glob("session_2*")):
            logs = session / "logs"
            if logs.is_dir():
                target = self.run_folder / "logs" / "ray" / session.name
                shutil.copytree(logs, target, dirs_exist_ok=True, ignore=shutil.ignore_patterns("*.sock"))

    # ------------------------------------------------------------------ tasks
    def share(self, value: Any) -> Any:
        """Put ``value`` in the object store once; tasks receive it resolved."""
        return self.ray.put(value)

    @property
    def pending(self) -> int:
        """Tasks submitted and not yet collected."""
        return len(self.waiting) + len(self.refs)

    def submit(self, task: Task) -> None:
        """Queue ``task``; it becomes a Ray task asking for one CPU when a CPU is free."""
        self.waiting.push(task)

    def _dispatch(self) -> None:
        while self.waiting and len(self.refs) < self.slots:
            task = self.waiting.pop()
            self.refs[self._remote.remote(task.function, *task.args)] = task

    def wait(self) -> list[Finished]:
        """Start what fits, then block until at least one task has ended."""
        self._dispatch()
        if not self.refs:
            return []
        ready, _ = self.ray.wait(list(self.refs), num_returns=1)
        exceptions = self.ray.exceptions
        died = (
            exceptions.WorkerCrashedError,
            exceptions.NodeDiedError,
            exceptions.LocalRayletDiedError,
            exceptions.OutOfMemoryError,
        )
        finished = []
        for ref in ready:
            task = self.refs.pop(ref)
            try:
                finished.append(Finished(task, value=self.ray.get(ref)))
            except died as error:
                finished.append(
                    Finished(task, error=f"worker died ({type(error).__name__})", worker_died=True)
                )
            except exceptions.RayTaskError as error:
                cause = error.cause if getattr(error, "cause", None) is not None else error
                finished.append(Finished(task, error=f"{type(cause).__name__}: {cause}"))
        return finished
