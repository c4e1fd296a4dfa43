"""The generic path: a PettingZoo env this project did not write (mpe2), through SuperSuit."""

from __future__ import annotations

from collections.abc import Callable

import cv2
import numpy as np
import pytest
from mpe2 import simple_spread_v4
from pettingzoo import ParallelEnv
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv

from baselines.config import PPOConfig
from baselines.envs import PixelObservation, make_pettingzoo_vec_env
from baselines.policies import make_model
from wrappers import ColorDetector, SemanticTrackletWrapper, Tracker, ego_by_order

# mpe2 draws every agent in one colour and every landmark in another.
MPE2_PALETTE = {"agent": (70, 70, 170), "landmark": (50, 50, 50)}


def make_spread() -> PixelObservation:
    env = simple_spread_v4.parallel_env(N=3, max_cycles=10, render_mode="rgb_array")
    return PixelObservation(
        env,
        image_source="render",
        image_size=64,
        detector=ColorDetector(MPE2_PALETTE),
        ego=ego_by_order("agent", env.possible_agents),
        tracker=Tracker(max_distance=None),  # mpe2's camera zooms: no distance gate
    )


def make_tracklets() -> SemanticTrackletWrapper:
    env = simple_spread_v4.parallel_env(N=3, max_cycles=10, render_mode="rgb_array")
    detector = ColorDetector(MPE2_PALETTE, min_area=20)
    ego = ego_by_order("agent", env.possible_agents)
    tracker = Tracker(max_distance=None)  # mpe2's camera zooms: no distance gate
    return SemanticTrackletWrapper(
        env, detector, ego=ego, image_source="render", k=5, tracker=tracker
    )


def train_tiny(arch: str, make_env: Callable[[], ParallelEnv]) -> tuple[VecEnv, PPO]:
    """PPO on 2 copies x 3 agents of ``make_env()`` for 120 timesteps: (venv, model)."""
    venv = make_pettingzoo_vec_env(make_env, num_envs=2, seed=0)
    assert venv.num_envs == 6
    model = make_model(arch, venv, PPOConfig(n_steps=10, minibatches=2, n_epochs=1), seed=0)
    model.learn(total_timesteps=120)
    assert model.num_timesteps >= 120
    return venv, model


def test_identity_plane_is_the_body_of_the_trackers_own_node() -> None:
    env = make_spread()
    agents = env.possible_agents
    obs, _ = env.reset(seed=0)
    # Three apart discs at the start: three disjoint planes that together are every agent pixel.
    planes = np.stack([obs[a][3] for a in agents]).astype(np.int64)
    image = obs[agents[0]][:3].transpose(1, 2, 0)
    assert np.array_equal(planes.sum(axis=0), 255 * np.all(image == MPE2_PALETTE["agent"], -1))
    centres = None
    for _ in range(10):
        first = obs[agents[0]]
        assert first.shape == (4, 64, 64) and first.dtype == np.uint8
        assert env.observation_space(agents[0]).contains(first)
        image = first[:3].transpose(1, 2, 0)
        body = np.all(image == MPE2_PALETTE["agent"], axis=-1)
        planes = np.stack([obs[a][3] for a in agents])
        assert set(np.unique(planes).tolist()) <= {0, 255}
        assert np.all(body[None] | (planes == 0))  # only agent-coloured pixels
        now = []
        for plane in planes:
            n, _ = cv2.connectedComponents(plane, connectivity=8)
            assert n == 2  # one blob: one agent's disc (or the blob it is part of)
            ys, xs = np.nonzero(plane)
            now.append((xs.mean(), ys.mean()))
        if centres is not None:  # each agent's plane follows its own disc
            assert np.abs(np.subtract(now, centres)).max() < 6
        centres = now
        obs, *_ = env.step({a: 1 for a in env.agents})
    env.close()


def test_generic_pixels_need_a_palette_or_a_detector() -> None:
    env = simple_spread_v4.parallel_env(N=3, render_mode="rgb_array")
    with pytest.raises(ValueError, match=r"PixelObservation: .* has no \.palette; pass detector="):
        PixelObservation(env)
    with pytest.raises(TypeError, match=r"PixelObservation: detector must be a wrappers\.Color"):
        PixelObservation(env, detector=lambda image: None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="PixelObservation: ego defaults to the role named"):
        PixelObservation(env, detector=ColorDetector(MPE2_PALETTE))


def test_ppo_trains_on_mpe2_at_a_tiny_budget() -> None:
    venv, model = train_tiny("cnn", make_spread)
    obs = venv.reset()
    obs, _, _, _ = venv.step(model.predict(obs)[0])
    assert obs.shape == (6, 4, 64, 64)
    venv.close()


def test_tracklets_gcn_trains_on_mpe2_through_render() -> None:
    venv, _ = train_tiny("gcn", make_tracklets)
    obs = venv.reset()
    assert obs["nodes"].shape == (6, 6, venv.observation_space["nodes"].shape[-1])
    assert obs["mask"].shape == (6, 6) and np.all(obs["mask"][:, 0] == 1)
    venv.close()
