"""The evaluation protocol and the reward convention.

Protocol (the paper's, after Colas et al. and Henderson et al., scaled to the budget): every
``E`` training episodes, run ``M`` evaluation episodes with the current policy; the final metric
is the mean over the last ten evaluations. Here every evaluation replays the same ``M`` start
states (arena ``j`` seeded ``eval_seed + j``), so evaluations differ only by the policy, and
actions are the policy's most likely ones (``deterministic=True``).

Reward convention: vmpe gives every agent the team reward each step. The paper's code base
(PIC, ``maddpg/eval.py``) sums the shared reward over agents and steps, so an episode's reward
there is ``N`` times the team return. :func:`paper_reward` reports that number (the tables);
the team return (the sum over steps of the team reward, counted once) is kept beside it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from baselines.config import EPISODE_STEPS

ActFn = Callable[[Any], np.ndarray]
"""A policy: batched slot observations -> one action per slot."""


def paper_reward(team_return: np.ndarray | float, n_agents: int) -> np.ndarray | float:
    """The paper's episode reward: the shared team reward summed over agents and steps."""
    return team_return * n_agents


def team_returns(act: ActFn, venv: VecEnv, n_agents: int, seed: int) -> np.ndarray:
    """One episode per arena of ``venv``: the team return of each, shape ``(arenas,)``.

    ``venv`` is seeded with ``seed`` (arena ``j`` gets ``seed + j``) and reset, then stepped for
    one episode; the team reward is read from each arena's first slot.
    """
    venv.seed(seed)
    obs = venv.reset()
    total = np.zeros(venv.num_envs // n_agents)
    for _ in range(EPISODE_STEPS):
        obs, rewards, _, _ = venv.step(act(obs))
        total += rewards[::n_agents]
    return total


def model_act(model: Any) -> ActFn:
    """The most likely actions of an SB3 model."""

    def act(obs: Any) -> np.ndarray:
        return model.predict(obs, deterministic=True)[0]

    return act


def random_act(num_slots: int, n_actions: int, seed: int) -> ActFn:
    """Uniformly random discrete actions from a seeded generator."""
    rng = np.random.default_rng(seed)

    def act(obs: Any) -> np.ndarray:
        return rng.integers(0, n_actions, num_slots)

    return act


def summarize(team: np.ndarray, n_agents: int) -> dict[str, float]:
    """Mean and std of the paper's reward and of the team return over episodes."""
    paper = paper_reward(team, n_agents)
    return {
        "mean": float(np.mean(paper)),
        "std": float(np.std(paper)),
        "team_mean": float(np.mean(team)),
        "team_std": float(np.std(team)),
    }


def final_metric(evaluations: list[dict[str, Any]], key: str = "mean", last: int = 10) -> float:
    """The protocol's final metric: the mean of ``key`` over the last ``last`` evaluations."""
    if not evaluations:
        return float("nan")
    return float(np.mean([e[key] for e in evaluations[-last:]]))
