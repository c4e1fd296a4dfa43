"""baselines.rollouts: the rollout in two halves of the arenas is SB3's, the same bit for bit
whether the first half runs ahead in its own workers or not, and a stopped rollout leaves the
env usable."""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
import pytest
import torch
from baselines_testing import TINY_PPO
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.utils import configure_logger
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecMonitor, VecNormalize

from baselines.config import PPOConfig, TrainArgs
from baselines.envs import make_task_vec_env
from baselines.policies import make_model
from baselines.ppo import SplitUpdatePPO
from baselines.rollouts import halves_apply
from baselines.workers import ShardedVecEnv

BUFFER = ("observations", "actions", "rewards", "episode_starts", "values", "log_probs")


class StopAt(BaseCallback):
    """Stops the rollout at step ``stop``."""

    def __init__(self, stop: int) -> None:
        super().__init__()
        self.stop, self.steps = stop, 0

    def _on_step(self) -> bool:
        self.steps += 1
        return self.steps < self.stop


def rollout(
    repr_: str,
    arch: str,
    workers: int,
    sb3_loop: bool = False,
    arenas: int = 4,
    norm_obs: bool = False,
    stop: int | None = None,
) -> tuple[dict[str, Any], SplitUpdatePPO, VecEnv, bool]:
    """One rollout of a fresh model (seed 0) on navigation N = 3: the buffer's arrays, the
    model, its env, and what ``collect_rollouts`` returned."""
    ppo = PPOConfig(**{**TINY_PPO.__dict__, "num_arenas": arenas})
    args = TrainArgs(task="navigation", agents=3, repr=repr_, arch=arch, seed=0, out="-", ppo=ppo)
    venv = make_task_vec_env(num_arenas=arenas, seed=0, workers=workers, **args.env_kwargs())
    env = VecNormalize(VecMonitor(venv), norm_obs=norm_obs, norm_reward=True, gamma=ppo.gamma)
    torch.manual_seed(0)
    model = make_model(arch, env, ppo, 0, device="cpu")
    model._setup_learn(10 * ppo.n_steps * env.num_envs, None)
    model.set_logger(configure_logger(0, None, "", False))
    callback = model._init_callback(CallbackList([] if stop is None else [StopAt(stop)]))
    collect = OnPolicyAlgorithm.collect_rollouts if sb3_loop else SplitUpdatePPO.collect_rollouts
    done = collect(model, model.env, callback, model.rollout_buffer, model.n_steps)
    buffer = model.rollout_buffer
    arrays = {key: getattr(buffer, key).copy() for key in BUFFER}
    if isinstance(arrays["observations"], dict):
        arrays |= {f"observations/{k}": v for k, v in arrays.pop("observations").items()}
    return arrays, model, env, done


@pytest.mark.parametrize(("repr_", "arch"), [("tracklets", "gcn"), ("pixels", "cnn")])
def test_the_first_half_ahead_in_its_workers_gives_the_same_rollout_bit_for_bit(
    repr_: str, arch: str
) -> None:
    one, _, env_one, _ = rollout(repr_, arch, workers=1)
    two, _, env_two, _ = rollout(repr_, arch, workers=2)  # 2 + 2 arenas: a half each
    three, _, env_three, _ = rollout(repr_, arch, workers=3)  # 2 + 1 + 1: the halves 1 and 2
    try:
        for key, value in one.items():
            assert np.array_equal(value, two[key]), key
            assert np.array_equal(value, three[key]), key
    finally:
        for env in (env_one, env_two, env_three):
            env.close()


def test_the_rollout_is_sb3s_but_for_float_rounding() -> None:
    """Rows of a matrix product can round differently in batches of another size: the
    policy's outputs may differ in their last bits, nothing else."""
    ours, _, env_ours, _ = rollout("tracklets", "gcn", workers=2)
    sb3, _, env_sb3, _ = rollout("tracklets", "gcn", workers=2, sb3_loop=True)
    try:
        for key, value in ours.items():
            if key in ("values", "log_probs"):
                np.testing.assert_allclose(value, sb3[key], rtol=1e-5, atol=1e-6)
            else:
                assert np.array_equal(value, sb3[key]), key
    finally:
        env_ours.close()
        env_sb3.close()


def test_observations_the_wrappers_change_are_never_acted_on_ahead() -> None:
    """With ``norm_obs`` the policy must see the normalised step, so no half runs ahead; the
    rollout is still the one of a single process."""
    one, _, env_one, _ = rollout("state", "mlp", workers=1, norm_obs=True)
    two, _, env_two, _ = rollout("state", "mlp", workers=2, norm_obs=True)
    try:
        for key, value in one.items():
            assert np.array_equal(value, two[key]), key
    finally:
        env_one.close()
        env_two.close()


def test_a_stopped_rollout_leaves_no_step_in_flight() -> None:
    _, model, env, done = rollout("tracklets", "mlp", workers=2, stop=3)
    try:
        assert done is False
        shards = env.venv.venv
        assert isinstance(shards, ShardedVecEnv) and shards._received == {}
        _, rewards, _, infos = env.step(np.zeros(env.num_envs, dtype=np.int64))
        assert rewards.shape == (env.num_envs,) and len(infos) == env.num_envs
        assert model.num_timesteps == 3 * env.num_envs
    finally:
        env.close()


def test_the_halves_apply_only_to_vecenvs_of_two_or_more_arenas() -> None:
    _, model, env, _ = rollout("state", "mlp", workers=1)
    single = make_task_vec_env("navigation", 1, seed=0, representation="state", N=3)
    try:
        assert halves_apply(model, env)
        assert not halves_apply(model, VecMonitor(single))  # one arena: no halves
        plain = DummyVecEnv([lambda: gymnasium.make("CartPole-v1")] * 2)
        assert not halves_apply(model, plain)  # SB3's own loop: no arenas it knows of
    finally:
        env.close()
        single.close()
