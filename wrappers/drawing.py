"""Figures of tracks over frames: ids, trails of the last frames, an agent's K neighbours."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import cv2
import imageio.v2 as imageio
import numpy as np

TRACK_COLOUR = (20, 20, 20)
UNSEEN_COLOUR = (160, 160, 160)
EGO_COLOUR = (200, 30, 200)
NEIGHBOUR_COLOUR = (30, 140, 230)


def draw_tracks(
    image: np.ndarray,
    trail: Sequence[np.ndarray],
    *,
    seen: np.ndarray | None = None,
    ego: int = -1,
    neighbours: Sequence[int] = (),
    scale: int = 4,
    show_ids: bool = True,
) -> np.ndarray:
    """Draw tracks over an RGB frame and return a new ``(scale H, scale W, 3)`` uint8 image.

    Args:
        image: the ``(H, W, 3)`` uint8 frame.
        trail: each track's positions ``(T, 2)`` (pixel x, y), most recent frame first; drawn
            as a polyline per track.
        seen: ``(T,)`` bool; unseen tracks are drawn grey.
        ego: the track of the agent whose graph is shown, or -1 for none.
        neighbours: tracks of that agent's graph; each gets a line from the agent.
        scale: integer upscaling (nearest neighbour, so pixels stay visible).
        show_ids: write each track's index next to it.
    """
    if not isinstance(image, np.ndarray) or image.ndim != 3 or image.dtype != np.uint8:
        raise TypeError(f"draw_tracks: image must be an (H, W, 3) uint8 ndarray, got {image!r}")
    if isinstance(scale, bool) or not isinstance(scale, (int, np.integer)) or scale < 1:
        raise ValueError(f"draw_tracks: scale must be an int >= 1, got {scale!r}")
    canvas = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST).copy()
    if not trail:
        return canvas
    now = np.asarray(trail[0], dtype=np.float64)
    # Pixel centre (x, y) sits at scale * (x + 0.5) - 0.5 after upscaling.
    points = [np.rint((np.asarray(xy) + 0.5) * scale - 0.5).astype(np.int32) for xy in trail]
    seen = np.ones(now.shape[0], bool) if seen is None else np.asarray(seen, bool)
    if 0 <= ego < now.shape[0]:
        for j in neighbours:
            if 0 <= j < now.shape[0] and j != ego:
                cv2.line(canvas, tuple(points[0][ego]), tuple(points[0][j]), NEIGHBOUR_COLOUR, 1)
    radius = max(2, scale)
    for t in range(now.shape[0]):
        colour = TRACK_COLOUR if seen[t] else UNSEEN_COLOUR
        path = np.array([p[t] for p in points if t < p.shape[0]], dtype=np.int32)
        if path.shape[0] > 1:
            cv2.polylines(canvas, [path.reshape(-1, 1, 2)], False, colour, 1, cv2.LINE_AA)
        centre = tuple(int(c) for c in points[0][t])
        cv2.circle(canvas, centre, radius, EGO_COLOUR if t == ego else colour, 1, cv2.LINE_AA)
        if show_ids:
            cv2.putText(
                canvas,
                str(t),
                (centre[0] + radius + 1, centre[1] - radius - 1),
                cv2.FONT_HERSHEY_SIMPLEX,
                0.3,
                colour,
                1,
                cv2.LINE_AA,
            )
    return canvas


def draw_wrapper(wrapper: Any, agent: str | None = None, *, scale: int = 4) -> np.ndarray:
    """Draw a ``SemanticTrackletWrapper``'s latest frame, tracks, and ``agent``'s graph."""
    if wrapper.last_image is None or wrapper.tracks is None:
        raise ValueError("draw_wrapper: the wrapper has no frame yet; call reset() first")
    ego, neighbours = -1, ()
    if agent is not None:
        row = wrapper.possible_agents.index(agent)
        ego = int(wrapper.ego_tracks[row])
        neighbours = [int(j) for j in wrapper.neighbours[row] if j >= 0]
    return draw_tracks(
        wrapper.last_image,
        wrapper.trail,
        seen=wrapper.tracks.seen,
        ego=ego,
        neighbours=neighbours,
        scale=scale,
    )


def save_png(path: str | Path, image: np.ndarray) -> Path:
    """Write an RGB image to a PNG file."""
    path = Path(path)
    imageio.imwrite(path, image, format="png")
    return path


def save_gif(path: str | Path, frames: Sequence[np.ndarray], fps: float = 10.0) -> Path:
    """Write RGB frames to a looping GIF that plays at ``fps`` frames per second.

    The GIF writer stores a run of identical frames once, with their durations summed, so the
    file may hold fewer frames than given; it plays for ``len(frames) / fps`` seconds either way.
    """
    if not frames:
        raise ValueError("save_gif: no frames to write")
    if not fps > 0:
        raise ValueError(f"save_gif: fps must be > 0, got {fps!r}")
    path = Path(path)
    # imageio's Pillow writer takes the frame duration in milliseconds
    imageio.mimwrite(path, list(frames), format="gif", duration=1000.0 / fps, loop=0)
    return path


def record_episode(
    wrapper: Any,
    *,
    agent: str | None = None,
    seed: int | None = None,
    policy: Callable[[str, Any], Any] | None = None,
    scale: int = 4,
) -> list[np.ndarray]:
    """Play one episode (random actions unless ``policy(agent, obs)``) and draw every frame.

    ``seed`` seeds the reset and the random actions, so the same seed draws the same frames.
    """
    obs, _ = wrapper.reset(seed=seed)
    if seed is not None and policy is None:
        for i, agent_name in enumerate(wrapper.possible_agents):
            wrapper.action_space(agent_name).seed(seed + i)
    frames = [draw_wrapper(wrapper, agent, scale=scale)]
    while wrapper.agents:
        actions = {
            a: policy(a, obs[a]) if policy else wrapper.action_space(a).sample()
            for a in wrapper.agents
        }
        obs, *_ = wrapper.step(actions)
        if wrapper.tracks is not None and obs:
            frames.append(draw_wrapper(wrapper, agent, scale=scale))
    return frames
