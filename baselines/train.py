"""Train one baseline with parameter-shared PPO on a vmpe task.

Example::

    python -m baselines.train --task navigation --agents 3 --repr tracklets --arch gcn \\
        --timesteps 300000 --seed 0 --out runs/nav_gcn

Writes into ``--out``: ``config.json``; ``results.json`` and ``evaluations.csv`` (every
evaluation, the final metric, wall time, agent-steps/s, seed, versions; updated as the run goes);
TensorBoard logs in ``tb/`` (``tensorboard --logdir DIR/tb``); checkpoints in ``checkpoints/``;
the final ``model.zip``. ``--resume`` continues the newest checkpoint of ``--out`` (the
environments restart their episodes there, so a resumed run is not bit-identical to an
uninterrupted one; ``results.json``'s ``segments`` lists each sitting's first agent-step and
commit). The budget is in agent-steps (one per agent and env step); see
``baselines.evaluation`` for the protocol and the reward convention.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path
from typing import Any

import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.vec_env import VecEnv, VecMonitor, VecNormalize

from baselines.allocator import keep_freed_memory
from baselines.bootstrap import TruncationBootstrap
from baselines.checkpoints import (
    CheckpointError,
    check_spaces,
    latest_checkpoint,
    load_model,
    load_normalizer,
    load_state,
    save_checkpoint,
)
from baselines.config import (
    ARCHS,
    DEVICES,
    REPRS,
    TASKS,
    PPOConfig,
    TrainArgs,
    add_engine_arguments,
    available_cores,
    check_args,
    from_dict,
    is_football,
    to_dict,
)
from baselines.envs import make_eval_env, make_task_vec_env
from baselines.evaluation import EpisodeArenas, final_metric
from baselines.policies import make_model
from baselines.protocol import EVAL_SEED as EVAL_SEED  # where the CLIs import it from
from baselines.protocol import ProtocolBook
from baselines.results import command_line, read_json, write_csv, write_json
from wrappers.graph import UNSEEN_MODES

REWARD_CONVENTION = (
    "mean over evaluation episodes of the episode reward as the paper reports it: the shared "
    "team reward summed over the episode's steps and over the N agents (N x the team return, as "
    "PIC's maddpg/eval.py sums reward_n); team_* fields count the team reward once"
)

FOOTBALL_REWARD_CONVENTION = (
    "GFootball: mean over evaluation episodes of the score difference (the engine's scoring "
    "reward, +1 for a goal of the controlled team and -1 against, summed over the episode's "
    "steps and counted once: the team return), the paper's metric for GFootball; team_* fields "
    "are the same numbers"
)

FOOTBALL_FINAL_METRIC = (
    "the best evaluation's mean (the paper's GFootball protocol: the best policy's average "
    "score difference over its evaluation episodes, Colas et al.'s absolute metric)"
)

EVAL_POLICY = (
    "stochastic: actions sampled from the policy (PIC evaluates with its exploration noise on); "
    "deterministic_* fields: the same episodes with the most likely actions"
)

EVAL_POLICY_SAMPLED = (
    "stochastic only: actions sampled from the policy (PIC evaluates with its exploration noise "
    "on; the paper's GFootball protocol has this one pass); the most likely actions were not "
    "played (eval_deterministic false: no deterministic_* fields, final_metric_deterministic null)"
)


class ProtocolCallback(ProtocolBook, BaseCallback):
    """Evaluates every ``eval_every`` training episodes, checkpoints, and keeps the record
    (``baselines.protocol.ProtocolBook``).

    Args:
        args: the run's arguments.
        eval_env: the ``args.eval_episodes`` evaluation arenas (``baselines.envs.make_eval_env``).
        run_dir: where results and checkpoints go.
        normalizer: the training env's reward normaliser (saved with checkpoints).
        state: the protocol's state to continue (``--resume``), else ``None``.
    """

    def __init__(
        self,
        args: TrainArgs,
        eval_env: VecEnv | EpisodeArenas,
        run_dir: Path,
        normalizer: VecNormalize | None,
        state: dict[str, Any] | None = None,
    ) -> None:
        BaseCallback.__init__(self)
        self.eval_env, self.run_dir, self.normalizer = eval_env, run_dir, normalizer
        self.open_book(args, state)

    def evaluate(self) -> dict[str, Any]:
        """Run the evaluation episodes now and record them."""
        row = self.record_evaluation(self.model)
        self.logger.record("eval/mean_reward", row["mean"])
        self.logger.record("eval/team_return", row["team_mean"])
        if "deterministic_mean" in row:  # not with --no-eval-deterministic
            self.logger.record("eval/deterministic_mean_reward", row["deterministic_mean"])
        self.logger.record("eval/final_metric", self.final_metric())
        return row

    def _on_step(self) -> bool:
        self.count_finished(self.locals["dones"])
        if self.episodes() >= self.next_eval:
            self.evaluate()
            self.next_eval += self.eval_every
            if len(self.evaluations) % self.checkpoint_every == 0:
                save_checkpoint(self.run_dir, self.model, self.normalizer, self.state())
            write_results(self.run_dir, self.args, self, status="running")
        limit = self.args.max_minutes
        if limit and self.wall_time() > 60.0 * limit:
            self.stopped_by_time = True
            return False
        return True


class UpdateThreads(BaseCallback):
    """Torch on one thread while collecting rollouts (the env work is single-threaded, and a
    second thread only contends with it) and on ``threads`` threads for each PPO update."""

    def __init__(self, threads: int) -> None:
        super().__init__()
        self.threads = threads

    def _on_rollout_start(self) -> None:
        torch.set_num_threads(1)

    def _on_rollout_end(self) -> None:
        torch.set_num_threads(self.threads)

    def _on_training_end(self) -> None:
        torch.set_num_threads(1)  # the final evaluation is rollout work too

    def _on_step(self) -> bool:
        return True


def update_cores(args: TrainArgs) -> int:
    """The cores a run's PPO updates may use: ``args.threads``, or (0) every core this process
    may use."""
    return args.threads or available_cores()


def halves_at_once(args: TrainArgs) -> bool:
    """Whether a GCN network's split update (``baselines.ppo``) runs its two halves at once:
    when the update has two cores or more."""
    return update_cores(args) >= 2


def update_threads(args: TrainArgs) -> int:
    """Torch threads of an update (of each half of a minibatch, for the GCN networks'
    split update, ``baselines.ppo``): the update's cores for the CNN, one for the MLP and GCN
    networks."""
    # The MLP and GCN updates are small matrix products that lose more to a second thread's
    # synchronisation than they gain: on one thread State+MLP trained 1.46x, Tracklets+MLP 1.25x
    # and Tracklets+GCN 1.05x faster, the CNNs 0.73x (docs/benchmarks.md, 2026-12-24).
    return update_cores(args) if args.arch == "cnn" else 1


def write_results(run_dir: Path, args: TrainArgs, cb: ProtocolCallback, status: str) -> dict:
    """Write ``results.json`` and ``evaluations.csv``; return the results."""
    steps = int(cb.num_timesteps)
    train_time = max(cb.wall_time() - cb.eval_time, 1e-9)
    results = {
        "baseline": args.baseline,
        "task": args.task,
        "agents": args.agents,
        "repr": args.repr,
        "arch": args.arch,
        "seed": args.seed,
        "drop_rate": args.drop_rate,
        "unseen": args.unseen,
        "status": status,
        "final_metric": cb.final_metric(),
        "final_metric_team": cb.final_metric("team_mean"),
        "final_metric_deterministic": cb.final_metric("deterministic_mean"),
        "final_metric_note": (
            FOOTBALL_FINAL_METRIC
            if is_football(args.task)
            else "mean of the last ten evaluations (the paper's protocol)"
        ),
        **(
            {"final_metric_last_ten": final_metric(cb.evaluations)}
            if is_football(args.task)
            else {}
        ),
        "eval_policy": EVAL_POLICY if args.eval_deterministic else EVAL_POLICY_SAMPLED,
        "reward_convention": (
            FOOTBALL_REWARD_CONVENTION if is_football(args.task) else REWARD_CONVENTION
        ),
        "agent_steps": steps,
        "train_episodes": cb.episodes(),
        "eval_every_episodes": cb.eval_every,
        "eval_episodes": args.eval_episodes,
        "wall_time_s": round(cb.wall_time(), 3),
        "eval_time_s": round(cb.eval_time, 3),
        "agent_steps_per_s": round(steps / train_time, 1),
        "segments": cb.segments,
        "evaluations": cb.evaluations,
        "config": to_dict(args),
        "versions": cb.versions,
        "command": command_line(),
    }
    write_json(run_dir / "results.json", results)
    write_csv(run_dir / "evaluations.csv", cb.evaluations)
    return results


def prepare_run_dir(args: TrainArgs, resume: bool) -> Path:
    """Create ``--out``, or check that it holds this same run when resuming."""
    run_dir = Path(args.out)
    config_path = run_dir / "config.json"
    if config_path.exists():
        if not resume:
            raise FileExistsError(
                f"{run_dir} already holds a run; pass --resume to continue it, or choose "
                f"another --out"
            )
        try:
            old = from_dict(read_json(config_path))
        except (ValueError, TypeError) as err:
            raise CheckpointError(f"{config_path} is not a readable run config ({err})") from err
        if old.identity() != args.identity():
            diff = {
                key: (old.identity()[key], value)
                for key, value in args.identity().items()
                if old.identity().get(key) != value
            }
            raise ValueError(
                f"--resume: {run_dir} holds a different run; differing arguments "
                f"(theirs, yours): {diff}. Use the same arguments or another --out"
            )
    run_dir.mkdir(parents=True, exist_ok=True)
    write_json(config_path, to_dict(args))
    return run_dir


def run(args: TrainArgs, resume: bool = False) -> dict[str, Any]:
    """Train, evaluate by the protocol, checkpoint, and write the results; return them.

    The SB3 engine sets this process's allocator to keep freed memory
    (``baselines.allocator.keep_freed_memory``, for the update's speed): the process does not
    give memory back to the system after the run."""
    check_args(args)
    if args.engine == "rllib":
        from baselines.rllib_engine import run as run_rllib  # a clear error without the extra

        return run_rllib(args, resume)
    torch.set_num_threads(1)
    keep_freed_memory()  # the update's large tensors reuse freed memory: no page faults
    run_dir = prepare_run_dir(args, resume)
    folder = latest_checkpoint(run_dir) if resume else None
    env_kwargs = args.env_kwargs()

    base = VecMonitor(
        make_task_vec_env(
            num_arenas=args.ppo.num_arenas, seed=args.seed, workers=args.workers(), **env_kwargs
        )
    )
    normalizer: VecNormalize | None = None
    if folder is not None and (folder / "vecnormalize.pkl").exists():
        normalizer = load_normalizer(folder, base)
    elif args.ppo.normalize_reward:
        normalizer = VecNormalize(base, norm_obs=False, norm_reward=True, gamma=args.ppo.gamma)
    venv: VecEnv = normalizer if normalizer is not None else base
    eval_env = make_eval_env(num_arenas=args.eval_episodes, **env_kwargs)

    state = None
    if folder is not None:
        model: PPO = load_model(folder / "model.zip", device=args.device)
        check_spaces(model, venv, folder / "model.zip")
        model.set_env(venv)
        model.tensorboard_log = str(run_dir / "tb")
        state = load_state(folder)
    else:
        model = make_model(
            args.arch, venv, args.ppo, args.seed, str(run_dir / "tb"), device=args.device
        )
    model.baselines_config = to_dict(args)
    model.update_concurrently = halves_at_once(args)

    callback = ProtocolCallback(args, eval_env, run_dir, normalizer, state)
    total = args.total_timesteps()
    remaining = total - model.num_timesteps
    if remaining > 0:
        model.learn(
            total_timesteps=remaining,
            # TruncationBootstrap last: it rewrites the step's infos that SB3 reads after it.
            callback=CallbackList(
                [callback, UpdateThreads(update_threads(args)), TruncationBootstrap()]
            ),
            progress_bar=args.progress,
            reset_num_timesteps=folder is None,
            tb_log_name="ppo",
        )
    last = callback.evaluations[-1]["agent_steps"] if callback.evaluations else -1
    if last != model.num_timesteps:
        callback.evaluate()  # the run ends between two scheduled evaluations
    model.save(run_dir / "model.zip")
    if normalizer is not None:
        normalizer.save(str(run_dir / "vecnormalize.pkl"))
    save_checkpoint(run_dir, model, normalizer, callback.state())
    status = "stopped at --max-minutes" if callback.stopped_by_time else "done"
    results = write_results(run_dir, args, callback, status=status)
    venv.close()
    eval_env.close()
    return results


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``python -m baselines.train``."""
    d = TrainArgs()
    p = argparse.ArgumentParser(
        prog="python -m baselines.train", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("--task", choices=tuple(TASKS), default=d.task)
    p.add_argument("--agents", type=int, default=d.agents, help="team size N")
    p.add_argument(
        "--repr",
        choices=REPRS,
        default=d.repr,
        help="observation; state = ground-truth vectors (a reference, not visual)",
    )
    p.add_argument("--arch", choices=ARCHS, default=d.arch)
    p.add_argument("--timesteps", type=int, default=d.timesteps, help="budget in agent-steps")
    p.add_argument("--seed", type=int, default=d.seed)
    p.add_argument("--out", default=d.out, help="run directory")
    p.add_argument(
        "--drop-rate", type=float, default=d.drop_rate, help="detection drop rate (tracklets)"
    )
    p.add_argument(
        "--unseen",
        choices=UNSEEN_MODES,
        default=d.unseen,
        help="what a tracklet node shows in a frame where its track was not seen: its last "
        "role and position (keep, the paper's tracker) or zeros (blank)",
    )
    p.add_argument(
        "--max-cycles",
        type=int,
        default=d.max_cycles,
        help="steps per episode of a vmpe task (default: the task's own, 25; push 50)",
    )
    p.add_argument("--evaluations", type=int, default=d.evaluations, help="evaluations per run")
    p.add_argument("--eval-episodes", type=int, default=d.eval_episodes)
    p.add_argument(
        "--eval-every-episodes",
        type=int,
        default=d.eval_every_episodes,
        help="evaluate every this many training episodes (0: --evaluations spread evenly)",
    )
    p.add_argument(
        "--no-eval-deterministic",
        action="store_true",
        help="play each evaluation's episodes with sampled actions only (the paper's GFootball "
        "protocol: one pass); by default they are played again with the most likely actions "
        "(the deterministic_* fields)",
    )
    p.add_argument("--checkpoints", type=int, default=d.checkpoints)
    p.add_argument(
        "--max-minutes", type=float, default=d.max_minutes, help="wall-time cap (0: none)"
    )
    p.add_argument("--device", choices=DEVICES, default=d.device, help="auto: a GPU if any")
    p.add_argument(
        "--threads",
        type=int,
        default=d.threads,
        help="cores a PPO update may use (0: every core)",
    )
    p.add_argument(
        "--env-workers",
        type=int,
        default=0,
        help="processes that step the training arenas (0: one per core; the same run, the env "
        "work spread)",
    )
    add_engine_arguments(p)
    p.add_argument("--resume", action="store_true", help="continue the run in --out")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--ppo",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a PPOConfig field (experiments and tests only; the reproduction uses "
        "the defaults for every representation)",
    )
    return p


def parse_ppo_overrides(items: list[str]) -> PPOConfig:
    """``["n_steps=50", ...]`` to a :class:`PPOConfig`, or a ``ValueError`` naming the fields."""
    fields = {f.name: f for f in dataclasses.fields(PPOConfig)}
    base = PPOConfig()
    changes: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or key not in fields:
            raise ValueError(f"--ppo {item!r}: use KEY=VALUE with KEY one of {tuple(fields)}")
        current = getattr(base, key)
        if isinstance(current, tuple):
            changes[key] = tuple(int(v) for v in value.split(",") if v)
        elif isinstance(current, bool):
            changes[key] = value.lower() in ("1", "true", "yes")
        else:
            changes[key] = type(current)(value)
    return dataclasses.replace(base, **changes)


def args_from_cli(argv: list[str] | None = None) -> tuple[TrainArgs, bool]:
    """Parse the command line into :class:`TrainArgs` and the ``--resume`` flag."""
    ns = build_parser().parse_args(argv)
    args = TrainArgs(
        task=ns.task,
        agents=ns.agents,
        repr=ns.repr,
        arch=ns.arch,
        timesteps=ns.timesteps,
        seed=ns.seed,
        out=ns.out,
        drop_rate=ns.drop_rate,
        unseen=ns.unseen,
        evaluations=ns.evaluations,
        eval_episodes=ns.eval_episodes,
        eval_every_episodes=ns.eval_every_episodes,
        eval_deterministic=not ns.no_eval_deterministic,
        checkpoints=ns.checkpoints,
        max_minutes=ns.max_minutes,
        progress=not ns.no_progress,
        device=ns.device,
        threads=ns.threads,
        env_workers=ns.env_workers,
        ppo=parse_ppo_overrides(ns.ppo),
        engine=ns.engine,
        address=ns.address,
        num_env_runners=ns.num_env_runners,
        max_cycles=ns.max_cycles,
    )
    return args, ns.resume


def main(argv: list[str] | None = None) -> int:
    """Entry point; prints a one-line summary and returns the exit status."""
    try:
        args, resume = args_from_cli(argv)
        results = run(args, resume)
    except (ValueError, FileExistsError, CheckpointError) as err:
        print(f"baselines.train: error: {err}", file=sys.stderr)
        return 2
    print(
        f"{results['baseline']} on {args.task} N={args.agents} seed={args.seed}: final metric "
        f"{results['final_metric']:.1f} (paper convention), {results['agent_steps']} agent-steps "
        f"in {results['wall_time_s']:.0f} s ({results['agent_steps_per_s']:.0f} agent-steps/s); "
        f"results in {Path(args.out) / 'results.json'}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
