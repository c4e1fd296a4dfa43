"""Run arguments, the shared PPO hyperparameters and the valid representation/architecture pairs.

Plain data (importing it loads no torch, SB3 or SuperSuit). One :class:`PPOConfig` serves every
representation: the comparison is never tuned unevenly.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import sys
from dataclasses import dataclass, field
from typing import Any

import vmpe
from vmpe.registration import SHORT_NAMES
from wrappers.graph import UNSEEN_MODES
from wrappers.stream import check_drop_rate

FOOTBALL_TASKS: dict[str, tuple[str, int]] = {
    # CLI name: (gfootball scenario, steps per episode at most: the scenario's game_duration)
    "football_3v1": ("academy_3_vs_1_with_keeper", 400),
    "football_pass_shoot": ("academy_pass_and_shoot_with_keeper", 400),
    "football_run_pass_shoot": ("academy_run_pass_and_shoot_with_keeper", 400),
    "football_lazy": ("academy_single_goal_versus_lazy", 400),
    "football_11v11": ("11_vs_11_stochastic", 3000),
}
"""The GFootball tasks (``football.gfootball_v0``, issue 17): the paper's scenarios. The team
sizes each allows are the adapter's (``football.SCENARIOS``). Nothing here imports gfootball."""

TASKS: dict[str, str] = {
    **SHORT_NAMES,
    **{task: scenario for task, (scenario, _) in FOOTBALL_TASKS.items()},
}
"""The one table of CLI task names: each vmpe task's module (from vmpe's table of tasks), then
each GFootball task's scenario (:data:`FOOTBALL_TASKS`)."""

VMPE_TASKS: tuple[str, ...] = tuple(SHORT_NAMES)
"""The CLI names of the vmpe tasks, in :data:`TASKS`'s order."""

EPISODE_STEPS: dict[str, int] = {
    **{
        task: getattr(vmpe, module).parallel_env.scenario_cls.episode_steps
        for task, module in SHORT_NAMES.items()
    },
    **{task: steps for task, (_, steps) in FOOTBALL_TASKS.items()},
}
"""Steps per episode of each task. vmpe (its ``max_cycles`` default): 25, and 50 for push, as in
the paper's VMPE ("episode length is either 25 or 50 steps"). GFootball: the longest an episode
lasts (the scenario's ``game_duration``); its episodes end earlier on a goal or a lost ball, so
for football the protocol's training-episode count (agent-steps / (N x this)) is nominal."""


def is_football(task: str) -> bool:
    """Whether ``task`` is a GFootball task (:data:`FOOTBALL_TASKS`)."""
    return task in FOOTBALL_TASKS


FOOTBALL_REPRS: tuple[str, ...] = ("pixels", "tracklets")
"""The representations a GFootball task trains with: the SMM image (with each agent's identity
plane) into the CNN, or its tracklet graphs."""


def paper_factor(task: str, agents: int) -> int:
    """What ``baselines.evaluation.paper_reward`` multiplies the team return by for ``task``:
    ``agents`` on vmpe (PIC sums the shared reward over the agents), 1 on GFootball (the paper's
    metric there is the score difference, which the team return of the scoring reward is)."""
    return 1 if is_football(task) else agents


FOOTBALL_SETUP = "bash scripts/setup_football.sh"
"""The command that makes the football venv (``.venv-football``, with gfootball)."""


def check_football(task: str, agents: int) -> None:
    """Raise ``ValueError`` when gfootball is not installed (naming :data:`FOOTBALL_SETUP`) or
    ``agents`` is not a team size the task's scenario allows. Imports ``football`` (not
    gfootball) only here."""
    import importlib.util

    if importlib.util.find_spec("gfootball") is None:
        raise ValueError(
            f"--task {task} needs gfootball, which this Python ({sys.executable}) does not have; "
            f"make the football venv with `{FOOTBALL_SETUP}` and run with "
            f".venv-football/bin/python (docs/football.md)"
        )
    from football import SCENARIOS

    allowed = SCENARIOS[TASKS[task]]
    if agents not in allowed:
        raise ValueError(
            f"--task {task} ({TASKS[task]}) allows --agents in {allowed} (the paper's team sizes), "
            f"got {agents}"
        )


