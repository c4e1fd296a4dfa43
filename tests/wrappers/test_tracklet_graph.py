"""Per-agent K-nearest graphs of tracklets: node order, features, padding, history."""

from __future__ import annotations

import numpy as np
import pytest

from wrappers import Detections, Tracker
from wrappers.graph import TrackletGraphs
from wrappers.tracker import init_tracks

ROLES = ("agent_0", "agent_1", "landmark")


def state_of(xy: list, roles: list[int], n_tracks: int | None = None):
    d = Detections(np.asarray(xy, float), np.asarray(roles, np.int64), ROLES)
    return init_tracks(d, n_tracks)


def make(k: int = 3, history: int = 2) -> TrackletGraphs:
    return TrackletGraphs(ROLES, ("agent_0", "agent_1"), k=k, history=history)


def frame(nodes: np.ndarray, graphs: TrackletGraphs, t: int = 0) -> dict[str, np.ndarray]:
    """Split a node's features of frame ``t-t`` into named parts."""
    f = nodes[..., t * graphs.frame_size : (t + 1) * graphs.frame_size]
    c = len(graphs.categories)
    return {
        "cat": f[..., :c],
        "xy": f[..., c : c + 2],
        "edges": f[..., c + 2 : c + 6],
        "seen": f[..., c + 6],
        "offset": f[..., c + 7 : c + 9],
    }


def test_own_node_first_then_nearest_with_self_teammate_and_role_columns() -> None:
    graphs = make(k=3)
    assert graphs.categories == ("self", "teammate", "landmark")
    state = state_of([[10, 10], [40, 10], [12, 10], [80, 80]], [0, 1, 2, 2])
    graphs.reset(state, 84, 84)
    nodes, mask, index = graphs.build(state, np.array([0, 1]), 84, 84)
    assert nodes.shape == (2, 4, graphs.node_size) and graphs.node_size == 2 * 12
    assert index.tolist() == [[0, 2, 1, 3], [1, 2, 0, 3]]
    assert mask.tolist() == [[1, 1, 1, 1], [1, 1, 1, 1]]
    cat = frame(nodes, graphs)["cat"]
    assert cat[0].tolist() == [[1, 0, 0], [0, 0, 1], [0, 1, 0], [0, 0, 1]]
    assert cat[1].tolist() == [[1, 0, 0], [0, 0, 1], [0, 1, 0], [0, 0, 1]]


def test_each_build_puts_the_agents_current_own_tracks_first() -> None:
    # Each build puts the agents' current own tracks first, whatever the last build's were.
    graphs = make(k=2, history=1)
    state = state_of([[10, 10], [70, 10], [40, 70]], [0, 1, 2])
    graphs.reset(state, 84, 84)
    for ego in ([0, 1], [1, 0], [2, 0], [1, 0]):
        nodes, _, index = graphs.build(state, np.array(ego), 84, 84)
        assert index[:, 0].tolist() == ego
        assert frame(nodes, graphs)["cat"][:, 0, 0].tolist() == [1, 1]  # "self"
        assert np.all(frame(nodes, graphs)["offset"][:, 0] == 0)


def test_offsets_are_from_the_viewers_own_node_in_each_frame() -> None:
    graphs = make(k=2, history=2)
    state = state_of([[0, 0], [83, 0], [83, 83]], [0, 1, 2])
    graphs.reset(state, 84, 84)
    moved = state_of([[83, 83], [83, 0], [83, 83]], [0, 1, 2])
    graphs.push(moved, 84, 84)
    nodes, _, index = graphs.build(moved, np.array([0, 1]), 84, 84)
    now, before = frame(nodes, graphs, 0)["offset"], frame(nodes, graphs, 1)["offset"]
    assert index[0].tolist() == [0, 2, 1]
    assert now[0].tolist() == [[0, 0], [0, 0], [0, -1]]
    assert before[0].tolist() == [[0, 0], [1, 1], [1, 0]]
    assert index[1].tolist() == [1, 0, 2] or index[1].tolist() == [1, 2, 0]
    assert now[1, 0].tolist() == [0, 0] and now[1, 1:].tolist() == [[0, 1], [0, 1]]


def test_an_agent_without_its_own_track_gets_no_offsets() -> None:
    graphs = make(k=1, history=1)
    state = state_of([[0, 0], [83, 83]], [0, 2])
    graphs.reset(state, 84, 84)
    nodes, mask, _ = graphs.build(state, np.array([0, -1]), 84, 84)
    assert mask[1].tolist() == [0, 1]
    assert frame(nodes, graphs)["offset"][1].tolist() == [[0, 0], [0, 0]]


