"""Exact multi-step determinism with pixels, seeding through reset only, pickle round-trips."""

from __future__ import annotations

import pickle
from typing import Any

import gymnasium
import numpy as np
import pytest
from vmpe_testing import (
    MODULES,
    TASKS,
    Step,
    assert_infos_equal,
    assert_objects_equal,
    assert_state_equal,
    assert_steps_equal,
    make,
    seeded_actions,
)

from vmpe.parallel_env import VmpeParallelEnv

CASES = [
    pytest.param(task, kwargs, id=f"{task}-{'-'.join(f'{k}={v}' for k, v in kwargs.items())}")
    for task in TASKS
    for kwargs in ({"N": 3}, {"N": 6, "continuous_actions": True})
] + [
    pytest.param("prey_predator_v1", {"N": 3, "prey_policy": "random"}, id="prey-random"),
    pytest.param("prey_predator_v1", {"N": 6, "prey_policy": "escape"}, id="prey-escape-6"),
]


def episode(env: VmpeParallelEnv, seed: int | None, action_seed: int, steps: int) -> list[Any]:
    """Reset with ``seed``, then ``steps`` steps of seeded actions; every output, in order."""
    out: list[Any] = [env.reset(seed=seed)]
    rng = np.random.default_rng(action_seed)
    for _ in range(steps):
        out.append(env.step(seeded_actions(env, rng)))
    return out


def assert_episodes_equal(a: list[Any], b: list[Any]) -> None:
    (obs_a, info_a), (obs_b, info_b) = a[0], b[0]
    assert obs_a.keys() == obs_b.keys()
    for agent in obs_a:
        assert np.array_equal(obs_a[agent], obs_b[agent])
    assert_infos_equal(info_a, info_b)
    assert len(a) == len(b)
    for step_a, step_b in zip(a[1:], b[1:], strict=True):
        assert_steps_equal(step_a, step_b)


@pytest.mark.parametrize(("task", "kwargs"), CASES)
def test_two_envs_same_seed(task: str, kwargs: dict[str, Any]) -> None:
    a = episode(make(task, max_cycles=60, **kwargs), 123, 7, 60)
    b = episode(make(task, max_cycles=60, **kwargs), 123, 7, 60)
    assert_episodes_equal(a, b)
    # the episode really ran: the picture changed and the last step truncated
    assert not np.array_equal(a[0][0]["agent_0"], a[-1][0]["agent_0"])
    assert all(a[-1][3].values())


@pytest.mark.parametrize("task", TASKS)
def test_different_seed_different_first_frame(task: str) -> None:
    env = make(task)
    frames = [env.reset(seed=s)[0]["agent_0"] for s in (0, 1, 2)]
    assert not np.array_equal(frames[0], frames[1])
    assert not np.array_equal(frames[0], frames[2])
    assert not np.array_equal(frames[1], frames[2])


@pytest.mark.parametrize(("task", "kwargs"), CASES)
def test_reset_with_the_same_seed_replays(task: str, kwargs: dict[str, Any]) -> None:
    env = make(task, max_cycles=55, **kwargs)
    first = episode(env, 5, 1, 55)
    second = episode(env, 5, 1, 55)
    assert_episodes_equal(first, second)


@pytest.mark.parametrize("task", TASKS)
def test_unseeded_resets_continue_the_seeded_generator(task: str) -> None:
    """After reset(seed=s), later reset() calls draw from the same generator: reproducible."""
    runs = []
    for _ in range(2):
        env = make(task, prey_policy="random") if task == "prey_predator_v1" else make(task)
        runs.append([episode(env, 9, 0, 10), episode(env, None, 1, 10), episode(env, None, 2, 5)])
    for a, b in zip(*runs, strict=True):
        assert_episodes_equal(a, b)
    # and the unseeded episodes are new ones, not replays
    assert not np.array_equal(runs[0][0][0][0]["agent_0"], runs[0][1][0][0]["agent_0"])


