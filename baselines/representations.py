"""The three representations of the baselines, applied to a whole batch of vmpe arenas.

Each is an SB3 ``VecEnvWrapper`` over :func:`vmpe.vector_env` (slots env-major: slot
``b * N + i`` is ``agent_i`` of arena ``b``):

- :class:`PixelsVecEnv` (``pixels``): the shared RGB image, channel-first, plus one
  agent-identity channel.
- :class:`SegmentationVecEnv` (``segmentation``): the ground-truth label map as one-hot
  channels ``[self, teammate, *other roles]``, channel-first (``wrappers.segmentation``).
- :class:`TrackletVecEnv` (``tracklets``): each agent's graph of its K nearest semantic
  tracklets, made per arena by the ``wrappers`` pieces (``ColorDetector``, ``Tracker``,
  ``TrackletGraphs``) exactly as ``wrappers.SemanticTrackletWrapper`` makes them for one env.
- :class:`StateVecEnv` (``state``, a reference, not visual): the ground-truth MPE vectors of a
  ``vmpe.vector_env(obs_type="state")``, unchanged.

:class:`CriticStateVecEnv` adds the state vectors to any of them, for a centralised critic.

Agent identity for the CNN baselines: all agents see one image, so each slot gets a binary
"self" channel (0 or 255): the pixels of the agent's own body. For pixels it is
``wrappers.identity.identity_plane`` of the agent's palette colour (exact: vmpe draws without
anti-aliasing); for segmentation it is the agent's class in the label map (the "self" channel
of ``wrappers.segmentation``). Tracklets carry identity in the "self" role of the node.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from wrappers import ColorDetector, Tracker, segmentation
from wrappers.ego import EgoResolver
from wrappers.graph import TrackletGraphs
from wrappers.identity import identity_plane
from wrappers.stream import TrackletStream, check_drop_rate


def _check_vmpe(who: str, venv: VecEnv) -> None:
    needed = (
        "num_arenas",
        "num_agents",
        "palette",
        "background",
        "possible_agents",
        "render_labels",
    )
    missing = [name for name in needed if not hasattr(venv, name)]
    if missing:
        raise TypeError(
            f"{who}: venv must be a vmpe.vector_env (obs_type='rgb'); {type(venv).__name__} "
            f"lacks {missing}. For other PettingZoo envs use baselines.envs.make_pettingzoo_vec_env"
        )
    space = venv.observation_space
    if not (isinstance(space, spaces.Box) and space.dtype == np.uint8 and len(space.shape) == 3):
        raise TypeError(f"{who}: venv must give RGB images (obs_type='rgb'), got {space}")


class _ArenaVecEnv(VecEnvWrapper):
    """Per-arena observation transform of a vmpe vector env, terminal observations included."""

    def __init__(self, venv: VecEnv, observation_space: spaces.Space) -> None:
        _check_vmpe(type(self).__name__, venv)
        super().__init__(venv, observation_space=observation_space)
        self.num_arenas: int = venv.num_arenas
        self.num_agents: int = venv.num_agents
        self.palette: dict[str, tuple[int, int, int]] = venv.palette
        self.possible_agents: list[str] = list(venv.possible_agents)

    def _images(self, obs: np.ndarray) -> np.ndarray:
        return obs[:: self.num_agents]

    def reset(self) -> Any:
        obs = self.venv.reset()
        return self._observe(self._images(obs), None, first=np.ones(self.num_arenas, bool))

    def step_wait(self) -> tuple[Any, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, rewards, dones, infos = self.venv.step_wait()
        n = self.num_agents
        finished = np.flatnonzero(dones[::n])
        if finished.size:
            terminal = np.stack([infos[b * n]["terminal_observation"] for b in finished])
            out = self._observe(terminal, finished, first=np.zeros(finished.size, bool))
            for j, b in enumerate(finished.tolist()):
                for i in range(n):
                    infos[b * n + i]["terminal_observation"] = _slot(out, j * n + i)
        first = np.zeros(self.num_arenas, bool)
        first[finished] = True
        return self._observe(self._images(obs), None, first), rewards, dones, infos

    def _observe(self, images: np.ndarray, arenas: np.ndarray | None, first: np.ndarray) -> Any:
        """Slot observations of ``images`` ``(A, H, W, 3)`` of ``arenas`` (None: all)."""
        raise NotImplementedError

    def render_labels(self) -> tuple[np.ndarray, tuple[str, ...]]:
        """The wrapped vector env's label maps and class names."""
        return self.venv.render_labels()

    def ground_truth(self) -> list[dict[str, Any]]:
        """The wrapped vector env's ground-truth objects per arena."""
        return self.venv.ground_truth()


