"""SB3's PPO with each minibatch's forward and backward split over two threads.

A PPO update's minibatches are small for a CPU: the GCN networks run slower on two torch threads
than on one (docs/benchmarks.md), so their second core idled. So each minibatch is cut in two
halves instead: one thread computes the loss and gradients of one half
on the policy, another those of the other half on a copy of it, and the two gradients are added
before SB3's gradient clipping and optimiser step. The update is SB3's (``PPO.train``) term for
term: the advantages are normalised over the whole minibatch and each half's loss terms are
sums divided by the whole minibatch's size, so the halves' gradients add up to the whole's; only
the order of the float sums differs. The halves are fixed, so a run computes the same on any
core count. On 2 cores Tracklets+GCN trains 1.29x and Tracklets+TypedGCN 1.25x faster with
it; the MLP and CNN rows gained under 5 % and keep SB3's update (docs/benchmarks.md,
2026-12-25).
"""

from __future__ import annotations

import copy
import functools
from concurrent.futures import ThreadPoolExecutor
from typing import Any, ClassVar

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.buffers import RolloutBufferSamples
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.utils import explained_variance


def _rows(observations: Any, rows: slice) -> Any:
    if isinstance(observations, dict):
        return {key: value[rows] for key, value in observations.items()}
    return observations[rows]


class SplitUpdatePPO(PPO):
    """:class:`stable_baselines3.PPO` whose update computes each minibatch in two halves on
    two threads, when ``update_parts`` is 2 (``baselines.policies.make_model`` sets it); at 1
    (the default, and every checkpoint saved before this class) it is SB3's own ``PPO.train``.

    Supports what ``baselines.config.PPOConfig`` uses: no value clipping (``clip_range_vf``)
    and no KL early stop (``target_kl``); other settings fall back to SB3's update.
    """

    update_parts: int = 1
    update_concurrently: bool = True
    """Run the two halves at once, on two threads (``baselines.train.run`` sets it from the
    update's cores); one after the other on one thread they compute the same, bit for bit."""
    _SPLIT_STATE: ClassVar[tuple[str, ...]] = ("_update_copy", "_update_pool")

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), *self._SPLIT_STATE]

    def _split_applies(self) -> bool:
        return (
            self.update_parts == 2
            and self.clip_range_vf is None
            and self.target_kl is None
            and self.normalize_advantage
            and isinstance(self.action_space, spaces.Discrete)
            and self.device.type == "cpu"
        )

    def train(self) -> None:
        """One PPO update over the rollout buffer (SB3's, in two halves per minibatch)."""
        if not self._split_applies():
            super().train()
            return
        if getattr(self, "_update_copy", None) is None:
            self._update_copy = copy.deepcopy(self.policy)
            self._update_pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="ppo-half")
        self.policy.set_training_mode(True)
        self._update_copy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        clip_range = float(self.clip_range(self._current_progress_remaining))  # type: ignore[operator]
        params = list(self.policy.parameters())
        copy_params = list(self._update_copy.parameters())
        logs: list[torch.Tensor] = []
        for _ in range(self.n_epochs):
            for batch in self.rollout_buffer.get(self.batch_size):
                with torch.no_grad():
                    for mine, theirs in zip(params, copy_params, strict=True):
                        theirs.copy_(mine)
                self.policy.optimizer.zero_grad()
                self._update_copy.zero_grad(set_to_none=True)
                size = len(batch.advantages)
                advantages = batch.advantages
                if size > 1:  # as SB3: no normalising a minibatch of one
                    advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
                terms = self._both_halves(batch, advantages, size // 2, clip_range)
                for mine, theirs in zip(params, copy_params, strict=True):
                    if theirs.grad is not None:
                        mine.grad = theirs.grad if mine.grad is None else mine.grad + theirs.grad
                torch.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                self.policy.optimizer.step()
                logs.append(terms / size)
            self._n_updates += 1
        self._record(torch.stack(logs).numpy(), clip_range)

    def _both_halves(
        self,
        batch: RolloutBufferSamples,
        advantages: torch.Tensor,
        half: int,
        clip_range: float,
    ) -> torch.Tensor:
        """Back-propagate the minibatch's rows ``[:half]`` on the policy and ``[half:]`` on its
        copy (at once, on the pool's thread, with ``update_concurrently``); return the sum of
        their log terms."""
        rows = slice(half, len(batch.advantages))
        second = functools.partial(
            self._half_loss, self._update_copy, batch, advantages, rows, clip_range
        )
        if not half:  # a minibatch of one
            return second()
        later = self._update_pool.submit(second) if self.update_concurrently else None
        first = self._half_loss(self.policy, batch, advantages, slice(0, half), clip_range)
        return first + (later.result() if later is not None else second())

    def _half_loss(
        self,
        policy: ActorCriticPolicy,
        batch: RolloutBufferSamples,
        advantages: torch.Tensor,
        rows: slice,
        clip_range: float,
    ) -> torch.Tensor:
        """Back-propagate one half's share of the minibatch loss; return its sums of the policy,
        value and entropy losses, clipped ratios and KL terms (for the logs)."""
        actions = batch.actions[rows].long().flatten()
        observations = _rows(batch.observations, rows)
        values, log_prob, entropy = policy.evaluate_actions(observations, actions)
        size = len(batch.advantages)
        log_ratio = log_prob - batch.old_log_prob[rows]
        ratio = torch.exp(log_ratio)
        gain = advantages[rows]
        policy_loss = -torch.min(
            gain * ratio, gain * torch.clamp(ratio, 1 - clip_range, 1 + clip_range)
        ).sum()
        value_loss = (batch.returns[rows] - values.flatten()).square().sum()
        entropy_loss = -entropy.sum()
        loss = policy_loss + self.ent_coef * entropy_loss + self.vf_coef * value_loss
        (loss / size).backward()
        with torch.no_grad():
            clipped = ((ratio - 1).abs() > clip_range).float().sum()
            kl = ((ratio - 1) - log_ratio).sum()
            return torch.stack([policy_loss, value_loss, entropy_loss, clipped, kl, loss]).detach()

    def _record(self, logs: np.ndarray, clip_range: float) -> None:
        """SB3's ``train/*`` logs, from each minibatch's (policy, value, entropy, clip, kl,
        loss) means."""
        buffer = self.rollout_buffer
        self.logger.record("train/entropy_loss", np.mean(logs[:, 2]))
        self.logger.record("train/policy_gradient_loss", np.mean(logs[:, 0]))
        self.logger.record("train/value_loss", np.mean(logs[:, 1]))
        last_epoch = logs[-len(logs) // self.n_epochs :]
        self.logger.record("train/approx_kl", np.mean(last_epoch[:, 4]))
        self.logger.record("train/clip_fraction", np.mean(logs[:, 3]))
        self.logger.record("train/loss", float(logs[-1, 5]))
        self.logger.record(
            "train/explained_variance",
            explained_variance(buffer.values.flatten(), buffer.returns.flatten()),
        )
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/clip_range", clip_range)
