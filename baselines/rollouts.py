"""The PPO rollout: SB3's, with the policy acting for two halves of the arenas in turn, so that
env workers can step one half while the policy acts for the other.

SB3's rollout loop alternates: the policy acts for every slot while the env workers wait, then
the workers step while the training process waits. Here the policy acts for the first half of
the arenas, then for the second. Where the arenas step in worker processes
(``baselines.workers.ShardedVecEnv``) and a worker boundary falls between the halves, the first
half runs half a step ahead: while the second half steps, the policy acts for the first; while
the first steps, the training process does the step's bookkeeping and acts for the second.
On 2 cores that collects a rollout about a quarter faster (docs/benchmarks.md, 2026-12-25).

The run is the same, bit for bit, with any number of workers (tested): the halves are the
arenas' own, whatever the workers, the policy does not change within a rollout, and the actions
are sampled half after half in slot order, from one random stream. Against SB3's loop, which
acts for every slot at once, only the float rounding of the policy's outputs can differ, as a
matrix product's rows can round differently in batches of other sizes; at 32 arenas of 3 or
6 agents (every committed run) the numbers were the same bit for bit on the project's machine.
The callbacks see every step whole, after both halves have stepped.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.utils import obs_as_tensor
from stable_baselines3.common.vec_env import VecEnv, VecMonitor, VecNormalize

from baselines.workers import ShardedVecEnv


def take_rows(observations: Any, rows: slice) -> Any:
    """The rows ``rows`` of a batch of observations (an array, or a dict of arrays)."""
    if isinstance(observations, dict):
        return {key: value[rows] for key, value in observations.items()}
    return observations[rows]


def _arenas(env: VecEnv) -> tuple[VecEnv, bool] | None:
    """The VecEnv of arenas under ``env``'s ``VecMonitor`` and ``VecNormalize``, and whether
    those hand the observations through unchanged (no ``norm_obs``); ``None`` if ``env`` is
    not such a stack."""
    transparent = True
    while isinstance(env, VecMonitor | VecNormalize):
        transparent &= not (isinstance(env, VecNormalize) and env.norm_obs)
        env = env.venv
    if not (hasattr(env, "num_arenas") and hasattr(env, "num_agents")):
        return None
    return env, transparent


def halves_apply(algo: OnPolicyAlgorithm, env: VecEnv) -> bool:
    """Whether :func:`collect_in_halves` runs ``algo``'s rollouts on ``env``: discrete actions,
    no gSDE, and a VecEnv of two or more arenas (``num_arenas`` and ``num_agents``, as vmpe's
    and ``baselines.envs``' VecEnvs tell) under at most a ``VecMonitor`` and a
    ``VecNormalize``."""
    found = _arenas(env)
    return (
        found is not None
        and found[0].num_arenas >= 2
        and isinstance(algo.action_space, spaces.Discrete)
        and not algo.use_sde
    )


def collect_in_halves(
    algo: OnPolicyAlgorithm,
    env: VecEnv,
    callback: BaseCallback,
    rollout_buffer: RolloutBuffer,
    n_rollout_steps: int,
) -> bool:
    """``algo.collect_rollouts(env, callback, rollout_buffer, n_rollout_steps)`` as SB3's,
    with the policy acting for the two halves of the arenas in turn, and the first half's
    workers half a step ahead where they can be (see the module's docstring); only where
    :func:`halves_apply`. Returns as SB3's: ``False`` if a callback stopped the rollout."""
    assert algo._last_obs is not None, "No previous observation was provided"
    arenas, transparent = _arenas(env)  # type: ignore[misc]
    split = -(-arenas.num_arenas // 2) * arenas.num_agents
    rows = (slice(0, split), slice(split, None))
    ahead_shards: range | None = None
    if isinstance(arenas, ShardedVecEnv) and transparent and split in arenas.shard_bounds():
        workers = arenas.shard_bounds().index(split) + 1
        ahead_shards, behind_shards = range(0, workers), range(workers, len(arenas.arenas))

    def act(observations: Any) -> tuple[np.ndarray, torch.Tensor, torch.Tensor]:
        with torch.no_grad():
            actions, values, log_probs = algo.policy(obs_as_tensor(observations, algo.device))
        return actions.cpu().numpy(), values, log_probs

    algo.policy.set_training_mode(False)
    n_steps = 0
    rollout_buffer.reset()
    callback.on_rollout_start()
    ahead = act(take_rows(algo._last_obs, rows[0]))
    if ahead_shards is not None:
        arenas.step_async_shards(ahead_shards, ahead[0])
    while n_steps < n_rollout_steps:
        behind = act(take_rows(algo._last_obs, rows[1]))
        actions = np.concatenate([ahead[0], behind[0]])
        values = torch.cat([ahead[1], behind[1]])
        log_probs = torch.cat([ahead[2], behind[2]])
        last_step = n_steps + 1 == n_rollout_steps
        if ahead_shards is None:
            env.step_async(actions)
        else:
            arenas.step_async_shards(behind_shards, behind[0])
            if not last_step:  # the first half's next step, while the second half steps
                ahead = act(arenas.receive_shards(ahead_shards))
                arenas.step_async_shards(ahead_shards, ahead[0])
        new_obs, rewards, dones, infos = env.step_wait()

        algo.num_timesteps += env.num_envs
        callback.update_locals(locals())
        if not callback.on_step():
            if ahead_shards is not None and not last_step:
                arenas.receive_shards(ahead_shards, keep=False)  # no answer left in flight
            return False
        algo._update_info_buffer(infos, dones)
        n_steps += 1
        actions = actions.reshape(-1, 1)
        for idx, done in enumerate(dones):  # SB3's bootstrap of time-limit truncations
            if (
                done
                and infos[idx].get("terminal_observation") is not None
                and infos[idx].get("TimeLimit.truncated", False)
            ):
                terminal_obs = algo.policy.obs_to_tensor(infos[idx]["terminal_observation"])[0]
                with torch.no_grad():
                    terminal_value = algo.policy.predict_values(terminal_obs)[0]
                rewards[idx] += algo.gamma * terminal_value
        rollout_buffer.add(
            algo._last_obs, actions, rewards, algo._last_episode_starts, values, log_probs
        )
        algo._last_obs = new_obs
        algo._last_episode_starts = dones
        if ahead_shards is None and not last_step:
            ahead = act(take_rows(new_obs, rows[0]))

    with torch.no_grad():
        values = algo.policy.predict_values(obs_as_tensor(new_obs, algo.device))
    rollout_buffer.compute_returns_and_advantage(last_values=values, dones=dones)
    callback.update_locals(locals())
    callback.on_rollout_end()
    return True