def test_coordinates_and_edge_distances_are_normalised() -> None:
    graphs = make(k=1, history=1)
    state = state_of([[0, 0], [83, 41.5]], [0, 2])
    graphs.reset(state, 84, 84)
    nodes, _, _ = graphs.build(state, np.array([0, -1]), 84, 84)
    parts = frame(nodes, graphs)
    assert parts["xy"][0, 0].tolist() == [-1, -1]
    assert parts["xy"][0, 1].tolist() == [1, 0]
    assert parts["edges"][0, 0].tolist() == [0, 1, 0, 1]
    assert parts["edges"][0, 1].tolist() == [1, 0, 0.5, 0.5]
    low, high = graphs.low_high()
    assert np.all(nodes[mask_rows(nodes)] >= low) and np.all(nodes[mask_rows(nodes)] <= high)


def mask_rows(nodes: np.ndarray) -> np.ndarray:
    return np.abs(nodes).sum(-1) > 0


def test_padding_when_fewer_objects_than_k() -> None:
    graphs = make(k=4)
    state = state_of([[10, 10], [20, 10]], [0, 2])
    graphs.reset(state, 84, 84)
    nodes, mask, index = graphs.build(state, np.array([0, -1]), 84, 84)
    assert mask[0].tolist() == [1, 1, 0, 0, 0]
    assert index[0].tolist() == [0, 1, -1, -1, -1]
    assert not nodes[0, 2:].any()
    # An agent whose own track is unknown: a padding row first, then the nearest to the centre.
    assert mask[1].tolist() == [0, 1, 1, 0, 0]
    assert index[1].tolist() == [-1, 1, 0, -1, -1]
    assert frame(nodes, graphs)["cat"][1, 1:3, 0].tolist() == [0, 0]


def test_unborn_tracks_are_not_neighbours() -> None:
    graphs = make(k=3)
    state = state_of([[10, 10]], [0], n_tracks=3)
    graphs.reset(state, 84, 84)
    _, mask, index = graphs.build(state, np.array([0, -1]), 84, 84)
    assert index[0].tolist() == [0, -1, -1, -1] and mask[0].sum() == 1


def test_history_is_most_recent_first_and_starts_with_copies() -> None:
    graphs = make(k=1, history=3)
    tracker = Tracker()
    xs = [10.0, 20.0, 30.0]
    for i, x in enumerate(xs):
        d = Detections(np.array([[x, 10.0], [60.0, 60.0]]), np.array([0, 2]), ROLES)
        state = tracker.update(d)
        if i == 0:
            graphs.reset(state, 84, 84)
            nodes, _, _ = graphs.build(state, np.array([0, -1]), 84, 84)
            first = [frame(nodes, graphs, t)["xy"][0, 0, 0] for t in range(3)]
            assert first == [frame(nodes, graphs, 0)["xy"][0, 0, 0]] * 3
        else:
            graphs.push(state, 84, 84)
    nodes, _, _ = graphs.build(state, np.array([0, -1]), 84, 84)
    got = [frame(nodes, graphs, t)["xy"][0, 0, 0] for t in range(3)]
    assert np.allclose(got, [2 * x / 83 - 1 for x in reversed(xs)])
    names = graphs.feature_names()
    assert len(names) == graphs.node_size
    assert names[0] == "self@t-0" and names[graphs.frame_size] == "self@t-1"


def test_seen_flag_follows_the_tracker() -> None:
    graphs = make(k=1, history=2)
    tracker = Tracker()
    state = tracker.update(
        Detections(np.array([[10.0, 10.0], [30.0, 10.0]]), np.array([0, 2]), ROLES)
    )
    graphs.reset(state, 84, 84)
    state = tracker.update(Detections(np.array([[11.0, 10.0]]), np.array([0]), ROLES))
    graphs.push(state, 84, 84)
    nodes, _, _ = graphs.build(state, np.array([0, -1]), 84, 84)
    assert frame(nodes, graphs, 0)["seen"][0].tolist() == [1, 0]
    assert frame(nodes, graphs, 1)["seen"][0].tolist() == [1, 1]


