"""The tracking step: assignment with surrogate matches, keep-last, role costs, purity."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

from wrappers import Detections, Tracker, TrackState
from wrappers.tracker import DEFAULT_ROLE_COST, init_tracks, role_cost_matrix, update_tracks

ROLES = ("agent", "landmark")


def dets(xy: list | np.ndarray, roles: list[int] | None = None) -> Detections:
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    r = np.zeros(len(xy), np.int64) if roles is None else np.asarray(roles, np.int64)
    return Detections(xy, r, ROLES)


def scatter(rng: np.random.Generator, n: int, spacing: float) -> np.ndarray:
    """``n`` points on a jittered grid at least ``spacing`` apart, inside an 84 px image."""
    side = int(np.ceil(np.sqrt(n)))
    cells = rng.permutation(side * side)[:n]
    base = np.stack((cells % side, cells // side), axis=1) * spacing + 5.0
    return base + rng.uniform(-0.1, 0.1, base.shape) * spacing


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 9))
def test_identities_kept_when_moves_are_under_half_the_separation(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    spacing = 20.0
    xy = scatter(rng, n, spacing)
    separation = np.linalg.norm(xy[:, None] - xy[None], axis=-1)
    np.fill_diagonal(separation, np.inf)
    half = separation.min() / 2 if n > 1 else spacing / 2
    tracker = Tracker()
    tracker.update(dets(xy))
    for _ in range(5):
        # Every object moves by less than half the smallest separation, in any direction.
        angle = rng.uniform(0, 2 * np.pi, n)
        step = rng.uniform(0, 0.45, n)[:, None] * half
        moved = xy + step * np.stack((np.cos(angle), np.sin(angle)), axis=1)
        perm = rng.permutation(n)
        state = tracker.update(dets(moved[perm]))
        assert np.allclose(state.xy, moved)
        assert state.seen.all()
        assert perm[state.detection].tolist() == list(range(n))
        xy = moved
        separation = np.linalg.norm(xy[:, None] - xy[None], axis=-1)
        np.fill_diagonal(separation, np.inf)
        half = separation.min() / 2 if n > 1 else spacing / 2


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 10))
def test_tracking_is_invariant_to_the_order_of_detections(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    first = dets(rng.uniform(0, 84, (n, 2)), rng.integers(0, 2, n).tolist())
    state = init_tracks(first)
    cost = role_cost_matrix(DEFAULT_ROLE_COST, 2)
    m = int(rng.integers(0, n + 3))
    nxt = dets(rng.uniform(0, 84, (m, 2)), rng.integers(0, 2, m).tolist())
    perm = rng.permutation(m)
    a = update_tracks(state, nxt, cost)
    b = update_tracks(state, nxt.select(perm), cost)
    # Ties aside (probability zero with continuous positions), the same tracks move the same way.
    assert np.array_equal(a.xy, b.xy) and np.array_equal(a.role, b.role)
    assert np.array_equal(a.seen, b.seen)
    mapped = np.full(n, -1)
    mapped[b.seen] = perm[b.detection[b.seen]]
    assert np.array_equal(mapped, a.detection)


def test_a_missed_detection_keeps_the_track_where_it_was() -> None:
    tracker = Tracker()
    tracker.update(dets([[10, 10], [50, 50], [70, 20]]))
    state = tracker.update(dets([[11, 10], [70, 21]]))
    assert state.seen.tolist() == [True, False, True]
    assert state.xy[1].tolist() == [50, 50]
    assert state.missed.tolist() == [0, 1, 0]
    assert state.detection.tolist() == [0, -1, 1]
    state = tracker.update(dets([[12, 10], [70, 22]]))
    assert state.xy[1].tolist() == [50, 50] and state.missed[1] == 2


def test_a_reappearing_object_is_reassigned_to_its_own_track() -> None:
    tracker = Tracker()
    tracker.update(dets([[10, 10], [50, 50], [70, 20]], [0, 1, 1]))
    tracker.update(dets([[11, 10], [70, 21]], [0, 1]))
    tracker.update(dets([[12, 10], [70, 22]], [0, 1]))
    state = tracker.update(dets([[52, 49], [13, 10], [70, 23]], [1, 0, 1]))
    assert state.seen.all()
    assert state.detection.tolist() == [1, 0, 2]
    assert state.xy[1].tolist() == [52, 49] and state.missed[1] == 0


def test_a_role_mismatch_costs_more_than_any_in_image_distance() -> None:
    # An agent track and a landmark track at opposite corners of a 700 px image: each detection
    # sits on the other's track, but roles win over distance (no gate: the paper's cost alone).
    tracker = Tracker(DEFAULT_ROLE_COST, max_distance=None)
    tracker.update(dets([[0, 0], [699, 699]], [0, 1]))
    state = tracker.update(dets([[0, 0], [699, 699]], [1, 0]))
    assert state.detection.tolist() == [1, 0]
    assert state.role.tolist() == [0, 1]
    assert DEFAULT_ROLE_COST > 2 * 7000**2


def test_a_track_takes_another_role_only_at_a_finite_role_distance() -> None:
    tracker = Tracker(role_distance=DEFAULT_ROLE_COST)
    tracker.update(dets([[10, 10]], [0]))
    state = tracker.update(dets([[11, 10]], [1]))
    assert state.role.tolist() == [1] and state.seen.all()
    tracker = Tracker()  # the default gate: roles never change; the track is missed instead
    tracker.update(dets([[10, 10]], [0]))
    state = tracker.update(dets([[11, 10]], [1]))
    assert state.role.tolist() == [0] and state.xy.tolist() == [[10, 10]]
    assert state.detection.tolist() == [-1] and state.missed.tolist() == [1]


def test_the_reported_impossible_match_is_a_miss() -> None:
    # Tracks agent_0, agent_1 and an obstacle; next frame agent_0 is gone and the obstacle's
    # blob splits in two. Agent_0's track must not become an obstacle.
    roles = ("agent_0", "agent_1", "obstacle")
    tracker = Tracker()
    tracker.update(Detections(np.array([[10.0, 10], [60, 60], [40, 12]]), np.arange(3), roles))
    split = Detections(np.array([[61.0, 60], [38, 12], [44, 12]]), np.array([1, 2, 2]), roles)
    state = tracker.update(split)
    assert state.role.tolist() == [0, 1, 2]
    assert state.seen.tolist() == [False, True, True]
    assert state.xy.tolist() == [[10, 10], [61, 60], [38, 12]]  # the nearer half
    assert state.detection.tolist() == [-1, 0, 1]


def test_a_track_never_takes_a_detection_beyond_the_distance_gate() -> None:
    tracker = Tracker(max_distance=10.0)
    tracker.update(dets([[10, 10], [50, 50]]))
    state = tracker.update(dets([[10, 25], [51, 50]]))  # 15 px: beyond one frame's reach
    assert state.seen.tolist() == [False, True] and state.xy[0].tolist() == [10, 10]
    state = tracker.update(dets([[10, 28], [52, 50]]))  # 18 px after one miss: within 20
    assert state.seen.tolist() == [True, True] and state.xy[0].tolist() == [10, 28]
    no_gate = Tracker(max_distance=None)
    no_gate.update(dets([[10, 10], [50, 50]]))
    assert no_gate.update(dets([[10, 80], [51, 50]])).seen.all()


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 9), st.floats(0.0, 0.5), st.floats(0.0, 0.5))
def test_gated_identities_survive_dropped_and_split_detections(
    seed: int, n: int, drop: float, split: float
) -> None:
    """Objects at least 120 px apart move up to 1 px a frame; each frame drops some detections
    and splits others in two (3 px either side). No track changes role, none takes a detection
    beyond its gate, and every seen track sits on its own object.

    The spacing is what makes the last claim hold: under the default gate a track missed k
    frames reaches ``16 (k + 1)`` px, 80 px by the fifth frame, and with objects closer than
    that it may rightly take the spare half of a neighbour's split detection."""
    rng = np.random.default_rng(seed)
    roles = rng.integers(0, 2, n)
    xy = scatter(rng, n, 150.0)
    tracker = Tracker()
    tracker.update(dets(xy, roles.tolist()))
    for _ in range(5):
        before = tracker.state
        xy = xy + rng.uniform(-1, 1, xy.shape)
        kept = rng.random(n) >= drop
        halves = kept & (rng.random(n) < split)
        points = [*xy[kept & ~halves], *(xy[halves] - [3, 0]), *(xy[halves] + [3, 0])]
        labels = [*roles[kept & ~halves], *roles[halves], *roles[halves]]
        perm = rng.permutation(len(points))
        new = dets(np.reshape(points, (-1, 2))[perm], np.asarray(labels, np.int64)[perm].tolist())
        state = tracker.update(new)
        assert state.role.tolist() == roles.tolist()
        reach = tracker.max_distance * (before.missed + 1)
        moved = np.linalg.norm(state.xy - before.xy, axis=1)
        assert np.all(moved[state.seen] <= reach[state.seen])
        assert np.all(np.linalg.norm(state.xy - xy, axis=1)[state.seen] <= 3.0 + 1e-9)
        assert np.all(state.seen == kept)  # a kept object, whole or split, is always found


