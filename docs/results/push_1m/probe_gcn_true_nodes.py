"""Probe: the paper's GCN (or the tracklet MLP) on graph nodes made from the true positions.

Trains ``python -m baselines.train --repr state`` with the given arguments, but each agent's
state vector becomes a tracklet-style graph: its own node first, then one node for every other
entity (push N = 6: five teammates, the ball, the target; all of them, so K = 7), each node
``[role one-hot (self, teammate, ball, target), x, y, dx, dy]`` with ``x, y`` the entity's
position and ``dx, dy`` its offset from the agent, exact (no pixels, no tracker, one frame).
``--arch mlp`` on it is Tracklets+MLP's network on these nodes in the state vector's fixed order
(teammates, ball, target); ``--gcn`` gives Tracklets+GCN's network, which no order can reach.
``--without-teammates`` keeps three nodes per graph: the agent's own, the ball's and the
target's.

    python docs/results/push_1m/probe_gcn_true_nodes.py --gcn --task push --agents 6 \
        --repr state --arch mlp --timesteps 10000000 --seed 0 --ppo learning_rate=0.0003 \
        --out OUT

A probe for docs/results/push_1m/README.md, not part of the package.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
from gymnasium import spaces
from probe_positions_only import MappedStateVecEnv, pop_flag  # this folder: run as a script

import baselines.envs
import baselines.policies
from baselines.train import main

GCN = False
TEAMMATES = True
spec_of = baselines.policies.policy_spec


class TrueNodesVecEnv(MappedStateVecEnv):
    """The state vectors as ``Dict(nodes=(E, 8), mask=(E,))``, every entity a node."""

    def __init__(self, venv: Any) -> None:
        super().__init__(venv)
        spec, n = venv.core.spec, venv.num_agents
        self.others = spec.num_entities - 1
        # Roles of the nodes: self, then agent i's others in the state vector's order
        # (teammates, then each non-agent entity its own role).
        roles = [0] + [1] * (n - 1) + list(range(2, self.others - n + 3))
        self.roles = np.eye(max(roles) + 1, dtype=np.float32)[roles]
        # The nodes kept: all, or the agent's own, the ball's and the target's.
        self.rows = list(range(self.others + 1)) if TEAMMATES else [0, n, n + 1]
        rows, width = len(self.rows), self.roles.shape[1] + 4
        self.observation_space = spaces.Dict(
            {
                "nodes": spaces.Box(-np.inf, np.inf, (rows, width), np.float32),
                "mask": spaces.Box(0.0, 1.0, (rows,), np.float32),
            }
        )

    def _convert(self, obs: np.ndarray) -> dict[str, np.ndarray]:
        own = obs[..., None, 2:4]
        rel = obs[..., 4 : 4 + 2 * self.others].reshape(*obs.shape[:-1], self.others, 2)
        offsets = np.concatenate([np.zeros_like(own), rel], axis=-2)
        roles = np.broadcast_to(self.roles, (*obs.shape[:-1], *self.roles.shape))
        nodes = np.concatenate([roles, own + offsets, offsets], axis=-1).astype(np.float32)
        nodes = nodes[..., self.rows, :]
        return {"nodes": nodes, "mask": np.ones(nodes.shape[:-1], np.float32)}


def true_nodes_spec(arch: str, ppo: Any, observation_space: Any = None) -> Any:
    """``policy_spec`` with ``mlp`` read as ``gcn`` where ``GCN``."""
    return spec_of("gcn" if GCN and arch == "mlp" else arch, ppo, observation_space)


if __name__ == "__main__":
    argv = sys.argv[1:]
    GCN = pop_flag(argv, "--gcn")
    TEAMMATES = not pop_flag(argv, "--without-teammates")
    baselines.envs.StateVecEnv = TrueNodesVecEnv
    baselines.policies.policy_spec = true_nodes_spec
    sys.exit(main(argv))
