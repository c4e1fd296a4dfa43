"""The batched core: a batch of envs is bit-identical to the same envs run one by one."""

from __future__ import annotations

import numpy as np
import pytest
from vmpe_testing import TASKS, make, place

from vmpe.core import BatchedCore, parse_image_size
from vmpe.palette import BACKGROUND


def scenario_of(task: str, **kwargs: object) -> object:
    return make(task, **kwargs).unwrapped.core.scenario


@pytest.mark.parametrize(
    ("task", "kwargs"),
    [
        ("cooperative_navigation_v1", {"N": 3}),
        ("prey_predator_v1", {"N": 6}),
        ("prey_predator_v1", {"N": 3, "prey_policy": "random"}),
        ("cooperative_push_v1", {"N": 4}),
    ],
)
def test_batch_equals_single_envs(task: str, kwargs: dict) -> None:
    seeds = [3, 17, 3]
    batch = BatchedCore(scenario_of(task, **kwargs), num_envs=3)
    batch.reset([0, 1, 2], seeds)
    singles = [make(task, max_cycles=100, **kwargs) for _ in seeds]
    for env, seed in zip(singles, seeds, strict=True):
        env.reset(seed=seed)
    rng = np.random.default_rng(0)
    n = batch.num_agents
    for _ in range(20):
        actions = rng.integers(0, 5, (3, n))
        rewards = batch.step(batch.action_force(actions, continuous=False))
        images = batch.render()
        labels = batch.render_labels()
        for b, env in enumerate(singles):
            obs, rew, *_ = env.step(dict(zip(env.agents, actions[b].tolist(), strict=True)))
            assert np.array_equal(batch.pos[b], env.unwrapped.core.pos[0])
            assert rewards[b] == rew["agent_0"]
            assert np.array_equal(images[b], obs["agent_0"])
            assert np.array_equal(labels[b], env.render_labels()[0])


@pytest.mark.parametrize("task", TASKS)
def test_reset_one_env_of_a_batch(task: str) -> None:
    batch = BatchedCore(scenario_of(task), num_envs=2)
    batch.reset([0, 1], [1, 2])
    batch.step(np.zeros((2, batch.num_agents, 2)))
    other = batch.pos[1].copy()
    batch.reset([0], [1])
    assert np.array_equal(batch.pos[1], other)
    single = make(task)
    single.reset(seed=1)
    assert np.array_equal(batch.pos[0], single.unwrapped.core.pos[0])
    assert batch.steps.tolist() == [0, 1]


@pytest.mark.parametrize("task", TASKS)
def test_reused_distances_follow_positions_changed_between_steps(task: str) -> None:
    """A step reuses the previous step's pairwise distances only while ``pos`` is unchanged:
    a reset or a hand-made change in place is seen (same steps as a core that never reuses)."""
    cores = [BatchedCore(scenario_of(task), num_envs=2) for _ in range(2)]
    rng = np.random.default_rng(1)
    for core in cores:
        core.reset([0, 1], [4, 5])
    for t in range(12):
        force = rng.normal(0.0, 1.0, (2, cores[0].num_agents, 2))
        cores[1]._derived_key = None  # never reuse
        rewards = [core.step(force) for core in cores]
        assert np.array_equal(rewards[0], rewards[1])
        assert np.array_equal(cores[0].pos, cores[1].pos)
        for core in cores:
            if t == 4:
                core.pos[1, 0] += 0.05  # in place
            if t == 8:
                core.reset([0], [6])


@pytest.mark.parametrize(
    ("size", "shape"), [(84, (84, 84)), ((64, 96), (64, 96)), (np.int64(40), (40, 40))]
)
def test_parse_image_size(size: object, shape: tuple[int, int]) -> None:
    assert parse_image_size(size) == shape


def test_render_follows_positions_written_by_hand() -> None:
    env = make("cooperative_navigation_v1")
    env.reset(seed=0)
    core = env.unwrapped.core
    core.render()  # fills the cache
    core.pos[0, 0] = [100.0, 100.0]  # agent_0 leaves the view
    image = core.render()[0]
    colour = np.asarray(env.unwrapped.palette["agent_0"], np.uint8)
    assert not np.all(image == colour, axis=-1).any()
    assert not core.objects(0)["visible"][0]
    # The ground truth and pixel positions handed out are copies: writing them changes no frame.
    core.objects(0)["xy"][:] = 40.0
    core.pixel_positions()[:] = 40.0
    assert np.array_equal(core.render()[0], image)
    assert np.array_equal(core.objects(0)["xy"], core.camera.world_to_pixel(core.pos[0]))


def test_label_ids_stay_distinct_for_big_teams() -> None:
    env = make("cooperative_navigation_v1", N=255)
    env.reset(seed=0)
    pos = np.zeros((510, 2))
    pos[:255, 0] = np.linspace(-3, 3, 255)  # agents on a row (they overlap: no matter)
    pos[255:] = [0.0, 3.0]  # every landmark at the top
    place(env, pos)
    labels, names = env.render_labels()
    x, y = np.rint(env.unwrapped.camera.world_to_pixel([0.0, 3.0])).astype(int)
    assert names[labels[y, x]] == "landmark"


def test_background_is_white() -> None:
    assert BACKGROUND == (255, 255, 255)