def test_a_custom_role_distance_matrix_is_used() -> None:
    # Zero role distance: pure nearest-position assignment.
    tracker = Tracker(role_distance=np.zeros((2, 2)))
    tracker.update(dets([[0, 0], [699, 699]], [0, 1]))
    state = tracker.update(dets([[0, 0], [699, 699]], [1, 0]))
    assert state.detection.tolist() == [0, 1]


def test_detections_beyond_the_track_count_are_dropped() -> None:
    tracker = Tracker()
    tracker.update(dets([[10, 10], [50, 50]]))
    state = tracker.update(dets([[30, 70], [51, 50], [11, 10]]))
    assert len(state) == 2
    assert state.detection.tolist() == [2, 1]


def test_n_tracks_gives_unborn_tracks_that_are_born_by_new_objects() -> None:
    tracker = Tracker(n_tracks=3)
    state = tracker.update(dets([[10, 10]]))
    assert len(state) == 3 and state.born.tolist() == [True, False, False]
    state = tracker.update(dets([[60, 60], [11, 10]]))
    assert state.born.tolist() == [True, True, False]
    assert state.detection.tolist() == [1, 0, -1]
    state = tracker.update(dets([[12, 10]]))
    assert state.xy[1].tolist() == [60, 60] and not state.seen[1]
    # More detections than n_tracks: the first ones fill the tracks, the rest are dropped.
    state = Tracker(n_tracks=1).update(dets([[1, 1], [2, 2]]))
    assert len(state) == 1 and state.xy[0].tolist() == [1, 1]


