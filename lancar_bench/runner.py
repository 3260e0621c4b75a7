"""Executing the matrix: train each agent, evaluate it on every case, commit each cell.

Tasks run on an executor (``local`` worker processes or ``ray``, :mod:`lancar_bench.executors`)
and return what they made: a trained agent's files, or an evaluated cell's episodes. Only this
process writes the run folder, each piece under a temporary name and then renamed, so neither a
dead worker nor a killed run can leave half a result, and workers need no shared filesystem. Each
cell depends only on its own seeds, so the numbers are the same on any executor and any number of
workers. A task whose worker dies is retried up to ``retries`` times; a task that raises is not
(its error would repeat). Executors start the longest waiting task first (estimates from
:mod:`lancar_bench.scheduling`), and an agent's cells are queued as soon as it is trained.
"""

from __future__ import annotations

import json
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lancar_bench.evaluation import evaluate
from lancar_bench.executors import Executor, Finished, Task, make_executor
from lancar_bench.layout import CONFIG_FILE, EpisodeRow
from lancar_bench.matrix import EvalCell, RunConfig, TrainCell, eval_cells, train_cells
from lancar_bench.provenance import run_record
from lancar_bench.registry import load_scenario
from lancar_bench.run_lock import RunLock
from lancar_bench.run_translations import Table, prepare_translations, uses_translator
from lancar_bench.scheduling import evaluation_seconds, training_seconds
from lancar_bench.shared_training import training_fingerprint, twin_files
from lancar_bench.store import RunStore, read_folder, write_folder
from lancar_bench.timing import task_seconds, timing_record
from lancar_bench.training import load_agent, resolve_config, train

DEFAULT_RETRIES = 2


@dataclass(frozen=True)
class Timed:
    """What a task made, and how long it took where: ``wall_seconds, env_steps, steps_per_second, host``."""

    value: Any
    timing: dict[str, Any]


def training_config_for(config: RunConfig, cell: TrainCell, translations: Table | None = None) -> Any:
    """The :class:`~lancar_bench.training.TrainingConfig` of one agent of the run.

    An encoder that reads sentences gets the run's translator and, when given, its ``translations``
    (:mod:`lancar_bench.run_translations`), which it reads instead of translating.
    """
    options: dict[str, Any] = {}
    if uses_translator(cell.method):
        options["translator"] = config.translator
        if translations is not None:
            options["translations"] = translations
    return resolve_config(
        cell.backbone,
        cell.method,
        preset=config.preset,
        seed=cell.seed,
        scenario=config.scenario,
        train_steps=config.train_steps.get(cell.backbone),
        episode_steps=config.episode_steps or None,  # 0: the preset's
        curve_points=config.curve_points,
        n_envs=1,  # the executor already uses every core; nested workers would oversubscribe
        encoder_options=options,
    )


def train_task(
    config: RunConfig, cell: TrainCell, tensorboard: str | None = None, translations: Table | None = None
) -> Timed:
    """Worker: train one agent; return its folder's files (its config.json records the timing).

    ``tensorboard``: a folder (on the worker's machine) for TensorBoard logs, a run per agent.
    ``translations``: the run's, so that the worker translates nothing.
    """
    with tempfile.TemporaryDirectory(prefix="lancar-bench-agent-") as scratch:
        logs = Path(tensorboard) if tensorboard else None
        training = training_config_for(config, cell, translations)
        folder = train(training, Path(scratch) / cell.key, tensorboard=logs)
        timing = json.loads((folder / CONFIG_FILE).read_text()).get("timing", {})
        return Timed(read_folder(folder), timing)


def eval_task(
    config: RunConfig,
    cell: EvalCell,
    run_id: str,
    agent_files: dict[str, bytes],
    translations: Table | None = None,
) -> Timed:
    """Worker: evaluate one agent (given as its files) on one case; return the cell's episodes."""
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="lancar-bench-agent-") as scratch:
        agent, training = load_agent(write_folder(Path(scratch) / cell.agent.key, agent_files))
        rows = evaluate_cell(config, cell, run_id, agent, training, translations)
    return Timed(rows, timing_record(time.perf_counter() - start, sum(int(r["steps"]) for r in rows)))


