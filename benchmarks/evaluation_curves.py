"""Evaluation curves for the agents of a run made before agents kept them, by training them again.

Usage::

    python benchmarks/evaluation_curves.py --run results/reference [--until 0.8] [--workers 2]
    lancar-bench table results/reference            # summary.md and evaluation_curves.png

Each trained agent of the run (``agents/<method>__<backbone>__s<seed>``, not the twins that share
another's training) is trained again from its ``config.json`` with the evaluation curve of its preset
(:mod:`lancar_bench.evaluation_curve`), which changes nothing in the training. The retraining must
be the saved agent's computation, and is checked to be:

- ``--until 1`` (the default) trains to the end; the model's parameters and the normaliser must equal
  the saved ones exactly.
- ``--until 0.8`` stops once the policy at 80% of the steps has been evaluated (20% cheaper: the last
  fifth's gain needs no more), after checking that every training-curve row so far equals the saved
  ``training_curve.csv``'s (each row is the mean return of an update's candidates, so one different
  action anywhere would show). The curve's last point is the saved model, evaluated the same way.

The curve is written into the agent's folder and into its twins' (``shared_training``). An agent that
already has one is skipped, so a killed retrofit continues where it stopped. Needs the run's models
(``model.zip``, not committed: the machine that made the run has them).
"""

from __future__ import annotations

import argparse
import csv
import json
import multiprocessing
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np
import pandas as pd

from lancar_bench.atomic import write_text_atomic
from lancar_bench.errors import LancarError
from lancar_bench.evaluation_curve import EvaluationCurve, evaluation_curve_text
from lancar_bench.layout import AGENTS_DIR, CONFIG_FILE, CURVE_FILE, EVALUATION_CURVE_FILE
from lancar_bench.presets import check_preset
from lancar_bench.reporting.statistics import evaluation_means, last_fifth_points, policy_last_fifth_gain
from lancar_bench.training import TrainingEnvFactory, build_backbone, curve_cells, load_agent


class ReachedStop(Exception):  # noqa: N818 - a signal, not an error
    """Raised from the curve once the point at the stop has been evaluated: training ends there."""


class StoppingCurve(EvaluationCurve):
    """An evaluation curve that ends the training after its point at or past ``stop`` steps."""

    def __init__(self, training, stop: int) -> None:
        super().__init__(training)
        self.stop = stop

    def offer(self, steps, current_actor) -> None:
        """Evaluate as usual; then, past the stop, end the training."""
        super().offer(steps, current_actor)
        if steps >= self.stop:
            raise ReachedStop


def saved_curve_rows(folder: Path) -> list[tuple[str, str, str]]:
    """``(step, episodes, mean_episode_reward)`` of the saved training curve, as written."""
    with (folder / CURVE_FILE).open() as stream:
        return [(r["step"], r["episodes"], r["mean_episode_reward"]) for r in csv.DictReader(stream)]


