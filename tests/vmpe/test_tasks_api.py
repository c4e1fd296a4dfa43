"""PettingZoo's own checkers over every task, team size and action kind, plus API conventions."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from functools import partial
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from gymnasium import spaces
from pettingzoo import AECEnv, ParallelEnv
from pettingzoo.test import (
    api_test,
    max_cycles_test,
    parallel_api_test,
    parallel_seed_test,
    render_test,
    seed_test,
    state_test,
)
from pettingzoo.utils.wrappers import OrderEnforcingWrapper
from vmpe_testing import MODULES, TASKS, make, noop

GRID = [
    pytest.param(task, n, cont, id=f"{task}-N{n}-{'cont' if cont else 'disc'}")
    for task in TASKS
    for n in (3, 6)
    for cont in (False, True)
]


# MPE-style state vectors are unbounded, as in MPE itself; PettingZoo warns about that.
UNBOUNDED = ("is -infinity", "is infinity")


def run_quietly(check: Callable[[], Any], allowed: tuple[str, ...] = ()) -> None:
    """Run a PettingZoo checker and fail on any warning it raises about the env."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check()
    messages = [
        str(w.message)
        for w in caught
        if not issubclass(w.category, DeprecationWarning)
        and not any(a in str(w.message) for a in allowed)
    ]
    assert messages == []


@pytest.mark.parametrize(("task", "n", "cont"), GRID)
def test_parallel_api(task: str, n: int, cont: bool) -> None:
    env = make(task, N=n, continuous_actions=cont)
    run_quietly(lambda: parallel_api_test(env, num_cycles=50))


@pytest.mark.parametrize(("task", "n", "cont"), GRID)
def test_aec_api(task: str, n: int, cont: bool) -> None:
    env = MODULES[task].env(N=n, continuous_actions=cont)
    assert isinstance(env, AECEnv)
    run_quietly(lambda: api_test(env, num_cycles=50))


@pytest.mark.parametrize(("task", "n", "cont"), GRID)
def test_render(task: str, n: int, cont: bool) -> None:
    def is_default_image(frame: np.ndarray) -> bool:
        return frame.shape == (84, 84, 3) and frame.dtype == np.uint8

    fn = partial(MODULES[task].env, N=n, continuous_actions=cont)
    run_quietly(lambda: render_test(fn, custom_tests={"rgb_array": is_default_image}))


@pytest.mark.parametrize(("task", "n", "cont"), GRID)
def test_max_cycles(task: str, n: int, cont: bool) -> None:
    mod = MODULES[task]
    # max_cycles_test takes a module; this one builds the env at team size n.
    shim = SimpleNamespace(
        env=partial(mod.env, N=n, continuous_actions=cont),
        parallel_env=partial(mod.parallel_env, N=n, continuous_actions=cont),
    )
    run_quietly(lambda: max_cycles_test(shim))


@pytest.mark.parametrize("task", TASKS)
def test_max_cycles_on_module(task: str) -> None:
    run_quietly(lambda: max_cycles_test(MODULES[task]))


@pytest.mark.parametrize(("task", "n", "cont"), GRID)
def test_seed(task: str, n: int, cont: bool) -> None:
    mod = MODULES[task]
    run_quietly(lambda: seed_test(partial(mod.env, N=n, continuous_actions=cont), 30))
    run_quietly(
        lambda: parallel_seed_test(partial(mod.parallel_env, N=n, continuous_actions=cont), 30)
    )


@pytest.mark.parametrize("task", TASKS)
def test_state(task: str) -> None:
    mod = MODULES[task]
    run_quietly(lambda: state_test(mod.env(), mod.parallel_env()))


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("cont", [False, True])
def test_state_obs_type_api(task: str, cont: bool) -> None:
    env = make(task, obs_type="state", continuous_actions=cont)
    run_quietly(lambda: parallel_api_test(env, num_cycles=50), UNBOUNDED)
    aec = MODULES[task].env(obs_type="state", continuous_actions=cont)
    run_quietly(lambda: api_test(aec, num_cycles=50), UNBOUNDED)


