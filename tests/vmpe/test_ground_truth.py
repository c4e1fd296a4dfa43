"""Ground truth for evaluation: ``infos[agent]["objects"]``, never part of the observation."""

from __future__ import annotations

import numpy as np
import pytest
from vmpe_testing import MODULES, TASKS, make, seeded_actions

KEYS = {"id", "role", "xy", "visible"}


def check_objects(objects: dict, env: object) -> None:
    core = env.unwrapped.core
    e = core.spec.num_entities
    assert set(objects) == KEYS
    np.testing.assert_array_equal(objects["id"], np.arange(e))
    assert tuple(objects["role"]) == core.spec.roles
    assert set(objects["role"]) <= set(env.unwrapped.palette)
    xy = np.asarray(objects["xy"])
    assert xy.shape == (e, 2) and np.issubdtype(xy.dtype, np.floating)
    np.testing.assert_array_equal(xy, core.camera.world_to_pixel(core.pos[0]))
    visible = np.asarray(objects["visible"])
    assert visible.shape == (e,) and visible.dtype == bool


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("n", [3, 6])
def test_objects_after_reset_and_every_step(task: str, n: int) -> None:
    env = make(task, N=n, max_cycles=10)
    obs, infos = env.reset(seed=0)
    rng = np.random.default_rng(0)
    while True:
        assert set(infos) == set(obs) == set(env.possible_agents)
        for agent in infos:
            check_objects(infos[agent]["objects"], env)
            assert isinstance(obs[agent], np.ndarray)  # the image only, no ground truth
        if not env.agents:
            break
        obs, _, _, _, infos = env.step(seeded_actions(env, rng))


@pytest.mark.parametrize("task", TASKS)
def test_objects_in_the_aec_env(task: str) -> None:
    env = MODULES[task].env()
    env.reset(seed=0)
    for _ in range(7):
        check_objects(env.infos[env.agent_selection]["objects"], env)
        obs, *_, info = env.last()
        assert isinstance(obs, np.ndarray)
        check_objects(info["objects"], env)
        env.step(1)


@pytest.mark.parametrize("task", TASKS)
def test_objects_are_not_shared_with_later_steps(task: str) -> None:
    """A kept info still describes its own step after the env moves on."""
    env = make(task)
    _, infos = env.reset(seed=0)
    kept = infos["agent_0"]["objects"]
    xy = np.array(kept["xy"], copy=True)
    env.step(dict.fromkeys(env.agents, 2))
    np.testing.assert_array_equal(kept["xy"], xy)


@pytest.mark.parametrize("task", TASKS)
def test_objects_track_entities(task: str) -> None:
    """Ids are stable: the same id follows the same entity as it moves."""
    env = make(task, max_cycles=10)
    _, infos = env.reset(seed=0)
    before = infos["agent_0"]["objects"]["xy"][0].copy()
    for _ in range(3):
        _, _, _, _, infos = env.step(dict.fromkeys(env.agents, 2))  # everyone right
    after = infos["agent_0"]["objects"]["xy"][0]
    assert after[0] > before[0]  # agent_0 (id 0) moved right in the image
    assert after[1] == pytest.approx(before[1], abs=1.0)
