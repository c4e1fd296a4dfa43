"""Probe: how fast can each network learn the push behaviour by supervised cloning?

On push (N = 6 by default), a behaviour policy that mixes the scripted pusher of
``scripts/push_scripted_policy.py`` and uniformly random actions plays episodes; each agent's
state becomes the graph nodes of ``probe_gcn_true_nodes.py`` (every entity a node, exact
positions, one frame), labelled with the scripted pusher's action for that agent. Four
networks with the baselines' sizes (extractor 128, 128; head 64, 64; Adam, learning rate 3e-4,
minibatches of 600) learn to predict the label: Tracklets+GCN's network on the nodes, the same
GCN with one ``W_other`` per node role (``probe_typed_gcn.py``),
Tracklets+MLP's on the nodes in the state vector's fixed order (teammates, ball, target), and
Tracklets+MLP's on the nodes nearest first. Printed: held-out accuracy after each number of
updates. It says whether a network can represent the pushing policy and how many updates
learning it costs, apart from reinforcement learning.

    python docs/results/push_1m/probe_cloning.py [--agents 6] [--updates 8000] [--seed 0] \
        [--without-teammates]

``--without-teammates`` keeps three nodes per graph: the agent's own, the ball's and the target's.

A probe for docs/results/push_1m/README.md, not part of the package.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import torch
from gymnasium import spaces
from torch import nn

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "scripts"))

from probe_gcn_true_nodes import TrueNodesVecEnv
from probe_typed_gcn import TypedGCN
from push_scripted_policy import pusher_actions

from baselines.envs import make_vmpe_vec_env
from baselines.networks import TrackletGCN, TrackletMLP, relu_mlp
from vmpe.scenario import preset


def collect(agents: int, arenas: int, episodes: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes ``(S, E, 8)`` and the scripted pusher's action ``(S,)`` of every agent-step."""
    venv = TrueNodesVecEnv(make_vmpe_vec_env("push", arenas, representation="state", N=agents))
    radius = preset(agents, 0.06, 0.04)  # the push scenario's agent radius
    rng = np.random.default_rng(seed)
    venv.seed(seed)
    obs = venv.reset()
    xs, ys = [], []
    for _ in range(episodes * 50):
        nodes = obs["nodes"]
        own, ball, target = nodes[:, 0, 4:6], nodes[:, agents, 4:6], nodes[:, agents + 1, 4:6]
        labels = np.array(
            [
                pusher_actions(np.stack([o, b, t]), 1, radius)[0]
                for o, b, t in zip(own, ball, target, strict=True)
            ]
        )
        xs.append(nodes)
        ys.append(labels)
        scripted = rng.random(len(labels)) < 0.5
        actions = np.where(scripted, labels, rng.integers(0, 5, len(labels)))
        obs, _, _, _ = venv.step(actions)
    venv.close()
    return np.concatenate(xs), np.concatenate(ys)


def nearest_first(nodes: np.ndarray) -> np.ndarray:
    """The nodes after the own one, sorted by distance (the tracklet graph's order)."""
    order = np.argsort(np.linalg.norm(nodes[:, 1:, 6:8], axis=-1), axis=1, kind="stable") + 1
    rows = np.concatenate([np.zeros((len(nodes), 1), np.int64), order], axis=1)
    return np.take_along_axis(nodes, rows[..., None], axis=1)


class Classifier(nn.Module):
    """Extractor, the policy head's MLP and the action logits, as the baselines' policy."""

    def __init__(self, extractor: nn.Module) -> None:
        super().__init__()
        self.extractor = extractor
        self.head = nn.Sequential(relu_mlp(extractor.features_dim, (64, 64)), nn.Linear(64, 5))

    def forward(self, nodes: torch.Tensor) -> torch.Tensor:
        mask = torch.ones(nodes.shape[:2])
        return self.head(self.extractor({"nodes": nodes, "mask": mask}))


def train(
    name: str,
    model: nn.Module,
    data: tuple[np.ndarray, ...],
    updates: int,
    marks: list[int],
    seed: int,
) -> None:
    """Adam on cross-entropy; prints held-out accuracy at each of ``marks``."""
    x, y, xt, yt = (torch.as_tensor(a) for a in data)
    opt = torch.optim.Adam(model.parameters(), lr=3e-4, eps=1e-5)
    gen = torch.Generator().manual_seed(seed)
    start, row = time.perf_counter(), [name]
    for u in range(1, updates + 1):
        idx = torch.randint(0, len(x), (600,), generator=gen)
        loss = nn.functional.cross_entropy(model(x[idx]), y[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
        if u in marks:
            with torch.no_grad():
                acc = (model(xt).argmax(1) == yt).float().mean().item()
            row.append(f"{acc:.3f}")
    print(f"| {' | '.join(row)} | {time.perf_counter() - start:.0f} |", flush=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--agents", type=int, default=6)
    p.add_argument("--updates", type=int, default=8000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--without-teammates", action="store_true")
    a = p.parse_args()
    torch.set_num_threads(1)
    x, y = collect(a.agents, 32, 24, a.seed)
    xt, yt = collect(a.agents, 32, 4, a.seed + 1)
    if a.without_teammates:
        x, xt = x[:, [0, a.agents, a.agents + 1]], xt[:, [0, a.agents, a.agents + 1]]
    space = spaces.Dict(
        {
            "nodes": spaces.Box(-np.inf, np.inf, x.shape[1:], np.float32),
            "mask": spaces.Box(0.0, 1.0, x.shape[1:2], np.float32),
        }
    )
    roles = x.shape[2] - 4  # each node is [role one-hot, x, y, dx, dy]
    marks = sorted({m for m in (250, 500, 1000, 2000, 4000, 8000, 16000) if m <= a.updates})
    counts = np.bincount(yt, minlength=5) / len(yt)
    nodes = "self, ball and target nodes" if a.without_teammates else "every entity a node"
    print(f"push N={a.agents}, {nodes}: {len(x)} training and {len(xt)} held-out agent-steps")
    print(f"held-out label shares {np.round(counts, 3).tolist()}; majority {counts.max():.3f}")
    print(f"| network | {' | '.join(f'{m} updates' for m in marks)} | s |")
    print(f"|---|{'---:|' * len(marks)}---:|")
    for name, make, order in (
        ("Tracklets+GCN's network", lambda: TrackletGCN(space, (128, 128)), lambda n: n),
        (
            "the GCN with one W_other per role",
            lambda: TypedGCN(space, (128, 128), roles),
            lambda n: n,
        ),
        ("Tracklets+MLP's, fixed order", lambda: TrackletMLP(space, (128, 128)), lambda n: n),
        ("Tracklets+MLP's, nearest first", lambda: TrackletMLP(space, (128, 128)), nearest_first),
    ):
        torch.manual_seed(a.seed)
        data = (order(x), y, order(xt), yt)
        train(name, Classifier(make()), data, a.updates, marks, a.seed)


if __name__ == "__main__":
    main()