def evaluate_cell(
    config: RunConfig,
    cell: EvalCell,
    run_id: str,
    agent: Any,
    training: Any,
    translations: Table | None = None,
) -> list[dict[str, Any]]:
    """The episodes of one agent on one case, as rows of ``episodes.csv``.

    With ``translations``, an encoder that reads sentences reads the run's (an agent trained before
    runs kept them would otherwise translate the case again).
    """
    pack = load_scenario(config.scenario)
    case = pack.case(cell.case)
    options = dict(training.encoder_options)
    if translations is not None and uses_translator(cell.method):
        options["translations"] = translations
    results = evaluate(
        agent.predict,
        pack,
        cell.method,
        [case],
        "eval",
        config.episodes,
        training.episode_steps,
        encoder_options=options,
        seed_base=config.evaluation_seed_base,
    )
    translator = config.translator if uses_translator(cell.method) else ""
    return [
        EpisodeRow(
            run_id=run_id,
            scenario=config.scenario,
            case=cell.case,
            context_level=case.context_level,
            method=cell.method,
            backbone=cell.backbone,
            seed=cell.seed,
            episode=result.episode,
            eval_seed=result.seed,
            reward=result.reward,
            distance=result.distance,
            steps=result.steps,
            fell=result.fell,
            translator=translator,
            levels=result.context,
            config_hash=config.config_hash,
            segment_distance=json.dumps([round(d, 4) for d in result.segment_distances]),
            fell_segment="" if result.fell_segment is None else result.fell_segment,
        ).as_row()
        for result in results
    ]


@dataclass
class RunOutcome:
    """What a run did."""

    trained: list[str] = field(default_factory=list)
    evaluated: list[str] = field(default_factory=list)
    skipped: int = 0
    failures: dict[str, str] = field(default_factory=dict)
    retried: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0


ProgressHook = Callable[[str, int, int, str, float | None], None]
"""(event, done, total, cell key or message, the finished task's wall seconds or None)."""


def run_matrix(
    config: RunConfig,
    out: Path,
    workers: int,
    resume: bool = False,
    run_id: str | None = None,
    on_progress: ProgressHook | None = None,
    executor: str = "local",
    ray_address: str | None = None,
    retries: int = DEFAULT_RETRIES,
    tensorboard: Path | None = None,
) -> RunOutcome:
    """Run (or resume) the matrix into ``out``; failed cells are reported, not raised.

    ``tensorboard``: a folder for the trainings' TensorBoard logs, one run per agent named like its
    folder under ``agents/`` (it does not change the numbers, so it is not part of the configuration).
    """
    store = RunStore(out)
    chosen = make_executor(executor, workers, Path(out), ray_address)  # checks the names first
    with RunLock(Path(out)):  # one process per run folder; a second one is refused here
        run_id = run_id or Path(out).name
        if resume and (Path(out) / CONFIG_FILE).is_file():
            run_id = store.read_record().get("run_id", run_id)
        resuming = store.check(config, resume)
        if resuming:
            store.clean_partials()
        with chosen:  # an executor that fails to start leaves no config.json behind
            if not resuming:
                store.begin(run_record(config, workers, run_id, executor))
            logs = str(Path(tensorboard).resolve()) if tensorboard is not None else None
            translations = prepare_translations(config, store)
            return MatrixRun(config, store, run_id, chosen, retries, on_progress, logs, translations).run()


