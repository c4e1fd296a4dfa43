"""PettingZoo facades (parallel and AEC) over a batch of one of the core."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv, ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from vmpe.actions import (
    NUM_ACTIONS,
    check_continuous,
    check_discrete,
    check_each_shape,
    gather,
    plain_discrete,
)
from vmpe.core import OBS_TYPES, BatchedCore
from vmpe.scenario import Scenario
from vmpe.viewer import Viewer

RENDER_MODES = ("human", "rgb_array")


def check_common_args(
    who: str, max_cycles: Any, obs_type: Any, render_mode: Any, continuous_actions: Any
) -> None:
    """Raise ``ValueError`` for arguments every facade shares, naming what is allowed."""
    if max_cycles is not None and (
        isinstance(max_cycles, bool)
        or not isinstance(max_cycles, (int, np.integer))
        or max_cycles < 1
    ):
        raise ValueError(
            f"{who}: max_cycles must be a positive int or None (the task's episode length), "
            f"got {max_cycles!r}"
        )
    if obs_type not in OBS_TYPES:
        raise ValueError(f"{who}: obs_type must be one of {OBS_TYPES}, got {obs_type!r}")
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(
            f"{who}: render_mode must be None or one of {RENDER_MODES}, got {render_mode!r}"
        )
    if not isinstance(continuous_actions, (bool, np.bool_)):
        raise ValueError(
            f"{who}: continuous_actions must be True or False, got {continuous_actions!r}"
        )


def agent_observation_space(core: BatchedCore, obs_type: str) -> spaces.Box:
    """One agent's observation space: the shared image, or its MPE-style state vector."""
    if obs_type == "rgb":
        return spaces.Box(0, 255, (core.camera.height, core.camera.width, 3), np.uint8)
    return spaces.Box(-np.inf, np.inf, (core.state_dim,), np.float32)


def agent_action_space(continuous: bool) -> spaces.Space:
    """One agent's action space: ``Discrete(5)``, or MPE's ``Box(0, 1, (5,))``."""
    if continuous:
        return spaces.Box(0.0, 1.0, (NUM_ACTIONS,), np.float32)
    return spaces.Discrete(NUM_ACTIONS)


def own_copy(objects: dict[str, Any]) -> dict[str, Any]:
    """A copy of a ground-truth dict whose arrays are copies too (its tuples are immutable)."""
    return {k: v.copy() if isinstance(v, np.ndarray) else v for k, v in objects.items()}


COMMON_ARGS = ("N", "max_cycles", "continuous_actions", "obs_type", "image_size", "render_mode")

SHARED_CARD = """**Common to every vmpe task**

Drawn radii: the true radius in pixels, at least 2.5 px, and each larger physical size at least 1
px more than the next smaller one (smaller entities are drawn on top, so they never hide a bigger
one completely).

| argument | default | meaning |
|---|---|---|
| `max_cycles` | `None` | steps per episode; `None`: the task's own length (above) |
| `continuous_actions` | `False` | `Box(0, 1, (5,))` actions as in MPE |
| `obs_type` | `"rgb"` | `"rgb"` image, or `"state"`: MPE-style vectors (a reference) |
| `image_size` | 84 | `int` or `(height, width)`, each >= 32 |
| `render_mode` | `None` | `"rgb_array"` or `"human"` |

Ground truth for evaluation: `infos[agent]["objects"]` (ids, roles, pixel centres, visibility) and
`env.unwrapped.render_labels()` (per-pixel class ids).
"""
"""The part of every task's card that all tasks share, written once (see :func:`task_card`)."""


def task_card(card: str | None) -> str:
    """A task module's docstring completed with :data:`SHARED_CARD`: the task's full card."""
    return f"{(card or '').rstrip()}\n\n{SHARED_CARD}"


def make_scenario(
    who: str, scenario_cls: type[Scenario], n: Any, task_kwargs: dict[str, Any]
) -> Scenario:
    """The scenario at team size ``n``; an unknown argument raises a ``TypeError`` listing the
    allowed ones."""
    allowed = [p for p in inspect.signature(scenario_cls.__init__).parameters if p != "self"]
    unknown = sorted(set(task_kwargs) - set(allowed))
    if unknown:
        options = [*COMMON_ARGS, *(p for p in allowed if p != "N")]
        raise TypeError(f"{who}: unknown argument(s) {unknown}; the arguments are {options}")
    return scenario_cls(n, **task_kwargs)