def _slot(out: Any, k: int) -> Any:
    if isinstance(out, dict):
        return {key: value[k] for key, value in out.items()}
    return out[k]


class PixelsVecEnv(_ArenaVecEnv):
    """RGB image, channel-first, and the agent's identity plane: ``(slots, 4, H, W)`` uint8.

    The identity plane is ``wrappers.identity.identity_plane`` of the agent's own palette
    colour: 255 on exactly its body's pixels (vmpe draws every agent in its own colour, without
    anti-aliasing), as ``baselines.envs.PixelObservation`` gives it for one env.
    """

    def __init__(self, venv: VecEnv) -> None:
        _check_vmpe(type(self).__name__, venv)
        height, width, _ = venv.observation_space.shape
        super().__init__(venv, spaces.Box(0, 255, (4, height, width), np.uint8))
        self._colours = [venv.palette[a] for a in venv.possible_agents]

    def _observe(self, images: np.ndarray, arenas: np.ndarray | None, first: np.ndarray) -> Any:
        a, n = images.shape[0], self.num_agents
        out = np.empty((a, n, 4, *images.shape[1:3]), np.uint8)
        out[:, :, :3] = images.transpose(0, 3, 1, 2)[:, None]
        for j in range(a):
            for i, colour in enumerate(self._colours):
                out[j, i, 3] = identity_plane(images[j], colour)
        return out.reshape(a * n, 4, *images.shape[1:3])


class SegmentationVecEnv(_ArenaVecEnv):
    """The ground-truth label map as each agent's segmentation channels (0/255).

    The representation of :mod:`wrappers.segmentation` (``ego=True``: ``[self, teammate,
    *other roles]``; ``ego=False``: one channel per role), as ``wrappers.SegmentationWrapper``
    gives it for one env: arena ``b`` of a vector env seeded with ``s`` matches that wrapper
    over ``parallel_env`` reset with ``seed=s + b``, bit for bit (tested).

    Live frames use the env's label map (``render_labels()``); terminal frames, whose label
    map is gone after the auto-reset, use the exact-colour classes of the terminal image, which
    equal the label map for vmpe's renderer (no anti-aliasing; tested).
    """

    def __init__(self, venv: VecEnv, ego: bool = True) -> None:
        who = type(self).__name__
        _check_vmpe(who, venv)
        _, names = venv.render_labels()
        agents = list(venv.possible_agents)
        self.ego = bool(ego)
        self.channels = segmentation.channel_names(names, agents, self.ego)
        self._table = segmentation.channel_table(who, names, agents, self.ego)
        height, width, _ = venv.observation_space.shape
        space = spaces.Box(0, segmentation.ON, (len(self.channels), height, width), np.uint8)
        super().__init__(venv, space)
        self.class_names = tuple(names)
        self.detector = ColorDetector(venv.palette, background=venv.background)
        if self.detector.roles != self.class_names[1:]:
            raise ValueError(
                f"{who}: palette roles {self.detector.roles} do not match the label classes "
                f"{self.class_names[1:]}"
            )

    def _observe(self, images: np.ndarray, arenas: np.ndarray | None, first: np.ndarray) -> Any:
        if arenas is None:
            labels, _ = self.venv.render_labels()
        else:
            labels = np.stack([self.detector.classify(image) for image in images])
        out = segmentation.one_hot(labels, self._table, len(self.channels))
        return out.reshape(-1, *out.shape[2:])