@pytest.mark.parametrize("task", TASKS)
def test_state_obs_content(task: str) -> None:
    """Own velocity, own position, then every other entity's position relative to the agent."""
    env = make(task, obs_type="state")
    env.reset(seed=1)
    obs, *_ = env.step({a: 2 for a in env.agents})
    core = env.unwrapped.core
    space = env.observation_space("agent_0")
    for i, agent in enumerate(env.agents):
        vec = obs[agent]
        assert vec.dtype == np.float32 and vec.shape == space.shape
        assert space.contains(vec)
        np.testing.assert_allclose(vec[:2], core.vel[0, i], rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(vec[2:4], core.pos[0, i], rtol=1e-6, atol=1e-6)
        others = [j for j in range(core.spec.num_entities) if j != i]
        rel = (core.pos[0, others] - core.pos[0, i]).ravel()
        np.testing.assert_allclose(vec[4 : 4 + rel.size], rel, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("task", TASKS)
def test_constructors_follow_pettingzoos_layout(task: str) -> None:
    # PettingZoo's own parallel-native envs: parallel_env is the ParallelEnv, raw_env the AEC
    # env without wrappers, env the AEC env in OrderEnforcingWrapper.
    mod = MODULES[task]
    raw = mod.raw_env(N=3)
    assert isinstance(raw, AECEnv) and not isinstance(raw, OrderEnforcingWrapper)
    assert isinstance(raw.unwrapped, mod.parallel_env)
    api_test(raw, num_cycles=10)
    wrapped = mod.env(N=3)
    assert isinstance(wrapped, OrderEnforcingWrapper)
    assert isinstance(wrapped.unwrapped, mod.parallel_env)


@pytest.mark.parametrize("task", TASKS)
def test_metadata_and_names(task: str) -> None:
    mod = MODULES[task]
    env = mod.parallel_env(N=6)
    assert isinstance(env, ParallelEnv)
    assert isinstance(env, mod.parallel_env)
    assert env.metadata["name"] == task
    assert set(env.metadata["render_modes"]) == {"human", "rgb_array"}
    assert env.metadata["render_fps"] > 0
    assert env.possible_agents == [f"agent_{i}" for i in range(6)]
    assert env.agents == []
    env.reset(seed=0)
    assert env.agents == env.possible_agents
    assert make(task).possible_agents == ["agent_0", "agent_1", "agent_2"]  # default N = 3


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("cont", [False, True])
def test_spaces_are_cached_and_documented(task: str, cont: bool) -> None:
    env = make(task, continuous_actions=cont)
    for agent in env.possible_agents:
        assert env.observation_space(agent) is env.observation_space(agent)
        assert env.action_space(agent) is env.action_space(agent)
        assert env.observation_space(agent) == spaces.Box(0, 255, (84, 84, 3), np.uint8)
        if cont:
            assert env.action_space(agent) == spaces.Box(0.0, 1.0, (5,), np.float32)
        else:
            assert env.action_space(agent) == spaces.Discrete(5)
    assert env.state_space == spaces.Box(0, 255, (84, 84, 3), np.uint8)


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("max_cycles", [1, None, 7])
def test_truncation_without_termination(task: str, max_cycles: int | None) -> None:
    kwargs = {} if max_cycles is None else {"max_cycles": max_cycles}
    env = make(task, **kwargs)
    if max_cycles is None:  # the task's own length: the paper's 50 steps for push, else 25
        max_cycles = 50 if task == "cooperative_push_v1" else 25
        assert env.unwrapped.max_cycles == max_cycles
    env.reset(seed=0)
    for t in range(1, max_cycles + 1):
        _, rewards, terms, truncs, _ = env.step(noop(env))
        assert set(rewards) == set(env.possible_agents)
        assert not any(terms.values())
        assert all(truncs.values()) == (t == max_cycles)
        assert any(truncs.values()) == (t == max_cycles)
    assert env.agents == []
    env.reset(seed=0)  # a new episode after truncation
    assert env.agents == env.possible_agents


@pytest.mark.parametrize("task", TASKS)
def test_observation_is_the_image(task: str) -> None:
    """The default observation is the shared image itself (no ground truth in it)."""
    env = make(task)
    obs, _ = env.reset(seed=0)
    for _ in range(3):
        for agent in env.agents:
            assert isinstance(obs[agent], np.ndarray)
            assert env.observation_space(agent).contains(obs[agent])
        obs, *_ = env.step(noop(env))