class VmpeParallelEnv(ParallelEnv):
    """A vmpe task as a PettingZoo ``ParallelEnv``. Each task module subclasses it as
    ``parallel_env``, whose docstring is the task's card (see :func:`make_env_functions`).

    Args:
        N: team size (number of learning agents), default 3.
        max_cycles: steps per episode; episodes truncate then (no early termination).
            ``None`` (default): the task's own length, ``scenario_cls.episode_steps``.
        continuous_actions: ``Box(0, 1, (5,))`` actions instead of ``Discrete(5)``.
        obs_type: ``"rgb"`` (the shared top-down image, default) or ``"state"`` (MPE vectors).
        image_size: ``int`` or ``(height, width)``, each >= 32; default 84.
        render_mode: ``None``, ``"rgb_array"`` or ``"human"`` (a pygame window).
        **task_kwargs: task-specific options (see the task's card).
    """

    scenario_cls: ClassVar[type[Scenario]]
    metadata: ClassVar[dict[str, Any]] = {
        "name": "vmpe_base",
        "render_modes": list(RENDER_MODES),
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        N: int = 3,
        *,
        max_cycles: int | None = None,
        continuous_actions: bool = False,
        obs_type: str = "rgb",
        image_size: int | tuple[int, int] = 84,
        render_mode: str | None = None,
        **task_kwargs: Any,
    ) -> None:
        who = self.metadata["name"]
        check_common_args(who, max_cycles, obs_type, render_mode, continuous_actions)
        scenario = make_scenario(who, self.scenario_cls, N, task_kwargs)
        self.core = BatchedCore(scenario, 1, image_size)
        self.max_cycles = scenario.episode_steps if max_cycles is None else int(max_cycles)
        self.continuous_actions = bool(continuous_actions)
        self.obs_type = obs_type
        self.render_mode = render_mode
        self.possible_agents = list(self.core.agent_names)
        self.agents: list[str] = []
        obs_space = agent_observation_space(self.core, obs_type)
        act_space = agent_action_space(self.continuous_actions)
        self.state_space = agent_observation_space(self.core, "rgb")
        self.observation_spaces = {a: obs_space for a in self.possible_agents}
        self.action_spaces = {a: act_space for a in self.possible_agents}
        self._image: np.ndarray | None = None
        self._viewer: Viewer | None = None
        self._has_reset = False

    # --------------------------------------------------------------------- public attributes
    @property
    def palette(self) -> dict[str, tuple[int, int, int]]:
        """Each agent's name and each other role's name, mapped to its RGB colour."""
        return self.core.palette

    @property
    def background(self) -> tuple[int, int, int]:
        """The RGB colour of empty arena."""
        return self.core.background

    @property
    def camera(self) -> Any:
        """The fixed world-to-pixel transform (:class:`vmpe.render.Camera`)."""
        return self.core.camera

    @property
    def image_shape(self) -> tuple[int, int]:
        """``(height, width)`` of the rendered image."""
        return self.core.camera.height, self.core.camera.width

    def observation_space(self, agent: str) -> spaces.Space:
        return self.observation_spaces[self._known(agent)]

    def action_space(self, agent: str) -> spaces.Space:
        return self.action_spaces[self._known(agent)]

    def _known(self, agent: str) -> str:
        if agent not in self.observation_spaces:
            raise ValueError(
                f"{self.metadata['name']}: unknown agent {agent!r}; agents are "
                f"{self.possible_agents}"
            )
        return agent

    # ----------------------------------------------------------------------------- episode
    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        self.core.reset([0], [seed])
        self.agents = list(self.possible_agents)
        self._image = None
        self._has_reset = True
        observations, infos = self._observe()
        if self.render_mode == "human":
            self.render()
        return observations, infos

    def step(
        self, actions: dict[str, Any]
    ) -> tuple[dict, dict[str, float], dict[str, bool], dict[str, bool], dict[str, Any]]:
        who = f"{self.metadata['name']}.step"
        if not self.agents:
            raise RuntimeError(
                f"{who}: the episode is over (or reset() was never called); "
                "call reset() to start a new one"
            )
        arr = self.check_actions(gather(actions, self.agents, who), self.agents)
        reward = float(
            self.core.step(self.core.action_force(arr[None], self.continuous_actions))[0]
        )
        self._image = None
        truncated = bool(self.core.steps[0] >= self.max_cycles)
        observations, infos = self._observe()
        rewards = dict.fromkeys(self.agents, reward)
        terminations = dict.fromkeys(self.agents, False)
        truncations = dict.fromkeys(self.agents, truncated)
        if truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def check_actions(self, values: list[Any], agents: list[str]) -> np.ndarray:
        """The actions ``values`` of ``agents`` as an array, or a ``ValueError`` saying why."""
        plain = None if self.continuous_actions else plain_discrete(values)
        if plain is not None:
            return plain
        who = f"{self.metadata['name']}.step"
        check_each_shape(values, agents, (NUM_ACTIONS,) if self.continuous_actions else (), who)
        if self.continuous_actions:
            return check_continuous(values, (len(values), NUM_ACTIONS), who)
        return check_discrete(values, (len(values),), who)

    def _observe(self) -> tuple[dict[str, Any], dict[str, Any]]:
        # Each agent gets its own arrays and its own info dict, as in PettingZoo's envs: a
        # change a user makes to one agent's observation never reaches another's.
        if self.obs_type == "rgb":
            image = self._current_image()
            observations = {a: image.copy() for a in self.agents}
        else:
            vectors = self.core.state_observations()[0]  # a fresh array: one row per agent
            observations = {a: vectors[i] for i, a in enumerate(self.possible_agents)}
        objects = self.core.objects(0)
        infos = {a: {"objects": own_copy(objects)} for a in self.agents}
        return observations, infos

    def _current_image(self) -> np.ndarray:
        # Rendered at most once per step (agents, render() and state() get copies); a new
        # array each step, so frames a user keeps are never overwritten.
        if self._image is None:
            self._image = self.core.render()[0]
        return self._image

    # --------------------------------------------------------------------------- rendering
    def render(self) -> np.ndarray | None:
        """``rgb_array``: a copy of the current frame; ``human``: show it in a window."""
        if self.render_mode is None:
            return None
        self._check_has_reset("render")
        frame = self._current_image().copy()
        if self.render_mode == "rgb_array":
            return frame
        if self._viewer is None:
            self._viewer = Viewer(self.metadata["name"])
        self._viewer.show(frame, self.metadata["render_fps"])
        return None

    def render_labels(self) -> tuple[np.ndarray, tuple[str, ...]]:
        """Per-pixel class ids ``(H, W)`` uint8 of the current frame, and the class names
        (``names[0] == "background"``, then the palette's keys in order)."""
        self._check_has_reset("render_labels")
        return self.core.render_labels()[0], self.core.class_names

    def state(self) -> np.ndarray:
        """The global state: the shared top-down image (a copy)."""
        self._check_has_reset("state")
        return self._current_image().copy()

    def _check_has_reset(self, method: str) -> None:
        # As PettingZoo's OrderEnforcingWrapper does for AEC envs: there is no frame yet.
        if not self._has_reset:
            raise RuntimeError(
                f"{self.metadata['name']}.{method}: reset() was never called; call reset() first"
            )

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_viewer"] = None  # a window cannot be pickled; a new one opens on demand
        return state


