"""Executing the matrix: train each agent, evaluate it on every case, commit each cell.

The local executor runs cells in a pool of worker processes. Each cell depends only on its own
seeds, so the numbers are the same for any number of workers. Workers die with the parent
process (``PR_SET_PDEATHSIG`` on Linux), so a killed run leaves no orphan still writing.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lancar_bench.matrix import EvalCell, RunConfig, TrainCell, eval_cells, train_cells
from lancar_bench.store import RunStore, run_record

PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    """Pool initializer: on Linux, have the kernel kill this worker when the parent dies."""
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        except OSError:
            pass
    os.environ.setdefault("LANCAR_BENCH_TORCH_THREADS", "1")


def training_config_for(config: RunConfig, cell: TrainCell) -> Any:
    """The :class:`~lancar_bench.training.TrainingConfig` of one agent of the run."""
    from lancar_bench.training import resolve_config

    options = {"translator": config.translator} if cell.method == "embedding" else {}
    return resolve_config(
        cell.backbone,
        cell.method,
        preset=config.preset,
        seed=cell.seed,
        scenario=config.scenario,
        train_steps=config.train_steps.get(cell.backbone),
        episode_steps=config.episode_steps,
        n_envs=1,  # the pool already uses every core; nested workers would oversubscribe
        encoder_options=options,
    )


def train_task(config: RunConfig, cell: TrainCell, root: str) -> str:
    """Worker: train one agent into the run folder."""
    from lancar_bench.training import train

    store = RunStore(Path(root))
    train(training_config_for(config, cell), store.agent_dir(cell))
    return cell.key


def eval_task(config: RunConfig, cell: EvalCell, root: str, run_id: str) -> str:
    """Worker: evaluate one agent on one case and commit the cell."""
    from lancar_bench.evaluation import evaluate
    from lancar_bench.registry import load_scenario
    from lancar_bench.training import load_agent

    store = RunStore(Path(root))
    agent, training = load_agent(store.agent_dir(cell.agent))
    pack = load_scenario(config.scenario)
    case = pack.case(cell.case)
    results = evaluate(
        agent.predict,
        pack,
        cell.method,
        [case],
        "eval",
        config.episodes,
        config.episode_steps,
        encoder_options=training.encoder_options,
        seed_base=config.evaluation_seed_base,
    )
    translator = config.translator if cell.method == "embedding" else ""
    rows = []
    for result in results:
        row = {
            "run_id": run_id,
            "scenario": config.scenario,
            "case": cell.case,
            "context_level": case.level,
            "method": cell.method,
            "backbone": cell.backbone,
            "seed": cell.seed,
            "episode": result.episode,
            "eval_seed": result.seed,
            "reward": result.reward,
            "distance": result.distance,
            "steps": result.steps,
            "fell": result.fell,
            "translator": translator,
            "config_hash": config.config_hash,
        }
        for prop, level in result.context.items():
            row[f"level_{prop}"] = level or ""
        rows.append(row)
    store.commit_cell(cell, rows)
    return cell.key


@dataclass
class RunOutcome:
    """What a run did."""

    trained: list[str] = field(default_factory=list)
    evaluated: list[str] = field(default_factory=list)
    skipped: int = 0
    failures: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0


ProgressHook = Callable[[str, int, int, str], None]  # (event, done, total, cell)


def run_matrix(
    config: RunConfig,
    out: Path,
    workers: int,
    resume: bool = False,
    run_id: str | None = None,
    on_progress: ProgressHook | None = None,
) -> RunOutcome:
    """Run (or resume) the matrix into ``out``; failed cells are reported, not raised."""
    store = RunStore(out)
    run_id = run_id or Path(out).name
    if resume and (Path(out) / "config.json").is_file():
        run_id = store.read_record().get("run_id", run_id)
    store.prepare(config, resume, run_record(config, workers, run_id))
    agents = train_cells(config)
    cells = eval_cells(config)
    outcome = RunOutcome()
    todo_agents = [a for a in agents if not store.agent_done(a)]
    todo_cells = [c for c in cells if not store.cell_done(c)]
    outcome.skipped = (len(agents) - len(todo_agents)) + (len(cells) - len(todo_cells))
    total, done = len(todo_agents) + len(todo_cells), 0
    notify = on_progress or (lambda *args: None)
    start = time.perf_counter()
    waiting: dict[str, list[EvalCell]] = {}
    for cell in todo_cells:
        waiting.setdefault(cell.agent.key, []).append(cell)
    context = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_die_with_parent) as pool:
        futures: dict[Future, tuple[str, Any]] = {}

        def submit_evaluations(agent_key: str) -> None:
            for cell in waiting.pop(agent_key, []):
                try:
                    futures[pool.submit(eval_task, config, cell, str(out), run_id)] = ("eval", cell)
                except BrokenProcessPool as error:  # a worker died: the cell waits for --resume
                    outcome.failures[cell.key] = f"not evaluated: {error}"

        for agent in todo_agents:
            futures[pool.submit(train_task, config, agent, str(out))] = ("train", agent)
        for agent in agents:
            if store.agent_done(agent):
                submit_evaluations(agent.key)
        notify("start", done, total, "")
        while futures:
            finished, _ = wait(futures, return_when=FIRST_COMPLETED)
            for future in finished:
                kind, cell = futures.pop(future)
                done += 1
                error = future.exception()
                if error is not None:
                    outcome.failures[cell.key] = f"{type(error).__name__}: {error}"
                    if kind == "train":
                        for orphan in waiting.pop(cell.key, []):
                            outcome.failures[orphan.key] = f"not evaluated: agent {cell.key} failed to train"
                            done += 1
                elif kind == "train":
                    outcome.trained.append(cell.key)
                    submit_evaluations(cell.key)
                else:
                    outcome.evaluated.append(cell.key)
                notify(kind, done, total, cell.key)
    outcome.seconds = time.perf_counter() - start
    return outcome
