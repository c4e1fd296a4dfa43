"""Semantic tracklets to per-agent K-nearest graphs: node features over the last frames.

Each node is one tracked object; its feature is the concatenation, most recent frame first, of
``history`` frames of ``[role one-hot, x, y, d_left, d_right, d_top, d_bottom, seen, dx, dy]``:

- the role one-hot has the categories ``("self", "teammate", *other_roles)``: "self" is the
  viewing agent's own track, "teammate" any other track whose role is a team role, and every
  non-team role has its own column;
- ``x, y`` are the pixel coordinates scaled to ``[-1, 1]`` (pixel centres 0 and W - 1 map to -1
  and 1);
- ``d_*`` are the distances to the four image edges, scaled to ``[0, 1]`` (global information);
- ``seen`` is 1 when the track was matched to a detection in that frame;
- ``dx, dy`` are the node's offset from the viewing agent's own node in that frame, in the same
  units as ``x, y`` halved (so in ``[-1, 1]``); 0 for the agent's own node, and 0 where either
  frame is missing (before a track's birth, or for an agent whose own track is unknown). The
  paper's node has role, coordinates and global information; the offset adds nothing that two
  nodes' ``x, y`` do not hold, but a graph layer that sums its neighbours cannot pair them up,
  so it is given.

Frames before a track's birth are all zeros. At the first frame the history holds copies of it.
A frame in which a track is not seen shows its last role and position (``unseen="keep"``, the
paper's tracker) or, with ``unseen="blank"``, is all zeros like a frame before its birth: the
missed object's information is gone from that frame, not only marked stale.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial.distance import cdist

from wrappers.tracker import TrackState

SELF, TEAMMATE = "self", "teammate"
GEOMETRY = ("x", "y", "d_left", "d_right", "d_top", "d_bottom", "seen", "dx", "dy")
# Columns within GEOMETRY: x, y and the four edge distances come from one affine map.
_SEEN, _DX = (GEOMETRY.index(n) for n in ("seen", "dx"))
UNSEEN_MODES = ("keep", "blank")


class TrackletGraphs:
    """Keeps the feature history of the tracks and builds each agent's graph from it.

    Args:
        roles: the detector's role names (the tracks' role vocabulary).
        team_roles: roles of the team; their tracks are "self" or "teammate".
        k: neighbours per agent besides itself.
        history: frames per node.
        unseen: what a frame of a track not seen in it shows: ``"keep"`` (its last role and
            position, seen flag 0) or ``"blank"`` (zeros, as before the track's birth).
    """

    def __init__(
        self,
        roles: Sequence[str],
        team_roles: Sequence[str],
        k: int,
        history: int,
        unseen: str = "keep",
    ) -> None:
        if unseen not in UNSEEN_MODES:
            raise ValueError(
                f"TrackletGraphs: unseen must be one of {UNSEEN_MODES}, got {unseen!r}"
            )
        self.unseen = unseen
        self.roles = tuple(roles)
        self.team_roles = tuple(r for r in self.roles if r in set(team_roles))
        self.other_roles = tuple(r for r in self.roles if r not in set(team_roles))
        self.categories: tuple[str, ...] = (SELF, TEAMMATE, *self.other_roles)
        self.k = int(k)
        self.history = int(history)
        self.frame_size = len(self.categories) + len(GEOMETRY)
        self.node_size = self.frame_size * self.history
        self._geo = 2 + len(self.other_roles)
        # Per role, the leading columns of a born track: born, team, one-hot of non-team roles.
        self._template = np.zeros((len(self.roles), self._geo), dtype=np.float32)
        self._template[:, 0] = 1.0
        for i, r in enumerate(self.roles):
            if r in self.team_roles:
                self._template[i, 1] = 1.0
            else:
                self._template[i, 2 + self.other_roles.index(r)] = 1.0
        # (u, v) in [0, 1]^2 -> (x, y, d_left, d_right, d_top, d_bottom).
        self._affine = np.array([[2, 0, 1, -1, 0, 0], [0, 2, 0, 0, 1, -1]], dtype=np.float64)
        self._offset = np.array([-1, -1, 0, 1, 0, 1], dtype=np.float32)
        self._affine_size = (0, 0)
        self._affine_scaled = self._affine
        self._rows: np.ndarray | None = None

    def feature_names(self) -> tuple[str, ...]:
        """Name of each entry of a node's feature vector (``t-0`` is the latest frame)."""
        per_frame = (*self.categories, *GEOMETRY)
        return tuple(f"{name}@t-{i}" for i in range(self.history) for name in per_frame)

    def low_high(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of a node's features, for the observation space."""
        low = np.zeros(self.frame_size, dtype=np.float32)
        c = len(self.categories)
        low[c : c + 2] = -1.0
        low[c + _DX : c + _DX + 2] = -1.0
        high = np.ones(self.frame_size, dtype=np.float32)
        return np.tile(low, self.history), np.tile(high, self.history)

    def _fill(self, rows: np.ndarray, state: TrackState, height: int, width: int) -> None:
        """Write one frame's viewer-independent rows into ``rows`` ``(T + 1, F)``.

        The last row is padding (left as it is: zeros). Columns 0 and 1 hold "born" and "born
        with a team role"; ``build`` turns them into the viewer's "self" and "teammate" columns
        and fills the offsets ``dx, dy``, which depend on the viewer.
        """
        body = rows[: len(state)]
        g = self._geo
        body[:, :g] = self._template.take(state.role, axis=0)
        body[:, g : g + _SEEN] = state.xy @ self._affine_for(height, width)
        body[:, g : g + _SEEN] += self._offset
        body[:, g + _SEEN] = state.seen
        body[~state.born] = 0.0
        if self.unseen == "blank":
            body[~state.seen] = 0.0

    def _affine_for(self, height: int, width: int) -> np.ndarray:
        """``(2, 6)``: pixel (x, y) -> (x, y, d_left, d_right, d_top, d_bottom), scaled."""
        if self._affine_size != (height, width):
            scale = np.array([[1.0 / max(width - 1, 1)], [1.0 / max(height - 1, 1)]])
            self._affine_scaled = self._affine * scale
            self._affine_size = (height, width)
        return self._affine_scaled

    def reset(self, state: TrackState, height: int, width: int) -> None:
        """Start a new episode's history, filled with copies of its first frame."""
        self._rows = np.zeros((len(state) + 1, self.history, self.frame_size), dtype=np.float32)
        self._fill(self._rows[:, 0], state, height, width)
        self._rows[:, 1:] = self._rows[:, :1]

    def push(self, state: TrackState, height: int, width: int) -> None:
        """Append a frame (the tracks must be the ones of this episode)."""
        assert self._rows is not None, "reset() first"
        self._rows[:, 1:] = self._rows[:, :-1]
        self._fill(self._rows[:, 0], state, height, width)

    def build(
        self, state: TrackState, ego: np.ndarray, height: int, width: int
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every agent's graph from the latest frame.

        Args:
            state: the latest tracks (the ones last pushed).
            ego: ``(A,)`` int64 track index of each agent, -1 where its own track is unknown.
            height, width: the image size.

        Returns:
            ``nodes`` ``(A, K + 1, node_size)`` float32 (the agent's own node first, then its
            K nearest tracks by current distance, nearest first, zero rows as padding),
            ``mask`` ``(A, K + 1)`` float32 (1 for a real node), and ``index`` ``(A, K + 1)``
            int64 (the track of each node, -1 for padding).
        """
        assert self._rows is not None, "reset() first"
        t, a, k1 = len(state), ego.shape[0], self.k + 1
        known = ego >= 0
        origin = np.full((a, 2), ((width - 1) / 2.0, (height - 1) / 2.0))  # unknown: the centre
        origin[known] = state.xy[ego[known]]
        dist = cdist(origin, state.xy, "sqeuclidean")
        dist[:, ~state.born] = np.inf  # unborn tracks sort last
        dist[known, ego[known]] = -1.0  # the agent's own track sorts first
        # Track index of each node; t (the zero padding row) where there is no track.
        index = np.full((a, k1), t, dtype=np.int64)
        index[:, : min(t, k1)] = np.argsort(dist, axis=1, kind="stable")[:, :k1]
        index[:, int(state.born.sum()) :] = t
        if not known.all():  # an agent whose own track is unknown gets padding in its place
            index[~known, 1:] = index[~known, :-1]
            index[~known, 0] = t
        nodes = self._rows.take(index, axis=0)  # (A, K + 1, history, F)
        self._offsets(nodes)
        # Node 0 is the agent's own track (or padding): "born" becomes "self" there only, and
        # "born with a team role" becomes "teammate" everywhere else.
        nodes[:, 1:, :, 0] = 0.0
        nodes[:, 0, :, 1] = 0.0
        valid = index < t
        return (
            nodes.reshape(a, k1, self.node_size),
            valid.astype(np.float32),
            np.where(valid, index, -1),
        )

    def _offsets(self, nodes: np.ndarray) -> None:
        """Fill ``dx, dy`` of ``nodes`` ``(A, K + 1, history, F)``: each node's offset from node 0
        (the agent's own, or padding), halved, where both frames exist (column 0, "born", is
        exactly 1 in a frame that exists and 0 in one that does not)."""
        g = self._geo
        offset = nodes[..., g + _DX : g + _DX + 2]
        np.subtract(nodes[..., g : g + 2], nodes[:, :1, :, g : g + 2], out=offset)
        offset *= 0.5
        offset *= nodes[..., :1] * nodes[:, :1, :, :1]