def retrain(folder: Path, until: float) -> dict:
    """Train the agent of ``folder`` again with its curve, checking that it is the same computation."""
    saved_agent, saved = load_agent(folder)
    points = int(check_preset(saved.preset).get("curve_points", 0)) or 10  # a preset without: 10
    config = replace(saved, curve_points=points)
    stop = round(until * config.train_steps) if until < 1 else None
    curve = StoppingCurve(config, stop) if stop is not None else EvaluationCurve(config)
    backbone = build_backbone(config)
    backbone.checkpoints = curve
    rows = []
    start = time.perf_counter()
    try:
        backbone.build(TrainingEnvFactory(config, backbone.terrain_selector), config.n_envs, config.seed)
        every = max(config.train_steps // 100, config.episode_steps)  # as training.train logs
        try:
            backbone.learn(config.train_steps, on_progress=rows.append, log_every=every)
        except ReachedStop:
            pass
        expected = saved_curve_rows(folder)
        mine = [curve_cells(row) for row in rows]
        if mine != expected[: len(mine)] or (stop is None and len(mine) != len(expected)):
            first = next(
                (i for i, (a, b) in enumerate(zip(mine, expected, strict=False)) if a != b), len(mine)
            )
            raise LancarError(
                f"{folder.name}: the retraining is not the saved training (curve row {first} differs)"
            )
        if stop is None:
            check_same_model(backbone, saved_agent, folder.name)
            curve.finish(backbone.curve[-1].steps, backbone.predict)
        else:
            curve.finish(int(expected[-1][0]), saved_agent.predict)  # the saved model, at its last step
    finally:
        backbone.close()
        curve.close()
    return {
        "agent": folder.name,
        "rows_checked": len(rows),
        "seconds": round(time.perf_counter() - start, 1),
        "curve": curve.points,
    }


def check_same_model(backbone, saved_agent, name: str) -> None:
    """The retrained model's parameters and normaliser equal the saved agent's exactly."""
    mine = backbone.model.policy.state_dict()
    theirs = saved_agent.model.policy.state_dict()
    for key, value in mine.items():
        if not np.array_equal(value.detach().numpy(), theirs[key].detach().numpy()):
            raise LancarError(f"{name}: the retrained parameter {key} differs from the saved model")
    if backbone.normaliser != saved_agent.normaliser:
        raise LancarError(f"{name}: the retrained observation statistics differ from the saved ones")


def twins_of(agents: Path, source: str) -> list[Path]:
    """Agent folders whose config.json says they share ``source``'s training."""
    found = []
    for folder in sorted(agents.iterdir()):
        record = json.loads((folder / CONFIG_FILE).read_text())
        if record.get("shared_training", {}).get("trained_as") == source:
            found.append(folder)
    return found


def write_curves(agents: Path, result: dict) -> list[Path]:
    """The curve into the agent's folder and its twins', each file written whole or not at all."""
    targets = [agents / result["agent"], *twins_of(agents, result["agent"])]
    for folder in targets:
        write_text_atomic(folder / EVALUATION_CURVE_FILE, evaluation_curve_text(result["curve"]))
    return targets


def _retrain_task(args: tuple[str, float]) -> dict:
    folder, until = args
    return retrain(Path(folder), until)


def main() -> None:
    """Retrofit every trained agent of ``--run`` that has no evaluation curve yet."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", type=Path, required=True)
    parser.add_argument("--until", type=float, default=1.0, help="fraction of training to retrain (0.8 or 1)")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    if not 0.0 < args.until <= 1.0:
        raise SystemExit(f"--until must be in (0, 1], got {args.until}")
    agents = args.run / AGENTS_DIR
    if not agents.is_dir():
        raise SystemExit(f"{args.run}: no {AGENTS_DIR}/ folder; not a run folder")
    todo = []
    for folder in sorted(agents.iterdir()):
        record = json.loads((folder / CONFIG_FILE).read_text())
        if "shared_training" in record or (folder / EVALUATION_CURVE_FILE).is_file():
            continue
        if not (folder / "model.zip").is_file():
            raise SystemExit(f"{folder}: no model.zip; the retrofit needs the run's models")
        todo.append((str(folder), args.until))
    print(f"agents to retrain until {args.until:.0%} of their training: {len(todo)} ({args.workers} workers)")
    context = multiprocessing.get_context("forkserver")
    with context.Pool(args.workers, maxtasksperchild=1) as pool:
        try:
            for result in pool.imap_unordered(_retrain_task, todo):
                report(agents, result)
        except LancarError as error:
            raise SystemExit(f"error: {error}") from None


def report(agents: Path, result: dict) -> None:
    """Write one agent's curve and say what was checked and what the last fifth gained."""
    targets = write_curves(agents, result)
    means = evaluation_means(pd.DataFrame([asdict(p) for p in result["curve"]]))
    before, end = last_fifth_points(means)
    gain = policy_last_fifth_gain(means)
    print(
        f"{result['agent']}: {result['rows_checked']} curve rows equal the saved training; "
        f"policy return {before.reward:.1f} at {before.step:.0f} -> {end.reward:.1f} at "
        f"{end.step:.0f} ({gain:+.1f}%); "
        f"{result['seconds']:.0f} s; written to {', '.join(t.name for t in targets)}",
        flush=True,
    )


if __name__ == "__main__":
    main()
