"""Probe: the paper's GCN with its ``W_other`` left at torch's default initialisation.

SB3 initialises every ``nn.Linear`` of the features extractor orthogonally with gain sqrt(2)
(``ActorCriticPolicy.init_weights``), so the paper's ``W_self`` and ``W_other`` start at the
same scale. The first typed-GCN probe (``probe_typed_gcn.py``) kept its per-role ``W_other``
as a plain parameter, which SB3 does not touch: it started at torch's default uniform range,
``1 / sqrt(in_features)``, 0.4x to 0.67x the orthogonal scale, and learned push N = 6; the
same typed layer with every ``W_other`` initialised as SB3 does stayed at random's level on
its first seed (seeds 1 and 2 learned later: push_1m's last section). This
probe asks whether that initial scale, not the matrix per role, is what the paper's layer
lacks: it trains ``python -m baselines.train`` with the paper's layer, its ``W_other`` wrapped
so that SB3's initialisation passes it by (the same draws, the same function).

    python docs/results/push_1m/probe_gcn_default_init.py --task push --agents 6 \
        --repr tracklets --arch gcn --timesteps 10000000 --seed 0 --ppo learning_rate=0.0003 \
        --ppo k=7 --out OUT

A probe for docs/results/push_1m/README.md, not part of the package.
"""

from __future__ import annotations

import sys

import torch
from torch import nn

import baselines.networks
from baselines.train import main


class DefaultInitLinear(nn.Module):
    """A bias-free linear map holding an existing weight; not an ``nn.Linear``, so SB3's
    orthogonal initialisation leaves it as torch initialised it."""

    def __init__(self, weight: nn.Parameter) -> None:
        super().__init__()
        self.weight = weight

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return nn.functional.linear(x, self.weight)


paper_init = baselines.networks.GCNLayer.__init__


def default_init(self: baselines.networks.GCNLayer, in_features: int, out_features: int) -> None:
    """``GCNLayer.__init__``, then its ``W_other`` hidden from SB3's initialisation."""
    paper_init(self, in_features, out_features)
    self.w_other = DefaultInitLinear(self.w_other.weight)


if __name__ == "__main__":
    baselines.networks.GCNLayer.__init__ = default_init
    sys.exit(main(sys.argv[1:]))
