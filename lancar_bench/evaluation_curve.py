"""The evaluation curve: the policy itself, evaluated at evenly spaced points of its training.

A training curve shows what the algorithm saw while it learned: ARS's is each update's mean over
its perturbed candidates, so one candidate that falls drags a point down, and whether training has
plateaued cannot be read from it to within a few percent. The evaluation curve measures the policy
the agent would be if training stopped there: at steps 0, T/p, 2T/p, … (p = ``curve_points``) and
at the end, the current deterministic policy walks every training terrain once, from the same reset
seeds at every point and told what training tells it. Two points therefore differ only by what
training changed in between.

It changes nothing in the training: the episodes run in an env of their own (not the training env,
whose terrain draw and statistics would move), the observation statistics are a frozen copy, and
the steps are not counted against the budget. ``evaluation_curve.csv`` in the agent folder
(``layout.EVALUATION_CURVE_FILE``) holds one row per (point, terrain).
"""

from __future__ import annotations

import csv
import io
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lancar_bench.backbones.base import Actor
from lancar_bench.encoders.wrapper import make_context_env
from lancar_bench.evaluation import run_episode
from lancar_bench.registry import load_scenario
from lancar_bench.seeds import CURVE_SEED

EVALUATION_CURVE_COLUMNS = ("step", "terrain_id", "seed", "reward", "distance", "steps", "fell")


@dataclass(frozen=True)
class CurvePoint:
    """One training terrain walked by the policy as it was after ``step`` training steps."""

    step: int
    terrain_id: str
    seed: int
    reward: float
    distance: float
    steps: int
    fell: bool


def due_steps(train_steps: int, points: int) -> tuple[int, ...]:
    """The steps at which the policy is evaluated during training: 0, T/p, …, (p - 1)T/p.

    The end of training (T) is evaluated as well, once the training has finished.
    """
    return tuple(round(train_steps * k / points) for k in range(points)) if points > 0 else ()


class EvaluationCurve:
    """Evaluates the policy a backbone offers between its updates, at the due points.

    The backbone calls :meth:`offer` between updates (:meth:`Backbone.offer_checkpoint`); a point is
    evaluated at the first offer at or after its step, so the step recorded is the offer's (an ARS
    update of 16,000 steps cannot stop at 10,000). :meth:`finish` evaluates the trained policy.
    """

    def __init__(self, training: Any) -> None:
        self.training = training
        self.due = list(due_steps(training.train_steps, training.curve_points))
        self.points: list[CurvePoint] = []
        self.seconds = 0.0
        """Wall time spent evaluating (the training's timing leaves it out)."""
        self._env: Any = None

    def offer(self, steps: int, current_actor: Callable[[], Actor]) -> None:
        """Evaluate ``current_actor()`` if a point is due at ``steps``; the actor is made only then."""
        if not self.due or steps < self.due[0]:
            return
        while self.due and self.due[0] <= steps:
            self.due.pop(0)
        self._walk(steps, current_actor())

    def finish(self, steps: int, act: Actor) -> None:
        """Evaluate the trained policy (the last point) and release the env."""
        try:
            if not self.points or self.points[-1].step != steps:
                self._walk(steps, act)
        finally:
            self.close()

    def close(self) -> None:
        """Release the evaluation env (training that fails midway calls this too)."""
        if self._env is not None:
            self._env.close()
            self._env = None

    @property
    def env_steps(self) -> int:
        """Env steps walked by the evaluations so far."""
        return sum(point.steps for point in self.points)

    def _walk(self, steps: int, act: Actor) -> None:
        start = time.perf_counter()
        env = self._evaluation_env()
        for terrain in env.terrains:
            result = run_episode(env, act, CURVE_SEED, terrain.id)
            self.points.append(
                CurvePoint(
                    step=int(steps),
                    terrain_id=terrain.id,
                    seed=CURVE_SEED,
                    reward=result.reward,
                    distance=result.distance,
                    steps=result.steps,
                    fell=result.fell,
                )
            )
        self.seconds += time.perf_counter() - start

    def _evaluation_env(self) -> Any:
        if self._env is None:
            config = self.training
            pack = load_scenario(config.scenario)
            self._env = make_context_env(
                pack,
                config.method,
                pack.training,
                "train",
                config.episode_steps,
                config.encoder_options,
                config.env_options,
            )
        return self._env


def evaluation_curve_text(points: list[CurvePoint]) -> str:
    """The evaluation curve as CSV text (:data:`EVALUATION_CURVE_COLUMNS`)."""
    stream = io.StringIO()
    writer = csv.writer(stream, lineterminator="\n")
    writer.writerow(EVALUATION_CURVE_COLUMNS)
    for p in points:
        writer.writerow(
            [p.step, p.terrain_id, p.seed, f"{p.reward:.6g}", f"{p.distance:.6g}", p.steps, p.fell]
        )
    return stream.getvalue()


def write_evaluation_curve(path: Path, points: list[CurvePoint]) -> None:
    """The evaluation curve as a CSV file."""
    Path(path).write_text(evaluation_curve_text(points))
