"""How much could a perfect context gain? ARS specialists, each trained on one case's ground, against
the generalist trained on all training terrains, evaluated on the same case with the same seeds.

Usage::

    python benchmarks/context_headroom.py [--cases B,H,I] [--preset standard] [--seeds 0]
                                          [--generalist-run results/reference] [--workers 2]
                                          [--cache results/headroom]

A specialist is a No-Context ARS agent whose every training episode walks the case's own terrain:
it needs no context because it only ever meets one ground, so it bounds what knowing the ground
can give a policy of this class at this budget. The generalist is the No-Context ARS agent of the
run given by ``--generalist-run`` (its episodes.csv, every seed), or, without it, trained here on the
pack's training terrains with ``--seeds``. Both get the preset's budget and are evaluated on the
case with the run's 16 fixed evaluation seeds. Headroom = (specialist − generalist) / |generalist|.
The last line reads ``headroom=<percent over the cases' mean>``. With ``--cache DIR`` every
trained-and-evaluated agent's result is kept as JSON and reused, so the specialists can be trained
while the generalists' run is still going, and the comparison printed once it has finished.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import multiprocessing
import statistics
import time
from dataclasses import replace
from functools import partial
from pathlib import Path

from lancar_bench.errors import LancarError
from lancar_bench.evaluation import evaluate
from lancar_bench.registry import load_scenario
from lancar_bench.seeds import EVALUATION_SEED_BASE
from lancar_bench.training import TrainingEnvFactory, build_backbone, resolve_config


def specialist_factory(scenario: str, case_id: str, episode_steps: int):
    """``make_env(rank)`` for training on one case's terrain only (picklable)."""
    return _SpecialistFactory(scenario, case_id, episode_steps)


class _SpecialistFactory:
    def __init__(self, scenario: str, case_id: str, episode_steps: int) -> None:
        self.scenario, self.case_id, self.episode_steps = scenario, case_id, episode_steps

    def __call__(self, rank: int):
        def build():
            from stable_baselines3.common.monitor import Monitor

            from lancar_bench.encoders.wrapper import make_context_env

            pack = load_scenario(self.scenario)
            ground = replace(pack.case(self.case_id), index=0, id=f"specialist-{self.case_id}")
            env = make_context_env(pack, "none", [ground], "train", self.episode_steps, selector="cycle")
            return Monitor(env)

        return build


def train_and_evaluate(
    task: tuple[str, str, str, int, int, tuple[str, ...]],
) -> tuple[str, int, dict[str, float], float]:
    """Train one agent (a specialist on its one case, or the generalist) and evaluate it on its cases."""
    kind, scenario, preset, seed, episodes, case_ids = task
    config = resolve_config("ars", "none", preset=preset, seed=seed, scenario=scenario)
    pack = load_scenario(scenario)
    backbone = build_backbone(config)
    start = time.perf_counter()
    try:
        factory = (
            specialist_factory(scenario, case_ids[0], config.episode_steps)
            if kind == "specialist"
            else TrainingEnvFactory(config, backbone.terrain_selector)
        )
        backbone.build(factory, 1, seed)
        backbone.learn(config.train_steps, log_every=config.train_steps)
        seconds = time.perf_counter() - start
        terrains = [pack.case(c) for c in case_ids]
        results = evaluate(backbone.predict, pack, "none", terrains, "eval", episodes, config.episode_steps)
    finally:
        backbone.close()
    means = {c: statistics.mean(r.reward for r in results if r.terrain_id == c) for c in case_ids}
    return kind, seed, means, seconds


def cached(task: tuple, cache: Path | None) -> tuple[str, int, dict[str, float], float] | None:
    """A task's result from the cache folder, if it ran before."""
    path = cache_path(task, cache)
    if path is None or not path.is_file():
        return None
    data = json.loads(path.read_text())
    return data["kind"], data["seed"], data["means"], data["seconds"]


def training_budget(preset: str, scenario: str) -> dict:
    """What a preset decides of a No-Context ARS training: steps, episode limit, hyper-parameters."""
    config = resolve_config("ars", "none", preset=preset, seed=0, scenario=scenario)
    return {
        "train_steps": config.train_steps,
        "episode_steps": config.episode_steps,
        "hyperparameters": config.hyperparameters,
    }


def budget_key(preset: str, scenario: str) -> str:
    """``t<steps>-<hash>``: names a budget in cache files, so a changed preset is not reused."""
    budget = training_budget(preset, scenario)
    digest = hashlib.sha1(json.dumps(budget, sort_keys=True).encode()).hexdigest()[:8]
    return f"t{budget['train_steps']}-{digest}"


def cache_path(task: tuple, cache: Path | None) -> Path | None:
    """Where a task's result is kept: one JSON file named by everything that decides it."""
    if cache is None:
        return None
    kind, scenario, preset, seed, episodes, cases = task
    name = f"{kind}__{scenario}__{preset}-{budget_key(preset, scenario)}__s{seed}__e{episodes}"
    return Path(cache) / f"{name}__{'-'.join(cases)}.json"


def run_task(task: tuple, cache: Path | None) -> tuple[str, int, dict[str, float], float]:
    """``train_and_evaluate``, through the cache."""
    hit = cached(task, cache)
    if hit is not None:
        return hit
    result = train_and_evaluate(task)
    path = cache_path(task, cache)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        kind, seed, means, seconds = result
        path.write_text(json.dumps({"kind": kind, "seed": seed, "means": means, "seconds": seconds}))
    return result


