"""The evaluation protocol's bookkeeping of a run, the same for every training engine.

:class:`ProtocolBook` keeps what ``results.json`` records and what ``--resume`` continues: the
evaluations so far, when the next one is due, wall and evaluation time, the versions the run
trains with, and its sittings (``segments``: the agent-step each started from and its commit).
The SB3 engine's ``baselines.train.ProtocolCallback`` and the RLlib engine's
``baselines.rllib_engine.RLlibProtocol`` are books; each keeps ``num_timesteps`` (agent-steps so
far) up to date and decides when to call :meth:`ProtocolBook.record_evaluation`.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from baselines.config import TrainArgs, is_football, paper_factor
from baselines.evaluation import evaluate_policy, final_metric
from baselines.results import versions

EVAL_SEED = 10_000
"""Evaluation arena ``j`` of a run with seed ``s`` is seeded ``EVAL_SEED + 1000 * s + j``."""


class ProtocolBook:
    """The protocol's state and records of one run (see the module docstring).

    Subclasses call :meth:`open_book` once, and give ``args``, ``eval_env`` (a vector env of
    ``args.eval_episodes`` arenas) and ``num_timesteps``.
    """

    args: TrainArgs
    eval_env: Any
    num_timesteps: int

    def open_book(self, args: TrainArgs, state: dict[str, Any] | None) -> None:
        """Start the book, or continue the ``state`` of a checkpoint (``--resume``)."""
        self.args = args
        # Read once at the start: the code that trains is the code of this commit, even if the
        # work tree moves on while the run goes.
        self.versions = versions()
        self.eval_every = args.eval_every()
        # Evaluations in the schedule (GFootball's episodes vary, so there the nominal count);
        # saving at every ``checkpoint_every``-th makes at least ``args.checkpoints`` saves.
        scheduled = args.evaluations
        if not is_football(args.task):
            episodes = args.total_timesteps() // (args.agents * args.episode_steps)
            scheduled = max(1, episodes // self.eval_every)
        self.checkpoint_every = max(1, scheduled // max(1, args.checkpoints))
        state = state or {}
        self.evaluations: list[dict[str, Any]] = list(state.get("evaluations", []))
        self.next_eval: int = int(state.get("next_eval", self.eval_every))
        self.wall_before: float = float(state.get("wall_time_s", 0.0))
        self.eval_time: float = float(state.get("eval_time_s", 0.0))
        self.finished_episodes: int = int(state.get("finished_episodes", 0))
        # One entry per sitting: a resumed run is not bit-identical to an uninterrupted one
        # (the environments restart their episodes), so its record says where it resumed.
        self.segments: list[dict[str, Any]] = list(state.get("segments", []))
        self.segments.append(
            {
                "from_agent_steps": int(state.get("num_timesteps", 0)),
                "commit": self.versions["commit"],
            }
        )
        self.started = time.perf_counter()
        self.stopped_by_time = False

    def wall_time(self) -> float:
        """Wall time of the run so far, earlier sessions (before ``--resume``) included."""
        return self.wall_before + time.perf_counter() - self.started

    def episodes(self) -> int:
        """Training episodes finished so far (all arenas' episodes): counted on GFootball,
        whose episodes end when the engine says; from the agent-steps on vmpe, whose episodes
        all have the task's length."""
        if is_football(self.args.task):
            return self.finished_episodes
        return self.num_timesteps // (self.args.agents * self.args.episode_steps)

    def count_finished(self, dones: Any) -> None:
        """Count the arena episodes that ended in this step (``dones``: one flag per slot; an
        arena's agents end together)."""
        self.finished_episodes += int(np.count_nonzero(dones)) // self.args.agents

    def final_metric(self, key: str = "mean") -> float | None:
        """The run's final metric of ``key`` so far: the best evaluation on GFootball, the mean
        of the last ten on vmpe (``baselines.evaluation.final_metric``); ``None`` for the
        ``deterministic_*`` keys of a run that does not play the most likely actions."""
        if key.startswith("deterministic_") and not self.args.eval_deterministic:
            return None
        return final_metric(self.evaluations, key, best=is_football(self.args.task))

    def state(self) -> dict[str, Any]:
        """What ``--resume`` needs to continue the protocol."""
        return {
            "evaluations": self.evaluations,
            "next_eval": self.next_eval,
            "wall_time_s": self.wall_time(),
            "eval_time_s": self.eval_time,
            "finished_episodes": self.finished_episodes,
            "num_timesteps": self.num_timesteps,
            "segments": self.segments,
        }

    def record_evaluation(self, model: Any) -> dict[str, Any]:
        """The evaluations of ``model`` (anything with SB3's ``predict`` and ``device``) on the
        run's evaluation episodes now, recorded; the new row. Sampled actions, and the most
        likely ones (``deterministic_*``) unless ``args.eval_deterministic`` is off."""
        t0 = time.perf_counter()
        seed = EVAL_SEED + 1000 * self.args.seed
        factor = paper_factor(self.args.task, self.args.agents)
        deterministic = self.args.eval_deterministic
        stats = evaluate_policy(model, self.eval_env, self.args.agents, seed, factor, deterministic)
        self.eval_time += time.perf_counter() - t0
        row = {
            "evaluation": len(self.evaluations) + 1,
            "train_episodes": self.episodes(),
            "agent_steps": int(self.num_timesteps),
            "wall_time_s": round(self.wall_time(), 3),
            **{k: v for k, v in stats.items() if not k.endswith("team")},
        }
        self.evaluations.append(row)
        return row
