"""The sizes of the study (``smoke``, ``cpu``, ``paper``, ``large``, ``football``) and the runs of
each: every run's :class:`~baselines.config.TrainArgs`, in its own directory under the tier's
``--out/runs``. A run's arguments are its identity: ``baselines.reproduce`` skips a run whose
record matches them, so changing what :func:`plan` gives retrains those runs.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from baselines.config import (
    BASELINES,
    EXTENSIONS,
    REFERENCES,
    PPOConfig,
    TrainArgs,
    is_football,
)

RANDOM_REPEATS = 10
"""Evaluations of the random policy per seed (like the final metric's ten evaluations)."""
CHECKPOINTS, CHECKPOINT_EVERY = 8, 500_000
"""A run saves at least ``CHECKPOINTS`` checkpoints, and one per ``CHECKPOINT_EVERY``
agent-steps where its evaluations are that dense: a run cut off by the end of a sitting
resumes having lost at most an eighth of its training or about that many agent-steps. How
often a run saves is not part of its identity: records made with other counts match the same
runs."""


@dataclass(frozen=True)
class Tier:
    """One size of the study.

    Attributes:
        name: the tier's name.
        cells: ``(task, N)`` pairs of Table I to run.
        seeds: seeds per cell.
        timesteps: agent-steps per run (the same for every representation).
        cell_timesteps: a ``(task, N)`` cell's own budget where it needs another (still the
            same for every representation of that cell, and for its Table II runs).
        evaluations: evaluations per run.
        eval_episodes: episodes per evaluation.
        dropout_cells: ``(task, N)`` pairs of the dropout study (Tracklets+GCN).
        drop_rates: drop rates besides 0 (the 0 % runs of ``keep`` are Table I's).
        dropout_unseen: the dropout study's ``--unseen`` modes: ``keep`` (the paper's tracker:
            a missed track keeps its last role and position) and ``blank`` (its frame is
            zeros: the dropped information is gone), which also runs its own 0 %.
        ppo: PPO hyperparameters (the same for every representation).
        cell_ppo: a ``(task, N)`` cell's own values of some :class:`PPOConfig` fields
            (``{"learning_rate": 3e-4}``), where the shared ones do not learn that cell even
            from the state vectors; still the same for every representation of the cell.
            Fields only the tracklets read (:data:`TRACKLET_FIELDS`: ``k``, ``history``)
            reach the tracklet runs alone, so the other runs of the cell keep their identity.
        references: also run the reference pairs (``baselines.config.REFERENCES``, e.g.
            State+MLP on the ground-truth vectors) on every Table I cell and seed.
        extensions: also run the pairs beyond the paper's (``baselines.config.EXTENSIONS``,
            Tracklets+TypedGCN) on every Table I cell and seed (not in Table II).
        pairs: the (representation, architecture) pairs of the comparison (default: every one
            of ``baselines.config.BASELINES``).
        eval_every_episodes: evaluate every this many training episodes instead of spreading
            ``evaluations`` over the budget (``TrainArgs.eval_every_episodes``; 0: spread).
        random_repeats: evaluations of the random policy per seed for the report's random row
            (default :data:`RANDOM_REPEATS`, like the final metric's ten evaluations).
        eval_deterministic: the runs also play each evaluation with the most likely actions
            (``TrainArgs.eval_deterministic``; ``False``: the sampled pass only).
    """

    name: str
    cells: tuple[tuple[str, int], ...]
    seeds: tuple[int, ...]
    timesteps: int
    evaluations: int
    eval_episodes: int
    dropout_cells: tuple[tuple[str, int], ...]
    drop_rates: tuple[float, ...] = (0.1, 0.2, 0.4)
    dropout_unseen: tuple[str, ...] = ("keep", "blank")
    ppo: PPOConfig = field(default_factory=PPOConfig)
    references: bool = True
    extensions: bool = False
    cell_timesteps: dict[tuple[str, int], int] = field(default_factory=dict)
    cell_ppo: dict[tuple[str, int], dict[str, Any]] = field(default_factory=dict)
    pairs: tuple[tuple[str, str], ...] | None = None
    eval_every_episodes: int = 0
    random_repeats: int = RANDOM_REPEATS
    eval_deterministic: bool = True

    def __post_init__(self) -> None:
        allowed = {f.name for f in dataclasses.fields(PPOConfig)}
        for cell, overrides in self.cell_ppo.items():
            unknown = sorted(set(overrides) - allowed)
            if unknown:
                raise ValueError(
                    f"tier {self.name!r}: cell_ppo[{cell}] sets {unknown}, which are not "
                    f"PPOConfig fields; allowed: {sorted(allowed)}"
                )

    @property
    def football(self) -> bool:
        """A GFootball tier (its report has the Table III layout)."""
        return any(is_football(task) for task, _ in self.cells)

    def budget(self, task: str, n: int) -> int:
        """Agent-steps per run of ``task`` with ``n`` agents."""
        return self.cell_timesteps.get((task, n), self.timesteps)

    def budget_text(self) -> str:
        """The budgets in words, for the report."""
        extra = "".join(f"; {t} N={n}: {b:,}" for (t, n), b in sorted(self.cell_timesteps.items()))
        return f"{self.timesteps:,} agent-steps per run{extra} (every representation alike)"

    def ppo_of(self, task: str, n: int, representation: str) -> PPOConfig:
        """PPO hyperparameters of the runs of ``representation`` on ``task`` with ``n``
        agents: the cell's own values, but for the tracklet-only ones on other
        representations."""
        overrides = self.cell_ppo.get((task, n), {})
        if representation != "tracklets":
            overrides = {k: v for k, v in overrides.items() if k not in TRACKLET_FIELDS}
        return dataclasses.replace(self.ppo, **overrides)

    def ppo_text(self) -> str:
        """The hyperparameters in words, for the report: the shared ones, then each cell's own."""
        shared = ", ".join(
            f"{f.name}={getattr(self.ppo, f.name)}" for f in dataclasses.fields(self.ppo)
        )
        cells = "".join(
            f"; {t} N={n}: "
            + ", ".join(
                f"{k}={v}" + (" (tracklets)" if k in TRACKLET_FIELDS else "")
                for k, v in sorted(overrides.items())
            )
            for (t, n), overrides in sorted(self.cell_ppo.items())
        )
        return shared + cells + (" (every representation alike)" if cells else "")


TRACKLET_FIELDS = ("k", "history")
"""The :class:`PPOConfig` fields only the tracklet representations read (the graph's size and
frames per node)."""

N3 = (("navigation", 3), ("prey_predator", 3), ("push", 3))
TABLE2_ROWS = (("navigation", 3), ("prey_predator", 6), ("push", 3))
"""The paper's Table II rows."""
TIERS: dict[str, Tier] = {
    "smoke": Tier(
        "smoke",
        cells=(("navigation", 3),),
        seeds=(0,),
        timesteps=600,
        evaluations=2,
        eval_episodes=2,
        dropout_cells=(("navigation", 3),),
        drop_rates=(0.4,),
        ppo=PPOConfig(num_arenas=4, n_steps=25, minibatches=2, n_epochs=1),
    ),
    "cpu": Tier(
        "cpu",
        cells=N3,
        seeds=(0, 1, 2),
        timesteps=300_000,
        evaluations=40,
        eval_episodes=20,
        dropout_cells=(("navigation", 3),),
    ),
    "paper": Tier(
        "paper",
        cells=(*N3, ("navigation", 6), ("prey_predator", 6), ("push", 6)),
        seeds=(0, 1, 2),
        timesteps=1_000_000,
        evaluations=40,
        eval_episodes=20,
        dropout_cells=TABLE2_ROWS,
        # At 1M even State+MLP stays within a spread of random on push (its 50-step episodes
        # give a third of the episodes); at 3M it clearly learns, but the tracklet rows only
        # leave random after about 5M: N = 3 gets the paper's own budget, 60,000 episodes of
        # 50 steps (docs/results/push_1m). On push N = 6 the shared learning rate learns
        # nothing up to 10M, the state vectors included; SB3's default 3e-4, chosen on the
        # state vectors only as the shared values were, learns it by 10M on 2 of 3 seeds
        # (docs/results/push_1m). Its tracklets take K = 7, every object: with K = 6 a
        # gathered team's graphs lose the target, and a scripted pusher reading them plays at
        # random's level (-681.2; -412.0 with K = 7; scripts/push_scripted_policy.py), so K,
        # like the learning rate, is chosen with no learner of the comparison.
        cell_timesteps={("push", 3): 9_000_000, ("push", 6): 10_000_000},
        cell_ppo={("push", 6): {"learning_rate": 3e-4, "k": 7}},
        extensions=True,
    ),
    "large": Tier(
        "large",
        cells=(*N3, ("navigation", 6), ("prey_predator", 6), ("push", 6)),
        seeds=(0, 1, 2, 3, 4),
        timesteps=3_000_000,
        evaluations=60,
        eval_episodes=100,
        dropout_cells=TABLE2_ROWS,
    ),
    "football": Tier(
        "football",
        cells=(("football_3v1", 3), ("football_pass_shoot", 2)),
        seeds=(0, 1, 2),
        # Sized for about 5 h with --jobs 2 on the 2-core machine; as run, 4.8 h
        # (docs/football.md, "The `football` tier").
        timesteps=240_000,
        evaluations=8,  # about that many at 100 episodes apart; sets the checkpoints' spacing
        eval_episodes=20,
        eval_every_episodes=100,
        # The paper's GFootball protocol plays each evaluation once; a second pass with the most
        # likely actions doubled the evaluation time (7.5 min an evaluation on pass and shoot).
        eval_deterministic=False,
        # An evaluation of random actions costs 30 to 50 s here (long episodes): 3 per seed.
        random_repeats=3,
        dropout_cells=(),
        references=False,
        pairs=(("tracklets", "gcn"), ("pixels", "cnn")),
    ),
}
"""The tiers: ``smoke`` (seconds), ``cpu`` (the N = 3 columns at 300k agent-steps), ``paper``
(all six columns of Table I and the three rows of Table II at 1M agent-steps, 3 seeds),
``large`` (a cluster), ``football`` (GFootball, the paper's Table III: 3 vs 1 with keeper N = 3
and pass and shoot with keeper N = 2, Tracklets+GCN vs None+CNN, 3 seeds, 240k agent-steps per
run, 20 evaluation episodes every 100 training episodes, sampled actions only; needs gfootball,
``bash scripts/setup_football.sh``)."""


def plan(tier: Tier, out: Path) -> list[TrainArgs]:
    """Every run of a tier, slowest first (CNN runs), each in its own directory."""
    runs = []
    for rep, arch in tier.pairs or tuple(BASELINES):
        for task, n in tier.cells:
            for seed in tier.seeds:
                runs.append(_args(tier, out, task, n, rep, arch, seed, 0.0))
    for unseen in tier.dropout_unseen:
        rates = tier.drop_rates if unseen == "keep" else (0.0, *tier.drop_rates)
        for task, n in tier.dropout_cells:
            for rate in rates:
                for seed in tier.seeds:
                    runs.append(_args(tier, out, task, n, "tracklets", "gcn", seed, rate, unseen))
    extras = (*(REFERENCES if tier.references else ()), *(EXTENSIONS if tier.extensions else ()))
    for rep, arch in extras:
        for task, n in tier.cells:
            for seed in tier.seeds:
                runs.append(_args(tier, out, task, n, rep, arch, seed, 0.0))
    return runs


def _args(
    tier: Tier,
    out: Path,
    task: str,
    n: int,
    rep: str,
    arch: str,
    seed: int,
    rate: float,
    unseen: str = "keep",
) -> TrainArgs:
    name = f"{task}_N{n}_{rep}_{arch}" + (f"_drop{round(100 * rate)}" if rate else "")
    name += "" if unseen == "keep" else f"_{unseen}"
    return TrainArgs(
        task=task,
        agents=n,
        repr=rep,
        arch=arch,
        timesteps=tier.budget(task, n),
        seed=seed,
        out=str(out / "runs" / f"{name}_s{seed}"),
        drop_rate=rate,
        unseen=unseen,
        evaluations=tier.evaluations,
        eval_episodes=tier.eval_episodes,
        eval_every_episodes=tier.eval_every_episodes,
        eval_deterministic=tier.eval_deterministic,
        checkpoints=max(CHECKPOINTS, math.ceil(tier.budget(task, n) / CHECKPOINT_EVERY)),
        progress=False,
        ppo=tier.ppo_of(task, n, rep),
    )


def only_tasks(tier: Tier, tasks: list[str] | None) -> Tier:
    """The tier restricted to ``tasks`` (all of it when ``None``); its name says so."""
    if not tasks:
        return tier
    return dataclasses.replace(
        tier,
        name=f"{tier.name} ({', '.join(tasks)} only)",
        cells=tuple(c for c in tier.cells if c[0] in tasks),
        dropout_cells=tuple(c for c in tier.dropout_cells if c[0] in tasks),
    )
