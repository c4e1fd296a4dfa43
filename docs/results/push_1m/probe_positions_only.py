"""Probe: State+MLP on push without the velocities in its state vectors.

Trains ``python -m baselines.train`` with the given arguments, but the ``state`` representation
keeps only the agent's own position and the other entities' relative positions (the
tracklets' information, exactly, without their pixel quantisation): the velocities of the
MPE vector, which tracklets carry only as position differences over frames, are cut out.

    python docs/results/push_1m/probe_positions_only.py --task push --agents 6 --repr state \
        --arch mlp --timesteps 10000000 --seed 0 --ppo learning_rate=0.0003 --out OUT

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


class PositionsOnlyVecEnv(StateVecEnv):
    """The state vectors less their velocities: own position, others' relative positions."""

    def __init__(self, venv: Any) -> None:
        super().__init__(venv)
        entities = venv.core.spec.num_entities
        self.columns = slice(2, 4 + 2 * (entities - 1))
        width = self.columns.stop - self.columns.start
        self.observation_space = spaces.Box(-np.inf, np.inf, (width,), np.float32)

    def reset(self) -> Any:
        return self.venv.reset()[:, self.columns]

    def step_wait(self) -> Any:
        obs, rewards, dones, infos = self.venv.step_wait()
        for info in infos:
            if "terminal_observation" in info:
                info["terminal_observation"] = info["terminal_observation"][self.columns]
        return obs[:, self.columns], rewards, dones, infos


if __name__ == "__main__":
    baselines.envs.StateVecEnv = PositionsOnlyVecEnv
    sys.exit(main(sys.argv[1:]))