class TrackletVecEnv(_ArenaVecEnv):
    """Every agent's graph of semantic tracklets: ``Dict(nodes=(slots, K + 1, D), mask=...)``.

    Per arena: ``ColorDetector`` on the shared image, random dropping of detections with
    probability ``drop_rate`` (never on an episode's first frame), the ``Tracker``, and
    ``TrackletGraphs`` for the K nearest tracks of each agent, as
    ``wrappers.SemanticTrackletWrapper`` does for one env; arena ``b`` of a vector env seeded
    with ``s`` matches that wrapper over ``parallel_env`` reset with ``seed=s + b`` (tested).

    After each step, ``tracks[b]``, ``trails[b]`` (the last ``history`` track positions, most
    recent first), ``ego_tracks[b]`` and ``neighbours[b]`` (each agent's node tracks) describe
    arena ``b``, for ``wrappers.draw_tracks``.

    Args:
        venv: a ``vmpe.vector_env`` with RGB observations.
        k: neighbours per agent besides itself.
        history: frames per node (the paper: 4).
        drop_rate: probability in ``[0, 1)`` of dropping each detection.
        unseen: ``"keep"`` or ``"blank"``: what a node shows in a frame where its track was not
            seen (see ``wrappers.graph.TrackletGraphs``).
    """

    def __init__(
        self,
        venv: VecEnv,
        k: int = 6,
        history: int = 4,
        drop_rate: float = 0.0,
        unseen: str = "keep",
    ) -> None:
        who = type(self).__name__
        _check_vmpe(who, venv)
        drop_rate = check_drop_rate(who, drop_rate)
        agents = list(venv.possible_agents)
        self.detector = ColorDetector(venv.palette, background=venv.background, single=agents)
        detector, roles = self.detector, self.detector.roles
        ego = EgoResolver(who, None, agents, roles)
        self.streams = [
            TrackletStream(
                who,
                detector,
                roles,
                TrackletGraphs(roles, agents, k, history, unseen),
                ego,
                Tracker(),
                drop_rate,
            )
            for _ in range(venv.num_arenas)
        ]
        low, high = self.streams[0].graphs.low_high()
        rows = int(k) + 1
        space = spaces.Dict(
            {
                "nodes": spaces.Box(
                    np.tile(low, (rows, 1)), np.tile(high, (rows, 1)), dtype=np.float32
                ),
                "mask": spaces.Box(0.0, 1.0, (rows,), dtype=np.float32),
            }
        )
        super().__init__(venv, space)
        self.k, self.history, self.drop_rate = int(k), int(history), float(drop_rate)
        self.unseen = unseen

    # Arena b's last frame (for wrappers.draw_tracks): see wrappers.stream.TrackletStream.
    @property
    def tracks(self) -> list[Any]:
        return [s.tracks for s in self.streams]

    @property
    def trails(self) -> list[list[np.ndarray]]:
        return [s.trail for s in self.streams]

    @property
    def ego_tracks(self) -> np.ndarray:
        return np.stack([s.ego_tracks for s in self.streams])

    @property
    def neighbours(self) -> np.ndarray:
        return np.stack([s.neighbours for s in self.streams])

    def seed(self, seed: int | None = None) -> Any:
        """Seed the env (arena ``b`` with ``seed + b``) and arena ``b``'s dropping likewise."""
        if seed is not None:
            for b, stream in enumerate(self.streams):
                stream.seed(seed + b)
        return self.venv.seed(seed)

    def _observe(self, images: np.ndarray, arenas: np.ndarray | None, first: np.ndarray) -> Any:
        ids = np.arange(self.num_arenas) if arenas is None else arenas
        a, n, rows = ids.size, self.num_agents, self.k + 1
        size = self.observation_space["nodes"].shape[1]
        nodes = np.empty((a, n, rows, size), np.float32)
        mask = np.empty((a, n, rows), np.float32)
        for j, b in enumerate(ids.tolist()):
            nodes[j], mask[j] = self.streams[b].observe(images[j], bool(first[j]))
        return {"nodes": nodes.reshape(a * n, rows, size), "mask": mask.reshape(a * n, rows)}


