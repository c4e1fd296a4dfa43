"""The centralised single-agent Gymnasium view of a vmpe task.

One controller sees the shared image and acts for the whole team: the action is
``MultiDiscrete([5] * N)`` (``Box(0, 1, (N, 5))`` with continuous actions) and the reward is the
team reward.
"""

from __future__ import annotations

import importlib
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from vmpe.actions import NUM_ACTIONS, check_continuous, check_discrete
from vmpe.parallel_env import RENDER_MODES, VmpeParallelEnv
from vmpe.registration import TASKS


def task_module(task: Any) -> Any:
    """A task module from its name (``"cooperative_navigation_v1"``) or the module itself."""
    if isinstance(task, str):
        if task not in TASKS:
            raise ValueError(f"unknown vmpe task {task!r}; tasks are {TASKS}")
        return importlib.import_module(f"vmpe.{task}")
    if getattr(task, "__name__", "").removeprefix("vmpe.") in TASKS:
        return task
    raise ValueError(f"unknown vmpe task {task!r}; tasks are {TASKS} (names or modules)")


class CentralisedEnv(gym.Env):
    """A vmpe task as a single-agent ``gymnasium.Env`` controlling the whole team.

    Args:
        task: a task module's name, e.g. ``"cooperative_navigation_v1"``.
        **kwargs: the task's arguments (``N``, ``max_cycles``, ``image_size``, ...).
    """

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": list(RENDER_MODES),
        "render_fps": VmpeParallelEnv.metadata["render_fps"],
    }

    def __init__(self, task: str, **kwargs: Any) -> None:
        self.par_env: VmpeParallelEnv = task_module(task).parallel_env(**kwargs)
        self.metadata = {**self.metadata, "name": self.par_env.metadata["name"]}
        self.render_mode = self.par_env.render_mode
        agents = self.par_env.possible_agents
        self.observation_space = self.par_env.observation_space(agents[0])
        if self.par_env.obs_type == "state":
            single = self.observation_space
            self.observation_space = spaces.Box(
                -np.inf, np.inf, (len(agents), *single.shape), np.float32
            )
        if self.par_env.continuous_actions:
            self.action_space = spaces.Box(0.0, 1.0, (len(agents), NUM_ACTIONS), np.float32)
        else:
            self.action_space = spaces.MultiDiscrete([NUM_ACTIONS] * len(agents))

    def _joint(self, observations: dict[str, Any]) -> np.ndarray:
        if self.par_env.obs_type == "rgb":
            return next(iter(observations.values()))
        return np.stack([observations[a] for a in self.par_env.possible_agents])

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        observations, infos = self.par_env.reset(seed=seed, options=options)
        return self._joint(observations), next(iter(infos.values()))

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        agents = self.par_env.possible_agents
        if self.par_env.continuous_actions:
            arr = check_continuous(action, (len(agents), NUM_ACTIONS), "CentralisedEnv.step")
        else:
            arr = check_discrete(action, (len(agents),), "CentralisedEnv.step")
        observations, rewards, _, truncations, infos = self.par_env.step(
            dict(zip(agents, arr, strict=True))
        )
        return (
            self._joint(observations),
            rewards[agents[0]],
            False,
            truncations[agents[0]],
            infos[agents[0]],
        )

    def render(self) -> np.ndarray | None:
        return self.par_env.render()

    def close(self) -> None:
        self.par_env.close()

    @property
    def palette(self) -> dict[str, tuple[int, int, int]]:
        """The task's palette (see the parallel env)."""
        return self.par_env.palette
