"""``TrackletStream``: the per-frame tracklet pipeline of one stream of images.

Detect, drop detections at random, track, and build every agent's graph. The PettingZoo
``SemanticTrackletWrapper`` runs one stream; a batched env runs one per arena.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from wrappers.detections import Detections
from wrappers.ego import EgoResolver
from wrappers.graph import TrackletGraphs
from wrappers.tracker import Tracker, TrackState

# The spawn key of the dropping's stream of a seed ("drop" in ASCII).
DROP_STREAM = 0x64726F70


def check_drop_rate(who: str, drop_rate: object, name: str = "drop_rate") -> float:
    """``drop_rate`` as a float, or a ``TypeError``/``ValueError`` unless it is a number in
    ``[0, 1)``: the one check of a detection drop rate, which every owner of a
    :class:`TrackletStream` calls.

    The message starts ``"{who}: {name}"``, or ``name`` alone when ``who`` is empty (a command
    line, where ``name`` is the flag).
    """
    prefix = f"{who}: {name}" if who else name
    if isinstance(drop_rate, bool) or not isinstance(
        drop_rate, (int, float, np.integer, np.floating)
    ):
        raise TypeError(f"{prefix} must be a float in [0, 1), got {drop_rate!r}")
    if not 0.0 <= float(drop_rate) < 1.0:
        raise ValueError(f"{prefix} must be a float in [0, 1), got {drop_rate!r}")
    return float(drop_rate)


class TrackletStream:
    """Semantic tracklets of one image stream.

    Args:
        who: the owner's name, for error messages.
        detector: a callable ``image -> wrappers.Detections`` with roles ``roles``.
        roles: the role names the detector must return.
        graphs: builds the nodes (its categories and ``k``, ``history`` fix the layout).
        ego: which track is each agent.
        tracker: reset on every episode's first frame.
        drop_rate: probability in ``[0, 1)`` of dropping each detection (never on a first frame,
            so that tracks start complete), drawn from ``rng`` (see :meth:`seed`); the owner
            checks it with :func:`check_drop_rate`.

    After each :meth:`observe`: ``last_image``, ``last_detections``, ``tracks`` (the
    ``TrackState``), ``trail`` (the last ``history`` track positions, most recent first),
    ``ego_tracks`` (each agent's track) and ``neighbours`` (each agent's node tracks, ``-1`` for
    padding) describe the frame, e.g. for ``wrappers.draw_tracks``.
    """

    def __init__(
        self,
        who: str,
        detector: Callable[[np.ndarray], Detections],
        roles: tuple[str, ...],
        graphs: TrackletGraphs,
        ego: EgoResolver,
        tracker: Tracker,
        drop_rate: float = 0.0,
    ) -> None:
        self.who = who
        self.detector = detector
        self.roles = roles
        self.graphs = graphs
        self.ego = ego
        self.tracker = tracker
        self.drop_rate = float(drop_rate)
        self.rng = np.random.default_rng()
        self.last_image: np.ndarray | None = None
        self.last_detections: Detections | None = None
        self.tracks: TrackState | None = None
        self.trail: list[np.ndarray] = []
        agents, rows = len(ego.agents), graphs.k + 1
        self.ego_tracks: np.ndarray = np.full(agents, -1, dtype=np.int64)
        self.neighbours: np.ndarray = np.full((agents, rows), -1, dtype=np.int64)

    def restart(self) -> None:
        """Forget the tracks: the next frame starts new ones."""
        self.tracker.reset()
        self.trail = []

    def seed(self, seed: int | None) -> None:
        """Re-create the dropping generator from ``seed``, as a stream of its own.

        Not ``default_rng(seed)``: vmpe and Gymnasium's seeding build the env's generator from
        the same number that way, so the dropping would replay the env's spawn draws and which
        detections drop would follow where the entities spawned."""
        self.rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(DROP_STREAM,)))

    def observe(self, image: np.ndarray, first: bool) -> tuple[np.ndarray, np.ndarray]:
        """Process one frame (``first``: an episode's first); return every agent's ``nodes``
        ``(agents, k + 1, D)`` and ``mask`` ``(agents, k + 1)``."""
        detections = self.detector(image)
        if not isinstance(detections, Detections):
            raise TypeError(
                f"{self.who}: the detector returned {type(detections).__name__}; allowed: a "
                f"wrappers.Detections"
            )
        if detections.role_names != self.roles:
            raise ValueError(
                f"{self.who}: the detector returned roles {detections.role_names!r}; expected "
                f"{self.roles!r}"
            )
        if self.drop_rate > 0.0 and not first and len(detections):
            detections = detections.select(self.rng.random(len(detections)) >= self.drop_rate)
        if first:
            self.restart()
        state = self.tracker.update(detections)
        height, width = image.shape[:2]
        if first:
            self.graphs.reset(state, height, width)
        else:
            self.graphs.push(state, height, width)
        self.trail = [state.xy, *self.trail[: self.graphs.history - 1]]
        ego = self.ego.resolve(state)
        nodes, mask, self.neighbours = self.graphs.build(state, ego, height, width)
        self.last_image, self.last_detections, self.tracks = image, detections, state
        self.ego_tracks = ego
        return nodes, mask
