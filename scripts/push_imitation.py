"""Can the baselines' networks represent a good push policy from tracklets? Imitation says.

Run: ``.venv/bin/python scripts/push_imitation.py [--episodes 200] [--epochs 30] [--agents 3]
[--test-episodes 100] [--k K]`` (``--k``: the tracklet graph's nearest objects, default
``PPOConfig.k``).

PPO from tracklets stays at random level on cooperative push N = 3 where PPO from the state
vectors learns (docs/results/paper/README.md). This separates the network from the learning:
the hand-written pusher of ``scripts/push_scripted_policy.py`` (true positions) plays
``--episodes`` training episodes (seeds 0 ..); each agent's tracklet observation
(``push_scripted_policy.make_env``, as the baselines train on) and state vector are
recorded with the pusher's action. The baselines' feature networks (``TrackletGCN``,
``TrackletMLP`` on the tracklets; ``VectorMLP`` on the state vectors; 128 x 128, one linear
action head) are fitted to those actions by cross-entropy (Adam, lr 1e-3, minibatches of 256),
and each fitted policy (its most likely action) then plays ``--test-episodes`` held-out
episodes (seeds 10,000 ..). Printed: each policy's agreement with the pusher's actions on the
training and on the held-out episodes, and its episode reward in the paper's convention, beside
the pusher's and random play's.

If a network imitates the pusher well from tracklets, the representation and the network can
hold a good push policy, and what PPO lacks is finding it.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

import numpy as np
import torch
from gymnasium import spaces
from push_scripted_policy import make_env, pusher_actions
from torch import nn

from baselines.evaluation import paper_reward
from baselines.networks import TrackletGCN, TrackletMLP, VectorMLP
from wrappers import SemanticTrackletWrapper

HELD_OUT_SEED = 10_000

Observation = tuple[np.ndarray, np.ndarray, np.ndarray]  # nodes, mask, state of every agent
Chooser = Callable[[Observation], list[int]]


def observe(env: SemanticTrackletWrapper, obs: dict) -> Observation:
    """Every agent's tracklet nodes and mask, and its state vector."""
    nodes = np.stack([obs[a]["nodes"] for a in env.possible_agents])
    mask = np.stack([obs[a]["mask"] for a in env.possible_agents])
    state = env.unwrapped.core.state_observations()[0]
    return nodes, mask, state


def play(env: SemanticTrackletWrapper, seeds: range, choose: Chooser) -> tuple[list, np.ndarray]:
    """Play one episode per seed with ``choose``; return the (observation, pusher actions)
    pairs of every step and the paper-convention episode rewards."""
    core, n = env.unwrapped.core, len(env.possible_agents)
    radius = core.scenario.agent_radius
    steps, rewards = [], []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        total = 0.0
        while env.agents:
            seen = observe(env, obs)
            steps.append((seen, pusher_actions(core.pos[0], n, radius)))
            obs, reward, *_ = env.step(dict(zip(env.agents, choose(seen), strict=True)))
            total += reward[env.possible_agents[0]]
        rewards.append(paper_reward(total, n))
    return steps, np.array(rewards)


class Imitator(nn.Module):
    """A baselines feature network and a linear head over the 5 actions."""

    def __init__(self, features: nn.Module, inputs: str) -> None:
        super().__init__()
        self.features, self.inputs = features, inputs
        self.head = nn.Linear(features.features_dim, 5)

    def forward(self, nodes: torch.Tensor, mask: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        x = state if self.inputs == "state" else {"nodes": nodes, "mask": mask}
        return self.head(self.features(x))


def tensors(steps: list) -> tuple[torch.Tensor, ...]:
    """Per-agent samples: nodes, mask, state, pusher action."""
    nodes = np.concatenate([s[0][0] for s in steps])
    mask = np.concatenate([s[0][1] for s in steps])
    state = np.concatenate([s[0][2] for s in steps])
    actions = np.concatenate([s[1] for s in steps])
    return tuple(torch.as_tensor(a) for a in (nodes, mask, state, actions))


def fit(model: Imitator, data: tuple[torch.Tensor, ...], epochs: int, seed: int) -> None:
    """Cross-entropy on the pusher's actions."""
    generator = torch.Generator().manual_seed(seed)
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3)
    *inputs, actions = data
    for _ in range(epochs):
        for batch in torch.randperm(len(actions), generator=generator).split(256):
            loss = nn.functional.cross_entropy(model(*(x[batch] for x in inputs)), actions[batch])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()


