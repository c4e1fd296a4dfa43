"""Env construction: the fast path over ``vmpe.vector_env`` and a generic PettingZoo path.

- :func:`make_vmpe_vec_env`: a vmpe task as one SB3 ``VecEnv`` with one slot per (arena, agent)
  (parameter sharing), the representation applied to the whole batch
  (``baselines.representations``).
- :func:`make_pettingzoo_vec_env`: any PettingZoo ``ParallelEnv`` whose agents share spaces,
  through SuperSuit's ``pettingzoo_env_to_vec_env_v1`` and ``concat_vec_envs_v1``; wrap the env
  first with :class:`PixelObservation` (pixels with an agent-indicator plane) or with
  ``wrappers.SemanticTrackletWrapper`` (tracklets).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import cv2
import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from stable_baselines3.common.vec_env import VecEnv
from supersuit import concat_vec_envs_v1, pettingzoo_env_to_vec_env_v1
from supersuit.vector.sb3_vector_wrapper import SB3VecEnvWrapper

import vmpe
from baselines.config import REPRS, TASKS, check_tracklet_options
from baselines.representations import PixelsVecEnv, SegmentationVecEnv, StateVecEnv, TrackletVecEnv
from wrappers.base import ObservationWrapperBase
from wrappers.image_source import ImageSource, check_image_source, grab_image


def task_module_name(task: str) -> str:
    """The vmpe module of a CLI task name (or of a module name), or a ``ValueError``."""
    if task in TASKS:
        return TASKS[task]
    if task in TASKS.values():
        return task
    raise ValueError(f"unknown task {task!r}; allowed: {tuple(TASKS)}")


def make_vmpe_vec_env(
    task: str,
    num_arenas: int,
    *,
    representation: str,
    N: int = 3,
    seed: int | None = None,
    k: int = 6,
    history: int = 4,
    drop_rate: float = 0.0,
    unseen: str = "keep",
    image_size: int = 84,
) -> VecEnv:
    """``num_arenas`` arenas of a vmpe task as a VecEnv of ``num_arenas * N`` slots.

    Args:
        task: ``navigation``, ``prey_predator`` or ``push`` (or the vmpe module name).
        num_arenas: arenas stepped together.
        representation: ``pixels``, ``segmentation``, ``tracklets`` or ``state`` (the
            ground-truth vectors, a reference).
        N: team size.
        seed: if given, arena ``b`` is seeded with ``seed + b`` at the first reset.
        k, history, drop_rate, unseen: tracklet options (``tracklets`` only).
        image_size: side of the rendered square image.
    """
    if representation not in REPRS:
        raise ValueError(f"unknown representation {representation!r}; allowed: {REPRS}")
    check_tracklet_options(representation, drop_rate, unseen)
    obs_type = "state" if representation == "state" else "rgb"
    base = vmpe.vector_env(
        task_module_name(task),
        num_arenas,
        N=N,
        image_size=image_size,
        obs_type=obs_type,
    )
    if representation == "state":
        venv: VecEnv = StateVecEnv(base)
    elif representation == "pixels":
        venv = PixelsVecEnv(base)
    elif representation == "segmentation":
        venv = SegmentationVecEnv(base)
    else:
        venv = TrackletVecEnv(base, k=k, history=history, drop_rate=drop_rate, unseen=unseen)
    if seed is not None:
        venv.seed(seed)
    return venv


class PixelObservation(ObservationWrapperBase):
    """Each agent observes the shared image, resized, channel-first, plus an indicator plane.

    For PettingZoo envs this project did not write. The agent indicator is a constant plane of
    value ``round(255 * (i + 1) / n)`` for the ``i``-th of ``n`` possible agents (SuperSuit's
    ``agent_indicator_v0`` idea as one channel), since such envs may draw all agents alike.
    Infos get ``TimeLimit.truncated`` so SB3 bootstraps truncated episodes.

    Args:
        env: a PettingZoo ParallelEnv.
        image_source: ``"render"`` (``env.render()``, render_mode ``"rgb_array"``),
            ``"observation"`` or ``"state"``, or a callable ``(env, observations) -> image``.
        image_size: side of the square image after resizing (OpenCV, area interpolation).
    """

    def __init__(
        self, env: ParallelEnv, image_source: ImageSource = "render", image_size: int = 84
    ) -> None:
        super().__init__(env)
        check_image_source(type(self).__name__, env, image_source)
        self.image_source = image_source
        self.image_size = int(image_size)
        space = spaces.Box(0, 255, (4, self.image_size, self.image_size), np.uint8)
        n = len(self.possible_agents)
        self._plane = {a: round(255 * (i + 1) / n) for i, a in enumerate(self.possible_agents)}
        self._observation_spaces = dict.fromkeys(self.possible_agents, space)

    def _convert(self, obs: dict[str, Any]) -> dict[str, np.ndarray]:
        if not obs:
            return {}
        image = grab_image(type(self).__name__, self.env, self.image_source, obs)
        size = (self.image_size, self.image_size)
        image = cv2.resize(image, size, interpolation=cv2.INTER_AREA).transpose(2, 0, 1)
        out = {}
        for agent in obs:
            frame = np.empty((4, *size), np.uint8)
            frame[:3] = image
            frame[3] = self._plane[agent]
            out[agent] = frame
        return out

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs, infos = self.env.reset(seed=seed, options=options)
        return self._convert(obs), infos

    def step(self, actions: dict[str, Any]) -> tuple[dict, ...]:
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        return (
            self._convert(obs),
            rewards,
            terminations,
            truncations,
            mark_truncation(infos, terminations, truncations),
        )


class MarkTruncation(ObservationWrapperBase):
    """Adds ``TimeLimit.truncated`` to infos (SuperSuit's vector env drops the truncation flag)."""

    def __init__(self, env: ParallelEnv) -> None:
        super().__init__(env)
        self._observation_spaces = {a: env.observation_space(a) for a in self.possible_agents}

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        return self.env.reset(seed=seed, options=options)

    def step(self, actions: dict[str, Any]) -> tuple[dict, ...]:
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        return (
            obs,
            rewards,
            terminations,
            truncations,
            mark_truncation(infos, terminations, truncations),
        )


def mark_truncation(
    infos: dict[str, dict], terminations: dict[str, bool], truncations: dict[str, bool]
) -> dict[str, dict]:
    """Infos with ``TimeLimit.truncated`` set where an agent was truncated, not terminated."""
    out = {}
    for agent, info in infos.items():
        cut = bool(truncations.get(agent, False)) and not bool(terminations.get(agent, False))
        out[agent] = {**info, "TimeLimit.truncated": cut} if cut else info
    return out


def make_pettingzoo_vec_env(
    env_fn: Callable[[], ParallelEnv], num_envs: int, seed: int | None = None
) -> VecEnv:
    """A PettingZoo ParallelEnv as an SB3 VecEnv with one slot per (copy, agent) (SuperSuit).

    ``env_fn()`` must give an env whose agents share observation and action spaces and live
    and die together (e.g. ``PixelObservation(mpe2.simple_spread_v4.parallel_env(...))``).
    """
    env = env_fn()
    if not isinstance(env, MarkTruncation | PixelObservation):
        env = MarkTruncation(env)
    vec = pettingzoo_env_to_vec_env_v1(env)
    concat = concat_vec_envs_v1(vec, num_envs, num_cpus=0, base_class="gymnasium")
    venv = SeededSuperSuitVecEnv(concat)
    if seed is not None:
        venv.seed(seed)
    return venv


class SeededSuperSuitVecEnv(SB3VecEnvWrapper):
    """SuperSuit's SB3 adapter with SB3's seeding: ``seed(s)`` applies at the next reset.

    SuperSuit's own adapter forwards ``seed()`` to its concatenated env, which has none (and
    SB3 calls it when a model is seeded). Copy ``i`` of the env is reset with ``seed + i``.
    """

    def __init__(self, venv: Any) -> None:
        super().__init__(venv)
        self._next_seed: int | None = None

    def seed(self, seed: int | None = None) -> list[int | None]:
        self._next_seed = seed
        return [seed] * self.num_envs

    def reset(self, seed: int | None = None, options: dict | None = None) -> np.ndarray:
        seed = self._next_seed if seed is None else seed
        self._next_seed = None
        observations, self.reset_infos = self.venv.reset(seed=seed, options=options)
        return observations
