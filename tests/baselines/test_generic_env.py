"""The generic path: a PettingZoo env this project did not write (mpe2), through SuperSuit."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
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
    return PixelObservation(env, image_source="render", image_size=64)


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


def test_pixels_from_render_with_agent_indicator() -> None:
    env = make_spread()
    obs, _ = env.reset(seed=0)
    assert set(obs) == set(env.possible_agents)
    first = obs[env.possible_agents[0]]
    assert first.shape == (4, 64, 64) and first.dtype == np.uint8
    planes = [int(obs[a][3, 0, 0]) for a in env.possible_agents]
    assert planes == [85, 170, 255]
    assert env.observation_space(env.possible_agents[0]).contains(first)
    env.close()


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
