"""Probe: Tracklets+GCN from pixels with the teammates' nodes taken out of each agent's graph.

Trains ``python -m baselines.train`` with the given arguments, but each agent's tracklet graph
(``wrappers.graph.TrackletGraphs.build``) keeps only the nodes that are not a teammate's: its
own node, then its nearest non-team objects; the teammates' nodes become padding (mask 0, all
zeros), which the GCN leaves out of its sums and its pooling. With every object in the graph
(push N = 6: ``--ppo k=7``) each graph is then the agent, the ball and the target.

    python docs/results/push_1m/probe_no_teammate_nodes.py --task push --agents 6 \
        --repr tracklets --arch gcn --timesteps 10000000 --seed 0 --ppo learning_rate=0.0003 \
        --ppo k=7 --out OUT

A probe for docs/results/push_1m/README.md, not part of the package.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from baselines.train import main
from wrappers.graph import TrackletGraphs

every_node_build = TrackletGraphs.build


def no_teammates_build(
    self: TrackletGraphs, state: Any, ego: np.ndarray, height: int, width: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``TrackletGraphs.build``, then the teammates' nodes (nodes 1..K of a team role) padded."""
    nodes, mask, index = every_node_build(self, state, ego, height, width)
    team = np.array([r in self.team_roles for r in self.roles])
    teammate = (index >= 0) & team[state.role[np.maximum(index, 0)]]
    teammate[:, 0] = False
    padded = np.where(teammate[..., None], 0.0, nodes), np.where(teammate, 0.0, mask)
    return *padded, np.where(teammate, -1, index)


if __name__ == "__main__":
    TrackletGraphs.build = no_teammates_build
    sys.exit(main(sys.argv[1:]))