def test_all_born_is_the_born_flags_all_along() -> None:
    tracker = Tracker(n_tracks=3)
    frames = [[[10, 10]], [[60, 60], [11, 10]], [], [[12, 10], [61, 60], [30, 70]], [[13, 10]]]
    for xy in frames:
        state = tracker.update(dets(xy))
        assert state.all_born == bool(state.born.all()), xy
    assert state.all_born
    fields = [getattr(state, f.name) for f in dataclasses.fields(TrackState) if f.init]
    assert TrackState(*fields).all_born
    # A state changed by hand never keeps the old answer.
    unborn = dataclasses.replace(state, born=np.array([True, False, True]))
    assert state.all_born and not unborn.all_born


def test_update_is_pure_and_state_is_shareable() -> None:
    state = init_tracks(dets([[10, 10], [50, 50]]))
    before = (state.xy.copy(), state.seen.copy(), state.missed.copy())
    cost = role_cost_matrix(DEFAULT_ROLE_COST, 2)
    a = update_tracks(state, dets([[12, 10]]), cost)
    b = update_tracks(state, dets([[12, 10]]), cost)
    assert np.array_equal(state.xy, before[0]) and np.array_equal(state.seen, before[1])
    assert np.array_equal(state.missed, before[2])
    assert np.array_equal(a.xy, b.xy) and a is not b


