"""Figures: tracks drawn over frames, written as PNG and GIF."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pytest
from PIL import Image
from wrappers_testing import PALETTE, DiscEnv

from wrappers import (
    ColorDetector,
    SemanticTrackletWrapper,
    draw_tracks,
    draw_wrapper,
    record_episode,
    save_gif,
    save_png,
)


def test_draw_tracks_marks_tracks_trails_and_neighbours() -> None:
    frame = np.full((20, 30, 3), 255, np.uint8)
    trail = [np.array([[5.0, 5.0], [20.0, 10.0]]), np.array([[3.0, 5.0], [20.0, 14.0]])]
    plain = draw_tracks(frame, [], scale=3)
    assert plain.shape == (60, 90, 3) and (plain == 255).all()
    drawn = draw_tracks(frame, trail, seen=np.array([True, False]), scale=3, show_ids=False)
    assert (drawn != 255).any(axis=-1).sum() > 20
    linked = draw_tracks(frame, trail, ego=0, neighbours=[1], scale=3, show_ids=False)
    assert (linked != drawn).any()
    assert frame.max() == 255 and frame.min() == 255  # the input is not modified
    with pytest.raises(ValueError, match="draw_tracks: scale must be an int >= 1"):
        draw_tracks(frame, trail, scale=0)


def test_episode_to_gif_and_png(tmp_path: Path) -> None:
    env = SemanticTrackletWrapper(DiscEnv(max_cycles=6), ColorDetector(PALETTE), k=2)
    with pytest.raises(ValueError, match="reset\\(\\) first"):
        draw_wrapper(env)
    frames = record_episode(env, agent="agent_1", seed=0, scale=2)
    assert len(frames) == 7 and frames[0].shape == (168, 168, 3)
    again = record_episode(env, agent="agent_1", seed=0, scale=2)
    assert all(np.array_equal(a, b) for a, b in zip(frames, again, strict=True))
    with Image.open(save_gif(tmp_path / "episode.gif", frames, fps=5.0)) as gif:
        durations = []
        for i in range(gif.n_frames):
            gif.seek(i)
            durations.append(gif.info["duration"])
    assert sum(durations) == 7 * 200  # ms: 7 frames at 5 fps, however many the file stores
    with pytest.raises(ValueError, match="fps must be > 0"):
        save_gif(tmp_path / "bad.gif", frames, fps=0)
    png = imageio.imread(save_png(tmp_path / "frame.png", frames[-1]))
    assert np.array_equal(png[..., :3], frames[-1])


def test_gif_keeps_the_time_of_repeated_frames(tmp_path: Path) -> None:
    black, white = np.zeros((8, 8, 3), np.uint8), np.full((8, 8, 3), 255, np.uint8)
    with Image.open(save_gif(tmp_path / "repeat.gif", [black, black, white], fps=10)) as gif:
        assert gif.info["loop"] == 0
        durations = []
        for i in range(gif.n_frames):
            gif.seek(i)
            durations.append(gif.info["duration"])
    assert sum(durations) == 300