@pytest.mark.parametrize("task", TASKS)
def test_unseeded_reset_of_fresh_envs_differ(task: str) -> None:
    frames = [make(task).reset()[0]["agent_0"] for _ in range(2)]
    assert not np.array_equal(frames[0], frames[1])


def test_prey_noise_comes_from_the_seed() -> None:
    """Same seed and actions, prey included: their scripted moves are seeded too."""
    for policy in ("escape", "random"):
        envs = [make("prey_predator_v1", prey_policy=policy) for _ in range(3)]
        for env, seed in zip(envs, (4, 4, 5), strict=True):
            env.reset(seed=seed)
            env.unwrapped.core.pos[0] = envs[0].unwrapped.core.pos[0]  # same start for all
        for _ in range(10):
            for env in envs:
                env.step(dict.fromkeys(env.agents, 0))
        prey = [env.unwrapped.core.pos[0, 3] for env in envs]
        assert np.array_equal(prey[0], prey[1])
        assert not np.array_equal(prey[0], prey[2])  # another seed, other noise


def continue_both(a: VmpeParallelEnv, b: VmpeParallelEnv, steps: int) -> None:
    rng_a, rng_b = np.random.default_rng(3), np.random.default_rng(3)
    for _ in range(steps):
        out_a: Step = a.step(seeded_actions(a, rng_a))
        out_b: Step = b.step(seeded_actions(b, rng_b))
        assert_steps_equal(out_a, out_b)


@pytest.mark.parametrize(("task", "kwargs"), CASES)
def test_pickle_fresh_env(task: str, kwargs: dict[str, Any]) -> None:
    env = make(task, **kwargs)
    clone = pickle.loads(pickle.dumps(env))
    assert_episodes_equal(episode(env, 3, 0, 20), episode(clone, 3, 0, 20))


@pytest.mark.parametrize(("task", "kwargs"), CASES)
def test_pickle_stepped_env(task: str, kwargs: dict[str, Any]) -> None:
    env = make(task, max_cycles=40, **kwargs)
    episode(env, 8, 0, 10)
    clone = pickle.loads(pickle.dumps(env))
    assert_state_equal(env, clone)
    continue_both(env, clone, 30)
    assert env.agents == clone.agents == []


@pytest.mark.parametrize("task", TASKS)
def test_pickle_env_with_a_window(task: str) -> None:
    env = make(task, render_mode="human")
    episode(env, 1, 0, 3)
    clone = pickle.loads(pickle.dumps(env))
    continue_both(env, clone, 5)
    env.close()
    clone.close()


@pytest.mark.parametrize("task", TASKS)
def test_pickle_aec_env(task: str) -> None:
    env = MODULES[task].env()
    env.reset(seed=2)
    for action in (1, 2):  # part-way through a cycle
        env.step(action)
    clone = pickle.loads(pickle.dumps(env))
    for e in (env, clone):
        for i in range(3 * 4):
            e.step(i % 5)
    assert env.agent_selection == clone.agent_selection
    obs, rew, term, trunc, info = env.last()
    obs_c, rew_c, term_c, trunc_c, info_c = clone.last()
    assert np.array_equal(obs, obs_c)
    assert (rew, term, trunc) == (rew_c, term_c, trunc_c)
    assert_objects_equal(info["objects"], info_c["objects"])


@pytest.mark.parametrize("env_id", ["vmpe/CooperativeNavigation-v1", "vmpe/PreyPredator-v1"])
def test_pickle_gymnasium_view(env_id: str) -> None:
    env = gymnasium.make(env_id)
    env.reset(seed=1)
    env.step(env.action_space.sample())
    clone = pickle.loads(pickle.dumps(env))
    for _ in range(5):
        action = np.arange(3) % 5
        out, out_c = env.step(action), clone.step(action)
        assert np.array_equal(out[0], out_c[0])
        assert out[1:4] == out_c[1:4]
