"""The centralised Gymnasium view: Gymnasium's checker, spaces, and agreement with PettingZoo."""

from __future__ import annotations

import warnings
from typing import Any

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.utils.env_checker import check_env
from vmpe_testing import GYM_IDS, make

from vmpe.gym_env import CentralisedEnv

VIEWS = [
    pytest.param(env_id, kwargs, id=f"{env_id}-{'-'.join(f'{k}={v}' for k, v in kwargs.items())}")
    for env_id in GYM_IDS
    for kwargs in ({"N": 3}, {"N": 6, "continuous_actions": True}, {"N": 3, "obs_type": "state"})
]


@pytest.mark.parametrize(("env_id", "kwargs"), VIEWS)
def test_check_env_unwrapped(env_id: str, kwargs: dict[str, Any]) -> None:
    env = gymnasium.make(env_id, **kwargs)
    assert isinstance(env.unwrapped, CentralisedEnv)
    check_env(env.unwrapped)


@pytest.mark.parametrize(("env_id", "kwargs"), VIEWS)
def test_check_env_made(env_id: str, kwargs: dict[str, Any]) -> None:
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*is different from the unwrapped version")
        check_env(gymnasium.make(env_id, **kwargs))


@pytest.mark.parametrize("env_id", GYM_IDS)
@pytest.mark.parametrize("n", [3, 6])
def test_spaces(env_id: str, n: int) -> None:
    env = gymnasium.make(env_id, N=n)
    assert env.action_space == spaces.MultiDiscrete([5] * n)
    assert env.observation_space == spaces.Box(0, 255, (84, 84, 3), np.uint8)
    cont = gymnasium.make(env_id, N=n, continuous_actions=True)
    assert cont.action_space == spaces.Box(0.0, 1.0, (n, 5), np.float32)
    state = gymnasium.make(env_id, N=n, obs_type="state")
    dim = state.unwrapped.par_env.observation_space("agent_0").shape[0]
    assert state.observation_space.shape == (n, dim)


@pytest.mark.parametrize("env_id", GYM_IDS)
@pytest.mark.parametrize("cont", [False, True])
def test_agrees_with_the_parallel_env(env_id: str, cont: bool) -> None:
    """Same seed and actions: the view's image, reward and info are the team's."""
    gym_env = gymnasium.make(env_id, continuous_actions=cont, max_cycles=12)
    par_env = make(GYM_IDS[env_id], continuous_actions=cont, max_cycles=12)
    obs, info = gym_env.reset(seed=4)
    par_obs, _ = par_env.reset(seed=4)
    assert np.array_equal(obs, par_obs["agent_0"])
    rng = np.random.default_rng(0)
    for t in range(1, 13):
        if cont:
            joint = rng.uniform(0, 1, (3, 5)).astype(np.float32)
        else:
            joint = rng.integers(0, 5, 3)
        obs, reward, terminated, truncated, info = gym_env.step(joint)
        out = par_env.step(dict(zip(par_env.possible_agents, joint, strict=True)))
        assert np.array_equal(obs, out[0]["agent_0"])
        assert reward == out[1]["agent_0"]
        assert isinstance(reward, float)
        assert terminated is False
        assert truncated is (t == 12)
        assert set(info["objects"]) == {"id", "role", "xy", "visible"}
        np.testing.assert_array_equal(info["objects"]["xy"], out[4]["agent_0"]["objects"]["xy"])


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_state_observation_stacks_the_agents(env_id: str) -> None:
    gym_env = gymnasium.make(env_id, obs_type="state")
    par_env = make(GYM_IDS[env_id], obs_type="state")
    obs, _ = gym_env.reset(seed=2)
    par_obs, _ = par_env.reset(seed=2)
    np.testing.assert_array_equal(obs, np.stack([par_obs[a] for a in par_env.possible_agents]))


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_bad_actions(env_id: str) -> None:
    env = gymnasium.make(env_id).unwrapped
    twin = gymnasium.make(env_id).unwrapped
    env.reset(seed=0)
    twin.reset(seed=0)
    for bad in ([0, 0], [0, 0, 0, 0], [0, 5, 0], [0, -1, 0], [0.5, 0, 0], np.zeros((3, 5))):
        with pytest.raises(ValueError, match=r"CentralisedEnv\.step"):
            env.step(bad)
    a = env.step(np.array([1, 2, 3]))
    b = twin.step(np.array([1, 2, 3]))
    assert np.array_equal(a[0], b[0]) and a[1:4] == b[1:4]
    cont = gymnasium.make(env_id, continuous_actions=True).unwrapped
    cont.reset(seed=0)
    for bad in (np.zeros((3, 4)), np.full((3, 5), np.nan), np.full((3, 5), 2.0), [0, 1, 2]):
        with pytest.raises(ValueError, match=r"CentralisedEnv\.step"):
            cont.step(bad)
    cont.step(np.zeros((3, 5), np.float32))


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_stepping_a_finished_episode(env_id: str) -> None:
    env = gymnasium.make(env_id, max_cycles=1).unwrapped
    env.reset(seed=0)
    *_, truncated, _ = env.step(np.zeros(3, np.int64))
    assert truncated
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3, np.int64))
    env.reset(seed=0)
    env.step(np.zeros(3, np.int64))


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_render_and_palette(env_id: str) -> None:
    env = gymnasium.make(env_id, render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    assert np.array_equal(env.render(), obs)
    assert env.unwrapped.palette == make(GYM_IDS[env_id]).unwrapped.palette
    env.close()


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_human_render_headless(env_id: str) -> None:
    env = gymnasium.make(env_id, render_mode="human")
    env.reset(seed=0)
    env.step(env.action_space.sample())
    assert env.render() is None
    env.close()


@pytest.mark.parametrize("render_mode", ["rgb_array", "human"])
def test_make_with_render_mode_is_quiet(render_mode: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gymnasium.make("vmpe/CooperativePush-v1", render_mode=render_mode)
    env.close()


@pytest.mark.parametrize("task", ["cooperative_navigation_v1", "prey_predator_v1"])
def test_direct_construction(task: str) -> None:
    env = CentralisedEnv(task, N=6)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (84, 84, 3)
    with pytest.raises(ValueError, match="unknown vmpe task"):
        CentralisedEnv("cooperative_chess_v0")
