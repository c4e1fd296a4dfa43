"""Evaluate a trained baseline: mean and std of the episode reward, optionally a GIF.

Example::

    python -m baselines.evaluate runs/nav_gcn --episodes 100 --gif runs/nav_gcn/episode.gif

``CHECKPOINT`` is a run directory, a checkpoint folder or a ``model.zip`` (a run of
``--engine rllib``: its directory or its ``policy.pt``, evaluated on the CPU). The task, team size
and representation come from the training arguments stored in the model; ``--task`` and
``--agents`` evaluate it elsewhere, when the observation spaces match (e.g. Tracklets+GCN
trained at N=3 on navigation N=6: its graph has K + 1 nodes whatever N). Rewards follow
``baselines.evaluation`` (the paper's convention, and the team return).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

import torch

from baselines.checkpoints import CheckpointError, check_spaces, load_model, resolve_model_path
from baselines.config import (
    DEVICES,
    TASKS,
    TrainArgs,
    check_args,
    from_dict,
    is_football,
    paper_factor,
)
from baselines.envs import make_eval_env, make_football_env, make_task_vec_env
from baselines.evaluation import (
    action_stream,
    evaluate_policy,
    model_act,
    random_act,
    summarize,
    team_returns,
)
from baselines.gif import record_gif, record_parallel_gif
from baselines.train import EVAL_SEED


def run_args(model: Any, path: Path) -> TrainArgs:
    """The training arguments stored in a model, or in ``config.json`` beside it."""
    stored = getattr(model, "baselines_config", None)
    if isinstance(stored, dict):
        return from_dict(stored)
    for folder in (path.parent, path.parent.parent, path.parent.parent.parent):
        config = folder / "config.json"
        if config.exists():
            return from_dict(json.loads(config.read_text()))
    raise CheckpointError(
        f"{path} carries no training arguments (not written by python -m baselines.train) and "
        f"no config.json was found beside it; evaluate a checkpoint of baselines.train"
    )


def evaluate(
    checkpoint: str | Path,
    *,
    episodes: int = 100,
    seed: int = EVAL_SEED,
    task: str | None = None,
    agents: int | None = None,
    gif: str | Path | None = None,
    random_baseline: bool = False,
    device: str = "auto",
) -> dict[str, Any]:
    """Evaluate ``checkpoint`` on ``episodes`` episodes (arena ``j`` seeded ``seed + j``), with
    the policy on ``device`` (``auto``: a GPU where torch sees one).

    Returns the paper-convention ``mean``/``std`` and the team return's, with sampled actions
    (the protocol's) and under ``deterministic_*`` with the most likely ones, the per-episode
    team returns of both, and with ``random_baseline`` the same for uniformly random actions.
    """
    torch.set_num_threads(1)
    rllib = Path(checkpoint) / "policy.pt" if Path(checkpoint).is_dir() else Path(checkpoint)
    if rllib.suffix == ".pt" and rllib.exists():  # a run of --engine rllib
        from baselines.rllib_engine import load_policy

        path = rllib
        model, args = load_policy(rllib)
    else:
        path = resolve_model_path(checkpoint)
        model = load_model(path, device=device)
        args = run_args(model, path)
    changes = {k: v for k, v in (("task", task), ("agents", agents)) if v is not None}
    args = dataclasses.replace(args, **changes)
    check_args(args)
    venv = make_eval_env(num_arenas=episodes, **args.env_kwargs())
    check_spaces(model, venv, path)
    factor = paper_factor(args.task, args.agents)
    stats = evaluate_policy(model, venv, args.agents, seed, factor)
    out: dict[str, Any] = {
        "checkpoint": str(path),
        "baseline": args.baseline,
        "task": args.task,
        "agents": args.agents,
        "episodes": episodes,
        "seed": seed,
        **{k: v for k, v in stats.items() if not k.endswith("team")},
        "team_returns": stats["team"].tolist(),
        "deterministic_team_returns": stats["deterministic_team"].tolist(),
    }
    if random_baseline:
        act = random_act(venv.num_envs, int(venv.action_space.n), action_stream(seed))
        rand = team_returns(act, venv, args.agents, seed)
        out["random"] = summarize(rand, factor)
    if gif is not None and is_football(args.task):
        kwargs = {k: v for k, v in args.env_kwargs().items() if k != "task"}
        one_arena = make_football_env(args.task, **kwargs)
        out["gif"] = str(record_parallel_gif(model_act(model), one_arena, gif, seed=seed))
    elif gif is not None:
        one = make_task_vec_env(num_arenas=1, **args.env_kwargs())
        out["gif"] = str(record_gif(model_act(model), one, gif, seed=seed))
        one.close()
    venv.close()
    return out


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``python -m baselines.evaluate``."""
    p = argparse.ArgumentParser(
        prog="python -m baselines.evaluate", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("checkpoint", help="run directory, checkpoint folder or model.zip")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=EVAL_SEED, help="seed of the first episode")
    p.add_argument("--task", choices=tuple(TASKS), default=None, help="evaluate on this task")
    p.add_argument("--agents", type=int, default=None, help="evaluate with this team size")
    p.add_argument("--gif", default=None, help="write one episode (tracks drawn) to this GIF")
    p.add_argument("--random", action="store_true", help="also evaluate random actions")
    p.add_argument("--json", default=None, help="write the results to this JSON file")
    p.add_argument("--device", choices=DEVICES, default="auto", help="auto: a GPU if any")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point; prints mean and std and returns the exit status."""
    ns = build_parser().parse_args(argv)
    try:
        if ns.episodes < 1:
            raise ValueError(f"--episodes must be >= 1, got {ns.episodes}")
        out = evaluate(
            ns.checkpoint,
            episodes=ns.episodes,
            seed=ns.seed,
            task=ns.task,
            agents=ns.agents,
            gif=ns.gif,
            random_baseline=ns.random,
            device=ns.device,
        )
    except (CheckpointError, ValueError) as err:
        print(f"baselines.evaluate: error: {err}", file=sys.stderr)
        return 2
    line = (
        f"{out['baseline']} on {out['task']} N={out['agents']}, {out['episodes']} episodes: "
        f"{out['mean']:.1f} +- {out['std']:.1f} sampled actions (the protocol; paper convention; "
        f"team return {out['team_mean']:.1f} +- {out['team_std']:.1f}), "
        f"{out['deterministic_mean']:.1f} +- {out['deterministic_std']:.1f} most likely actions"
    )
    print(line)
    if "random" in out:
        r = out["random"]
        print(f"random policy, same episodes: {r['mean']:.1f} +- {r['std']:.1f}")
    if "gif" in out:
        print(f"GIF: {out['gif']}")
    if ns.json:
        Path(ns.json).write_text(json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
