"""The paper's tracking step: assignment of unordered detections to ordered tracks.

Given the tracks of frame ``t - 1`` and the detections of frame ``t``, the assignment minimises
the sum of ``||c_track - c_detection||^2 + d(role_track, role_detection)`` (Eq. tracking of Liu
et al., IROS 2021). The problem is unbalanced (as many tracks as objects seen so far, as many
detections as found now); zero-cost surrogate rows or columns make it square, and
``scipy.optimize.linear_sum_assignment`` solves it (unless each track's cheapest detection is a
different one: that choice is then already optimal). A track matched to a detection takes its role
and position; a track matched to a surrogate keeps its last role and position and is flagged as
not seen. A detection matched to a surrogate (more detections than tracks) is dropped.

Tracks are created from the first frame's detections, in the detector's order; their number is
then fixed for the episode. With ``n_tracks`` given instead, there are always ``n_tracks`` tracks:
the first frame's detections fill the first ones, the others are "unborn" and each is born at the
first detection that no born track takes (an unborn track costs ``birth_cost`` to match, more than
any born track of the right role nearby). Detections beyond the track count are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

from wrappers.detections import Detections

DEFAULT_ROLE_COST = 1e8
"""Zero-one role cost in squared pixels: more than any squared distance in a 7,000 px image."""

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

    ``all_born`` is kept once known (the tracker sets it when it knows it for free); it is not a
    constructor argument, so ``dataclasses.replace`` never carries a stale one over.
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
    _known_all_born: bool | None = field(default=None, init=False, repr=False)

    def __len__(self) -> int:
        return int(self.role.shape[0])

    @property
    def all_born(self) -> bool:
        """Whether every track is born."""
        if self._known_all_born is None:
            object.__setattr__(self, "_known_all_born", bool(self.born.all()))
        return self._known_all_born


def role_cost_matrix(role_distance: float | np.ndarray, n_roles: int) -> np.ndarray:
    """The ``(R, R)`` role distance: ``c * (1 - I)`` for a scalar ``c``, else the matrix given."""
    if np.ndim(role_distance) == 0:
        cost = float(role_distance)
        if not np.isfinite(cost) or cost < 0:
            raise ValueError(f"Tracker: role_distance must be finite and >= 0, got {cost!r}")
        return cost * (1.0 - np.eye(n_roles))
    matrix = np.asarray(role_distance, dtype=np.float64)
    if matrix.shape != (n_roles, n_roles):
        raise ValueError(
            f"Tracker: role_distance matrix must have shape ({n_roles}, {n_roles}) for "
            f"{n_roles} roles, got {matrix.shape}"
        )
    if not np.all(np.isfinite(matrix)) or np.any(matrix < 0):
        raise ValueError("Tracker: role_distance matrix entries must be finite and >= 0")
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
) -> TrackState:
    """One tracking step, a pure function of the previous tracks and the new detections.

    Args:
        state: tracks after the previous frame.
        detections: this frame's detections (same ``role_names`` as the tracks).
        role_cost: ``(R, R)`` role distance, e.g. from :func:`role_cost_matrix`.
        birth_cost: cost of matching an unborn track; default the largest role cost.
        motion: ``"none"`` (the paper: distances to the last positions) or
            ``"constant_velocity"`` (distances to the last positions moved on by the last
            velocity for each frame since the last match); the stored positions are always the
            last matched ones.
    """
    _check_detections(detections)
    if detections.role_names is not state.role_names and detections.role_names != state.role_names:
        raise ValueError(
            f"Tracker: detections have roles {detections.role_names!r} but the tracks have "
            f"{state.role_names!r}; a detector must keep one role vocabulary"
        )
    t, m = len(state), len(detections)
    # Rows are tracks, columns detections; zero padding to a square is the surrogate matches.
    every_hit = False
    if t and m:
        origin = state.xy
        if motion == "constant_velocity":
            origin = origin + state.velocity * (state.missed + 1)[:, None]
        block = cdist(origin, detections.xy, "sqeuclidean")
        # (Two takes: a fraction of the cost of the equivalent fancy index.)
        block += role_cost.take(state.role, axis=0).take(detections.roles, axis=1)
        if not state.all_born:
            unborn = np.flatnonzero(~state.born)
            base = role_cost.max() if birth_cost is None else birth_cost
            # A tiny rising cost, so that the earliest unborn track is born first.
            block[unborn] = (base + 1e-3 * np.arange(unborn.size))[:, None]
        match = _nearest_if_distinct(block) if t <= m else None
        every_hit = match is not None  # each track took a real detection
        if match is None:
            cost = block
            if t != m:
                cost = np.zeros((max(t, m), max(t, m)))
                cost[:t, :m] = block
            # Rows come back as 0..size-1 in order: the first t columns are the tracks' matches.
            match = linear_sum_assignment(cost)[1][:t]
            every_hit = t <= m or bool((match < m).all())
    else:
        match = np.full(t, m, dtype=np.int64)  # nothing to match: every track to a surrogate
    if motion == "constant_velocity":
        velocity = state.velocity.copy()
    else:
        velocity = state.velocity  # unused: shared, never written
    if every_hit:
        xy, role = detections.xy.take(match, axis=0), detections.roles.take(match)
        hit = match < m  # all true
        missed, detection, born = np.zeros(t, np.int64), match, hit
        if motion == "constant_velocity":
            again = state.seen
            velocity[again] = xy[again] - state.xy[again]
            velocity[~again] = 0.0
        all_born: bool | None = True
    else:
        hit = match < m
        det = match[hit]
        xy = state.xy.copy()
        xy[hit] = detections.xy[det]
        role = state.role.copy()
        role[hit] = detections.roles[det]
        missed = np.where(hit, 0, state.missed + 1)
        detection = np.where(hit, match, -1)
        born = state.born | hit
        if motion == "constant_velocity":
            again = hit & state.seen
            velocity[again] = xy[again] - state.xy[again]
            velocity[hit & ~state.seen] = 0.0
        all_born = True if state._known_all_born else None
    out = TrackState(
        xy, role, hit, born, missed, detection, velocity, state.frame + 1, state.role_names
    )
    if all_born is not None:
        object.__setattr__(out, "_known_all_born", all_born)
    return out


def _nearest_if_distinct(block: np.ndarray) -> np.ndarray | None:
    """Each track's cheapest detection, if no two tracks share one; else ``None``.

    With at least as many detections as tracks, no assignment costs less than the sum of the
    rows' minima, so one that reaches it is optimal: the common frame needs no solver.
    """
    nearest = block.argmin(axis=1)
    chosen = nearest.tolist()
    if len(set(chosen)) == len(chosen):  # (a set of a few ints beats any numpy check here)
        return nearest
    return None


def _check_detections(detections: object) -> None:
    if not isinstance(detections, Detections):
        raise TypeError(
            f"Tracker: detections must be a wrappers.Detections, got {type(detections).__name__}"
        )


class Tracker:
    """Stateful wrapper of :func:`init_tracks` and :func:`update_tracks` for one stream.

    Args:
        role_distance: a scalar ``c`` (zero-one role loss scaled by ``c``, in squared pixels;
            the default makes any role change cost more than any in-image move) or an
            ``(R, R)`` matrix of role distances.
        n_tracks: a fixed number of tracks; default one per detection of the first frame.
        birth_cost: cost of matching an unborn track (only with ``n_tracks``).
        motion: ``"none"`` (the paper) or ``"constant_velocity"``; see :func:`update_tracks`.
    """

    def __init__(
        self,
        role_distance: float | np.ndarray = DEFAULT_ROLE_COST,
        *,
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
        if np.ndim(role_distance) == 0:
            role_cost_matrix(role_distance, 1)  # validates the scalar now
        if motion not in MOTION_MODELS:
            raise ValueError(f"Tracker: motion must be one of {MOTION_MODELS}, got {motion!r}")
        self.motion = motion
        self.role_distance = role_distance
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
                self._state, detections, self._role_cost, self.birth_cost, self.motion
            )
        return self._state