BASELINES: dict[tuple[str, str], str] = {
    ("pixels", "cnn"): "None+CNN",
    ("segmentation", "cnn"): "Segmentation+CNN",
    ("tracklets", "mlp"): "Tracklets+MLP",
    ("tracklets", "gcn"): "Tracklets+GCN",
}
"""The paper's four baselines: (representation, architecture) -> the paper's row name."""

REFERENCES: dict[tuple[str, str], str] = {("state", "mlp"): "State+MLP"}
"""Reference runs that are not in the paper: the ground-truth state vectors (vmpe's
``obs_type="state"``, MPE's observations) into an MLP. Not visual; what PPO reaches at the same
budget when perception is perfect."""

EXTENSIONS: dict[tuple[str, str], str] = {("tracklets", "typed_gcn"): "Tracklets+TypedGCN"}
"""Representations beyond the paper's: the tracklet graph into a GCN with one ``W_other`` per
node role (``baselines.networks.TypedGCNLayer``) instead of the paper's one. On push N = 6 the
paper's layer sums five teammates' nodes through the same matrix as the ball's and the
target's; a matrix per role keeps them apart (its results: docs/results/push_1m)."""

PAIRS: dict[tuple[str, str], str] = {**BASELINES, **EXTENSIONS, **REFERENCES}
"""Every (representation, architecture) pair that can be trained."""

REPRS: tuple[str, ...] = tuple(dict.fromkeys(rep for rep, _ in PAIRS))
"""The representations, in the order of :data:`PAIRS`."""

ARCHS: tuple[str, ...] = tuple(dict.fromkeys(arch for _, arch in PAIRS))
"""The architectures, in the order of :data:`PAIRS`."""


def available_cores() -> int:
    """The CPU cores this process may run on."""
    return len(os.sched_getaffinity(0))


ENGINES = ("sb3", "rllib")
"""Training engines: ``sb3`` (stable-baselines3, one process) and ``rllib`` (Ray RLlib, the extra
``rllib``: a local Ray or a cluster; ``baselines.rllib_engine``)."""

DEVICES = ("auto", "cpu", "cuda")
"""Where torch trains and evaluates: ``auto`` is a GPU where torch sees one, else the CPU."""

CRITICS = ("own", "state")
"""What the value function reads (``PPOConfig.critic``): the agent's own observation, or the
ground-truth state vectors (a centralised critic)."""


@dataclass(frozen=True)
class PPOConfig:
    """PPO hyperparameters, the same for every representation.

    A tier may give one ``(task, N)`` cell its own values of some fields, for all of that cell's
    representations alike (``tiers.Tier.cell_ppo``: the paper tier's push N = 6 learning
    rate).

    ``num_arenas`` arenas of N agents give ``num_arenas * N`` slots; a rollout is ``n_steps``
    steps of every slot (one 25-step episode of each arena; half of push's 50-step episode,
    which PPO bootstraps like any rollout that ends mid-episode).

    The values were chosen on the ground-truth state vectors only (a reference outside the
    comparison), never on the four representations, so none of them is favoured; how they were
    chosen: docs/results/cpu_tier/README.md. The same rule chose push N = 6's learning rate:
    docs/results/push_1m/README.md.

    ``critic`` is what the value function reads: ``"own"`` (the default, and every committed
    tier's) shares the agent's own observation and extractor with the policy; ``"state"`` is
    a centralised critic (centralised training, decentralised execution, as MAPPO's and as the
    paper's MADDPG critic, which sees every agent): the value reads the agent's ground-truth
    state vector through its own MLP, while the policy still acts on the representation alone
    (``baselines.policies.StateCriticPolicy``). SB3 on vmpe tasks only.

    Rollout shape: 32 arenas x 25 steps (one episode of each arena per rollout), for every
    representation alike. Before issue 14 it was 8 arenas x 100 steps: the same 2,400
    agent-steps per rollout at N = 3 and the same minibatches, in a quarter of the env and
    policy calls. The cpu tier in docs/results was made with 8 x 100.

    The GCN networks' update is SB3's, computed in two halves per minibatch since 2026-12-25
    (``baselines.ppo.SplitUpdatePPO``): the same update to float rounding, so their runs
    committed before it (every tier's) repeat in distribution, not bit for bit.
    """

    num_arenas: int = 32
    n_steps: int = 25
    minibatches: int = 4
    n_epochs: int = 4
    learning_rate: float = 1e-3
    gamma: float = 0.95
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.01
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    normalize_reward: bool = True
    features_dim: int = 128
    gcn_layers: int = 2
    pi_layers: tuple[int, ...] = (64, 64)
    vf_layers: tuple[int, ...] = (64, 64)
    k: int = 6
    history: int = 4
    critic: str = "own"


