"""Bad input gets a clear error and leaves the env exactly as it was, still usable."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from vmpe_testing import MODULES, TASKS, assert_state_equal, assert_steps_equal, make, noop

from vmpe.parallel_env import VmpeParallelEnv

Actions = Callable[[VmpeParallelEnv], Any]


def with_agent(agent: str, value: Any) -> Actions:
    def build(env: VmpeParallelEnv) -> dict[str, Any]:
        actions = noop(env)
        actions[agent] = value
        return actions

    return build


def without(agent: str) -> Actions:
    def build(env: VmpeParallelEnv) -> dict[str, Any]:
        actions = noop(env)
        del actions[agent]
        return actions

    return build


# (bad actions, error type, words the message must contain)
DISCRETE_BAD = {
    "unknown-agent": (with_agent("agent_9", 0), ValueError, ["agent_9", "unknown"]),
    "unknown-name": (with_agent("predator_0", 1), ValueError, ["predator_0"]),
    "missing-agent": (without("agent_1"), ValueError, ["agent_1", "missing"]),
    "empty-dict": (lambda env: {}, ValueError, ["missing"]),
    "action-5": (with_agent("agent_0", 5), ValueError, ["0..4"]),
    "action-minus-1": (with_agent("agent_2", -1), ValueError, ["0..4"]),
    "action-1.5": (with_agent("agent_0", 1.5), ValueError, ["integer"]),
    "action-nan": (with_agent("agent_0", float("nan")), ValueError, ["integer"]),
    "action-none": (with_agent("agent_0", None), ValueError, ["integer"]),
    "action-string": (with_agent("agent_0", "up"), ValueError, ["integer"]),
    "not-a-dict": (lambda env: [0] * len(env.agents), TypeError, ["dict"]),
}
CONTINUOUS_BAD = {
    "unknown-agent": (with_agent("agent_7", np.zeros(5)), ValueError, ["agent_7"]),
    "missing-agent": (without("agent_0"), ValueError, ["agent_0", "missing"]),
    "nan": (with_agent("agent_0", np.full(5, np.nan)), ValueError, ["finite"]),
    "inf": (with_agent("agent_1", np.array([0, np.inf, 0, 0, 0])), ValueError, ["finite"]),
    "above-1": (with_agent("agent_0", np.full(5, 1.5)), ValueError, ["[0, 1]"]),
    "below-0": (with_agent("agent_2", np.array([0, -0.1, 0, 0, 0])), ValueError, ["[0, 1]"]),
    "all-shape-4": (lambda env: {a: np.zeros(4) for a in env.agents}, ValueError, ["shape"]),
    "all-shape-1x5": (lambda env: {a: np.zeros((1, 5)) for a in env.agents}, ValueError, ["shape"]),
    "discrete-ints": (lambda env: dict.fromkeys(env.agents, 1), ValueError, ["shape"]),
    "strings": (with_agent("agent_0", ["a"] * 5), ValueError, ["number"]),
}
SHAPE_DISCRETE = {
    "action-array-1": (with_agent("agent_0", np.array([1])), ValueError, ["shape", "step"]),
}
SHAPE_CONTINUOUS = {
    "one-shape-4": (with_agent("agent_0", np.zeros(4)), ValueError, ["shape", "agent_0"]),
    "one-shape-6": (with_agent("agent_1", np.zeros(6)), ValueError, ["shape", "agent_1"]),
    "one-scalar": (with_agent("agent_0", 0.5), ValueError, ["shape", "agent_0"]),
}


def params(table: dict[str, Any], cont: bool, marks: Any = ()) -> list[Any]:
    return [
        pytest.param(task, cont, *case, id=f"{task}-{name}", marks=marks)
        for name, case in table.items()
        for task in TASKS
    ]


BAD = (
    params(DISCRETE_BAD, False)
    + params(CONTINUOUS_BAD, True)
    + params(SHAPE_DISCRETE, False)
    + params(SHAPE_CONTINUOUS, True)
)


@pytest.mark.parametrize(("task", "cont", "bad", "error", "words"), BAD)
def test_bad_action_leaves_env_usable(
    task: str, cont: bool, bad: Actions, error: type[Exception], words: list[str]
) -> None:
    env, twin = make(task, continuous_actions=cont), make(task, continuous_actions=cont)
    env.reset(seed=1)
    twin.reset(seed=1)
    rng = np.random.default_rng(0)
    for _ in range(3):  # mid-episode, with non-zero velocities
        actions = {a: int(rng.integers(0, 5)) for a in env.agents}
        if cont:
            actions = {a: np.eye(5, dtype=np.float32)[v] for a, v in actions.items()}
        env.step(actions)
        twin.step(actions)
    with pytest.raises(error) as err:
        env.step(bad(env))
    message = str(err.value)
    for word in words:
        assert word in message, (word, message)
    assert_state_equal(env, twin)  # nothing changed, not even the RNG
    for _ in range(2):
        assert_steps_equal(env.step(noop(env)), twin.step(noop(twin)))


@pytest.mark.parametrize("task", TASKS)
def test_the_error_names_the_env(task: str) -> None:
    env = make(task)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=re.escape(f"{task}.step")):
        env.step(with_agent("agent_0", 7)(env))


@pytest.mark.parametrize("task", TASKS)
def test_integral_floats_are_accepted_for_discrete(task: str) -> None:
    env, twin = make(task), make(task)
    env.reset(seed=0)
    twin.reset(seed=0)
    a = env.step(dict.fromkeys(env.agents, 2.0))
    b = twin.step(dict.fromkeys(twin.agents, np.int64(2)))
    assert_steps_equal(a, b)


@pytest.mark.parametrize("task", TASKS)
def test_stepping_a_finished_env(task: str) -> None:
    env = make(task, max_cycles=2)
    with pytest.raises(RuntimeError, match="reset"):  # never reset
        env.step({})
    env.reset(seed=0)
    env.step(noop(env))
    _, _, _, truncs, _ = env.step(noop(env))
    assert all(truncs.values()) and env.agents == []
    for actions in ({}, dict.fromkeys(env.possible_agents, 0)):
        with pytest.raises(RuntimeError, match="reset"):
            env.step(actions)
    env.reset(seed=0)  # usable again
    env.step(noop(env))


@pytest.mark.parametrize("task", TASKS)
def test_no_frame_before_the_first_reset(task: str) -> None:
    """As PettingZoo's OrderEnforcingWrapper says for AEC envs: no state or frame before reset;
    after an episode's end the last frame stays."""
    env = make(task, max_cycles=1, render_mode="rgb_array")
    for method in (env.state, env.render, env.render_labels):
        with pytest.raises(RuntimeError, match="reset"):
            method()
    env.reset(seed=0)
    env.step(noop(env))
    assert env.agents == []
    assert np.array_equal(env.render(), env.state())
    env.render_labels()


