"""``TruncationBootstrap``: SB3's value bootstrap of truncated episodes, one forward per step.

When an episode ends by time limit, SB3's rollout adds ``gamma * V(terminal observation)`` to
the last reward (its issue #633), calling the value network once per finished slot. vmpe's
arenas all end together every 25 steps, so a rollout of 32 arenas x 3 agents makes 96 calls of
batch size one per episode end. This callback does the same bootstrap in one call over all the
step's truncated slots, before SB3's loop looks at them, and sets their ``TimeLimit.truncated``
to ``False``, so SB3 does not add it twice: Tracklets+GCN trains 1.08x faster
(docs/benchmarks.md).

The values are the same function of the same observations; the batched matrix products may
round the last bit differently from SB3's batches of one.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback


class TruncationBootstrap(BaseCallback):
    """Add ``gamma * V(terminal observation)`` to the reward of every time-limit-truncated slot
    of a rollout step, in one value forward. Must be the last callback of the list (it changes
    the step's ``infos`` that SB3 reads after the callbacks)."""

    def _on_step(self) -> bool:
        dones, infos = self.locals.get("dones"), self.locals.get("infos")
        if dones is None or infos is None or "rewards" not in self.locals:
            return True  # not a rollout step of an on-policy algorithm
        slots = [
            i
            for i in np.flatnonzero(dones).tolist()
            if infos[i].get("terminal_observation") is not None
            and infos[i].get("TimeLimit.truncated", False)
        ]
        if not slots:
            return True
        terminal = _stack([infos[i]["terminal_observation"] for i in slots])
        policy = self.model.policy
        with torch.no_grad():
            values = policy.predict_values(policy.obs_to_tensor(terminal)[0])
        rewards = self.locals["rewards"]
        rewards[slots] += (self.model.gamma * values[:, 0].cpu().numpy()).astype(rewards.dtype)
        for i in slots:
            infos[i]["TimeLimit.truncated"] = False  # bootstrapped here
        return True


def _stack(observations: list[Any]) -> Any:
    """One batch of single observations (arrays, or dicts of arrays)."""
    if isinstance(observations[0], dict):
        return {key: np.stack([o[key] for o in observations]) for key in observations[0]}
    return np.stack(observations)