class MatrixRun:
    """One pass over the matrix on one executor: schedule, retry dead workers, commit results."""

    def __init__(
        self,
        config: RunConfig,
        store: RunStore,
        run_id: str,
        executor: Executor,
        retries: int,
        on_progress: ProgressHook | None,
        tensorboard: str | None = None,
        translations: Table | None = None,
    ) -> None:
        self.config, self.store, self.run_id = config, store, run_id
        self.tensorboard, self.translations = tensorboard, translations
        # The table goes to every task; an executor with an object store keeps one copy.
        self.shared_translations = executor.share(translations) if translations is not None else None
        self.executor, self.retries = executor, max(0, int(retries))
        self.notify: ProgressHook = on_progress or (lambda *args: None)
        self.outcome = RunOutcome()
        self.attempts: dict[str, int] = {}
        self.cells: dict[str, TrainCell | EvalCell] = {}
        self.waiting: dict[str, list[EvalCell]] = {}
        self.twins: dict[str, list[TrainCell]] = {}  # source agent key -> agents sharing its training
        self.total = self.done = 0

    def run(self) -> RunOutcome:
        """Train what is missing, evaluate what is missing, until nothing is pending."""
        start = time.perf_counter()
        agents = train_cells(self.config)
        cells = eval_cells(self.config)
        todo_agents = [a for a in agents if not self.store.agent_done(a)]
        todo_cells = [c for c in cells if not self.store.cell_done(c)]
        self.outcome.skipped = (len(agents) - len(todo_agents)) + (len(cells) - len(todo_cells))
        self.total = len(todo_agents) + len(todo_cells)
        for cell in todo_cells:
            self.waiting.setdefault(cell.agent.key, []).append(cell)
        sources = self.group_shared_trainings(agents)
        self.notify("start", self.done, self.total, "", None)
        for agent in todo_agents:
            if agent.key in sources:
                continue  # trained as its source
            args = (self.config, agent, self.tensorboard, self.shared_translations)
            self.submit(Task(f"train:{agent.key}", train_task, args, cost=self.training_cost(agent)), agent)
        for agent in agents:  # trained before: its missing cells, and twins not yet committed
            missing_twins = any(not self.store.agent_done(t) for t in self.twins.get(agent.key, []))
            if self.store.agent_done(agent) and (agent.key in self.waiting or missing_twins):
                files = read_folder(self.store.agent_dir(agent))
                self.submit_evaluations(agent, files)
                self.commit_twins(agent, files)
        while self.executor.pending:
            for finished in self.executor.wait():
                self.collect(finished)
        self.store.record_failures(self.outcome.failures)
        self.outcome.seconds = time.perf_counter() - start
        return self.outcome

    def submit(self, task: Task, cell: TrainCell | EvalCell) -> None:
        """Send ``task`` to the executor, counting its attempts."""
        self.cells[task.key] = cell
        self.attempts[task.key] = self.attempts.get(task.key, 0) + 1
        self.executor.submit(task)

    def submit_evaluations(self, agent: TrainCell, files: dict[str, bytes]) -> None:
        """Evaluate a trained agent on every case still missing."""
        cells = self.waiting.pop(agent.key, [])
        if not cells:
            return
        shared = self.executor.share(files)
        cost = evaluation_seconds(self.config.episodes, self.training_config(agent).episode_steps)
        for cell in cells:
            args = (self.config, cell, self.run_id, shared, self.shared_translations)
            self.submit(Task(f"eval:{cell.key}", eval_task, args, cost=cost), cell)

    def group_shared_trainings(self, agents: list[TrainCell]) -> dict[str, TrainCell]:
        """Agents that are another's training (:mod:`lancar_bench.shared_training`): key -> that agent."""
        first: dict[str, TrainCell] = {}
        sources: dict[str, TrainCell] = {}
        for agent in agents:
            source = first.setdefault(training_fingerprint(self.training_config(agent)), agent)
            if source is not agent:
                sources[agent.key] = source
                self.twins.setdefault(source.key, []).append(agent)
        return sources

    def commit_twins(self, source: TrainCell, files: dict[str, bytes]) -> None:
        """Commit the agents that share ``source``'s training, and queue their evaluations."""
        for twin in self.twins.get(source.key, []):
            if self.store.agent_done(twin):
                continue
            copy = twin_files(files, twin, self.training_config(twin), source)
            self.store.commit_agent(twin, copy)
            self.outcome.trained.append(twin.key)
            self.done += 1
            self.notify(
                "train", self.done, self.total, f"{twin.key} (as {source.key}: the same training)", None
            )
            self.submit_evaluations(twin, copy)

    def training_cost(self, agent: TrainCell) -> float:
        """Estimated seconds to train ``agent``."""
        return training_seconds(agent.backbone, self.training_config(agent).train_steps)

    def training_config(self, agent: TrainCell) -> Any:
        """The resolved training configuration of ``agent``, with the run's translations."""
        return training_config_for(self.config, agent, self.translations)

    def collect(self, finished: Finished) -> None:
        """Commit a result, retry a dead worker's task, or record a failure."""
        task, cell = finished.task, self.cells[finished.task.key]
        kind = task.key.split(":", 1)[0]
        if finished.worker_died and self.attempts[task.key] <= self.retries:
            self.outcome.retried[cell.key] = self.attempts[task.key]
            self.notify("retry", self.done, self.total, f"{cell.key} ({finished.error})", None)
            self.submit(task, cell)
            return
        self.done += 1
        seconds = None
        if not finished.ok:
            tries = self.attempts[task.key]
            suffix = f" (after {tries} attempts)" if tries > 1 else ""
            self.outcome.failures[cell.key] = f"{finished.error}{suffix}"
            if isinstance(cell, TrainCell):
                for twin in self.twins.get(cell.key, []):
                    self.outcome.failures[twin.key] = (
                        f"not trained: it shares the training of {cell.key}, which failed"
                    )
                    self.done += 1
                for agent in (cell, *self.twins.get(cell.key, [])):
                    for orphan in self.waiting.pop(agent.key, []):
                        self.outcome.failures[orphan.key] = (
                            f"not evaluated: agent {agent.key} failed to train"
                        )
                        self.done += 1
            self.store.record_failures(self.outcome.failures)
            kind = "failed"
        elif isinstance(cell, TrainCell):
            result: Timed = finished.value
            self.store.commit_agent(cell, result.value)
            self.outcome.trained.append(cell.key)
            seconds = task_seconds(result.timing)
            self.submit_evaluations(cell, result.value)
            self.notify(kind, self.done, self.total, cell.key, seconds)
            self.commit_twins(cell, result.value)
            return
        else:
            result = finished.value
            self.store.commit_cell(cell, result.value, result.timing)
            self.outcome.evaluated.append(cell.key)
            seconds = result.timing.get("wall_seconds")
        self.notify(kind, self.done, self.total, cell.key, seconds)
