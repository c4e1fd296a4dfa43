"""Wrapping an env this project did not write: mpe2's simple_spread through ``render()``.

mpe2 draws every agent in one colour, (0.35, 0.35, 0.85) x 200, and landmarks in
(0.25, 0.25, 0.25) x 200, with 1 px black outlines, without anti-aliasing, on a 700 x 700
canvas whose camera zooms to fit the entities every frame.
"""

from __future__ import annotations

import numpy as np
import pytest
from mpe2 import simple_spread_v4

from wrappers import (
    ColorDetector,
    MotCounter,
    SegmentationWrapper,
    SemanticTrackletWrapper,
    Tracker,
    ego_by_order,
)

MPE2_PALETTE = {"agent": (70, 70, 170), "landmark": (50, 50, 50)}


def mpe2_truth(raw) -> np.ndarray:
    """Pixel centres of mpe2's entities, by its own drawing formula (zoom included)."""
    pos = np.array([e.state.p_pos for e in raw.world.entities])
    cam = np.max(np.abs(pos))
    x = (pos[:, 0] / cam) * raw.width // 2 * 0.9 + raw.width // 2
    y = (-pos[:, 1] / cam) * raw.height // 2 * 0.9 + raw.height // 2
    return np.stack((x, y), axis=1)


def make_wrapped() -> SemanticTrackletWrapper:
    env = simple_spread_v4.parallel_env(N=3, render_mode="rgb_array", max_cycles=25)
    return SemanticTrackletWrapper(
        env,
        ColorDetector(MPE2_PALETTE, min_area=20),
        ego=ego_by_order("agent", env.possible_agents),
        image_source="render",
        k=5,
        tracker=Tracker(max_distance=None),  # the zooming camera moves entities up to ~150 px
    )


def test_mpe2_tracks_follow_the_true_entities() -> None:
    env = make_wrapped()
    raw = env.unwrapped
    rng = np.random.default_rng(0)
    mot = MotCounter(max_distance=10.0)
    for episode in range(6):
        obs, _ = env.reset(seed=episode)
        mot.new_sequence()
        assert len(env.tracks) == 6
        assert sorted(env.ego_tracks.tolist()) == np.flatnonzero(env.tracks.role == 0).tolist()
        while True:
            truth, tracks = mpe2_truth(raw), env.tracks
            mot.update(np.arange(6), truth, np.flatnonzero(tracks.seen), tracks.xy[tracks.seen])
            for agent in obs:
                assert env.observation_space(agent).contains(obs[agent])
                assert obs[agent]["nodes"][0, 0] == 1  # its own node first
            if not env.agents:
                break
            obs, *_ = env.step({a: int(rng.integers(5)) for a in env.agents})
    # Agent discs are ~46 px in radius and often overlap; outlines keep them apart.
    assert mot.matches > 0.97 * mot.objects
    assert mot.mean_error < 2.5  # pygame rounds centres down: about 1.4 px of the error
    assert mot.switches_per_1000 < 5


def test_mpe2_vector_observations_need_another_image_source() -> None:
    env = simple_spread_v4.parallel_env(N=3, render_mode="rgb_array")
    with pytest.raises(TypeError, match="SemanticTrackletWrapper: observations of 'agent_0'"):
        SemanticTrackletWrapper(
            env, ColorDetector(MPE2_PALETTE), ego=ego_by_order("agent", env.possible_agents)
        )


def test_mpe2_segmentation_from_colours() -> None:
    env = simple_spread_v4.parallel_env(N=3, render_mode="rgb_array", max_cycles=5)
    with pytest.raises(ValueError, match="ego=True needs a class named like each agent"):
        SegmentationWrapper(env, MPE2_PALETTE, image_source="render", image_shape=(700, 700))
    seg = SegmentationWrapper(
        env, MPE2_PALETTE, ego=False, one_hot=False, image_source="render", image_shape=(700, 700)
    )
    obs, _ = seg.reset(seed=0)
    labels = obs["agent_0"][0]
    assert seg.classes == ("background", "agent", "landmark")
    counts = np.bincount(labels.ravel(), minlength=3)
    # Three agent discs of radius ~46 px and three landmarks of ~14 px.
    assert 3 * np.pi * 40**2 < counts[1] < 3 * np.pi * 50**2
    assert 3 * np.pi * 10**2 < counts[2] < 3 * np.pi * 16**2
