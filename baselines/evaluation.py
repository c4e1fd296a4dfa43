"""The evaluation protocol and the reward convention.

Protocol (the paper's, after Colas et al. and Henderson et al., scaled to the budget): every
``E`` training episodes, run ``M`` evaluation episodes with the current policy; the final metric
is the mean over the last ten evaluations. Here every evaluation replays the same ``M`` start
states (arena ``j`` seeded ``eval_seed + j``), so evaluations differ only by the policy.

Each evaluation plays the episodes twice. **Stochastic** (the protocol's metric, the tables'):
actions sampled from the policy, the PPO counterpart of PIC's evaluation with its exploration
noise on (``maddpg/eval.py``: ``select_action(..., action_noise=True)``); the samples come from a
torch generator seeded per evaluation, so they neither depend on nor disturb training's random
stream. **Deterministic**: the policy's most likely actions, kept beside it (``deterministic_*``
fields); an argmax policy can stay the same for many evaluations while the sampled one learns.
A run with ``TrainArgs.eval_deterministic`` off (the football tier) plays the stochastic pass
only: its records have no ``deterministic_*`` fields, and its sampled pass and its training are
those of the same run with both passes, bit for bit.

Reward convention: vmpe gives every agent the team reward each step. The paper's code base
(PIC, ``maddpg/eval.py``) sums the shared reward over agents and steps, so an episode's reward
there is ``N`` times the team return. :func:`paper_reward` reports that number (the tables);
the team return (the sum over steps of the team reward, counted once) is kept beside it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.vec_env import VecEnv

ActFn = Callable[[Any], np.ndarray]
"""A policy: batched slot observations -> one action per slot."""


def paper_reward(team_return: np.ndarray | float, n_agents: int) -> np.ndarray | float:
    """The paper's episode reward: the shared team reward summed over agents and steps.

    On GFootball the paper reports the score difference instead, which is the team return of the
    scoring reward itself: callers pass ``n_agents=1`` there (``baselines.config.paper_factor``).
    """
    return team_return * n_agents


class EpisodeArenas:
    """Evaluation arenas as separate PettingZoo ParallelEnvs (GFootball's): one episode each,
    stepped only while it runs, so an evaluation costs the sum of its episodes' lengths, not
    the longest one's times the arenas (a vector env steps every arena together).

    Has a vector env's ``num_envs`` (slots: arenas x agents), ``observation_space``,
    ``action_space`` and ``close()``; :func:`team_returns` plays it.
    """

    def __init__(self, make_env: Callable[[], Any], num_arenas: int) -> None:
        self.envs = [make_env() for _ in range(num_arenas)]
        self.agents = list(self.envs[0].possible_agents)
        self.num_envs = num_arenas * len(self.agents)
        self.observation_space = self.envs[0].observation_space(self.agents[0])
        self.action_space = self.envs[0].action_space(self.agents[0])

    def close(self) -> None:
        """Close every arena."""
        for env in self.envs:
            env.close()


def _stack(observations: list[Any]) -> Any:
    if isinstance(observations[0], dict):
        return {k: np.stack([o[k] for o in observations]) for k in observations[0]}
    return np.stack(observations)


def _arena_returns(act: ActFn, arenas: EpisodeArenas, seed: int) -> np.ndarray:
    agents = arenas.agents
    obs = [env.reset(seed=seed + j)[0] for j, env in enumerate(arenas.envs)]
    total = np.zeros(len(arenas.envs))
    live = list(range(len(arenas.envs)))
    while live:
        actions = act(_stack([obs[j][a] for j in live for a in agents]))
        still = []
        for i, j in enumerate(live):
            chosen = actions[i * len(agents) : (i + 1) * len(agents)]
            step = arenas.envs[j].step(dict(zip(agents, chosen, strict=True)))
            obs[j], rewards, terminations, truncations, _ = step
            total[j] += rewards[agents[0]]
            if not (any(terminations.values()) or any(truncations.values())):
                still.append(j)
        live = still
    return total


def team_returns(act: ActFn, venv: VecEnv | EpisodeArenas, n_agents: int, seed: int) -> np.ndarray:
    """One episode per arena of ``venv``: the team return of each, shape ``(arenas,)``.

    Arena ``j`` is seeded ``seed + j``. A vector env is reset, then stepped until every arena
    has ended its first episode (vmpe's arenas all end together; an arena that has ended is
    stepped on but no longer counted); the team reward is read from each arena's first slot.
    :class:`EpisodeArenas` step only the arenas whose episode runs (``act`` then gets the live
    arenas' slots).
    """
    if isinstance(venv, EpisodeArenas):
        return _arena_returns(act, venv, seed)
    venv.seed(seed)
    obs = venv.reset()
    total = np.zeros(venv.num_envs // n_agents)
    running = np.ones(len(total), bool)
    while True:
        obs, rewards, dones, _ = venv.step(act(obs))
        total[running] += rewards[::n_agents][running]
        running &= ~np.asarray(dones[::n_agents], bool)
        if not running.any():
            return total


def model_act(model: Any, deterministic: bool = True) -> ActFn:
    """The actions of an SB3 model: its most likely ones, or samples (``deterministic=False``;
    wrap the episodes in :func:`sampling_seed` to make them reproducible)."""

    def act(obs: Any) -> np.ndarray:
        return model.predict(obs, deterministic=deterministic)[0]

    return act


@contextmanager
def sampling_seed(seed: int, device: torch.device | str = "cpu") -> Iterator[None]:
    """Torch's random state seeded with ``seed`` inside, restored after: sampled evaluation
    actions that are reproducible and leave training's random stream as it was."""
    device = torch.device(device)
    devices = [device.index or 0] if device.type == "cuda" else []
    with torch.random.fork_rng(devices=devices):
        torch.manual_seed(seed)
        yield


def evaluate_policy(
    model: Any,
    venv: VecEnv,
    n_agents: int,
    seed: int,
    factor: int | None = None,
    deterministic: bool = True,
) -> dict[str, Any]:
    """The evaluations of ``model`` on the episodes of ``seed``: the stochastic summary (the
    protocol's ``mean``, ``std``, ``team_mean``, ``team_std``) and its per-episode team returns
    (``team``); with ``deterministic`` (the default) also the same episodes with the most
    likely actions, under ``deterministic_*`` keys (``deterministic_team``: their returns).
    Without it those keys are absent. The sampled pass comes first and is the same either way.
    ``factor``: :func:`summarize`'s (default ``n_agents``)."""
    with sampling_seed(seed, model.device):
        sampled = team_returns(model_act(model, deterministic=False), venv, n_agents, seed)
    factor = n_agents if factor is None else factor
    stats: dict[str, Any] = {**summarize(sampled, factor), "team": sampled}
    if deterministic:
        likeliest = team_returns(model_act(model), venv, n_agents, seed)
        stats |= {f"deterministic_{k}": v for k, v in summarize(likeliest, factor).items()}
        stats["deterministic_team"] = likeliest
    return stats


def random_act(num_slots: int, n_actions: int, seed: int | np.random.SeedSequence) -> ActFn:
    """Uniformly random discrete actions from a seeded generator.

    Give it a seed apart from the episodes': :func:`team_returns` seeds arena ``j`` with
    ``seed + j``, and a generator with an arena's seed would draw the actions from the numbers
    that placed that arena's entities (:func:`action_stream` makes one from the episodes' seed).
    """
    rng = np.random.default_rng(seed)

    def act(obs: Any) -> np.ndarray:
        return rng.integers(0, n_actions, num_slots)

    return act


def action_stream(seed: int) -> np.random.SeedSequence:
    """A seed for :func:`random_act` that no arena of :func:`team_returns` with ``seed`` uses
    (a child of ``seed``'s sequence; the arenas' generators take ``seed + j`` itself)."""
    return np.random.SeedSequence(seed).spawn(1)[0]


def summarize(team: np.ndarray, n_agents: int) -> dict[str, float]:
    """Mean and std of the paper's reward and of the team return over episodes (``n_agents``:
    :func:`paper_reward`'s factor, 1 on GFootball)."""
    paper = paper_reward(team, n_agents)
    return {
        "mean": float(np.mean(paper)),
        "std": float(np.std(paper)),
        "team_mean": float(np.mean(team)),
        "team_std": float(np.std(team)),
    }


def final_metric(
    evaluations: list[dict[str, Any]], key: str = "mean", last: int = 10, best: bool = False
) -> float:
    """The protocol's final metric: the mean of ``key`` over the last ``last`` evaluations (the
    paper on VMPE), or with ``best`` the largest ``key`` of any evaluation (the paper on
    GFootball: the best policy's average score difference, Colas et al.'s absolute metric)."""
    if not evaluations:
        return float("nan")
    if best:
        return float(max(e[key] for e in evaluations))
    return float(np.mean([e[key] for e in evaluations[-last:]]))