def agreement(model: Imitator, data: tuple[torch.Tensor, ...]) -> float:
    """The share of samples whose most likely action is the pusher's."""
    with torch.no_grad():
        predicted = model(*data[:3]).argmax(dim=1)
    return float((predicted == data[3]).float().mean())


def greedy(model: Imitator) -> Chooser:
    """The fitted policy's most likely action for each agent."""

    def choose(seen: Observation) -> list[int]:
        with torch.no_grad():
            logits = model(*(torch.as_tensor(x) for x in seen))
        return logits.argmax(dim=1).tolist()

    return choose


def main() -> None:
    """Fit, play and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--epochs", type=int, default=30)
    parser.add_argument("--agents", type=int, default=3)
    parser.add_argument("--test-episodes", type=int, default=100)
    parser.add_argument("--k", type=int, default=None, help="default: PPOConfig.k")
    ns = parser.parse_args()
    torch.manual_seed(0)
    env = make_env(ns.agents, k=ns.k)
    radius = env.unwrapped.core.scenario.agent_radius
    train_seeds = range(ns.episodes)
    test_seeds = range(HELD_OUT_SEED, HELD_OUT_SEED + ns.test_episodes)

    def pusher(seen: Observation) -> list[int]:
        return pusher_actions(env.unwrapped.core.pos[0], ns.agents, radius)

    rng = np.random.default_rng(0)

    def random(seen: Observation) -> list[int]:
        return rng.integers(5, size=ns.agents).tolist()

    train, _ = play(env, train_seeds, pusher)
    test, pusher_reward = play(env, test_seeds, pusher)
    data, held_out = tensors(train), tensors(test)
    node_space = env.observation_space(env.possible_agents[0])
    state_space = spaces.Box(-np.inf, np.inf, data[2].shape[1:], np.float32)
    networks = {
        "Tracklets+GCN": Imitator(TrackletGCN(node_space), "tracklets"),
        "Tracklets+MLP": Imitator(TrackletMLP(node_space), "tracklets"),
        "State+MLP": Imitator(VectorMLP(state_space), "state"),
    }
    print(
        f"cooperative_push_v1 N={ns.agents}, k={env.k}: imitating the scripted pusher "
        f"({len(data[3]):,} agent-steps from {ns.episodes} episodes, {ns.epochs} epochs); "
        f"{ns.test_episodes} held-out episodes"
    )
    print(
        "| policy | action accuracy, training episodes | action accuracy, held-out episodes "
        "| episode reward (paper convention) |"
    )
    print("|---|---:|---:|---:|")
    print(
        f"| scripted pusher | 1.000 | 1.000 "
        f"| {pusher_reward.mean():.1f} ± {pusher_reward.std():.1f} |"
    )
    for name, model in networks.items():
        fit(model, data, ns.epochs, seed=0)
        fitted, accuracy = (agreement(model, d) for d in (data, held_out))
        _, reward = play(env, test_seeds, greedy(model))
        print(
            f"| {name} imitation | {fitted:.3f} | {accuracy:.3f} "
            f"| {reward.mean():.1f} ± {reward.std():.1f} |"
        )
    _, random_reward = play(env, test_seeds, random)
    print(f"| random | | | {random_reward.mean():.1f} ± {random_reward.std():.1f} |")


if __name__ == "__main__":
    main()