class StateVecEnv(VecEnvWrapper):
    """The ground-truth state vectors of a ``vmpe.vector_env(obs_type="state")``, unchanged.

    A reference, not a visual representation: what a policy gets when perception is perfect.
    """

    def __init__(self, venv: VecEnv) -> None:
        space = venv.observation_space
        if not hasattr(venv, "num_arenas") or not (
            isinstance(space, spaces.Box) and space.dtype == np.float32 and len(space.shape) == 1
        ):
            raise TypeError(
                f"StateVecEnv: venv must be a vmpe.vector_env with obs_type='state', got "
                f"{type(venv).__name__} with observation space {space}"
            )
        super().__init__(venv)
        self.num_arenas: int = venv.num_arenas
        self.num_agents: int = venv.num_agents

    def reset(self) -> Any:
        return self.venv.reset()

    def step_wait(self) -> tuple[Any, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        return self.venv.step_wait()


CRITIC_STATE = "critic_state"
"""The observation key of :class:`CriticStateVecEnv`'s state vectors."""

ACTOR_OBS = "obs"
"""The observation key of a ``Box`` representation under :class:`CriticStateVecEnv`."""


def actor_observation_space(space: spaces.Dict) -> spaces.Space:
    """The representation's own part of a :class:`CriticStateVecEnv` observation space."""
    keys = [key for key in space.spaces if key != CRITIC_STATE]
    if keys == [ACTOR_OBS]:
        return space[ACTOR_OBS]
    return spaces.Dict({key: space[key] for key in keys})


class CriticStateVecEnv(VecEnvWrapper):
    """A representation's observations plus each slot's ground-truth state vector, for a
    centralised critic (``PPOConfig.critic="state"``).

    The observation becomes ``Dict(**representation, critic_state=Box((D,)))``: a ``Dict``
    representation (tracklets) keeps its keys, a ``Box`` one (images, state vectors) is under
    ``"obs"``. ``critic_state`` is the agent's MPE state vector
    (``vmpe.vector_env(...).state_observations()``); at an episode's end the terminal
    observation gets the slot's ``terminal_state``. Only the value function reads it
    (``baselines.policies.StateCriticPolicy``): the policy acts on the representation alone.

    Args:
        venv: a representation of ``base`` (``PixelsVecEnv``, ``TrackletVecEnv``, ...) or
            ``base`` itself.
        base: the ``vmpe.vector_env`` under ``venv``.
    """

    def __init__(self, venv: VecEnv, base: VecEnv) -> None:
        if not hasattr(base, "state_observations") or not hasattr(base, "num_arenas"):
            raise TypeError(
                f"CriticStateVecEnv: base must be a vmpe.vector_env, got {type(base).__name__}"
            )
        inner = venv.observation_space
        keys = dict(inner.spaces) if isinstance(inner, spaces.Dict) else {ACTOR_OBS: inner}
        if CRITIC_STATE in keys:
            raise ValueError(f"CriticStateVecEnv: the observation already has {CRITIC_STATE!r}")
        state = spaces.Box(-np.inf, np.inf, (base.core.state_dim,), np.float32)
        super().__init__(venv, observation_space=spaces.Dict({**keys, CRITIC_STATE: state}))
        self.base = base
        self._boxed = not isinstance(inner, spaces.Dict)

    def _merge(self, obs: Any, state: np.ndarray) -> dict[str, Any]:
        actor = {ACTOR_OBS: obs} if self._boxed else dict(obs)
        return {**actor, CRITIC_STATE: state}

    def reset(self) -> Any:
        obs = self.venv.reset()
        return self._merge(obs, self.base.state_observations())

    def step_wait(self) -> tuple[Any, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, rewards, dones, infos = self.venv.step_wait()
        for info in infos:
            if "terminal_observation" in info:
                info["terminal_observation"] = self._merge(
                    info["terminal_observation"], info["terminal_state"]
                )
        return self._merge(obs, self.base.state_observations()), rewards, dones, infos