@pytest.mark.parametrize("task", TASKS)
def test_unknown_agent_in_space_lookups(task: str) -> None:
    env = make(task)
    with pytest.raises((KeyError, ValueError), match="agent_99"):
        env.observation_space("agent_99")
    with pytest.raises((KeyError, ValueError), match="agent_99"):
        env.action_space("agent_99")


BAD_ARGS = [
    ({"obs_type": "pixels"}, "'rgb'"),
    ({"obs_type": None}, "'state'"),
    ({"render_mode": "rgb"}, "'rgb_array'"),
    ({"render_mode": "ansi"}, "'human'"),
    ({"max_cycles": 0}, "positive"),
    ({"max_cycles": 2.5}, "positive"),
    ({"continuous_actions": "yes"}, "True or False"),
    ({"image_size": 16}, ">= 32"),
]


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize(("kwargs", "allowed"), BAD_ARGS)
def test_bad_arguments(task: str, kwargs: dict[str, Any], allowed: str) -> None:
    with pytest.raises(ValueError, match=allowed):
        make(task, **kwargs)
    with pytest.raises(ValueError, match=allowed):
        MODULES[task].env(**kwargs)


@pytest.mark.parametrize("policy", ["smart", "", None, "Escape"])
def test_bad_prey_policy(policy: Any) -> None:
    with pytest.raises(ValueError, match="'escape'"):
        make("prey_predator_v1", prey_policy=policy)


@pytest.mark.parametrize("task", ["cooperative_navigation_v1", "cooperative_push_v1"])
def test_prey_policy_is_only_for_prey_predator(task: str) -> None:
    with pytest.raises(TypeError, match="prey_policy"):
        make(task, prey_policy="random")


@pytest.mark.parametrize("task", TASKS)
def test_aec_bad_action_then_valid_action(task: str) -> None:
    """In the AEC env, a bad action from the cycle's last agent raises; a retry works."""
    env, twin = MODULES[task].env(), MODULES[task].env()
    for e in (env, twin):
        e.reset(seed=3)
        e.step(1)
        e.step(2)
    with pytest.raises(ValueError, match=r"0\.\.4"):
        env.step(9)
    env.step(3)
    twin.step(3)
    assert env.agent_selection == twin.agent_selection == "agent_0"
    for agent in env.agents:
        assert env.rewards[agent] == twin.rewards[agent]
    assert np.array_equal(env.observe("agent_0"), twin.observe("agent_0"))


@pytest.mark.parametrize("continuous", [False, True])
@pytest.mark.parametrize("task", TASKS)
def test_aec_bad_action_of_any_agent_raises_at_once_and_a_retry_works(
    task: str, continuous: bool
) -> None:
    env, twin = (MODULES[task].env(continuous_actions=continuous) for _ in range(2))
    good = np.full(5, 0.5, np.float32) if continuous else 1
    bad = np.full(5, 2.0, np.float32) if continuous else 9
    for e in (env, twin):
        e.reset(seed=4)
    with pytest.raises(ValueError, match=r"0\.\.4|\[0, 1\]"):
        env.step(bad)  # the first agent of the cycle
    assert env.agent_selection == "agent_0"
    for _ in range(2 * len(env.agents)):
        env.step(good)
        twin.step(good)
    assert env.agent_selection == twin.agent_selection
    assert np.array_equal(env.observe("agent_0"), twin.observe("agent_0"))


@pytest.mark.parametrize("task", TASKS)
def test_unknown_argument_names_the_env_and_the_allowed_ones(task: str) -> None:
    with pytest.raises(TypeError, match=rf"{task}: unknown argument\(s\) \['foo'\].*max_cycles"):
        make(task, foo=1)
