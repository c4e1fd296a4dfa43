"""The paper's tracking step: assignment of unordered detections to ordered tracks.

Given the tracks of frame ``t - 1`` and the detections of frame ``t``, the assignment minimises
the sum of ``||c_track - c_detection||^2 + d(role_track, role_detection)`` (Eq. tracking of Liu
et al., IROS 2021) over the pairs inside a gate, and ``scipy.optimize.linear_sum_assignment``
solves it. The problem is unbalanced (as many tracks as objects seen so far, as many detections
as found now): as in the paper, as many tracks as possible take a detection, and the others are
matched to surrogates; a track matched to a surrogate keeps its last role and position and is
flagged as not seen, and a detection no track takes is dropped.

The gate, as in SORT's IoU threshold: a track never takes a detection of a role whose role
distance is infinite (by default every other role: roles never change), nor one farther than
``max_distance`` pixels per frame since the track was last seen. It is missed instead.

Tracks are created from the first frame's detections, in the detector's order; their number is
then fixed for the episode. With ``n_tracks`` given instead, there are always ``n_tracks`` tracks:
the first frame's detections fill the first ones, the others are "unborn" and each is born at the
first detection that no born track takes (an unborn track costs ``birth_cost`` to match, more than
any born track of the right role nearby, and is outside no gate). Detections beyond the track
count are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

from wrappers.detections import Detections

DEFAULT_ROLE_COST = 1e8
"""A finite cost in squared pixels, more than any squared distance in a 7,000 px image: the
default birth cost, and, passed as ``role_distance``, the paper's zero-one role loss at a scale
where a track changes role only when no detection of its own role fits."""

DEFAULT_MAX_DISTANCE = 16.0
"""Default distance gate, in pixels per frame since a track was last seen: over twice the
fastest step of any vmpe entity in an 84 px image (benchmarks/entity_speed.py)."""

MOTION_MODELS = ("none", "constant_velocity")


@dataclass(frozen=True, slots=True, eq=False)
class TrackState:
    """Ordered tracks after a frame; immutable, so a state can be kept or shared.

    Attributes:
        xy: ``(T, 2)`` float64 last known pixel position of each track.
        role: ``(T,)`` int64 last known role index (into ``role_names``).
        seen: ``(T,)`` bool, matched to a detection in the latest frame.
        born: ``(T,)`` bool, matched at least once (always true without ``n_tracks``).
        missed: ``(T,)`` int64 consecutive frames without a match.
        detection: ``(T,)`` int64 index of the matched detection in the latest frame, or -1.
        velocity: ``(T, 2)`` float64 pixels per frame between the last two matches (zero until a
            track is matched twice in a row); used only by ``motion="constant_velocity"``.
        frame: frames seen since the tracks were created (0 on the first).
        role_names: the role vocabulary of the detections.
    """

    xy: np.ndarray
    role: np.ndarray
    seen: np.ndarray
    born: np.ndarray
    missed: np.ndarray
    detection: np.ndarray
    velocity: np.ndarray
    frame: int
    role_names: tuple[str, ...]

    def __len__(self) -> int:
        return int(self.role.shape[0])

    @property
    def all_born(self) -> bool:
        """Whether every track is born."""
        return bool(self.born.all())


def role_cost_matrix(role_distance: float | np.ndarray, n_roles: int) -> np.ndarray:
    """The ``(R, R)`` role distance: ``c`` off the diagonal and 0 on it for a scalar ``c``
    (``inf``: roles never change), else the matrix given (``inf`` entries are gated out)."""
    if np.ndim(role_distance) == 0:
        cost = float(role_distance)
        if np.isnan(cost) or cost < 0:
            raise ValueError(f"Tracker: role_distance must be >= 0 (inf allowed), got {cost!r}")
        return np.where(np.eye(n_roles, dtype=bool), 0.0, cost)
    matrix = np.asarray(role_distance, dtype=np.float64)
    if matrix.shape != (n_roles, n_roles):
        raise ValueError(
            f"Tracker: role_distance matrix must have shape ({n_roles}, {n_roles}) for "
            f"{n_roles} roles, got {matrix.shape}"
        )
    if np.any(np.isnan(matrix)) or np.any(matrix < 0):
        raise ValueError("Tracker: role_distance matrix entries must be >= 0 (inf allowed)")
    return matrix


def init_tracks(detections: Detections, n_tracks: int | None = None) -> TrackState:
    """Tracks from the first frame: one per detection, or ``n_tracks`` (extra ones unborn)."""
    _check_detections(detections)
    m = len(detections)
    t = m if n_tracks is None else int(n_tracks)
    used = min(m, t)
    xy = np.zeros((t, 2))
    xy[:used] = detections.xy[:used]
    role = np.zeros(t, dtype=np.int64)
    role[:used] = detections.roles[:used]
    born = np.arange(t) < used
    detection = np.where(born, np.arange(t), -1)
    return TrackState(
        xy,
        role,
        born.copy(),
        born,
        np.zeros(t, np.int64),
        detection,
        np.zeros((t, 2)),
        0,
        detections.role_names,
    )


def update_tracks(
    state: TrackState,
    detections: Detections,
    role_cost: np.ndarray,
    birth_cost: float | None = None,
    motion: str = "none",
    max_distance: float | None = None,
) -> TrackState:
    """One tracking step, a pure function of the previous tracks and the new detections.

    Args:
        state: tracks after the previous frame.
        detections: this frame's detections (same ``role_names`` as the tracks).
        role_cost: ``(R, R)`` role distance, e.g. from :func:`role_cost_matrix`; a pair at an
            infinite role distance is outside the gate.
        birth_cost: cost of matching an unborn track; default the larger of
            ``DEFAULT_ROLE_COST`` and the largest finite role distance.
        motion: ``"none"`` (the paper: distances to the last positions) or
            ``"constant_velocity"`` (distances to the last positions moved on by the last
            velocity for each frame since the last match); the stored positions are always the
            last matched ones.
        max_distance: the distance gate in pixels per frame since a track was last seen (a
            track missed ``n`` frames reaches ``(n + 1) * max_distance``); ``None``: no gate.
    """
    _check_detections(detections)
    if detections.role_names is not state.role_names and detections.role_names != state.role_names:
        raise ValueError(
            f"Tracker: detections have roles {detections.role_names!r} but the tracks have "
            f"{state.role_names!r}; a detector must keep one role vocabulary"
        )
    t, m = len(state), len(detections)
    match = np.full(t, -1, dtype=np.int64)
    if t and m:
        origin = state.xy
        if motion == "constant_velocity":
            origin = origin + state.velocity * (state.missed + 1)[:, None]
        block = cdist(origin, detections.xy, "sqeuclidean")  # rows tracks, columns detections
        if max_distance is not None:
            reach = max_distance * (state.missed + 1)
            block[block > (reach * reach)[:, None]] = np.inf
        block += role_cost.take(state.role, axis=0).take(detections.roles, axis=1)
        if not state.born.all():
            unborn = np.flatnonzero(~state.born)
            base = birth_cost
            if base is None:
                finite = role_cost[np.isfinite(role_cost)]
                base = max(DEFAULT_ROLE_COST, float(finite.max(initial=0.0)))
            # A tiny rising cost, so that the earliest unborn track is born first.
            block[unborn] = (base + 1e-3 * np.arange(unborn.size))[:, None]
        match = _assign(block)
    hit = match >= 0
    det = match[hit]
    xy = state.xy.copy()
    xy[hit] = detections.xy[det]
    role = state.role.copy()
    role[hit] = detections.roles[det]
    velocity = state.velocity
    if motion == "constant_velocity":
        velocity = velocity.copy()
        again = hit & state.seen
        velocity[again] = xy[again] - state.xy[again]
        velocity[hit & ~state.seen] = 0.0
    return TrackState(
        xy,
        role,
        hit,
        state.born | hit,
        np.where(hit, 0, state.missed + 1),
        match,
        velocity,
        state.frame + 1,
        state.role_names,
    )


def _assign(block: np.ndarray) -> np.ndarray:
    """The detection of each track (row), or -1 for a surrogate: as many tracks as possible
    take a detection inside the gate (a finite entry), at the least total cost."""
    t, m = block.shape
    nearest = block.argmin(axis=1)
    # Each track's cheapest detection, if all are distinct and inside the gate, is optimal: no
    # assignment costs less than the sum of the rows' minima. (A set of a few ints beats any
    # numpy check here.)
    if len(set(nearest.tolist())) == t and block.min(axis=1).max() < np.inf:
        return nearest
    finite = block[np.isfinite(block)]
    if not finite.size:
        return np.full(t, -1, dtype=np.int64)
    # A surrogate costs more than any whole assignment inside the gate, so that the solver
    # matches as many tracks as it can (the paper's balanced problem), then minimises the cost.
    surrogate = 1.0 + t * float(finite.max())
    cost = np.hstack((block, np.full((t, t), surrogate)))
    columns = linear_sum_assignment(cost)[1]  # rows come back as 0..t-1 in order
    return np.where(columns < m, columns, -1)


def _check_detections(detections: object) -> None:
    if not isinstance(detections, Detections):
        raise TypeError(
            f"Tracker: detections must be a wrappers.Detections, got {type(detections).__name__}"
        )


class Tracker:
    """Stateful wrapper of :func:`init_tracks` and :func:`update_tracks` for one stream.

    Args:
        role_distance: a scalar ``c`` (zero-one role loss scaled by ``c``, in squared pixels)
            or an ``(R, R)`` matrix of role distances. An infinite distance is outside the
            gate: the default ``inf`` never lets a track change its role.
        max_distance: the distance gate in pixels per frame since a track was last seen
            (``None``: no distance gate). The default suits vmpe's 84 px images; scale it with
            the image and with how fast objects move in pixels.
        n_tracks: a fixed number of tracks; default one per detection of the first frame.
        birth_cost: cost of matching an unborn track (only with ``n_tracks``).
        motion: ``"none"`` (the paper) or ``"constant_velocity"``; see :func:`update_tracks`.
    """

    def __init__(
        self,
        role_distance: float | np.ndarray = np.inf,
        *,
        max_distance: float | None = DEFAULT_MAX_DISTANCE,
        n_tracks: int | None = None,
        birth_cost: float | None = None,
        motion: str = "none",
    ) -> None:
        if n_tracks is not None and (
            isinstance(n_tracks, bool)
            or not isinstance(n_tracks, (int, np.integer))
            or n_tracks < 0
        ):
            raise ValueError(f"Tracker: n_tracks must be None or an int >= 0, got {n_tracks!r}")
        if max_distance is not None and (
            isinstance(max_distance, bool)
            or not isinstance(max_distance, (int, float, np.integer, np.floating))
            or not 0 < max_distance < np.inf
        ):
            raise ValueError(
                f"Tracker: max_distance must be None or a finite number > 0, got {max_distance!r}"
            )
        if np.ndim(role_distance) == 0:
            role_cost_matrix(role_distance, 1)  # validates the scalar now
        if motion not in MOTION_MODELS:
            raise ValueError(f"Tracker: motion must be one of {MOTION_MODELS}, got {motion!r}")
        self.motion = motion
        self.role_distance = role_distance
        self.max_distance = None if max_distance is None else float(max_distance)
        self.n_tracks = n_tracks
        self.birth_cost = birth_cost
        self._role_cost: np.ndarray | None = None
        self._state: TrackState | None = None

    @property
    def state(self) -> TrackState | None:
        """The tracks after the latest frame, or ``None`` before the first."""
        return self._state

    def reset(self) -> None:
        """Forget all tracks; the next frame creates new ones."""
        self._state = None

    def update(self, detections: Detections) -> TrackState:
        """Track one frame and return the new state."""
        if self._state is None:
            self._state = init_tracks(detections, self.n_tracks)
            if self._role_cost is None or self._role_cost.shape[0] != len(detections.role_names):
                self._role_cost = role_cost_matrix(self.role_distance, len(detections.role_names))
        else:
            assert self._role_cost is not None
            self._state = update_tracks(
                self._state,
                detections,
                self._role_cost,
                self.birth_cost,
                self.motion,
                self.max_distance,
            )
        return self._state
