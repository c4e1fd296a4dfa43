"""Probe: Tracklets+MLP with its nodes in a fixed role order instead of nearest first.

Trains ``python -m baselines.train`` with the given arguments, but each agent's tracklet graph
(``wrappers.graph.TrackletGraphs.build``) keeps the same nodes (its own, then its K nearest)
and orders the K by role, the team's first, then the task's other roles in the detector's
order, nearest first within a role; padding stays last. With every object in the graph (push
N = 6: ``--ppo k=7``) the ball's and the target's nodes then always have the same rows, as in
the state vectors. The GCN is invariant to the order; the MLP is not.

    python docs/results/push_1m/probe_role_order.py --task push --agents 6 --repr tracklets \
        --arch mlp --timesteps 10000000 --seed 0 --ppo learning_rate=0.0003 --ppo k=7 --out OUT

A probe for docs/results/push_1m/README.md, not part of the package.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from baselines.train import main
from wrappers.graph import TrackletGraphs

nearest_first_build = TrackletGraphs.build


def role_order_build(
    self: TrackletGraphs, state: Any, ego: np.ndarray, height: int, width: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``TrackletGraphs.build``, then nodes 1..K sorted by role rank (stable: nearest first
    within a role; padding last)."""
    nodes, mask, index = nearest_first_build(self, state, ego, height, width)
    rank = np.array(
        [0 if r in self.team_roles else 1 + self.other_roles.index(r) for r in self.roles]
    )
    tail = index[:, 1:]
    key = np.where(tail >= 0, rank[state.role[np.maximum(tail, 0)]], 1 << 20)
    order = np.argsort(key, axis=1, kind="stable") + 1
    rows = np.concatenate([np.zeros((len(order), 1), np.int64), order], axis=1)
    take = np.take_along_axis
    return (
        take(nodes, rows[..., None], axis=1),
        take(mask, rows, axis=1),
        take(index, rows, axis=1),
    )


if __name__ == "__main__":
    TrackletGraphs.build = role_order_build
    sys.exit(main(sys.argv[1:]))
