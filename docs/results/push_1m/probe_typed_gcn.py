"""Probe: the paper's GCN with one ``W_other`` per node role (a typed graph convolution).

The paper's layer sums every other node through one matrix, ``A P W_other``. Here each node
sends its message through the matrix of its own role (its role one-hot in the node's most
recent frame: self, teammate, or each non-team role), so a sum over five teammates no longer
shares channels with the ball's and the target's nodes:

    h_i = relu((P_i W_self + sum_{j != i, real} P_j W_other[role(j)]) / (K + 1))

With one role the layer is the paper's. The max-pool, the heads, PPO and everything else are
Tracklets+GCN's. Trains ``python -m baselines.train`` with the given arguments and this network
in place of ``TrackletGCN`` (``--arch gcn``); ``--ppo history=H`` tells it where the roles are.

    python docs/results/push_1m/probe_typed_gcn.py --task push --agents 6 --repr tracklets \
        --arch gcn --timesteps 10000000 --seed 0 --ppo learning_rate=0.0003 --out OUT

A probe for docs/results/push_1m/README.md, not part of the package.
"""

from __future__ import annotations

import itertools
import math
import sys
from collections.abc import Sequence

import torch
from gymnasium import spaces
from torch import nn

import baselines.policies
from baselines.config import PPOConfig
from baselines.extractors import _CoreExtractor
from baselines.networks import tracklet_shape
from baselines.train import main
from wrappers.graph import GEOMETRY

HISTORY = PPOConfig.history


class TypedGCNLayer(nn.Module):
    """``relu((P_i W_self + sum_{j != i} P_j W_other[role(j)]) / (K + 1))`` on real nodes."""

    def __init__(self, in_features: int, out_features: int, roles: int) -> None:
        super().__init__()
        self.w_self = nn.Linear(in_features, out_features, bias=True)
        self.w_other = nn.Parameter(torch.empty(roles, in_features, out_features))
        bound = 1.0 / math.sqrt(in_features)  # nn.Linear's default initialisation range
        nn.init.uniform_(self.w_other, -bound, bound)

    def forward(self, nodes: torch.Tensor, sender: torch.Tensor) -> torch.Tensor:
        """``nodes`` ``(B, n, F)``, ``sender`` ``(B, n, R)``: the role one-hot of each real node
        (zeros on padding) to new nodes ``(B, n, F_out)``."""
        message = torch.einsum("bnf,rfo,bnr->bno", nodes, self.w_other, sender)
        total = message.sum(dim=1, keepdim=True)
        return torch.relu((self.w_self(nodes) + total - message) / nodes.shape[1])


class TypedGCN(nn.Module):
    """``TrackletGCN`` with :class:`TypedGCNLayer`; roles are the first ``roles`` columns.

    Args:
        observation_space: ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``.
        hidden: output size of each graph layer; the last one is ``features_dim``.
        roles: width of the role one-hot at the start of each node (its most recent frame).
    """

    def __init__(self, observation_space: spaces.Dict, hidden: Sequence[int], roles: int) -> None:
        _, size = tracklet_shape("TypedGCN", observation_space)
        super().__init__()
        self.roles = roles
        self.features_dim = hidden[-1]
        self.layers = nn.ModuleList(
            TypedGCNLayer(a, b, roles) for a, b in itertools.pairwise((size, *hidden))
        )

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        real = observations["mask"][..., None] > 0.5
        weight = real.to(observations["nodes"].dtype)
        nodes = observations["nodes"] * weight
        sender = nodes[..., : self.roles]
        for layer in self.layers:
            nodes = layer(nodes, sender)
        pooled = nodes.masked_fill(~real, float("-inf")).amax(dim=1)
        return torch.where(real.any(dim=1), pooled, torch.zeros_like(pooled))


class TypedGCNExtractor(_CoreExtractor):
    """``GCNExtractor`` on :class:`TypedGCN`; the roles' width from ``HISTORY`` frames."""

    def __init__(self, observation_space: spaces.Dict, hidden: Sequence[int] = (128, 128)) -> None:
        _, size = tracklet_shape("TypedGCNExtractor", observation_space)
        roles = size // HISTORY - len(GEOMETRY)
        super().__init__(observation_space, TypedGCN(observation_space, list(hidden), roles))


def history_of(argv: list[str]) -> int:
    """The ``--ppo history=H`` among ``argv``, else ``PPOConfig``'s default."""
    for flag, value in itertools.pairwise(argv):
        if flag == "--ppo" and value.startswith("history="):
            return int(value.split("=", 1)[1])
    return PPOConfig.history


if __name__ == "__main__":
    HISTORY = history_of(sys.argv[1:])
    baselines.policies.GCNExtractor = TypedGCNExtractor
    sys.exit(main(sys.argv[1:]))
