"""The centralised critic (``PPOConfig.critic="state"``): the value reads the ground-truth state
vectors, the policy acts on the representation alone, and a run trains, saves and resumes."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import torch
from baselines_testing import TINY_PPO, tiny_args
from stable_baselines3 import PPO

import vmpe
from baselines.config import TrainArgs, check_args
from baselines.envs import make_vmpe_vec_env
from baselines.policies import StateCriticPolicy, make_model
from baselines.representations import CRITIC_STATE, CriticStateVecEnv, StateVecEnv
from baselines.train import run

STATE_CRITIC = dataclasses.replace(TINY_PPO, critic="state")
PAIRS = [("tracklets", "gcn"), ("tracklets", "mlp"), ("pixels", "cnn"), ("state", "mlp")]


def critic_env(representation: str, task: str = "push", seed: int = 0) -> object:
    args = TrainArgs(task=task, repr=representation, ppo=STATE_CRITIC)
    return make_vmpe_vec_env(num_arenas=2, seed=seed, **args.env_kwargs())


def test_the_state_is_the_state_representations_observation() -> None:
    both = critic_env("pixels", task="navigation", seed=4)
    state = StateVecEnv(vmpe.vector_env("cooperative_navigation_v1", 2, obs_type="state"))
    state.seed(4)
    obs, reference = both.reset(), state.reset()
    assert np.array_equal(obs[CRITIC_STATE], reference)
    assert obs["obs"].shape == (6, 4, 84, 84)
    actions = np.arange(6) % 5
    for _ in range(25):  # through the episode's end and auto-reset
        both.step_async(actions)
        state.step_async(actions)
        (obs, _, dones, infos), (ref, _, _, ref_infos) = both.step_wait(), state.step_wait()
        assert np.array_equal(obs[CRITIC_STATE], ref)
    assert dones.all()
    for info, ref_info in zip(infos, ref_infos, strict=True):
        terminal = info["terminal_observation"]
        assert set(terminal) == {"obs", CRITIC_STATE}
        assert np.array_equal(terminal[CRITIC_STATE], ref_info["terminal_observation"])


def test_a_dict_representation_keeps_its_keys() -> None:
    space = critic_env("tracklets").observation_space
    assert set(space.spaces) == {"nodes", "mask", CRITIC_STATE}


def test_the_wrapper_needs_a_vmpe_vector_env() -> None:
    base = vmpe.vector_env("cooperative_push_v1", 2)
    with pytest.raises(TypeError, match=r"must be a vmpe\.vector_env"):
        CriticStateVecEnv(base, base=object())  # type: ignore[arg-type]


@pytest.mark.parametrize(("representation", "arch"), PAIRS)
def test_actions_do_not_depend_on_the_state_and_values_do(representation: str, arch: str) -> None:
    venv = critic_env(representation)
    model = make_model(arch, venv, STATE_CRITIC, seed=0, device="cpu")
    policy = model.policy
    assert isinstance(policy, StateCriticPolicy)
    assert policy.pi_features_extractor is not policy.vf_features_extractor
    obs = venv.reset()
    other = {**obs, CRITIC_STATE: np.random.default_rng(0).normal(size=obs[CRITIC_STATE].shape)}
    with torch.no_grad():
        tensors = [policy.obs_to_tensor(o)[0] for o in (obs, other)]
        logits = [policy.get_distribution(t).distribution.logits for t in tensors]
        values = [policy.predict_values(t) for t in tensors]
    assert torch.equal(logits[0], logits[1])
    assert not torch.equal(values[0], values[1])


def test_a_model_saves_and_loads(tmp_path: Path) -> None:
    venv = critic_env("tracklets")
    model = make_model("gcn", venv, STATE_CRITIC, seed=0, device="cpu")
    model.save(tmp_path / "model.zip")
    loaded = PPO.load(tmp_path / "model.zip", device="cpu")
    assert isinstance(loaded.policy, StateCriticPolicy)
    for a, b in zip(model.policy.parameters(), loaded.policy.parameters(), strict=True):
        assert torch.equal(a, b)


def test_a_run_trains_and_resumes(tmp_path: Path) -> None:
    args = tiny_args(tmp_path / "run", task="push", timesteps=150, evaluations=1, ppo=STATE_CRITIC)
    first = run(args)
    assert first["config"]["ppo"]["critic"] == "state"
    more = run(dataclasses.replace(args, timesteps=300), resume=True)
    assert more["agent_steps"] == 300


def test_the_own_critic_is_the_default() -> None:
    args = TrainArgs()
    assert args.ppo.critic == "own"
    assert args.env_kwargs()["critic_state"] is False


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"ppo": dataclasses.replace(TINY_PPO, critic="central")}, "critic must be one of"),
        ({"engine": "rllib", "ppo": STATE_CRITIC}, "with --engine sb3"),
    ],
)
def test_bad_critic_choices(tmp_path: Path, changes: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        check_args(tiny_args(tmp_path, **changes))


def test_a_state_critic_needs_the_state_key() -> None:
    venv = StateVecEnv(vmpe.vector_env("cooperative_push_v1", 2, obs_type="state"))
    with pytest.raises(ValueError, match="critic_state"):
        make_model("mlp", venv, STATE_CRITIC, seed=0, device="cpu")