class CheckedAECWrapper(parallel_to_aec_wrapper):
    """PettingZoo's ``parallel_to_aec`` wrapper that checks each agent's action at its own
    ``step``: a bad action raises at once and is not stored, so the same agent can retry (the
    plain wrapper stores it and fails at the cycle's end, on every retry). For any
    ``ParallelEnv`` with a ``check_actions(values, agents)`` that raises ``ValueError`` (vmpe's
    tasks, the GFootball adapter)."""

    def step(self, action: Any) -> None:
        agent = self.agent_selection
        if not (self.terminations.get(agent) or self.truncations.get(agent)):
            self.env.check_actions([action], [agent])
        super().step(action)


def make_env_functions(
    parallel_env: type[VmpeParallelEnv], card: str
) -> tuple[Callable[..., AECEnv], Callable[..., AECEnv]]:
    """The ``raw_env`` and ``env`` (AEC) constructors of a task module, PettingZoo's layout.

    As in PettingZoo's own parallel-native envs, ``parallel_env`` is the ``ParallelEnv``
    class, ``raw_env`` the AEC env without wrappers and ``env`` the AEC env with
    ``OrderEnforcingWrapper``. ``card`` (the module's docstring, from :func:`task_card`)
    becomes the docstring of all three, so ``help()`` on any of them shows the task's card.
    """

    def raw_env(**kwargs: Any) -> AECEnv:
        return CheckedAECWrapper(parallel_env(**kwargs))

    def env(**kwargs: Any) -> AECEnv:
        return OrderEnforcingWrapper(raw_env(**kwargs))

    aec = (
        "the parallel env through ``parallel_to_aec``'s wrapper, each action checked at its "
        "agent's ``step``"
    )
    parallel_env.__doc__ = card
    raw_env.__doc__ = f"The task as a PettingZoo AEC env without wrappers ({aec}).\n\n{card}"
    env.__doc__ = (
        f"The task as a PettingZoo AEC env ({aec}), in ``OrderEnforcingWrapper``.\n\n{card}"
    )
    return raw_env, env
