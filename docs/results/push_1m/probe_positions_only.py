"""Probe: State+MLP on push without the velocities in its state vectors.

Trains ``python -m baselines.train`` with the given arguments, but the ``state`` representation
keeps only the agent's own position and the other entities' relative positions (the
tracklets' information, exactly, without their pixel quantisation): the velocities of the
MPE vector, which tracklets carry only as position differences over frames, are cut out.
With ``--nearest-first`` the other entities come as the tracklets' nodes do, nearest first,
each with its role one-hot (teammate, then the task's other roles in entity order) before
its relative position, instead of in a fixed order. ``--scale X`` multiplies the positions
by X (0.4167 = 0.5 / 1.2 gives the tracklets' units: pixel coordinates in [-1, 1] over the
camera's 2.4-wide view, offsets halved).

    python docs/results/push_1m/probe_positions_only.py [--nearest-first] --task push \
        --agents 6 --repr state --arch mlp --timesteps 10000000 --seed 0 \
        --ppo learning_rate=0.0003 --out OUT

A probe for docs/results/push_1m/README.md, not part of the package.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
from gymnasium import spaces

import baselines.envs
from baselines.representations import StateVecEnv
from baselines.train import main

NEAREST_FIRST = False
SCALE = 1.0


def pop_flag(argv: list[str], flag: str) -> bool:
    """Whether ``flag`` is in ``argv``, removing it (the probes' own options)."""
    if flag not in argv:
        return False
    argv.remove(flag)
    return True


class MappedStateVecEnv(StateVecEnv):
    """The state vectors through ``_convert``, terminal observations included (the probes'
    shared plumbing)."""

    def _convert(self, obs: np.ndarray) -> Any:
        raise NotImplementedError

    def reset(self) -> Any:
        return self._convert(self.venv.reset())

    def step_wait(self) -> Any:
        obs, rewards, dones, infos = self.venv.step_wait()
        for info in infos:
            if "terminal_observation" in info:
                info["terminal_observation"] = self._convert(info["terminal_observation"])
        return self._convert(obs), rewards, dones, infos


class PositionsOnlyVecEnv(MappedStateVecEnv):
    """The state vectors less their velocities: own position, others' relative positions
    (nearest first, with role one-hots, where ``NEAREST_FIRST``)."""

    def __init__(self, venv: Any) -> None:
        super().__init__(venv)
        spec, n = venv.core.spec, venv.num_agents
        others = spec.num_entities - 1
        self.columns = slice(2, 4 + 2 * others)
        # Roles of agent i's other entities, in the state vector's order: teammates, then the
        # non-agent entities (push: ball, target), each its own role.
        roles = [0] * (n - 1) + list(range(1, others - n + 2))
        self.roles = np.eye(max(roles) + 1, dtype=np.float32)[roles]
        width = 2 + others * (self.roles.shape[1] + 2) if NEAREST_FIRST else 2 + 2 * others
        self.observation_space = spaces.Box(-np.inf, np.inf, (width,), np.float32)

    def _convert(self, obs: np.ndarray) -> np.ndarray:
        obs = obs[..., self.columns] * np.float32(SCALE)
        if not NEAREST_FIRST:
            return obs
        own, rel = obs[..., :2], obs[..., 2:].reshape(*obs.shape[:-1], -1, 2)
        order = np.argsort(np.linalg.norm(rel, axis=-1), axis=-1, kind="stable")
        rel = np.take_along_axis(rel, order[..., None], axis=-2)
        roles = self.roles[order]
        nodes = np.concatenate([roles, rel], axis=-1).reshape(*obs.shape[:-1], -1)
        return np.concatenate([own, nodes], axis=-1).astype(np.float32)


if __name__ == "__main__":
    argv = sys.argv[1:]
    NEAREST_FIRST = pop_flag(argv, "--nearest-first")
    if "--scale" in argv:
        at = argv.index("--scale")
        SCALE = float(argv[at + 1])
        del argv[at : at + 2]
    baselines.envs.StateVecEnv = PositionsOnlyVecEnv
    sys.exit(main(argv))
