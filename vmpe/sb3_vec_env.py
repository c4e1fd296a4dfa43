"""A stable-baselines3 ``VecEnv`` over a batch of vmpe envs: one slot per (env, agent) pair.

All agents of all envs share one SB3 policy (parameter sharing). Slots are env-major:
slot ``b * N + i`` is agent ``agent_i`` of env ``b``. Every slot of an env sees that env's image,
and every slot gets the env's team reward.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from vmpe.actions import NUM_ACTIONS, check_continuous, check_discrete
from vmpe.core import BatchedCore
from vmpe.gym_env import task_module
from vmpe.parallel_env import (
    agent_action_space,
    agent_observation_space,
    check_common_args,
    make_scenario,
)
from vmpe.viewer import Viewer

try:
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv
except ImportError as _err:  # pragma: no cover - depends on the install
    raise ImportError(
        "vmpe.vector_env needs stable-baselines3: install torch first (its CPU build where "
        'there is no GPU, see the README), then pip install "vmpe[baselines]"'
    ) from _err


class VmpeVecEnv(VecEnv):
    """``num_envs`` envs of one task stepped together by the batched core.

    SB3's ``num_envs`` here is the number of slots, ``num_envs * N``; the number of arenas is
    ``num_arenas``. Observations keep the single env's layout: ``(slots, H, W, 3)`` uint8 images,
    channel-last, which SB3's ``CnnPolicy`` accepts as is (SB3 wraps the env in
    ``VecTransposeImage`` itself), or ``(slots, D)`` float32 with ``obs_type="state"``.
    Episodes end for all slots of an env together; the env then resets itself and the slot's
    info carries ``terminal_observation``, ``TimeLimit.truncated`` and ``terminal_state`` (the
    slot's state vector at the episode's end, as :meth:`state_observations` gave it before the
    reset; what a centralised critic bootstraps from).

    Seeding follows SB3: ``seed(s)`` makes the next ``reset()`` seed arena ``b`` with ``s + b``,
    so arena ``b`` replays exactly a single ``parallel_env`` reset with ``seed=s + b``.
    """

    def __init__(
        self,
        task: Any,
        num_envs: int,
        *,
        N: int = 3,
        max_cycles: int | None = None,
        continuous_actions: bool = False,
        obs_type: str = "rgb",
        image_size: int | tuple[int, int] = 84,
        render_mode: str | None = None,
        **task_kwargs: Any,
    ) -> None:
        module = task_module(task)
        who = "vmpe.vector_env"
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise ValueError(f"{who}: num_envs must be a positive int, got {num_envs!r}")
        if num_envs < 1:
            raise ValueError(f"{who}: num_envs must be a positive int, got {num_envs!r}")
        check_common_args(who, max_cycles, obs_type, render_mode, continuous_actions)
        scenario = make_scenario(who, module.parallel_env.scenario_cls, N, task_kwargs)
        self.core = BatchedCore(scenario, int(num_envs), image_size)
        self.task = module.__name__.removeprefix("vmpe.")
        self.num_arenas = int(num_envs)
        self.num_agents = self.core.num_agents
        self.possible_agents = list(self.core.agent_names)
        self.max_cycles = scenario.episode_steps if max_cycles is None else int(max_cycles)
        self.continuous_actions = bool(continuous_actions)
        self.obs_type = obs_type
        self.render_mode = render_mode
        height, width = self.core.camera.height, self.core.camera.width
        obs_space = agent_observation_space(self.core, obs_type)
        act_space = agent_action_space(self.continuous_actions)
        self._images = np.empty((self.num_arenas, height, width, 3), np.uint8)
        self._actions: np.ndarray | None = None
        self._needs_reset = True
        self._viewer: Viewer | None = None
        super().__init__(self.num_arenas * self.num_agents, obs_space, act_space)
        self.metadata = {**module.parallel_env.metadata, **self.metadata}

    @property
    def palette(self) -> dict[str, tuple[int, int, int]]:
        """The task's palette (as ``parallel_env().unwrapped.palette``)."""
        return self.core.palette

    @property
    def background(self) -> tuple[int, int, int]:
        """The RGB colour of empty arena (as ``parallel_env().unwrapped.background``)."""
        return self.core.background

    # ----------------------------------------------------------------------------- episode
    def reset(self) -> np.ndarray:
        self.core.reset(range(self.num_arenas), self._seeds[:: self.num_agents])
        self._reset_seeds()
        self._reset_options()
        self._needs_reset = False
        return self._observe()

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seed arena ``b`` with ``seed + b`` at the next ``reset()``; returns one seed per slot."""
        arena_seeds = super().seed(seed)[: self.num_arenas]
        self._seeds = [s for s in arena_seeds for _ in range(self.num_agents)]
        return self._seeds

    def step_async(self, actions: np.ndarray) -> None:
        who = "vmpe.vector_env.step"
        if self._needs_reset:
            raise RuntimeError(f"{who}: reset() was never called; call reset() before step()")
        b, n = self.num_arenas, self.num_agents
        if self.continuous_actions:
            arr = check_continuous(actions, (b * n, NUM_ACTIONS), who).reshape(b, n, NUM_ACTIONS)
        else:
            arr = check_discrete(actions, (b * n,), who).reshape(b, n)
        self._actions = arr

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        if self._actions is None:
            raise RuntimeError("vmpe.vector_env: step_wait() called without step_async()")
        force = self.core.action_force(self._actions, self.continuous_actions)
        self._actions = None
        team_reward = self.core.step(force)
        done = self.core.steps >= self.max_cycles
        observations = self._observe()
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        finished = np.flatnonzero(done).tolist()
        if finished:
            states = self.state_observations()
            for b in finished:
                for slot in range(b * self.num_agents, (b + 1) * self.num_agents):
                    infos[slot]["terminal_observation"] = observations[slot]
                    infos[slot]["terminal_state"] = states[slot]
                    infos[slot]["TimeLimit.truncated"] = True
            self.core.reset(finished, [None] * len(finished))
            observations = self._observe()
        rewards = np.repeat(team_reward.astype(np.float32), self.num_agents)
        return observations, rewards, np.repeat(done, self.num_agents), infos

    def state_observations(self) -> np.ndarray:
        """Every slot's ground-truth MPE state vector ``(slots, D)`` float32, whatever
        ``obs_type`` is: own velocity and position, the other entities' positions relative to
        the agent and the other movable entities' velocities (the ``obs_type="state"``
        observation)."""
        return self.core.state_observations().reshape(self.num_envs, -1)

    def _observe(self) -> np.ndarray:
        if self.obs_type == "state":
            return self.state_observations()
        self.core.render(self._images)
        return np.repeat(self._images, self.num_agents, axis=0)

    # --------------------------------------------------------------------------- rendering
    def render_labels(self) -> tuple[np.ndarray, tuple[str, ...]]:
        """Per-pixel class ids ``(num_arenas, H, W)`` of every arena, and the class names."""
        return self.core.render_labels(), self.core.class_names

    def ground_truth(self) -> list[dict[str, Any]]:
        """Per arena, the objects a single env puts in ``infos[agent]["objects"]``."""
        return [self.core.objects(b) for b in range(self.num_arenas)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        """One image per slot (the slot's arena image)."""
        images = self.core.render()
        return [images[b] for b in range(self.num_arenas) for _ in range(self.num_agents)]

    def render(self, mode: str | None = None) -> np.ndarray | None:
        """Arena 0's image: returned (``rgb_array``) or shown in a window (``human``)."""
        mode = mode or self.render_mode
        if mode is None:
            return None
        frame = self.core.render()[0]
        if mode == "rgb_array":
            return frame
        if mode != "human":
            raise ValueError(
                f"vmpe.vector_env.render: mode must be 'human' or 'rgb_array', got {mode!r}"
            )
        if self._viewer is None:
            self._viewer = Viewer(self.task)
        self._viewer.show(frame, self.metadata.get("render_fps", 10))
        return None

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    # ------------------------------------------------------- SB3's per-env attribute access
    # The slots are views of one batched object, so attributes are the vector env's own:
    # get_attr reads them for any slots, set_attr and env_method act on all slots at once only.
    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        self._check_all_slots("set_attr", indices)
        setattr(self, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
    ) -> list[Any]:
        self._check_all_slots("env_method", indices)
        result = getattr(self, method_name)(*method_args, **method_kwargs)
        return [result for _ in range(self.num_envs)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def _check_all_slots(self, method: str, indices: Any) -> None:
        if list(self._get_indices(indices)) != list(range(self.num_envs)):
            raise ValueError(
                f"vmpe.vector_env.{method}: slots share one batched env, so {method} acts on all "
                "slots at once only (indices=None)"
            )

    def _get_indices(self, indices: Any) -> Iterable[int]:
        if indices is None:
            return range(self.num_envs)
        chosen = [indices] if isinstance(indices, (int, np.integer)) else list(indices)
        for i in chosen:
            if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
                raise TypeError(f"vmpe.vector_env: slot indices must be ints, got {i!r}")
            if not -self.num_envs <= i < self.num_envs:
                raise IndexError(
                    f"vmpe.vector_env: slot index {i} out of range; slots are "
                    f"0..{self.num_envs - 1} (or from the end, -{self.num_envs}..-1)"
                )
        return [int(i) % self.num_envs for i in chosen]

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_viewer"] = None
        return state


def vector_env(task: Any, num_envs: int, **task_kwargs: Any) -> VmpeVecEnv:
    """A stable-baselines3 ``VecEnv`` of ``num_envs`` envs of ``task``, one slot per (env, agent).

    ``task`` is a task module's name (e.g. ``"cooperative_navigation_v1"``) or the module;
    ``task_kwargs`` are the single env's arguments (``N``, ``image_size``, ...). See
    :class:`VmpeVecEnv`.
    """
    return VmpeVecEnv(task, num_envs, **task_kwargs)
