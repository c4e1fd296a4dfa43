"""Helpers of the GFootball adapter's tests: random-action rollouts with their frames."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

import football


def make(scenario: str = "academy_3_vs_1_with_keeper", N: int | None = None, **kwargs: Any):
    """An adapter env (the default scenario is the paper's 3 vs 1 with keeper, N = 3)."""
    return football.parallel_env(scenario, N, **kwargs)


def frames(
    env: football.FootballParallelEnv, seed: int, steps: int, action_seed: int = 0
) -> Iterator[tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]]:
    """``(observations, infos)`` of the reset and of up to ``steps`` random steps (one episode)."""
    rng = np.random.default_rng(action_seed)
    obs, infos = env.reset(seed=seed)
    yield obs, infos
    for _ in range(steps):
        if not env.agents:
            return
        actions = {a: int(rng.integers(len(football.ACTION_NAMES))) for a in env.agents}
        obs, _, _, _, infos = env.step(actions)
        yield obs, infos
