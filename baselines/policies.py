"""The PPO model of a baseline: policy class, features extractor and heads from the config."""

from __future__ import annotations

from typing import Any

from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv

from baselines.config import DEVICES, PPOConfig
from baselines.extractors import (
    GCNExtractor,
    SmallCNN,
    TrackletMLPExtractor,
    VectorMLPExtractor,
)


def policy_spec(
    arch: str, ppo: PPOConfig, observation_space: spaces.Space | None = None
) -> tuple[str, dict[str, Any]]:
    """SB3 policy name and ``policy_kwargs`` of an architecture (``cnn``, ``mlp``, ``gcn``).

    Policy and value share the extractor and have separate MLP heads
    (``net_arch=dict(pi=..., vf=...)``), as in the paper. Adam (SB3's default, ``eps=1e-5``)
    takes its multi-tensor step. ``mlp`` on a flat ``Box``
    ``observation_space`` (state vectors) is the same MLP on the vector.
    """
    heads = {
        "net_arch": {"pi": list(ppo.pi_layers), "vf": list(ppo.vf_layers)},
        # SB3's Adam eps (which it sets only when no optimizer_kwargs are given), with the
        # multi-tensor step: the same updates, bit for bit, as the per-parameter loop torch
        # picks on the CPU, in less time (figures: docs/benchmarks.md).
        "optimizer_kwargs": {"eps": 1e-5, "foreach": True},
    }
    width = ppo.features_dim
    if arch == "cnn":
        extractor: dict[str, Any] = {
            "features_extractor_class": SmallCNN,
            "features_extractor_kwargs": {"features_dim": width},
        }
        return "CnnPolicy", {**extractor, **heads}
    hidden = [width] * ppo.gcn_layers
    if arch == "gcn":
        extractor = {
            "features_extractor_class": GCNExtractor,
            "features_extractor_kwargs": {"hidden": hidden},
        }
    elif arch == "mlp" and isinstance(observation_space, spaces.Box):
        extractor = {
            "features_extractor_class": VectorMLPExtractor,
            "features_extractor_kwargs": {"hidden": hidden},
        }
        return "MlpPolicy", {**extractor, **heads}
    elif arch == "mlp":
        extractor = {
            "features_extractor_class": TrackletMLPExtractor,
            "features_extractor_kwargs": {"hidden": hidden},
        }
    else:
        raise ValueError(f"unknown architecture {arch!r}; allowed: cnn, mlp, gcn")
    return "MultiInputPolicy", {**extractor, **heads}


def resolve_device(device: str) -> str:
    """``auto`` -> ``cuda`` where torch sees a GPU, else ``cpu``; ``cuda`` without one raises."""
    import torch

    if device not in DEVICES:
        raise ValueError(f"device must be one of {DEVICES}, got {device!r}")
    if device == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if device == "cuda" and not torch.cuda.is_available():
        raise ValueError(
            "device 'cuda' was asked for, but torch sees no GPU (a CPU build of torch, or no "
            "driver); use --device auto or cpu"
        )
    return device


def make_model(
    arch: str,
    venv: VecEnv,
    ppo: PPOConfig,
    seed: int,
    tensorboard_log: str | None = None,
    device: str = "auto",
) -> PPO:
    """A PPO model on ``venv`` with the shared hyperparameters, on ``device``."""
    policy, policy_kwargs = policy_spec(arch, ppo, venv.observation_space)
    rollout = venv.num_envs * ppo.n_steps
    return PPO(
        policy,
        venv,
        learning_rate=ppo.learning_rate,
        n_steps=ppo.n_steps,
        batch_size=max(1, rollout // ppo.minibatches),
        n_epochs=ppo.n_epochs,
        gamma=ppo.gamma,
        gae_lambda=ppo.gae_lambda,
        clip_range=ppo.clip_range,
        ent_coef=ppo.ent_coef,
        vf_coef=ppo.vf_coef,
        max_grad_norm=ppo.max_grad_norm,
        policy_kwargs=policy_kwargs,
        tensorboard_log=tensorboard_log,
        seed=seed,
        device=resolve_device(device),
        verbose=0,
    )