@dataclass
class TrainArgs:
    """Arguments of one training run (the CLI of ``python -m baselines.train``).

    Attributes:
        task: ``navigation``, ``prey_predator`` or ``push``.
        agents: team size N.
        repr: ``pixels``, ``segmentation`` or ``tracklets``.
        arch: ``cnn`` (pixels, segmentation), ``mlp``, ``gcn`` or ``typed_gcn`` (tracklets).
        timesteps: training budget in agent-steps (SB3 timesteps: one per slot and step).
        seed: seeds torch, the action sampling, the arenas and the detection dropping.
        out: run directory (results, checkpoints, TensorBoard logs).
        drop_rate: probability of dropping each detection (tracklets only).
        unseen: ``keep`` or ``blank``, what a tracklet node shows in a frame where its track
            was not seen (tracklets only; see ``wrappers.graph.TrackletGraphs``).
        evaluations: number of evaluations over the run (the paper: 60, every 1,000 episodes).
        eval_episodes: episodes per evaluation (the paper: 100).
        eval_every_episodes: evaluate every this many training episodes instead (0: spread
            ``evaluations`` evenly over the budget). GFootball's episodes end when the engine
            says, so there the finished episodes are counted (the paper: every 100); vmpe's
            have a fixed length.
        eval_deterministic: also play each evaluation's episodes with the most likely actions
            (the ``deterministic_*`` fields); ``False`` plays the sampled pass only (the
            paper's GFootball protocol has one pass), which halves the evaluation episodes.
            Part of :meth:`identity`, since it changes what a run records (records from before
            the field existed played both passes: ``True``); ``baselines.reproduce.finished``
            counts a run with both passes as finished for the same run without the second.
        checkpoints: checkpoints over the run, at least (plus the final one; saved at
            evaluations, so at most one per evaluation). How often a run is saved,
            not what it trains (saving reads the model and draws from no random stream;
            tested), so not part of :meth:`identity`: a study may save its runs more often
            than the runs of its records did.
        max_minutes: stop training after this wall time (0: no limit); the run then ends early.
        progress: show a progress bar.
        device: ``auto`` (a GPU where torch sees one, else the CPU), ``cpu`` or ``cuda``.
        threads: the cores a PPO update may use (0: every core this process may use);
            rollouts always use one, since the env work is single-threaded. The CNN updates on
            all of them, the MLP on one thread; the GCN networks' SB3 updates compute each
            minibatch in two halves (``baselines.ppo.SplitUpdatePPO``), at once on two threads
            when they have two cores or more, one torch thread each (whichever trains fastest;
            ``baselines.train.update_threads``). How a run is executed, not what it is:
            neither this nor ``device`` is part of :meth:`identity`. The MLP and GCN runs
            compute the same, bit for bit, on any value; a CNN run's value changes the last
            bits of its float sums, and from there the run (equal in distribution, not bit for
            bit; docs/results/main_job).
        env_workers: processes that step the training arenas during rollouts, each a block of
            them (``baselines.workers.ShardedVecEnv``; 0: one per core, at most one per arena;
            1: in this process): the same run, bit for bit, with the env work spread over the
            cores. Not part of :meth:`identity`. The command lines default to 0; here the
            default is 1, since worker processes need the calling script to have
            ``if __name__ == "__main__":`` (as SB3's ``SubprocVecEnv`` does).
        ppo: the shared hyperparameters.
        engine: ``sb3`` or ``rllib`` (see :data:`ENGINES`); part of :meth:`identity`, since the
            engines' runs differ (records from before the field existed are ``sb3``).
        address: the Ray cluster of ``--engine rllib`` (``""``: a Ray started for the run, on
            this machine).
        num_env_runners: RLlib's sampling processes (0: the driver samples); like ``address``
            how a run is executed, not part of :meth:`identity`.
        max_cycles: steps per episode of a vmpe task, for training and evaluation (``None``: the
            task's own, :data:`EPISODE_STEPS`); the vmpe envs' ``max_cycles``. Part of
            :meth:`identity` (records from before the field existed are ``None``).
    """

    task: str = "navigation"
    agents: int = 3
    repr: str = "tracklets"
    arch: str = "gcn"
    timesteps: int = 300_000
    seed: int = 0
    out: str = "runs/train"
    drop_rate: float = 0.0
    unseen: str = "keep"
    evaluations: int = 40
    eval_episodes: int = 20
    eval_every_episodes: int = 0
    eval_deterministic: bool = True
    checkpoints: int = 4
    max_minutes: float = 0.0
    progress: bool = True
    device: str = "auto"
    threads: int = 0
    env_workers: int = 1
    ppo: PPOConfig = field(default_factory=PPOConfig)
    engine: str = "sb3"
    address: str = ""
    num_env_runners: int = 0
    max_cycles: int | None = None

    @property
    def baseline(self) -> str:
        """The paper's name of this representation/architecture pair."""
        return PAIRS[(self.repr, self.arch)]

    @property
    def episode_steps(self) -> int:
        """Steps per episode of the run's task (``max_cycles`` where set)."""
        return self.max_cycles or EPISODE_STEPS[self.task]

    @property
    def rollout_steps(self) -> int:
        """Agent-steps per PPO rollout."""
        return self.ppo.num_arenas * self.agents * self.ppo.n_steps

    def total_timesteps(self) -> int:
        """The budget rounded up to whole rollouts (what SB3 actually trains)."""
        rollouts = max(1, -(-self.timesteps // self.rollout_steps))
        return rollouts * self.rollout_steps

    def eval_every(self) -> int:
        """Training episodes (arena episodes) between evaluations: ``eval_every_episodes``, or
        ``evaluations`` spread evenly over the budget (a multiple of num_arenas)."""
        if self.eval_every_episodes:
            return self.eval_every_episodes
        episodes = self.total_timesteps() // (self.agents * self.episode_steps)
        arenas = self.ppo.num_arenas
        rounds = max(1, round(episodes / arenas / max(1, self.evaluations)))
        return rounds * arenas

    def workers(self) -> int:
        """The training env's worker processes: ``env_workers``, or (0) one per core this
        process may use, at most one per arena."""
        return self.env_workers or min(available_cores(), self.ppo.num_arenas)

    def env_kwargs(self) -> dict[str, Any]:
        """The arguments of ``baselines.envs.make_vmpe_vec_env`` that this run fixes (all but
        ``num_arenas`` and ``seed``); ``max_cycles`` for vmpe tasks only."""
        kwargs: dict[str, Any] = {
            "task": self.task,
            "representation": self.repr,
            "N": self.agents,
            "k": self.ppo.k,
            "history": self.ppo.history,
            "drop_rate": self.drop_rate,
            "unseen": self.unseen,
        }
        if not is_football(self.task):
            kwargs["max_cycles"] = self.max_cycles
            kwargs["critic_state"] = self.ppo.critic == "state"
        return kwargs

    def identity(self) -> dict[str, Any]:
        """What defines the experiment (a resumed run must match it; the budget may grow)."""
        d = to_dict(self)
        execution = ("device", "threads", "env_workers", "address", "num_env_runners")
        for key in ("timesteps", "out", "progress", "max_minutes", "checkpoints", *execution):
            d.pop(key)
        return d


def check_tracklet_options(representation: str, drop_rate: float, unseen: str) -> None:
    """Raise ``ValueError`` when a tracklets-only option is set for another representation (the
    one check behind both ``python -m baselines.train`` and ``make_vmpe_vec_env``)."""
    if representation != "tracklets" and drop_rate:
        raise ValueError(
            f"drop_rate={drop_rate} (--drop-rate) drops detections, which only the tracklets "
            f"representation has; remove it or use the tracklets representation (--repr tracklets)"
        )
    if representation != "tracklets" and unseen != "keep":
        raise ValueError(
            f"unseen={unseen!r} (--unseen) is a tracklets option; remove it or use the tracklets "
            f"representation (--repr tracklets)"
        )


def check_args(args: TrainArgs) -> None:
    """Raise ``ValueError`` with what is allowed for an impossible combination of arguments."""
    if args.task not in TASKS:
        raise ValueError(f"--task must be one of {tuple(TASKS)}, got {args.task!r}")
    if args.repr not in REPRS:
        raise ValueError(f"--repr must be one of {REPRS}, got {args.repr!r}")
    if args.arch not in ARCHS:
        raise ValueError(f"--arch must be one of {ARCHS}, got {args.arch!r}")
    if (args.repr, args.arch) not in PAIRS:
        pairs = ", ".join(f"--repr {r} --arch {a}" for r, a in PAIRS)
        raise ValueError(
            f"--repr {args.repr} cannot be used with --arch {args.arch}: images go to the CNN, "
            f"tracklet graphs to the MLP, GCN or typed GCN and state vectors to the MLP. Allowed "
            f"pairs: {pairs}"
        )
    check_tracklet_options(args.repr, args.drop_rate, args.unseen)
    check_drop_rate("", args.drop_rate, "--drop-rate")
    if args.unseen not in UNSEEN_MODES:
        raise ValueError(f"--unseen must be one of {UNSEEN_MODES}, got {args.unseen!r}")
    if args.device not in DEVICES:
        raise ValueError(f"--device must be one of {DEVICES}, got {args.device!r}")
    if args.max_cycles is not None and (is_football(args.task) or args.max_cycles < 1):
        raise ValueError(
            f"--max-cycles must be a positive number of steps, for a vmpe task "
            f"({', '.join(VMPE_TASKS)}; GFootball's scenarios fix their own), got "
            f"{args.max_cycles} with --task {args.task}"
        )
    check_engine(args.engine, args.address, args.num_env_runners)
    if args.threads < 0:
        raise ValueError(
            f"--threads must be >= 0 (the cores an update may use; 0: every core), "
            f"got {args.threads}"
        )
    if not 0 <= args.env_workers <= args.ppo.num_arenas:
        raise ValueError(
            f"--env-workers must be in 0..{args.ppo.num_arenas} (0: one per core; at most one per "
            f"training arena), got {args.env_workers}"
        )
    if args.env_workers > 1 and args.engine != "sb3":
        raise ValueError(
            f"--env-workers {args.env_workers} is for --engine sb3; RLlib spreads sampling with "
            f"--num-env-runners"
        )
    if args.agents < 1:
        raise ValueError(f"--agents must be >= 1, got {args.agents}")
    if args.task == "prey_predator" and args.agents % 3:
        raise ValueError(
            f"--task prey_predator needs --agents a multiple of 3 (N predators, N/3 prey), "
            f"got {args.agents}"
        )
    if is_football(args.task):
        if args.repr not in FOOTBALL_REPRS:
            raise ValueError(
                f"--task {args.task} trains with --repr in {FOOTBALL_REPRS} (the SMM image or its "
                f"tracklets), got --repr {args.repr}"
            )
        if args.engine != "sb3":
            raise ValueError(f"--task {args.task} trains with --engine sb3 only")
        check_football(args.task, args.agents)
    if args.timesteps < 1:
        raise ValueError(f"--timesteps must be >= 1, got {args.timesteps}")
    if args.evaluations < 1 or args.eval_episodes < 1:
        raise ValueError("--evaluations and --eval-episodes must be >= 1")
    if args.eval_every_episodes < 0:
        raise ValueError(
            f"--eval-every-episodes must be >= 0 (0: --evaluations spread over the budget), "
            f"got {args.eval_every_episodes}"
        )
    if args.ppo.n_steps < 1 or args.ppo.num_arenas < 1:
        raise ValueError("PPOConfig.n_steps and PPOConfig.num_arenas must be >= 1")
    if args.ppo.critic not in CRITICS:
        raise ValueError(f"--ppo critic must be one of {CRITICS}, got {args.ppo.critic!r}")
    if args.ppo.critic == "state" and (is_football(args.task) or args.engine != "sb3"):
        raise ValueError(
            f"--ppo critic=state (a value function on the ground-truth state vectors) is for "
            f"vmpe tasks ({', '.join(VMPE_TASKS)}) with --engine sb3, got --task {args.task} "
            f"--engine {args.engine}"
        )


RAY_ADDRESS = re.compile(r"^(auto|(ray://)?[A-Za-z0-9.\-\[\]:]+:\d{1,5})$")
"""What ``--address`` may be: ``auto``, ``HOST:PORT`` or ``ray://HOST:PORT``."""


def check_engine(engine: str, address: str, num_env_runners: int) -> None:
    """Raise ``ValueError`` for an unknown engine, a malformed Ray address or an RLlib option
    given to SB3 (checked without importing Ray)."""
    if engine not in ENGINES:
        raise ValueError(f"--engine must be one of {ENGINES}, got {engine!r}")
    if num_env_runners < 0:
        raise ValueError(
            f"--num-env-runners must be >= 0 (0: the driver samples), got {num_env_runners}"
        )
    if engine != "rllib" and (address or num_env_runners):
        raise ValueError(
            "--address and --num-env-runners are options of the RLlib engine; add --engine rllib "
            "or remove them"
        )
    if address and not RAY_ADDRESS.match(address):
        raise ValueError(
            f"--address {address!r} is not a Ray cluster address; use HOST:PORT of the head "
            f"node (e.g. 10.0.0.5:6379), ray://HOST:PORT (Ray Client), auto (the cluster that "
            f"`ray start` made on this node), or leave it out for a Ray started for the run"
        )


def add_engine_arguments(p: argparse.ArgumentParser) -> None:
    """``--engine``, ``--address`` and ``--num-env-runners`` (``baselines.train`` and
    ``baselines.reproduce``)."""
    d = TrainArgs()
    p.add_argument(
        "--engine",
        choices=ENGINES,
        default=d.engine,
        help="sb3: stable-baselines3 in this process; rllib: Ray RLlib (the extra rllib, "
        "bash scripts/setup.sh --rllib), on this machine or a cluster (--address)",
    )
    p.add_argument(
        "--address",
        default=d.address,
        help="rllib: the Ray cluster to join (HOST:PORT of its head, or auto); default: a Ray "
        "started for the run on this machine",
    )
    p.add_argument(
        "--num-env-runners",
        type=int,
        default=d.num_env_runners,
        help="rllib: sampling processes, spread over the cluster (0: the driver samples)",
    )


def to_dict(args: TrainArgs) -> dict[str, Any]:
    """JSON-friendly dict of the arguments (tuples as lists)."""
    d = dataclasses.asdict(args)
    d["ppo"] = {k: list(v) if isinstance(v, tuple) else v for k, v in d["ppo"].items()}
    return d


def from_dict(d: dict[str, Any]) -> TrainArgs:
    """Inverse of :func:`to_dict`."""
    d = dict(d)
    ppo = {k: tuple(v) if isinstance(v, list) else v for k, v in d.pop("ppo", {}).items()}
    return TrainArgs(**d, ppo=PPOConfig(**ppo))
