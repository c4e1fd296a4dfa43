"""The PPO model of a baseline: policy class, features extractor and heads from the config."""

from __future__ import annotations

import dataclasses
from typing import Any

import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.policies import MultiInputActorCriticPolicy
from stable_baselines3.common.preprocessing import is_image_space
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.vec_env import VecEnv

from baselines.config import ARCHS, DEVICES, PPOConfig
from baselines.extractors import (
    GCNExtractor,
    SmallCNN,
    TrackletMLPExtractor,
    TypedGCNExtractor,
    VectorMLPExtractor,
)
from baselines.image_buffer import ChannelsLastRolloutBuffer
from baselines.ppo import SplitUpdatePPO
from baselines.representations import ACTOR_OBS, CRITIC_STATE, actor_observation_space


class ActorExtractor(BaseFeaturesExtractor):
    """A representation's extractor on its part of a :class:`CriticStateVecEnv` observation
    (every key but ``critic_state``; a ``Box`` representation's ``"obs"``).

    Args:
        observation_space: ``Dict(**representation, critic_state=Box)``.
        extractor_class: the representation's extractor (``SmallCNN``, ``GCNExtractor``, ...).
        extractor_kwargs: its keyword arguments.
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        extractor_class: type[BaseFeaturesExtractor],
        extractor_kwargs: dict[str, Any],
    ) -> None:
        own = actor_observation_space(observation_space)
        inner = extractor_class(own, **extractor_kwargs)
        super().__init__(observation_space, features_dim=inner.features_dim)
        self.inner = inner
        self.boxed = not isinstance(own, spaces.Dict)
        self.keys = [] if self.boxed else list(own.spaces)

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        if self.boxed:
            return self.inner(observations[ACTOR_OBS])
        return self.inner({key: observations[key] for key in self.keys})


class CriticStateExtractor(BaseFeaturesExtractor):
    """The State+MLP network (``VectorMLPExtractor``) on a ``critic_state`` key.

    Args:
        observation_space: a ``Dict`` with a ``critic_state`` ``Box``.
        hidden: hidden layer sizes; the last one is ``features_dim``.
    """

    def __init__(self, observation_space: spaces.Dict, hidden: tuple[int, ...]) -> None:
        inner = VectorMLPExtractor(observation_space[CRITIC_STATE], hidden)
        super().__init__(observation_space, features_dim=inner.features_dim)
        self.inner = inner

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        return self.inner(observations[CRITIC_STATE])


class StateCriticPolicy(MultiInputActorCriticPolicy):
    """A centralised critic: the policy acts on the representation, the value reads the
    ground-truth state vector (``PPOConfig.critic="state"``).

    The policy's extractor is the representation's own (``features_extractor_class`` and its
    kwargs, through :class:`ActorExtractor`); the value has its own, the State+MLP network on
    ``critic_state`` (:class:`CriticStateExtractor`), so nothing the value learns reaches the
    acting network. Observations come from
    :class:`baselines.representations.CriticStateVecEnv`; acting needs its ``critic_state``
    key present (any values: the actions do not depend on it; tested).

    Args:
        critic_hidden: the value extractor's layer sizes; the last must equal the policy
            extractor's ``features_dim`` (SB3 builds both heads on one size).
        *args, **kwargs: those of SB3's ``MultiInputActorCriticPolicy`` but
            ``share_features_extractor``, which is ``False``.
    """

    def __init__(self, *args: Any, critic_hidden: tuple[int, ...] = (128, 128), **kwargs: Any):
        self.critic_hidden = tuple(critic_hidden)
        super().__init__(*args, share_features_extractor=False, **kwargs)
        if self.vf_features_extractor.features_dim != self.features_dim:
            raise ValueError(
                f"StateCriticPolicy: critic_hidden {self.critic_hidden} must end in the policy "
                f"extractor's features_dim {self.features_dim}"
            )

    def make_features_extractor(self) -> BaseFeaturesExtractor:
        # SB3 makes the policy's extractor first, then (not shared) the value's.
        if "features_extractor" not in self._modules:
            extractor, kwargs = self.features_extractor_class, self.features_extractor_kwargs
            return ActorExtractor(self.observation_space, extractor, kwargs)
        return CriticStateExtractor(self.observation_space, self.critic_hidden)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.pop("share_features_extractor")
        return {**data, "critic_hidden": self.critic_hidden}


def policy_spec(
    arch: str, ppo: PPOConfig, observation_space: spaces.Space | None = None
) -> tuple[str | type, dict[str, Any]]:
    """SB3 policy (name or class) and ``policy_kwargs`` of an architecture (``cnn``, ``mlp``,
    ``gcn``, ``typed_gcn``).

    Policy and value share the extractor and have separate MLP heads
    (``net_arch=dict(pi=..., vf=...)``), as in the paper. Adam (SB3's default, ``eps=1e-5``)
    takes its multi-tensor step. ``mlp`` on a flat ``Box``
    ``observation_space`` (state vectors) is the same MLP on the vector. With
    ``ppo.critic == "state"`` the policy is :class:`StateCriticPolicy` on the same extractor
    and heads, and ``observation_space`` is :class:`CriticStateVecEnv`'s.
    """
    if ppo.critic == "state":
        keys = list(getattr(observation_space, "spaces", {}))
        if not isinstance(observation_space, spaces.Dict) or CRITIC_STATE not in keys:
            raise ValueError(
                f"critic 'state' needs Dict observations with a {CRITIC_STATE!r} key "
                f"(baselines.representations.CriticStateVecEnv), got "
                f"{type(observation_space).__name__} with keys {keys}"
            )
        own = actor_observation_space(observation_space)
        _, kwargs = policy_spec(arch, dataclasses.replace(ppo, critic="own"), own)
        hidden = tuple([ppo.features_dim] * ppo.gcn_layers)
        return StateCriticPolicy, {**kwargs, "critic_hidden": hidden}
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
    elif arch == "typed_gcn":
        extractor = {
            "features_extractor_class": TypedGCNExtractor,
            "features_extractor_kwargs": {"hidden": hidden, "history": ppo.history},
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
        raise ValueError(f"unknown architecture {arch!r}; allowed: {', '.join(ARCHS)}")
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
    """A PPO model on ``venv`` with the shared hyperparameters, on ``device``.

    The GCN networks' updates compute each minibatch in two halves on two threads (on the
    CPU; :class:`baselines.ppo.SplitUpdatePPO`); the others' are SB3's own. Image
    observations are kept channels-last in the rollout buffer
    (:class:`baselines.image_buffer.ChannelsLastRolloutBuffer`).
    """
    policy, policy_kwargs = policy_spec(arch, ppo, venv.observation_space)
    rollout = venv.num_envs * ppo.n_steps
    # Channels-last images: None+CNN 1.07x-1.13x, Segmentation+CNN 1.08x faster training, the
    # same run bit for bit (docs/benchmarks.md, 2026-12-25).
    images = is_image_space(venv.observation_space)
    model = SplitUpdatePPO(
        policy,
        venv,
        rollout_buffer_class=ChannelsLastRolloutBuffer if images else None,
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
    # Split: Tracklets+GCN 1.29x, TypedGCN 1.25x faster training; MLP 1.04x, State+MLP 1.05x,
    # CNN 1.01x, under the 5 % a fast path must save (docs/benchmarks.md, 2026-12-25).
    model.update_parts = 2 if arch in ("gcn", "typed_gcn") else 1
    return model
