"""Env construction: the fast path over ``vmpe.vector_env`` and a generic PettingZoo path.

- :func:`make_vmpe_vec_env`: a vmpe task as one SB3 ``VecEnv`` with one slot per (arena, agent)
  (parameter sharing), the representation applied to the whole batch
  (``baselines.representations``).
- :func:`make_pettingzoo_vec_env`: any PettingZoo ``ParallelEnv`` whose agents share spaces,
  through SuperSuit's ``pettingzoo_env_to_vec_env_v1`` and ``concat_vec_envs_v1``; wrap the env
  first with :class:`PixelObservation` (pixels with the agent's identity plane) or with
  ``wrappers.SemanticTrackletWrapper`` (tracklets).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import Any

import cv2
import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from stable_baselines3.common.vec_env import VecEnv
from supersuit import concat_vec_envs_v1, pettingzoo_env_to_vec_env_v1
from supersuit.vector.sb3_vector_wrapper import SB3VecEnvWrapper

import vmpe
from baselines.config import (
    FOOTBALL_REPRS,
    REPRS,
    TASKS,
    VMPE_TASKS,
    check_football,
    check_tracklet_options,
    is_football,
)
from baselines.evaluation import EpisodeArenas
from baselines.representations import (
    CriticStateVecEnv,
    PixelsVecEnv,
    SegmentationVecEnv,
    StateVecEnv,
    TrackletVecEnv,
)
from baselines.workers import ShardedVecEnv, check_workers
from wrappers import ColorDetector, Tracker
from wrappers.base import ObservationWrapperBase
from wrappers.ego import EgoFn, EgoResolver
from wrappers.identity import identity_plane
from wrappers.image_source import ImageSource, check_image_source, grab_image
from wrappers.palette import env_palette


def task_module_name(task: str) -> str:
    """The vmpe module of a CLI task name (or of a module name), or a ``ValueError``."""
    if task in VMPE_TASKS:
        return TASKS[task]
    if task in (TASKS[t] for t in VMPE_TASKS):
        return task
    if is_football(task):
        raise ValueError(f"{task!r} is a GFootball task; use make_task_vec_env for it")
    raise ValueError(f"unknown task {task!r}; allowed: {VMPE_TASKS}")


def make_task_vec_env(
    task: str, num_arenas: int, *, seed: int | None = None, workers: int = 1, **kwargs: Any
) -> VecEnv:
    """Any CLI task as a VecEnv: :func:`make_vmpe_vec_env` for vmpe's (unchanged), else
    :func:`make_football_vec_env`; ``seed`` and ``kwargs`` are theirs
    (``TrainArgs.env_kwargs()`` less the task).

    ``workers > 1`` steps the arenas in that many processes, each a block of them
    (``baselines.workers.ShardedVecEnv``): the same observations, rewards and dones as one
    process, bit for bit."""
    make = make_football_vec_env if is_football(task) else make_vmpe_vec_env
    if check_workers("make_task_vec_env", workers, num_arenas) == 1:
        return make(task, num_arenas, seed=seed, **kwargs)
    venv = ShardedVecEnv(functools.partial(make, task, **kwargs), num_arenas, workers)
    if seed is not None:
        venv.seed(seed)
    return venv


def make_eval_env(task: str, num_arenas: int, **kwargs: Any) -> VecEnv | EpisodeArenas:
    """The evaluation arenas of any CLI task (``kwargs`` as :func:`make_task_vec_env`'s, no
    ``seed``): a vmpe vector env (its episodes all have the task's length), or GFootball's
    arenas as :class:`baselines.evaluation.EpisodeArenas`, each stepped only while its episode
    runs (an episode lasts from a few steps to the scenario's 400)."""
    if is_football(task):
        return EpisodeArenas(functools.partial(make_football_env, task, **kwargs), num_arenas)
    return make_vmpe_vec_env(task, num_arenas, **kwargs)


def make_football_env(
    task: str,
    *,
    representation: str,
    N: int = 3,
    k: int = 6,
    history: int = 4,
    drop_rate: float = 0.0,
    unseen: str = "keep",
    image_size: int = 84,
) -> ParallelEnv:
    """One arena of a GFootball task (``baselines.config.FOOTBALL_TASKS``) as a PettingZoo
    ParallelEnv with the representation's observations.

    ``pixels``: the SMM image (``football.parallel_env``'s default, 288 x 216) resized to
    ``image_size`` with each agent's identity plane (:class:`PixelObservation`). ``tracklets``:
    ``wrappers.SemanticTrackletWrapper`` on the SMM image, its tracker given the adapter's
    ``football.team_role_distance`` (identities follow the players; docs/football.md). Imports
    ``football`` here only; a clear ``ValueError`` when gfootball is missing.
    """
    if not is_football(task):
        raise ValueError(f"{task!r} is not a GFootball task; allowed: {tuple(TASKS)}")
    if representation not in FOOTBALL_REPRS:
        raise ValueError(
            f"{task}: representation must be one of {FOOTBALL_REPRS}, got {representation!r}"
        )
    check_tracklet_options(representation, drop_rate, unseen)
    check_football(task, N)
    import football
    from wrappers import SemanticTrackletWrapper

    env = football.parallel_env(TASKS[task], N)
    if representation == "pixels":
        return PixelObservation(env, image_source="observation", image_size=image_size)
    roles = ColorDetector(env.unwrapped.palette).roles
    tracker = Tracker(football.team_role_distance(roles, env.possible_agents))
    return SemanticTrackletWrapper(
        env, k=k, history=history, drop_rate=drop_rate, unseen=unseen, tracker=tracker
    )


def make_football_vec_env(
    task: str, num_arenas: int, *, seed: int | None = None, **kwargs: Any
) -> VecEnv:
    """``num_arenas`` copies of :func:`make_football_env` (``kwargs`` are its) as a VecEnv of
    ``num_arenas * N`` slots, through :func:`make_pettingzoo_vec_env`."""
    return make_pettingzoo_vec_env(
        functools.partial(make_football_env, task, **kwargs), num_arenas, seed=seed
    )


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
    max_cycles: int | None = None,
    critic_state: bool = False,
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
        max_cycles: steps per episode (``None``: the task's own).
        critic_state: add each slot's ground-truth state vector for a centralised critic
            (:class:`baselines.representations.CriticStateVecEnv`).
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
        max_cycles=max_cycles,
    )
    if representation == "state":
        venv: VecEnv = StateVecEnv(base)
    elif representation == "pixels":
        venv = PixelsVecEnv(base)
    elif representation == "segmentation":
        venv = SegmentationVecEnv(base)
    else:
        venv = TrackletVecEnv(base, k=k, history=history, drop_rate=drop_rate, unseen=unseen)
    if critic_state:
        venv = CriticStateVecEnv(venv, base)
    if seed is not None:
        venv.seed(seed)
    return venv


class PixelObservation(ObservationWrapperBase):
    """Each agent observes the shared image, resized, channel-first, plus its identity plane.

    For PettingZoo envs this project did not write. The identity plane is the one the vmpe
    baselines use (``wrappers.identity.identity_plane``; on a vmpe env this wrapper gives what
    ``baselines.representations.PixelsVecEnv`` gives, tested): 255 on the agent's own body.
    Where every agent's own role (by ``ego``) is a ``single`` role of the detector, the agent
    has a colour of its own and the plane is that colour's pixels. Otherwise (mpe2 draws all
    agents alike) the body is found from the tracker's own node, as there is no ground truth:
    ``detector``, ``tracker`` and ``ego`` run on the resized image, and the agent's own track
    gives its role, hence colour, and its position; an agent whose own track is unknown or not
    seen in the frame gets an empty plane. Infos get ``TimeLimit.truncated`` so SB3 bootstraps
    truncated episodes.

    Args:
        env: a PettingZoo ParallelEnv.
        image_source: ``"render"`` (``env.render()``, render_mode ``"rgb_array"``),
            ``"observation"`` or ``"state"``, or a callable ``(env, observations) -> image``.
        image_size: side of the square image after resizing (OpenCV, area interpolation).
        detector: a ``wrappers.ColorDetector`` whose palette holds the colours of the agents'
            bodies; default ``ColorDetector(env.unwrapped.palette, single=...)`` with the roles
            named like an agent as single objects (vmpe).
        ego: which track is each agent, as ``wrappers.SemanticTrackletWrapper``'s ``ego``:
            ``None`` (the role named like the agent), a mapping ``agent -> role``, or a callable
            such as ``wrappers.ego_by_order(role, env.possible_agents)`` (mpe2).
        tracker: the tracker (default ``wrappers.Tracker()``); it is reset on ``reset()``.
    """

    def __init__(
        self,
        env: ParallelEnv,
        image_source: ImageSource = "render",
        image_size: int = 84,
        *,
        detector: ColorDetector | None = None,
        ego: Mapping[str, str] | EgoFn | None = None,
        tracker: Tracker | None = None,
    ) -> None:
        super().__init__(env)
        who = type(self).__name__
        check_image_source(who, env, image_source)
        if detector is None:
            palette = env_palette(
                who, env, "; pass detector=wrappers.ColorDetector({role: (r, g, b)}) and ego"
            )
            detector = ColorDetector(
                palette, single=[a for a in self.possible_agents if a in palette]
            )
        if not isinstance(detector, ColorDetector):
            raise TypeError(
                f"{who}: detector must be a wrappers.ColorDetector (the identity plane needs its "
                f"colours), got {type(detector).__name__}"
            )
        if tracker is not None and not isinstance(tracker, Tracker):
            raise TypeError(f"{who}: tracker must be a wrappers.Tracker, got {tracker!r}")
        self.image_source = image_source
        self.image_size = int(image_size)
        self.detector = detector
        self.tracker = Tracker() if tracker is None else tracker
        self._ego = EgoResolver(who, ego, self.possible_agents, detector.roles)
        self._row = {a: i for i, a in enumerate(self.possible_agents)}
        # Agents whose own role is a single object need no tracking: their colour is theirs.
        roles = [self._ego.role_of.get(a) for a in self.possible_agents]
        own = all(r is not None and r in detector.single for r in roles)
        self._own_role: list[str] | None = roles if own else None  # type: ignore[assignment]
        space = spaces.Box(0, 255, (4, self.image_size, self.image_size), np.uint8)
        self._observation_spaces = dict.fromkeys(self.possible_agents, space)

    def _convert(self, obs: dict[str, Any], first: bool) -> dict[str, np.ndarray]:
        if not obs:
            return {}
        image = grab_image(type(self).__name__, self.env, self.image_source, obs)
        size = (self.image_size, self.image_size)
        image = cv2.resize(image, size, interpolation=cv2.INTER_AREA)
        own = self._own_bodies(image, first)
        channels = image.transpose(2, 0, 1)
        out = {}
        for agent in obs:
            frame = np.zeros((4, *size), np.uint8)
            frame[:3] = channels
            role, xy = own[self._row[agent]]
            if role is not None:
                frame[3] = identity_plane(
                    image,
                    self.detector.palette[role],
                    xy,
                    tolerance=self.detector.tolerance,
                    connectivity=self.detector.connectivity,
                )
            out[agent] = frame
        return out

    def _own_bodies(self, image: np.ndarray, first: bool) -> list[tuple[str | None, Any]]:
        """Per possible agent, the role of its own body and its position (``None`` for a role
        of its own), or ``(None, None)`` when its own track is unknown or not seen."""
        if self._own_role is not None:  # every agent has a single role of its own
            return [(role, None) for role in self._own_role]
        if first:
            self.tracker.reset()
        state = self.tracker.update(self.detector(image))
        out: list[tuple[str | None, Any]] = []
        for track in self._ego.resolve(state).tolist():
            if track < 0 or not state.seen[track]:
                out.append((None, None))
                continue
            role = state.role_names[state.role[track]]
            out.append((role, None if role in self.detector.single else state.xy[track]))
        return out

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs, infos = self.env.reset(seed=seed, options=options)
        return self._convert(obs, first=True), infos

    def step(self, actions: dict[str, Any]) -> tuple[dict, ...]:
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        return (
            self._convert(obs, first=False),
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
