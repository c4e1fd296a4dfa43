"""Reproduce the paper's VMPE comparison (Table I) and dropout study (Table II) with PPO.

Examples::

    python -m baselines.reproduce --tier smoke --out runs/smoke     # seconds: CI-sized check
    python -m baselines.reproduce --tier paper --out docs/results/paper --plan   # its cost
    python -m baselines.reproduce --tier paper --out docs/results/paper          # resumes
    python -m baselines.reproduce --tier paper --out docs/results/paper --report-only

Writes ``results.md`` (Table I and II layouts, ours beside the paper's numbers, training
throughput per representation, the acceptance checks, the commands, commits, machines and wall
times of the runs), ``curves.png`` (evaluation reward vs agent-steps, mean over seeds with the
min-max band) and ``summary.json`` (``baselines.tier_report``), and ``random_policy.json``, into
``--out``; every run has its own
directory under ``--out/runs``. Each run's record (``results.json``, ``evaluations.csv``) is
complete when the run finishes; finished runs are skipped when the command is repeated, so a
study resumes from its records alone (checkpoints are not needed), and ``--report-only``
rebuilds the report from the records, byte for byte. Every representation gets the same
agent-step budget and the same PPO hyperparameters.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import dataclasses
import json
import multiprocessing
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from baselines.checkpoints import latest_checkpoint, load_state
from baselines.config import (
    DEVICES,
    PAIRS,
    TASKS,
    TrainArgs,
    add_engine_arguments,
    available_cores,
    check_engine,
    check_football,
    from_dict,
    is_football,
    paper_factor,
    to_dict,
)
from baselines.envs import make_eval_env, make_vmpe_vec_env
from baselines.evaluation import paper_reward, random_act, team_returns
from baselines.report import unseen_of
from baselines.results import read_json, versions, write_json
from baselines.tier_report import write_report
from baselines.tiers import RANDOM_REPEATS, TIERS, Tier, only_tasks, plan


def finished(args: TrainArgs) -> dict[str, Any] | None:
    """The results of a run that already finished with these arguments, else ``None``."""
    path = Path(args.out) / "results.json"
    if not path.exists():
        return None
    try:
        results = read_json(path)
    except ValueError:
        return None
    try:
        # Through TrainArgs, so that a field added since (at its default) still matches; how
        # a run was executed (device, threads, progress bar) does not matter.
        done = from_dict(results.get("config", {}))
    except TypeError:  # a field that no longer exists
        return None
    if done.eval_deterministic and not args.eval_deterministic:
        # A run that also played the most likely actions trained and recorded its sampled
        # pass as the run without them does, bit for bit (that pass comes first and feeds no
        # random stream of the others; tested): its record is that run's, with more fields.
        done = dataclasses.replace(done, eval_deterministic=False)
    same = done.identity() == args.identity() and done.timesteps == args.timesteps
    return results if same and results.get("status") == "done" else None


def run_one(config: dict[str, Any]) -> dict[str, Any]:
    """Train one run (in a worker process); resume it if it was interrupted."""
    from baselines.train import run

    args = from_dict(config)
    resume = (Path(args.out) / "config.json").exists()
    return run(args, resume=resume)


def reproduce(
    tier: Tier,
    out: Path,
    jobs: int,
    log: Any = sys.stdout,
    report_only: bool = False,
    device: str = "auto",
    only: tuple[str, ...] | None = None,
    command: str | None = None,
    engine: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Train every run of ``tier`` that has no finished record in ``out``, then write the
    tables, the figure and a summary of every finished run.

    ``report_only``: train nothing. ``only``: train only the runs of these baselines (the
    paper's names, e.g. ``Tracklets+GCN``); the report still shows every finished run. Runs go
    to ``device``; each of the ``jobs`` parallel runs updates, and steps its arenas, on its share
    of the cores.
    ``command`` is the command line the report names (default: the tier's). ``engine``: the
    runs' ``engine``, ``address`` and ``num_env_runners`` (default SB3); RLlib runs go one at a
    time (Ray spreads each run's sampling).
    """
    out.mkdir(parents=True, exist_ok=True)
    engine = engine or {}
    jobs = 1 if engine.get("engine") == "rllib" else jobs
    threads = max(1, available_cores() // jobs)
    workers = threads if engine.get("engine", "sb3") == "sb3" else 1
    runs = [
        dataclasses.replace(
            args,
            device=device,
            threads=threads,
            env_workers=min(workers, args.ppo.num_arenas),
            **engine,
        )
        for args in plan(tier, out)
    ]
    records: dict[str, dict[str, Any]] = {}
    todo = []
    for args in runs:
        done = finished(args)
        if done is not None:
            records[args.out] = done
        elif not report_only and (only is None or args.baseline in only):
            todo.append(args)
    print(
        f"{tier.name} tier: {len(runs)} runs, {len(records)} finished, {len(todo)} to train, "
        f"{jobs} at a time",
        file=log,
    )
    started = time.perf_counter()
    if jobs <= 1:
        for i, args in enumerate(todo, 1):
            records[args.out] = run_one(to_dict(args))
            _progress(log, i, len(todo), records[args.out])
    else:
        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
            futures = {pool.submit(run_one, to_dict(a)): a.out for a in todo}
            for i, fut in enumerate(cf.as_completed(futures), 1):
                records[futures[fut]] = fut.result()
                _progress(log, i, len(todo), records[futures[fut]])
    results = [records[args.out] for args in runs if args.out in records]  # in plan order
    reference = random_reference_record(tier, out)
    summary = write_report(tier, out, results, reference, len(runs), command)
    wall = time.perf_counter() - started
    print(f"wrote {out / 'results.md'} and {out / 'curves.png'} ({wall:.0f} s)", file=log)
    return summary


def random_reference_record(tier: Tier, out: Path) -> dict[tuple[str, int], tuple[float, float]]:
    """The random policy on each Table I cell of ``tier``, read from ``out/random_policy.json``
    where it was measured with the same seeds and episodes, else measured now and added there
    (so that a report is rebuilt from the records alone)."""
    path = out / "random_policy.json"
    record = read_json(path) if path.exists() else {}
    protocol = {
        "seeds": list(tier.seeds),
        "eval_episodes": tier.eval_episodes,
        "repeats": tier.random_repeats,
    }
    missing = [
        (task, n)
        for task, n in tier.cells
        if {k: record.get(f"{task} N={n}", {}).get(k) for k in protocol} != protocol
    ]
    if missing:
        measured = random_reference(
            dataclasses.replace(tier, cells=tuple(missing)), tier.random_repeats
        )
        commit = versions()["commit"]
        for (task, n), (mean, std) in measured.items():
            record[f"{task} N={n}"] = {"mean": mean, "std": std, **protocol, "commit": commit}
        write_json(path, dict(sorted(record.items())))
    return {
        (task, n): (record[f"{task} N={n}"]["mean"], record[f"{task} N={n}"]["std"])
        for task, n in tier.cells
    }


def random_reference(
    tier: Tier, repeats: int = RANDOM_REPEATS, max_cycles: int | None = None
) -> dict[tuple[str, int], tuple[float, float]]:
    """The random policy on each Table I cell of ``tier``, by the runs' evaluation protocol.

    For each seed ``s``: ``repeats`` evaluations of uniformly random actions (generator seeds
    ``100 * s + r``) on the evaluation episodes of seed ``s`` (the start states every run of
    that seed is evaluated on), averaged like the final metric averages its last ten
    evaluations. Returns ``{(task, N): (mean, std over seeds)}`` in the paper's convention.
    ``max_cycles`` plays the vmpe cells at that episode length (runs made with
    ``--max-cycles``) instead of each task's own.
    """
    from baselines.train import EVAL_SEED

    out: dict[tuple[str, int], tuple[float, float]] = {}
    for task, n in tier.cells:
        # Random actions ignore what they see: the state vectors skip the rendering (GFootball
        # has none: its pixels; its paper reward is the score difference, factor 1).
        if is_football(task):
            venv = make_eval_env(task, tier.eval_episodes, representation="pixels", N=n)
        else:
            venv = make_vmpe_vec_env(
                task, tier.eval_episodes, representation="state", N=n, max_cycles=max_cycles
            )
        factor = paper_factor(task, n)
        n_actions = int(venv.action_space.n)
        per_seed = []
        for s in tier.seeds:
            means = [
                paper_reward(
                    team_returns(
                        random_act(venv.num_envs, n_actions, 100 * s + r),
                        venv,
                        n,
                        EVAL_SEED + 1000 * s,
                    ),
                    factor,
                ).mean()
                for r in range(repeats)
            ]
            per_seed.append(float(np.mean(means)))
        venv.close()
        out[(task, n)] = (float(np.mean(per_seed)), float(np.std(per_seed)))
    return out


RATES = Path(__file__).resolve().parents[1] / "docs" / "training_rates.json"
"""Training agent-steps/s per representation and team size, as ``benchmarks/training.py
--json`` measured them (the repository's copy; absent from an installed wheel)."""


def rate_key(args: TrainArgs, jobs: int = 1) -> str:
    """A run's key in ``docs/training_rates.json``: ``"REPR+ARCH N=n"``, with ``" jobs=J"`` for
    the rate measured with J runs at once."""
    key = f"{args.repr}+{args.arch} N={args.agents}"
    return key if jobs == 1 else f"{key} jobs={jobs}"


def estimate_hours(runs: list[TrainArgs], rates: dict[str, float], jobs: int = 1) -> list[float]:
    """Each run's estimated wall time in hours, from the measured training rates: alone, or
    (``jobs`` > 1) beside ``jobs - 1`` others as ``reproduce --jobs`` runs them, each on its
    share of the cores. Then a run gets ``1 / jobs`` of the rate measured with ``jobs`` runs at
    once (``"REPR+ARCH N=n jobs=J"``: ``benchmarks/training.py --jobs J``, their rates summed);
    where that was not measured, no gain over one run at a time is assumed (``jobs`` times its
    time alone).

    Evaluation is counted at the training rate (it has no updates, so this overestimates).
    A run whose representation and team size were not measured is ``nan``.
    """
    hours = []
    for args in runs:
        # The measured rates are vmpe's; GFootball's are not measured yet (nan).
        alone = None if is_football(args.task) else rates.get(rate_key(args))
        shared = None if is_football(args.task) else rates.get(rate_key(args, jobs))
        if jobs > 1 and shared:
            rate: float | None = shared / jobs  # a run's share of the summed rate
        elif alone is not None:
            rate = alone / jobs  # one run at a time's (no gain assumed beside others)
        else:
            rate = None
        # Every evaluation plays each episode twice (sampled and most likely actions), or once.
        passes = 2 if args.eval_deterministic else 1
        steps = args.total_timesteps() + passes * args.evaluations * args.eval_episodes * (
            args.episode_steps * args.agents
        )
        hours.append(float("nan") if rate is None else steps / rate / 3600)
    return hours


def from_records(args: TrainArgs, records: list[dict[str, Any] | None]) -> float:
    """A run's estimated wall time in hours from the finished ``records`` of its baseline, task
    and team size (their wall time per agent-step, evaluations included): the estimate where no
    rate was measured (GFootball's); ``nan`` where none has finished. A record of both
    evaluation passes overestimates a run that plays the sampled one only."""
    same = [
        r["wall_time_s"] / r["agent_steps"]
        for r in records
        if r is not None
        and (r["baseline"], r["task"], r["agents"]) == (args.baseline, args.task, args.agents)
    ]
    return float(np.mean(same)) * args.total_timesteps() / 3600 if same else float("nan")


def checkpointed_steps(args: TrainArgs) -> int:
    """The agent-steps of an interrupted run's newest checkpoint in its ``--out`` (0 if none):
    where ``reproduce`` resumes it."""
    folder = latest_checkpoint(Path(args.out))
    return 0 if folder is None else int(load_state(folder).get("num_timesteps", 0))


def print_plan(tier: Tier, out: Path, jobs: int, log: Any = sys.stdout) -> float:
    """Print every run of ``tier`` with its estimated wall time with ``jobs`` runs at once, or
    its record's where it has finished in ``out``; an interrupted run counts only what is left
    after its newest checkpoint. Return the estimated wall time of the runs still to train, in
    hours."""
    runs = plan(tier, out)
    rates = json.loads(RATES.read_text())["rates"] if RATES.exists() else {}
    done = [finished(args) for args in runs]
    resumed = [
        0 if d is not None else checkpointed_steps(a) for a, d in zip(runs, done, strict=True)
    ]

    def hours_with(at_once: int) -> list[float]:
        """Each run's estimate with ``at_once`` runs at once (where no rate was measured, from
        its baseline's finished records), an interrupted one's for what is left to train."""
        hours = [
            from_records(args, done) if np.isnan(h) else h
            for args, h in zip(runs, estimate_hours(runs, rates, at_once), strict=True)
        ]
        return [
            h * (1 - steps / a.total_timesteps())
            for a, h, steps in zip(runs, hours, resumed, strict=True)
        ]

    hours = hours_with(jobs)
    todo = sum(d is None for d in done)
    print(
        f"{tier.name} tier: {len(runs)} runs, {len(runs) - todo} finished in {out}, {todo} to "
        f"train, {jobs} at a time (rates: {RATES})",
        file=log,
    )
    for args, h, record, steps in zip(runs, hours, done, resumed, strict=True):
        name = Path(args.out).name
        if record is not None:
            cost = f"finished ({record['wall_time_s'] / 60:.0f} min)"
        else:
            cost = "no measured rate, no finished run" if np.isnan(h) else f"~{h * 60:.0f} min"
            cost += f" (resumes from its checkpoint at {steps:,})" if steps else ""
        print(f"  {name}: {args.total_timesteps():,} agent-steps, {cost}", file=log)
    if todo == 0:
        print(f"nothing left to train: all {_runs(len(runs))} are finished", file=log)
        return 0.0

    def to_train(hours: list[float]) -> list[float]:
        return [h for h, record in zip(hours, done, strict=True) if record is None]

    # jobs runs at once: their summed time over the jobs (one run left cannot be split).
    total = float(np.nansum(to_train(hours))) / min(jobs, todo)
    missing = int(np.isnan(to_train(hours)).sum())
    how = "one run at a time"
    if jobs > 1:
        serial = float(np.nansum(to_train(hours_with(1))))
        unmeasured = sum(
            rate_key(a, jobs) not in rates
            for a, record in zip(runs, done, strict=True)
            if record is None and not is_football(a.task)
        )
        measured = (
            f"at the rates measured with {jobs} runs at once"
            if not unmeasured
            else f"{_runs(unmeasured)} with no rate measured with {jobs} at once: no gain "
            f"over one run at a time assumed for them"
        )
        how = (
            f"with --jobs {jobs}, each run on its share of the cores ({measured}); "
            f"{serial:.1f} h one run at a time"
        )
    print(
        f"estimated wall time of the {_runs(todo)} to train: {total:.1f} h {how} "
        f"(evaluation is counted at the training rate: an overestimate)"
        + (f" ({_runs(missing)} without a measured rate left out)" if missing else ""),
        file=log,
    )
    return total


def _runs(count: int) -> str:
    """'1 run', '2 runs': a count with its noun."""
    return f"{count} run" if count == 1 else f"{count} runs"


def _progress(log: Any, i: int, total: int, r: dict[str, Any]) -> None:
    drop = f" drop {r['drop_rate']:.0%}" if r["drop_rate"] else ""
    drop += " blank" if unseen_of(r) == "blank" else ""
    print(
        f"[{i}/{total}] {r['baseline']} {r['task']} N={r['agents']}{drop} seed {r['seed']}: "
        f"{r['final_metric']:.1f} ({r['agent_steps_per_s']:.0f} agent-steps/s, "
        f"{r['wall_time_s']:.0f} s)",
        file=log,
        flush=True,
    )


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``python -m baselines.reproduce``."""
    p = argparse.ArgumentParser(
        prog="python -m baselines.reproduce", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("--tier", choices=tuple(TIERS), default="cpu")
    p.add_argument("--out", default=None, help="output directory (default runs/reproduce_TIER)")
    p.add_argument("--jobs", type=int, default=2, help="runs in parallel (processes)")
    p.add_argument(
        "--tasks",
        nargs="+",
        choices=tuple(TASKS),
        default=None,
        help="run only these tasks' cells of the tier (default: all of them)",
    )
    p.add_argument(
        "--baselines",
        nargs="+",
        choices=tuple(PAIRS.values()),
        default=None,
        metavar="NAME",
        help=f"train only these baselines' runs (of {', '.join(PAIRS.values())}); the report "
        f"shows every finished run",
    )
    p.add_argument("--device", choices=DEVICES, default="auto", help="auto: a GPU if any")
    add_engine_arguments(p)
    p.add_argument(
        "--plan",
        action="store_true",
        help="train nothing: print each run with its estimated wall time (measured rates)",
    )
    p.add_argument(
        "--report-only",
        action="store_true",
        help="train nothing: write the report of the runs already finished in --out",
    )
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point."""
    ns = build_parser().parse_args(argv)
    if ns.jobs < 1:
        print("baselines.reproduce: error: --jobs must be >= 1", file=sys.stderr)
        return 2
    out = Path(ns.out or f"runs/reproduce_{ns.tier}")
    tier = only_tasks(TIERS[ns.tier], ns.tasks)
    if ns.plan:
        print_plan(tier, out, ns.jobs)
        return 0
    command = f"python -m baselines.reproduce --tier {ns.tier} --out {out}"
    command += f" --tasks {' '.join(ns.tasks)}" if ns.tasks else ""
    command += "" if ns.engine == "sb3" else f" --engine {ns.engine}"
    engine = {"engine": ns.engine, "address": ns.address, "num_env_runners": ns.num_env_runners}
    try:
        check_engine(**engine)
        for task, n in tier.cells:
            # gfootball present (its set-up script named if not); a report from the committed
            # records (random_policy.json included) needs no engine.
            if is_football(task) and not ns.report_only:
                check_football(task, n)
        if ns.engine == "rllib":
            from baselines.rllib_engine import require_rllib

            require_rllib()
    except ValueError as err:
        print(f"baselines.reproduce: error: {err}", file=sys.stderr)
        return 2
    only = tuple(ns.baselines) if ns.baselines else None
    reproduce(
        tier,
        out,
        ns.jobs,
        report_only=ns.report_only,
        device=ns.device,
        only=only,
        command=command,
        engine=engine,
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
