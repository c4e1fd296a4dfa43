"""Each agent owns its observation and its info: writing into one never changes another's."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from vmpe_testing import MODULES, TASKS, make, seeded_actions

import vmpe


def scribble_on_agent_0(observations: dict[str, Any], infos: dict[str, Any]) -> dict[str, Any]:
    """Overwrite agent_0's observation and objects in place; return the others' as they were."""
    before = {
        a: (np.copy(observations[a]), np.copy(infos[a]["objects"]["xy"]))
        for a in observations
        if a != "agent_0"
    }
    observations["agent_0"][...] = 7
    infos["agent_0"]["objects"]["xy"][...] = -1.0
    infos["agent_0"]["note"] = "mine"
    return before


def assert_untouched(
    observations: dict[str, Any], infos: dict[str, Any], before: dict[str, Any]
) -> None:
    assert len(before) >= 2
    for agent, (obs, xy) in before.items():
        np.testing.assert_array_equal(observations[agent], obs)
        np.testing.assert_array_equal(infos[agent]["objects"]["xy"], xy)
        assert "note" not in infos[agent]


@pytest.mark.parametrize("obs_type", ["rgb", "state"])
@pytest.mark.parametrize("task", TASKS)
def test_parallel_env_agents_own_their_outputs(task: str, obs_type: str) -> None:
    env = make(task, N=3, obs_type=obs_type)
    observations, infos = env.reset(seed=0)
    assert_untouched(observations, infos, scribble_on_agent_0(observations, infos))
    observations, _, _, _, infos = env.step(seeded_actions(env, np.random.default_rng(0)))
    assert_untouched(observations, infos, scribble_on_agent_0(observations, infos))
    if obs_type == "rgb":  # nor does it reach the env's own frame
        np.testing.assert_array_equal(env.state(), observations["agent_1"])


@pytest.mark.parametrize("task", TASKS)
def test_aec_env_agents_own_their_observations(task: str) -> None:
    env = MODULES[task].env(N=3)
    env.reset(seed=0)
    first = env.observe("agent_0")
    others = {a: env.observe(a).copy() for a in env.possible_agents[1:]}
    first[...] = 7
    for agent, obs in others.items():
        np.testing.assert_array_equal(env.observe(agent), obs)
    infos = env.infos
    infos["agent_0"]["note"] = "mine"
    assert all("note" not in infos[a] for a in env.possible_agents[1:])


def test_vector_env_slots_own_their_observations() -> None:
    venv = vmpe.vector_env("cooperative_navigation_v1", num_envs=2, N=3)
    venv.seed(0)
    obs = venv.reset()
    slot_1 = obs[1].copy()
    obs[0][...] = 7
    np.testing.assert_array_equal(obs[1], slot_1)
    obs, _, _, infos = venv.step(np.zeros(venv.num_envs, dtype=np.int64))
    slot_1 = obs[1].copy()
    obs[0][...] = 7
    infos[0]["note"] = "mine"
    np.testing.assert_array_equal(obs[1], slot_1)
    assert "note" not in infos[1]
