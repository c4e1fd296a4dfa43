"""``SemanticTrackletWrapper``: pixels to per-agent graphs of semantic tracklets."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from wrappers.base import ObservationWrapperBase
from wrappers.color_detector import ColorDetector
from wrappers.detections import Detections
from wrappers.ego import EgoFn, EgoResolver
from wrappers.graph import UNSEEN_MODES, TrackletGraphs
from wrappers.image_source import ImageSource, check_image_source, grab_image
from wrappers.palette import env_palette
from wrappers.stream import TrackletStream, check_drop_rate
from wrappers.tracker import Tracker, TrackState

OBS_FORMATS = ("dict", "box")


class SemanticTrackletWrapper(ObservationWrapperBase):
    """Replace each agent's observation by its graph of the K nearest semantic tracklets.

    Every step: take the shared image (``image_source``), detect objects (``detector``), drop
    each detection with probability ``drop_rate``, track (``tracker``), and build per agent the
    nodes of its own track and its ``k`` nearest tracks, each node the last ``history`` frames
    of [role one-hot ("self", "teammate", other roles), coordinates in [-1, 1], distances to the
    four image edges, seen flag, offset from the agent's own node] (see ``wrappers.graph``).
    Rewards, terminations and infos pass through unchanged; tracks reset on ``reset()``.

    Observation space of every agent, with ``D = history * (n_categories + 9)``:

    - ``obs_format="dict"``: ``Dict(nodes=Box((k + 1, D)), mask=Box(0, 1, (k + 1,)))``;
    - ``obs_format="box"``: ``Box((k + 1, D + 1))``, the mask as the last column.

    Args:
        env: a PettingZoo ParallelEnv whose shared image the wrapper can get.
        detector: any callable ``image -> wrappers.Detections``, e.g. ``ColorDetector``;
            default ``ColorDetector(env.unwrapped.palette, single=...)`` with the palette roles
            named like an agent as single objects (the fast path; the env must have a palette).
        ego: which track is each agent: ``None`` (the role named like the agent), a mapping
            ``agent -> role`` (the first track of that role), or a callable
            ``(agent, tracks) -> track index`` such as ``wrappers.ego_by_order``.
        k: neighbours per agent besides itself (>= 1); missing ones are masked padding.
        history: frames per node (>= 1); the paper uses 4.
        drop_rate: probability in ``[0, 1)`` of dropping each detection before tracking (the
            paper's robustness study), drawn from a generator seeded by ``reset(seed=...)``;
            the first frame of an episode is never dropped, so that tracks start complete.
        unseen: what a node shows in a frame where its track was not seen (a dropped, missed
            or hidden detection): ``"keep"`` (the paper's tracker: the last role and position,
            seen flag 0) or ``"blank"`` (zeros, as before the track's birth).
        image_source: ``"observation"`` (any agent's observation; all are the same image),
            ``"render"`` (``env.render()`` in ``rgb_array`` mode), ``"state"`` (``env.state()``),
            or a callable ``(env, observations) -> image``.
        roles: the detector's role names; default ``detector.roles``.
        team_roles: roles whose tracks are "self"/"teammate"; default the roles named like an
            agent plus the roles ``ego`` names.
        tracker: the tracker to use (default ``Tracker()``); it is reset on ``reset()``.
        obs_format: ``"dict"`` or ``"box"``.
    """

    def __init__(
        self,
        env: ParallelEnv,
        detector: Callable[[np.ndarray], Detections] | None = None,
        *,
        ego: Mapping[str, str] | EgoFn | None = None,
        k: int = 6,
        history: int = 4,
        drop_rate: float = 0.0,
        unseen: str = "keep",
        image_source: ImageSource = "observation",
        roles: Sequence[str] | None = None,
        team_roles: Sequence[str] | None = None,
        tracker: Tracker | None = None,
        obs_format: str = "dict",
    ) -> None:
        super().__init__(env)
        who = type(self).__name__
        if detector is None:
            palette = env_palette(
                who,
                env,
                " for the default detector; pass a detector, e.g. ColorDetector({role: (r, g, b)})",
            )
            own = [a for a in self.possible_agents if a in palette]
            detector = ColorDetector(palette, single=own)
        if not callable(detector):
            raise TypeError(
                f"{who}: detector must be a callable image -> wrappers.Detections, got "
                f"{type(detector).__name__}"
            )
        roles = getattr(detector, "roles", None) if roles is None else roles
        if roles is None:
            raise ValueError(
                f"{who}: the detector {detector!r} has no .roles; pass roles=(role names)"
            )
        if isinstance(roles, str) or not all(isinstance(r, str) for r in roles) or not roles:
            raise TypeError(f"{who}: roles must be a non-empty sequence of str, got {roles!r}")
        for name, value, low in (("k", k, 1), ("history", history, 1)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"{who}: {name} must be an int >= {low}, got {value!r}")
        drop_rate = check_drop_rate(who, drop_rate)
        if unseen not in UNSEEN_MODES:
            raise ValueError(f"{who}: unseen must be one of {UNSEEN_MODES}, got {unseen!r}")
        if obs_format not in OBS_FORMATS:
            raise ValueError(f"{who}: obs_format must be one of {OBS_FORMATS}, got {obs_format!r}")
        if tracker is not None and not isinstance(tracker, Tracker):
            raise TypeError(f"{who}: tracker must be a wrappers.Tracker, got {tracker!r}")
        check_image_source(who, env, image_source)
        self.detector = detector
        self.roles: tuple[str, ...] = tuple(roles)
        self.image_source = image_source
        self.drop_rate = float(drop_rate)
        self.obs_format = obs_format
        self.tracker = Tracker() if tracker is None else tracker
        self._ego = EgoResolver(who, ego, self.possible_agents, self.roles)
        if team_roles is None:
            team = set(self.possible_agents) | self._ego.roles
        else:
            unknown = sorted(set(team_roles) - set(self.roles))
            if unknown:
                raise ValueError(
                    f"{who}: team_roles {unknown!r} are not among the roles {self.roles!r}"
                )
            team = set(team_roles)
        self.unseen = unseen
        self.graphs = TrackletGraphs(
            self.roles, [r for r in self.roles if r in team], k, history, unseen
        )
        self.k = int(k)
        self.history = int(history)
        self.metadata["name"] = f"{self.metadata.get('name', type(env).__name__)}_tracklets"
        self._agent_row = {a: i for i, a in enumerate(self.possible_agents)}
        low, high = self.graphs.low_high()
        rows = self.k + 1
        for agent in self.possible_agents:
            if obs_format == "dict":
                space: spaces.Space = spaces.Dict(
                    {
                        "nodes": spaces.Box(
                            np.tile(low, (rows, 1)), np.tile(high, (rows, 1)), dtype=np.float32
                        ),
                        "mask": spaces.Box(0.0, 1.0, (rows,), dtype=np.float32),
                    }
                )
            else:
                space = spaces.Box(
                    np.tile(np.append(low, np.float32(0.0)), (rows, 1)),
                    np.tile(np.append(high, np.float32(1.0)), (rows, 1)),
                    dtype=np.float32,
                )
            self._observation_spaces[agent] = space
        self.stream = TrackletStream(
            who, detector, self.roles, self.graphs, self._ego, self.tracker, self.drop_rate
        )

    # What the last frame showed (for wrappers.draw_wrapper): see TrackletStream.
    @property
    def last_image(self) -> np.ndarray | None:
        return self.stream.last_image

    @property
    def last_detections(self) -> Detections | None:
        return self.stream.last_detections

    @property
    def tracks(self) -> TrackState | None:
        return self.stream.tracks

    @property
    def trail(self) -> list[np.ndarray]:
        return self.stream.trail

    @property
    def ego_tracks(self) -> np.ndarray:
        return self.stream.ego_tracks

    @property
    def neighbours(self) -> np.ndarray:
        return self.stream.neighbours

    @property
    def categories(self) -> tuple[str, ...]:
        """The role one-hot categories of a node: ``("self", "teammate", *other roles)``."""
        return self.graphs.categories

    def feature_names(self) -> tuple[str, ...]:
        """The name of each column of ``nodes`` (``t-0`` is the latest frame)."""
        return self.graphs.feature_names()

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        """Reset the env and the tracker; ``seed`` also seeds the detection dropping."""
        obs, infos = self.env.reset(seed=seed, options=options)
        if seed is not None:
            self.stream.seed(seed)
        self.stream.restart()
        if not obs and self.image_source == "observation":
            return {}, infos
        return self._process(obs, first=True), infos

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, Any], ...]:
        """Step the env and return tracklet observations for the agents it observed."""
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        if not obs and self.image_source == "observation":
            return {}, rewards, terminations, truncations, infos
        return self._process(obs, first=False), rewards, terminations, truncations, infos

    def _process(self, obs: Mapping[str, Any], first: bool) -> dict[str, Any]:
        image = grab_image(type(self).__name__, self.env, self.image_source, obs)
        nodes, mask = self.stream.observe(image, first)
        out: dict[str, Any] = {}
        rows = self._agent_row
        if self.obs_format == "dict":
            for agent in obs:
                i = rows[agent]
                out[agent] = {"nodes": nodes[i], "mask": mask[i]}
        else:
            packed = np.concatenate((nodes, mask[..., None]), axis=-1)
            for agent in obs:
                out[agent] = packed[rows[agent]]
        return out
