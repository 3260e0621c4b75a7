"""Matrix throughput on 1 and 2 local workers and on Ray, side by side, with peak memory.

Usage::

    python benchmarks/matrix_scaling.py [--rounds 3] [--train-steps 16000] [--episode-steps 200]

One small matrix (4 ARS agents: methods none and indexing, seeds 0 and 1; 2 cases of 4
evaluation episodes) runs in every round on ``local`` with 1 worker, ``local`` with 2 and ``ray``
with 2, in a rotating order so that drift on a noisy machine hits all three alike. Reported,
as medians over rounds:

- wall seconds of the matrix (tasks only) and of the whole call (Ray's start and stop included);
- parallel efficiency of 2 local workers, T(1) / (2 T(2)), per round then the median;
- Ray's overhead against local at 2 workers, T(ray) / T(local) - 1, per round then the median;
- peak resident memory of one worker process, and of everything the run started (sampled every
  0.1 s from /proc: local task processes, or Ray's workers plus its raylet, GCS and helpers).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import threading
import time
from pathlib import Path

from lancar_bench.matrix import resolve_run_config
from lancar_bench.runner import run_matrix


def process_tree() -> dict[int, list[int]]:
    """Children of every live process (from /proc/*/stat)."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            children.setdefault(int(fields[1]), []).append(int(entry))
    return children


def descendants(root: int, children: dict[int, list[int]]) -> list[int]:
    """Every live descendant of ``root``."""
    found, stack = [], [root]
    while stack:
        for child in children.get(stack.pop(), []):
            found.append(child)
            stack.append(child)
    return found


def rss_mib(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def command_name(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="ignore")
    except OSError:
        return ""


class MemorySampler(threading.Thread):
    """Peak RSS of one worker and of all descendants together, sampled until stopped."""

    def __init__(self, executor: str) -> None:
        super().__init__(daemon=True)
        self.executor, self.stopped = executor, threading.Event()
        self.peak_worker = self.peak_total = 0.0

    def workers(self, pids: list[int], children: dict[int, list[int]]) -> list[int]:
        """Ray's task workers, or the local task processes (children of the forkserver)."""
        if self.executor == "ray":
            return [pid for pid in pids if command_name(pid).startswith("ray::")]
        servers = [pid for pid in pids if "forkserver" in command_name(pid)]
        return [child for server in servers for child in children.get(server, [])]

    def run(self) -> None:
        while not self.stopped.is_set():
            children = process_tree()
            pids = descendants(os.getpid(), children)
            sizes = {pid: rss_mib(pid) for pid in pids}
            self.peak_total = max(self.peak_total, sum(sizes.values()))
            workers = [sizes.get(pid, 0.0) for pid in self.workers(pids, children)]
            self.peak_worker = max([self.peak_worker, *workers])
            time.sleep(0.1)


def one_run(config, executor: str, workers: int) -> dict[str, float]:
    sampler = MemorySampler(executor)
    sampler.start()
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        outcome = run_matrix(config, Path(folder) / "run", workers, executor=executor)
        wall = time.perf_counter() - start
    sampler.stopped.set()
    sampler.join()
    assert not outcome.failures, outcome.failures
    return {
        "tasks": outcome.seconds,
        "wall": wall,
        "worker_mib": sampler.peak_worker,
        "total_mib": sampler.peak_total,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--train-steps", type=int, default=16_000)
    parser.add_argument("--episode-steps", type=int, default=200)
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--setups", default="local:1,local:2,ray:2", help="executor:workers, comma-separated")
    args = parser.parse_args()
    setups = [(name, int(n)) for name, n in (item.split(":") for item in args.setups.split(","))]
    config = resolve_run_config(
        "lancar-paper",
        "A,G",
        "none,indexing",  # four distinct trainings (Oracle would share Embedding's: three)
        "ars",
        seeds=2,
        episodes=args.episodes,
        preset="smoke",
        train_steps=args.train_steps,
        episode_steps=args.episode_steps,
    )
    results: dict[tuple[str, int], list[dict[str, float]]] = {setup: [] for setup in setups}
    ratios: dict[str, list[float]] = {"efficiency": [], "wall overhead": [], "task overhead": []}
    for round_index in range(args.rounds):
        shift = round_index % len(setups)
        measured = {}
        for executor, workers in setups[shift:] + setups[:shift]:
            row = measured[executor, workers] = one_run(config, executor, workers)
            results[executor, workers].append(row)
            print(
                f"round {round_index}: {executor} x{workers}: tasks {row['tasks']:.1f} s, "
                f"wall {row['wall']:.1f} s, worker peak {row['worker_mib']:.0f} MiB, "
                f"all processes peak {row['total_mib']:.0f} MiB",
                flush=True,
            )
        one, two, ray = measured.get(("local", 1)), measured.get(("local", 2)), measured.get(("ray", 2))
        if one and two:
            ratios["efficiency"].append(one["tasks"] / (2 * two["tasks"]))
        if ray and two:
            ratios["wall overhead"].append(ray["wall"] / two["wall"] - 1)
            ratios["task overhead"].append(ray["tasks"] / two["tasks"] - 1)
    print(
        "\n| executor | workers | tasks (s) | wall (s) | peak per worker (MiB) | peak, all processes (MiB) |"
    )
    print("|---|---|---|---|---|---|")
    for (executor, workers), rows in results.items():
        median = {key: statistics.median(r[key] for r in rows) for key in rows[0]}
        print(
            f"| {executor} | {workers} | {median['tasks']:.1f} | {median['wall']:.1f} | "
            f"{median['worker_mib']:.0f} | {median['total_mib']:.0f} |"
        )
    labels = {
        "efficiency": "parallel efficiency of 2 local workers, T1 / (2 T2)",
        "wall overhead": "Ray against local at 2 workers, wall (start and stop included)",
        "task overhead": "Ray against local at 2 workers, tasks only",
    }
    for key, values in ratios.items():
        if values:
            rounds = ", ".join(f"{v:+.1%}" if "overhead" in key else f"{v:.1%}" for v in values)
            median = statistics.median(values)
            shown = f"{median:+.1%}" if "overhead" in key else f"{median:.1%}"
            print(f"{labels[key]}: median {shown} (rounds: {rounds})")


if __name__ == "__main__":
    main()