def test_unseen_blank_zeros_the_frames_of_unseen_tracks_and_keep_does_not() -> None:
    detections = [
        Detections(
            np.array([[10.0, 10.0], [30.0, 10.0], [60.0, 60.0]]), np.array([0, 1, 2]), ROLES
        ),
        Detections(np.array([[11.0, 10.0], [31.0, 10.0]]), np.array([0, 1]), ROLES),  # no landmark
        Detections(np.array([[12.0, 10.0], [60.0, 60.0]]), np.array([0, 2]), ROLES),  # no agent_1
    ]
    built = {}
    for unseen in ("keep", "blank"):
        graphs = TrackletGraphs(ROLES, ("agent_0", "agent_1"), k=2, history=3, unseen=unseen)
        tracker = Tracker()
        graphs.reset(tracker.update(detections[0]), 84, 84)
        for d in detections[1:]:
            state = tracker.update(d)
            graphs.push(state, 84, 84)
        built[unseen] = graphs.build(state, np.array([0, 1]), 84, 84)
    keep, blank = built["keep"], built["blank"]
    np.testing.assert_array_equal(keep[1], blank[1])  # the same nodes and mask ...
    np.testing.assert_array_equal(keep[2], blank[2])
    graphs = TrackletGraphs(ROLES, ("agent_0", "agent_1"), k=2, history=3)
    seen_at = {0: [1, 1, 1], 1: [0, 1, 1], 2: [1, 0, 1]}  # frames t-0, t-1, t-2 of each track
    for agent in (0, 1):
        for row, track in enumerate(keep[2][agent].tolist()):
            for t, seen in enumerate(seen_at[track]):
                kept = frame(keep[0], graphs, t)
                part = {name: v[agent, row] for name, v in frame(blank[0], graphs, t).items()}
                if not seen:  # zeros (keep shows the last role and position, seen 0)
                    assert not any(v.any() for v in part.values())
                    assert kept["seen"][agent, row] == 0 and kept["cat"][agent, row].any()
                    continue
                for name in ("cat", "xy", "edges", "seen"):  # as with keep where it was seen
                    np.testing.assert_array_equal(part[name], kept[name][agent, row])
                if seen_at[agent][t]:  # offsets need the viewer's own frame too
                    np.testing.assert_array_equal(part["offset"], kept["offset"][agent, row])
                else:
                    assert not part["offset"].any() and kept["offset"][agent, row].any()


def test_unseen_must_be_keep_or_blank() -> None:
    with pytest.raises(ValueError, match=r"unseen must be one of \('keep', 'blank'\), got 'zero'"):
        TrackletGraphs(ROLES, ("agent_0",), k=1, history=1, unseen="zero")


def expected_offsets(nodes: np.ndarray, graphs: TrackletGraphs, t: int) -> np.ndarray:
    """Offsets from the xy columns: (xy - own xy) / 2 where both frames exist, else 0."""
    parts = frame(nodes, graphs, t)
    present = parts["edges"][..., 0] + parts["edges"][..., 1]
    both = present * present[:, :1]
    return (parts["xy"] - parts["xy"][:, :1]) / 2 * both[..., None]


def test_offsets_stay_zero_before_a_late_birth_and_agree_once_the_history_is_complete() -> None:
    graphs = make(k=2, history=3)
    tracker = Tracker(n_tracks=3)
    roles = np.array([0, 1, 2])
    first = Detections(np.array([[10.0, 10.0], [40.0, 10.0]]), np.array([0, 1]), ROLES)
    state = tracker.update(first)
    graphs.reset(state, 84, 84)
    everyone = Detections(np.array([[11.0, 10.0], [40.0, 12.0], [70.0, 70.0]]), roles, ROLES)
    for step in range(5):
        state = tracker.update(everyone)
        graphs.push(state, 84, 84)
        nodes, mask, _ = graphs.build(state, np.array([0, 1]), 84, 84)
        assert mask.all()
        for t in range(3):
            np.testing.assert_allclose(
                frame(nodes, graphs, t)["offset"], expected_offsets(nodes, graphs, t)
            )
        landmark = index_of(nodes, graphs)
        if step < 2:  # the landmark's oldest frames predate its birth
            assert frame(nodes, graphs, 2)["offset"][0, landmark].tolist() == [0, 0]


def index_of(nodes: np.ndarray, graphs: TrackletGraphs) -> int:
    """The node of agent 0's graph that is the landmark."""
    return int(np.flatnonzero(frame(nodes, graphs)["cat"][0, :, 2])[0])


def test_offsets_agree_under_births_misses_and_blank_frames() -> None:
    """Births, misses and blank frames in random order: every frame's offsets are the
    independently computed ones (zero where either frame is missing)."""
    rng = np.random.default_rng(0)
    for unseen in ("keep", "blank"):
        graphs = TrackletGraphs(ROLES, ("agent_0", "agent_1"), k=3, history=3, unseen=unseen)
        tracker = Tracker(n_tracks=4)
        xy = rng.uniform(0, 83, (4, 2))
        roles = np.array([0, 1, 2, 2])
        for step in range(60):
            present = rng.random(4) > (0.6 if step < 3 else 0.1)
            d = Detections(xy[present], roles[present], ROLES)
            state = tracker.update(d)
            (graphs.reset if step == 0 else graphs.push)(state, 84, 84)
            nodes, _, _ = graphs.build(state, np.array([0, 1]), 84, 84)
            for t in range(3):
                np.testing.assert_allclose(
                    frame(nodes, graphs, t)["offset"], expected_offsets(nodes, graphs, t)
                )
            xy = np.clip(xy + rng.normal(0, 1.0, xy.shape), 0, 83)
