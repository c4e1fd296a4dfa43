"""The pieces of the RLlib engine that import Ray: the env, the RLModule and the PPO settings.

Imported only by ``baselines.rllib_engine`` once it has checked that Ray is installed (the
extra ``rllib``), and by Ray's own processes.

- :class:`VmpeArenasEnv`: ``make_vmpe_vec_env`` (the SB3 engine's observations, exactly) as one
  RLlib ``MultiAgentEnv`` whose agents are every (arena, agent) slot, so the batched physics,
  rendering and perception stay batched. Rewards go through SB3's ``VecNormalize`` when
  ``PPOConfig.normalize_reward`` is on, as in the SB3 engine.
- :class:`SharedPPOModule`: the network of ``baselines.networks`` (shared by policy and value,
  as SB3's extractor is) with SB3's separate tanh MLP heads and SB3's orthogonal init.
- :func:`rllib_config`: ``PPOConfig`` mapped to RLlib's PPO (docs/rllib.md lists what matches).
- :class:`ModulePolicy`: an RLModule with SB3's ``predict``, so ``baselines.evaluation`` and
  ``baselines.gif`` evaluate it with the code that evaluates SB3 models.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from ray.rllib.algorithms.ppo import PPOConfig as RLlibPPOConfig
from ray.rllib.algorithms.ppo.torch.ppo_torch_learner import PPOTorchLearner
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.apis import ValueFunctionAPI
from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
from ray.rllib.core.rl_module.rl_module import RLModuleSpec
from ray.rllib.core.rl_module.torch import TorchRLModule
from ray.rllib.env.multi_agent_env import MultiAgentEnv
from stable_baselines3.common.vec_env import VecEnv, VecNormalize
from torch import nn

from baselines.config import PPOConfig, TrainArgs
from baselines.envs import make_vmpe_vec_env
from baselines.networks import features_network

POLICY = "shared"
"""The one policy every agent of every arena is mapped to (parameter sharing)."""


def arenas_per_runner(args: TrainArgs) -> int:
    """Arenas of each sampling env: ``num_arenas`` split over the env runners (rounded up), so
    that a rollout of all runners is ``num_arenas`` arenas, as in the SB3 engine."""
    return max(1, math.ceil(args.ppo.num_arenas / max(1, args.num_env_runners)))


class VmpeArenasEnv(MultiAgentEnv):
    """``arenas`` arenas of a vmpe task as one multi-agent env of ``arenas * N`` agents.

    Agent ``"{b}.{agent}"`` is agent ``agent`` of arena ``b``; the observations are those of
    ``baselines.envs.make_vmpe_vec_env`` (slot ``b * N + i``). All arenas end their episodes
    together (a fixed episode length: a truncation, so PPO bootstraps). The wrapped vector env
    resets itself when episodes end; the episode's last observations are returned then, and the
    next :meth:`reset` without a seed hands out the new episodes' first ones.

    ``env_steps`` counts the steps taken (which Ray nodes sampled: ``sampling_nodes``).

    Args:
        config: ``{"args": to_dict(TrainArgs), "arenas": int}`` (RLlib's ``env_config``).
    """

    def __init__(self, config: dict[str, Any]) -> None:
        from baselines.config import from_dict

        super().__init__()
        args = from_dict(config["args"])
        self.num_arenas = int(config["arenas"])
        self.n = args.agents
        base = make_vmpe_vec_env(num_arenas=self.num_arenas, **args.env_kwargs())
        self.venv: VecEnv = base
        if args.ppo.normalize_reward:
            self.venv = VecNormalize(base, norm_obs=False, norm_reward=True, gamma=args.ppo.gamma)
        names = [f"{b}.{agent}" for b in range(self.num_arenas) for agent in base.possible_agents]
        self.agents = self.possible_agents = names
        self.observation_spaces = dict.fromkeys(names, base.observation_space)
        self.action_spaces = dict.fromkeys(names, base.action_space)
        self._next: dict[str, Any] | None = None
        self.env_steps = 0

    def _per_agent(self, obs: Any) -> dict[str, Any]:
        if isinstance(obs, dict):
            return {a: {k: v[s] for k, v in obs.items()} for s, a in enumerate(self.agents)}
        return dict(zip(self.agents, obs, strict=True))

    def reset(
        self, *, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        if seed is not None or self._next is None:
            self.venv.seed(seed)
            self._next = self._per_agent(self.venv.reset())
        obs, self._next = self._next, None
        return obs, {}

    def step(self, action_dict: dict[str, Any]) -> tuple[dict[str, Any], ...]:
        actions = np.array([action_dict[a] for a in self.agents])
        obs, rewards, dones, infos = self.venv.step(actions)
        self.env_steps += 1
        reward = {a: float(r) for a, r in zip(self.agents, rewards, strict=True)}
        done = bool(dones.all())
        if done:
            self._next = self._per_agent(obs)
            last = [info["terminal_observation"] for info in infos]
            if isinstance(last[0], dict):
                out = {a: last[s] for s, a in enumerate(self.agents)}
            else:
                out = dict(zip(self.agents, last, strict=True))
        else:
            out = self._per_agent(obs)
        flags = dict.fromkeys(self.agents, done)
        return out, reward, {"__all__": False}, {**flags, "__all__": done}, {}


def _tanh_mlp(width: int, hidden: tuple[int, ...]) -> tuple[nn.Sequential, int]:
    layers: list[nn.Module] = []
    for h in hidden:
        layers += [nn.Linear(width, h), nn.Tanh()]
        width = h
    return nn.Sequential(*layers), width


def _orthogonal(module: nn.Module, gain: float) -> None:
    """SB3's ``ActorCriticPolicy.init_weights``: orthogonal weights, zero biases."""
    for m in module.modules():
        if isinstance(m, nn.Linear | nn.Conv2d):
            nn.init.orthogonal_(m.weight, gain=gain)
            if m.bias is not None:
                m.bias.data.fill_(0.0)


class SharedPPOModule(TorchRLModule, ValueFunctionAPI):
    """Actor-critic over one network of ``baselines.networks``, as SB3's policy builds it.

    The network (``arch`` on the observation space) is shared by two heads, each a tanh MLP
    (``pi_layers``, ``vf_layers``) and a linear output, initialised like SB3 (orthogonal,
    gains sqrt(2) for the network and the MLPs, 0.01 for the action logits, 1 for the value).
    uint8 images are scaled to ``[0, 1]`` as SB3 does.

    ``model_config``: ``arch``, ``features_dim``, ``gcn_layers``, ``history``, ``pi_layers``,
    ``vf_layers`` (the run's ``PPOConfig``).
    """

    def setup(self) -> None:
        cfg = self.model_config
        space = self.observation_space
        self.scale_images = isinstance(space, spaces.Box) and space.dtype == np.uint8
        self.features = features_network(
            cfg["arch"],
            space,
            int(cfg["features_dim"]),
            int(cfg["gcn_layers"]),
            int(cfg.get("history", PPOConfig.history)),  # checkpoints before typed_gcn lack it
        )
        width = self.features.features_dim
        self.pi, pi_width = _tanh_mlp(width, tuple(cfg["pi_layers"]))
        self.vf, vf_width = _tanh_mlp(width, tuple(cfg["vf_layers"]))
        self.logits = nn.Linear(pi_width, int(self.action_space.n))
        self.value = nn.Linear(vf_width, 1)
        for module, gain in (
            (self.features, math.sqrt(2)),
            (self.pi, math.sqrt(2)),
            (self.vf, math.sqrt(2)),
            (self.logits, 0.01),
            (self.value, 1.0),
        ):
            _orthogonal(module, gain)

    def embed(self, obs: Any) -> torch.Tensor:
        """The shared network's features of a batch of observations."""
        if self.scale_images:
            obs = obs.float() / 255.0
        return self.features(obs)

    def _forward(self, batch: dict[str, Any], **kwargs: Any) -> dict[str, Any]:
        return {Columns.ACTION_DIST_INPUTS: self.logits(self.pi(self.embed(batch[Columns.OBS])))}

    def _forward_train(self, batch: dict[str, Any], **kwargs: Any) -> dict[str, Any]:
        features = self.embed(batch[Columns.OBS])
        return {
            Columns.ACTION_DIST_INPUTS: self.logits(self.pi(features)),
            Columns.EMBEDDINGS: features,
        }

    def compute_values(
        self, batch: dict[str, Any], embeddings: torch.Tensor | None = None
    ) -> torch.Tensor:
        if embeddings is None:
            embeddings = self.embed(batch[Columns.OBS])
        return self.value(self.vf(embeddings)).squeeze(-1)


class SB3AdamLearner(PPOTorchLearner):
    """RLlib's PPO learner with SB3's optimiser: Adam with ``eps=1e-5`` (torch's default, and
    RLlib's, is 1e-8)."""

    def configure_optimizers_for_module(self, module_id: str, config: Any = None) -> None:
        params = self.get_parameters(self._module[module_id])
        self.register_optimizer(
            module_id=module_id,
            optimizer=torch.optim.Adam(params, eps=1e-5),
            params=params,
            lr_or_lr_schedule=config.lr,
        )


def module_spec(
    args: TrainArgs,
    observation_space: spaces.Space | None = None,
    action_space: spaces.Space | None = None,
) -> RLModuleSpec:
    """The shared policy's module spec (RLlib takes the spaces from the env unless given)."""
    ppo = args.ppo
    return RLModuleSpec(
        module_class=SharedPPOModule,
        observation_space=observation_space,
        action_space=action_space,
        model_config={
            "arch": args.arch,
            "features_dim": ppo.features_dim,
            "gcn_layers": ppo.gcn_layers,
            "history": ppo.history,
            "pi_layers": list(ppo.pi_layers),
            "vf_layers": list(ppo.vf_layers),
        },
    )


def rllib_config(args: TrainArgs, env_config: dict[str, Any]) -> RLlibPPOConfig:
    """RLlib's PPO with the run's ``PPOConfig`` (what matches SB3's and what cannot:
    docs/rllib.md). One rollout is ``num_arenas * N * n_steps`` agent-steps, as in SB3."""
    ppo = args.ppo
    rollout = args.rollout_steps
    return (
        RLlibPPOConfig()
        .environment(env=VmpeArenasEnv, env_config=env_config, disable_env_checking=True)
        .framework("torch")
        .env_runners(
            num_env_runners=args.num_env_runners,
            num_envs_per_env_runner=1,
            # In agent-steps (count_steps_by): n_steps env-steps of this runner's arenas.
            rollout_fragment_length=ppo.n_steps * env_config["arenas"] * args.agents,
            num_cpus_per_env_runner=1,
            batch_mode="truncate_episodes",
        )
        .learners(num_learners=0)
        .multi_agent(
            policies={POLICY},
            policy_mapping_fn=_to_shared,
            count_steps_by="agent_steps",
        )
        .rl_module(rl_module_spec=MultiRLModuleSpec(rl_module_specs={POLICY: module_spec(args)}))
        .training(
            lr=ppo.learning_rate,
            gamma=ppo.gamma,
            lambda_=ppo.gae_lambda,
            clip_param=ppo.clip_range,
            entropy_coeff=ppo.ent_coef,
            vf_loss_coeff=ppo.vf_coef,
            grad_clip=ppo.max_grad_norm,
            grad_clip_by="global_norm",
            num_epochs=ppo.n_epochs,
            train_batch_size_per_learner=rollout,
            minibatch_size=minibatch_size(args),
            shuffle_batch_per_epoch=True,
            use_kl_loss=False,
            kl_coeff=0.0,
            vf_clip_param=float("inf"),
            use_gae=True,
            learner_class=SB3AdamLearner,
        )
        .debugging(seed=args.seed, log_level="ERROR")
        .reporting(metrics_num_episodes_for_smoothing=1)
    )


def minibatch_size(args: TrainArgs) -> int:
    """RLlib's minibatch size for ``PPOConfig.minibatches`` minibatches per epoch, as in SB3.

    RLlib's train batch also holds one artificial step per agent and episode piece (the
    value bootstrap, masked out of the loss), and its minibatches cycle through the batch until
    they have covered it: sized on the rollout alone, an epoch would take one minibatch more.
    """
    pieces = args.ppo.num_arenas * args.agents * math.ceil(args.ppo.n_steps / args.episode_steps)
    return max(1, math.ceil((args.rollout_steps + pieces) / args.ppo.minibatches))


def _to_shared(agent_id: Any, episode: Any = None, **kwargs: Any) -> str:
    return POLICY


def sampling_nodes(algo: Any) -> dict[str, int]:
    """Agent-steps sampled on each Ray node (by node id) by ``algo``'s env runners so far."""
    import ray

    def report(runner: Any) -> tuple[str, int]:
        env = runner.env.envs[0].unwrapped
        return ray.get_runtime_context().get_node_id(), env.env_steps * env.num_arenas * env.n

    if algo.config.num_env_runners:
        reports = algo.env_runner_group.foreach_env_runner(report, local_env_runner=False)
    else:
        reports = [report(algo.env_runner)]
    nodes: dict[str, int] = {}
    for node, steps in reports:
        nodes[node] = nodes.get(node, 0) + steps
    return nodes


class ModulePolicy:
    """An RLModule with the ``predict``/``device`` of an SB3 model (``baselines.evaluation``).

    Sampled actions draw from torch's global generator, so ``evaluation.sampling_seed`` makes
    them reproducible as it does for SB3 models.
    """

    def __init__(self, module: SharedPPOModule, config: dict[str, Any] | None = None) -> None:
        self.module = module
        self.device = torch.device("cpu")
        self.observation_space = module.observation_space
        self.action_space = module.action_space
        self.baselines_config = config  # the run's to_dict(TrainArgs), as SB3 models carry it

    def follow(self, algo: Any) -> ModulePolicy:
        """Take the weights that ``algo``'s learner has now; return self."""
        self.module.set_state(algo.learner_group.get_weights([POLICY])[POLICY])
        return self

    def predict(self, obs: Any, deterministic: bool = True) -> tuple[np.ndarray, None]:
        if isinstance(obs, dict):
            batch: Any = {k: torch.as_tensor(v) for k, v in obs.items()}
        else:
            batch = torch.as_tensor(obs)
        with torch.no_grad():
            logits = self.module.forward_inference({Columns.OBS: batch})[Columns.ACTION_DIST_INPUTS]
            if deterministic:
                actions = logits.argmax(dim=-1)
            else:
                actions = torch.distributions.Categorical(logits=logits).sample()
        return actions.numpy(), None