def test_constant_velocity_predicts_through_a_crossing() -> None:
    # Two objects approach on one line; the paper's nearest-last-position rule swaps them when
    # a step is larger than half their gap, the constant-velocity model does not.
    left = [[10.0, 40.0], [20.0, 40.0], [30.0, 40.0], [40.0, 40.0]]
    right = [[60.0, 40.0], [50.0, 40.0], [44.0, 40.0], [38.0, 40.0]]
    results = {}
    for motion in ("none", "constant_velocity"):
        tracker = Tracker(motion=motion)
        for a, b in zip(left, right, strict=True):
            state = tracker.update(dets([a, b]))
        results[motion] = state.xy[0].tolist()
    assert results["constant_velocity"] == [40.0, 40.0]
    assert results["none"] == [38.0, 40.0]


def test_reset_forgets_tracks() -> None:
    tracker = Tracker()
    tracker.update(dets([[10, 10]]))
    tracker.reset()
    assert tracker.state is None
    assert len(tracker.update(dets([[1, 1], [2, 2]]))) == 2


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"role_distance": -1.0}, "role_distance must be >= 0"),
        ({"role_distance": float("nan")}, "role_distance must be >= 0"),
        ({"max_distance": 0.0}, "max_distance must be None or a finite number > 0"),
        ({"max_distance": float("inf")}, "max_distance must be None or a finite number > 0"),
        ({"max_distance": "far"}, "max_distance must be None or a finite number > 0"),
        ({"n_tracks": -1}, "n_tracks must be None or an int >= 0"),
        ({"motion": "kalman"}, "motion must be one of"),
    ],
)
def test_bad_tracker_arguments_are_named(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=f"Tracker: {match}"):
        Tracker(**kwargs)


def test_bad_role_matrix_and_detections_are_named() -> None:
    tracker = Tracker(role_distance=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="must have shape \\(2, 2\\)"):
        tracker.update(dets([[1, 1]]))
    with pytest.raises(TypeError, match=r"Tracker: detections must be a wrappers\.Detections"):
        Tracker().update([(1, 1)])  # type: ignore[arg-type]
    tracker = Tracker()
    tracker.update(dets([[1, 1]]))
    with pytest.raises(ValueError, match="one role vocabulary"):
        tracker.update(Detections(np.zeros((1, 2)), np.zeros(1, np.int64), ("x", "y")))


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 8), st.integers(0, 8), st.floats(0.5, 40.0))
def test_every_match_is_a_minimum_cost_assignment(seed: int, t: int, m: int, spread: float) -> None:
    """Against the solver on the padded matrix, whether or not the nearest-detection shortcut
    applies (clustered detections make tracks share a nearest one)."""
    rng = np.random.default_rng(seed)
    roles = rng.integers(0, 2, t + m)
    state = init_tracks(dets(rng.uniform(0, 84, (t, 2)), roles[:t].tolist()))
    new = dets(rng.uniform(40, 40 + spread, (m, 2)), roles[t:].tolist())
    role_cost = role_cost_matrix(DEFAULT_ROLE_COST, len(ROLES))
    out = update_tracks(state, new, role_cost)
    size = max(t, m)
    cost = np.zeros((size, size))
    if m:
        d = state.xy[:, None] - new.xy[None]
        cost[:t, :m] = (d**2).sum(axis=2) + role_cost[state.role[:, None], new.roles]
    rows, cols = linear_sum_assignment(cost)
    match = np.where(out.detection >= 0, out.detection, -1)
    ours = sum(cost[i, match[i]] for i in range(t) if match[i] >= 0)
    assert np.isclose(ours, cost[rows, cols].sum(), rtol=1e-12, atol=1e-9)
    assert len(set(match[match >= 0].tolist())) == int((match >= 0).sum())  # one track each