def check_same_budget(run: Path, budget: dict) -> None:
    """Exit unless every No-Context ARS agent of the run was trained with this budget."""
    configs = sorted((Path(run) / "agents").glob("none__ars__s*/config.json"))
    for path in configs:
        saved = json.loads(path.read_text())["config"]
        hyperparameters = {k: v for k, v in saved["hyperparameters"].items() if k != "algorithm"}
        hyperparameters.setdefault("learning_rate_schedule", "constant")  # saved before the key existed
        theirs = {k: saved[k] for k in ("train_steps", "episode_steps")} | hyperparameters
        ours = {k: v for k, v in budget.items() if k != "hyperparameters"} | budget["hyperparameters"]
        differ = [
            f"{key} {theirs.get(key)!r} there, {ours.get(key)!r} here"
            for key in sorted(set(theirs) | set(ours))
            if theirs.get(key) != ours.get(key)
        ]
        if differ:
            raise SystemExit(
                f"{path.parent} was trained at another budget than these specialists "
                f"({'; '.join(differ)}): compare them at the run's budget"
            )


def generalist_from_run(run: Path, cases: list[str]) -> dict[str, dict[int, float]]:
    """Per case and seed, the No-Context ARS agent's mean reward in a run's committed cells."""
    from lancar_bench.store import RunStore

    try:
        episodes = RunStore(Path(run)).episodes()
    except LancarError as error:
        raise SystemExit(
            f"{error}; run this again when it has (with --cache, nothing is trained twice)"
        ) from None
    part = episodes[(episodes.method == "none") & (episodes.backbone == "ars") & (episodes.case.isin(cases))]
    missing = sorted(set(cases) - set(part.case))
    if missing:
        raise SystemExit(
            f"{run}: no No-Context ARS episodes on case {', '.join(missing)} yet; run this again when "
            "the run has evaluated them (with --cache, the specialists are not trained again)"
        )
    if int(part.eval_seed.min()) != EVALUATION_SEED_BASE:
        raise SystemExit(f"{run}: evaluation seeds differ from this benchmark's")
    means = part.groupby(["case", "seed"])["reward"].mean()
    return {case: {int(s): float(v) for s, v in means[case].items()} for case in cases}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default="B,H,I")
    parser.add_argument("--preset", default="standard")
    parser.add_argument("--scenario", default="lancar-paper")
    parser.add_argument("--seeds", default="0", help="Comma-separated training seeds of the specialists.")
    parser.add_argument("--episodes", type=int, default=16)
    parser.add_argument("--generalist-run", type=Path, default=None)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--cache", type=Path, default=None, help="Keep and reuse each agent's result here.")
    args = parser.parse_args()
    cases = [c.strip() for c in args.cases.split(",") if c.strip()]
    seeds = [int(s) for s in args.seeds.split(",")]
    pack = load_scenario(args.scenario)
    for case in cases:
        pack.case(case)  # an unknown case names the valid ones before anything runs

    budget = training_budget(args.preset, args.scenario)
    if args.generalist_run is not None:
        check_same_budget(args.generalist_run, budget)  # before anything trains
    tasks = [("specialist", args.scenario, args.preset, s, args.episodes, (c,)) for c in cases for s in seeds]
    if args.generalist_run is None:
        tasks += [("generalist", args.scenario, args.preset, s, args.episodes, tuple(cases)) for s in seeds]
    generalist: dict[str, dict[int, float]] = {c: {} for c in cases}
    specialist: dict[str, dict[int, float]] = {c: {} for c in cases}
    context = multiprocessing.get_context("forkserver")
    with context.Pool(max(1, args.workers)) as pool:
        runs = pool.imap_unordered(partial(run_task, cache=args.cache), tasks)
        for kind, seed, means, seconds in runs:
            target = specialist if kind == "specialist" else generalist
            for case, mean in means.items():
                target[case][seed] = mean
                print(
                    f"{kind} seed {seed} on {case}: mean reward {mean:.1f} (trained in {seconds:.0f} s)",
                    flush=True,
                )

    if args.generalist_run is not None:
        check_same_budget(args.generalist_run, budget)
        generalist = generalist_from_run(args.generalist_run, cases)
    print()
    print("| case | ground | generalist (seeds) | specialist (seeds) | headroom |")
    print("|---|---|---|---|---|")
    gains = []
    for case in cases:
        g, s = statistics.mean(generalist[case].values()), statistics.mean(specialist[case].values())
        gain = 100.0 * (s - g) / abs(g)
        gains.append((g, s))
        print(
            f"| {case} | {pack.case(case).name} | {g:.1f} ({len(generalist[case])}) | "
            f"{s:.1f} ({len(specialist[case])}) | {gain:+.1f}% |"
        )
    mean_g = statistics.mean(g for g, _ in gains)
    mean_s = statistics.mean(s for _, s in gains)
    print(
        f"headroom={100.0 * (mean_s - mean_g) / abs(mean_g):+.1f}% "
        f"(specialists {mean_s:.1f} vs generalist {mean_g:.1f})"
    )


if __name__ == "__main__":
    main()
