"""The SB3 vector env: bit-exact against single envs, SB3's auto-reset and seeding, bad input."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv, VecMonitor, VecTransposeImage

import vmpe

TASKS = vmpe.TASKS


def single_envs(task: str, count: int, seed: int, **kwargs: object) -> list:
    envs = [getattr(vmpe, task).parallel_env(**kwargs) for _ in range(count)]
    for b, env in enumerate(envs):
        env.reset(seed=seed + b)
    return envs


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("continuous", [False, True])
def test_vector_env_is_bit_identical_to_single_envs(task: str, continuous: bool) -> None:
    n, arenas, seed = (6 if task == "prey_predator_v1" else 3), 4, 11
    kwargs = {"N": n, "max_cycles": 10, "continuous_actions": continuous}
    venv = vmpe.vector_env(task, arenas, **kwargs)
    venv.seed(seed)
    observations = venv.reset()
    envs = single_envs(task, arenas, seed, **kwargs)
    first = [env.state() for env in envs]
    for b in range(arenas):
        for i in range(n):
            assert np.array_equal(observations[b * n + i], first[b])
    rng = np.random.default_rng(0)
    saw_reset = False
    for _ in range(25):  # crosses two episode ends (max_cycles=10)
        if continuous:
            actions = rng.uniform(0, 1, (venv.num_envs, 5)).astype(np.float32)
        else:
            actions = rng.integers(0, 5, venv.num_envs)
        observations, rewards, dones, infos = venv.step(actions)
        for b, env in enumerate(envs):
            joint = {f"agent_{i}": actions[b * n + i] for i in range(n)}
            obs, rew, _, trunc, _ = env.step(joint)
            for i in range(n):
                slot = b * n + i
                assert rewards[slot] == np.float32(rew[f"agent_{i}"])
                assert dones[slot] == trunc[f"agent_{i}"]
                if trunc[f"agent_{i}"]:
                    saw_reset = True
                    assert np.array_equal(infos[slot]["terminal_observation"], obs["agent_0"])
                    assert infos[slot]["TimeLimit.truncated"] is True
                else:
                    assert np.array_equal(observations[slot], obs["agent_0"])
            if not env.agents:
                env.reset()
                for i in range(n):
                    assert np.array_equal(observations[b * n + i], env.state())
    assert saw_reset


def test_state_observations_match_single_env() -> None:
    venv = vmpe.vector_env("cooperative_push_v1", 2, obs_type="state")
    venv.seed(3)
    obs = venv.reset()
    envs = single_envs("cooperative_push_v1", 2, 3, obs_type="state")
    assert obs.dtype == np.float32 and obs.shape == (6, venv.observation_space.shape[0])
    for b, env in enumerate(envs):
        single, _ = env.reset(seed=3 + b)
        for i in range(3):
            assert np.array_equal(obs[b * 3 + i], single[f"agent_{i}"])


def test_an_image_env_gives_the_state_vectors_too() -> None:
    """``state_observations()`` and the terminal ``terminal_state`` of an RGB vector env are the
    observations and terminal observations of the same arenas with ``obs_type="state"``."""
    images = vmpe.vector_env("prey_predator_v1", 2, max_cycles=5)
    states = vmpe.vector_env("prey_predator_v1", 2, max_cycles=5, obs_type="state")
    images.seed(7)
    states.seed(7)
    images.reset()
    assert np.array_equal(images.state_observations(), states.reset())
    actions = np.arange(images.num_envs) % 5
    for _ in range(5):
        _, _, _, infos = images.step(actions)
        expected, _, dones, state_infos = states.step(actions)
        assert np.array_equal(images.state_observations(), expected)
    assert dones.all()
    for info, state_info in zip(infos, state_infos, strict=True):
        assert np.array_equal(info["terminal_state"], state_info["terminal_observation"])


def test_slots_are_env_major_and_share_team_reward() -> None:
    venv = vmpe.vector_env("cooperative_navigation_v1", 3, N=2)
    assert isinstance(venv, VecEnv)
    assert venv.num_envs == 6 and venv.num_arenas == 3 and venv.num_agents == 2
    obs = venv.reset()
    assert obs.shape == (6, 84, 84, 3) and obs.dtype == np.uint8
    assert np.array_equal(obs[0], obs[1]) and not np.array_equal(obs[1], obs[2])
    _, rewards, dones, infos = venv.step(np.zeros(6, dtype=np.int64))
    assert rewards.dtype == np.float32 and rewards.shape == (6,)
    assert rewards[0] == rewards[1] and rewards[2] == rewards[3]
    assert dones.shape == (6,) and not dones.any()
    assert len(infos) == 6


def test_seed_semantics_follow_sb3() -> None:
    venv = vmpe.vector_env("prey_predator_v1", 2)
    seeds = venv.seed(5)
    assert len(seeds) == venv.num_envs and seeds[:3] == [5, 5, 5] and seeds[3:] == [6, 6, 6]
    a = venv.reset()
    venv.seed(5)
    b = venv.reset()
    assert np.array_equal(a, b)
    c = venv.reset()  # seeds are used once, as in SB3
    assert not np.array_equal(a, c)


def test_observations_are_fresh_arrays() -> None:
    venv = vmpe.vector_env("cooperative_navigation_v1", 2)
    first = venv.reset()
    kept = first.copy()
    venv.step(np.ones(venv.num_envs, dtype=np.int64))
    assert np.array_equal(first, kept)


def test_render_labels_ground_truth_and_render() -> None:
    venv = vmpe.vector_env("cooperative_push_v1", 2, render_mode="rgb_array")
    obs = venv.reset()
    labels, names = venv.render_labels()
    assert labels.shape == (2, 84, 84) and names[0] == "background"
    palette = np.array([(255, 255, 255), *venv.palette.values()], dtype=np.uint8)
    assert np.array_equal(palette[labels[1]], obs[3])
    truth = venv.ground_truth()
    assert len(truth) == 2 and len(truth[0]["id"]) == 5
    assert np.array_equal(venv.render(), obs[0])
    assert len(venv.get_images()) == venv.num_envs


def test_sb3_wrappers_and_ppo_accept_it() -> None:
    venv = VecMonitor(vmpe.vector_env("cooperative_navigation_v1", 2, image_size=36))
    assert venv.get_attr("render_mode") == [None] * 6
    assert venv.env_is_wrapped(VecMonitor) == [False] * 6
    model = PPO(
        "CnnPolicy",
        venv,
        n_steps=8,
        batch_size=24,
        n_epochs=1,
        seed=0,
        policy_kwargs={"normalize_images": True, "features_extractor_kwargs": {"features_dim": 16}},
        device="cpu",
    )
    assert isinstance(model.get_env(), VecTransposeImage)  # SB3 transposes channel-last images
    model.learn(32)


def test_pickle_round_trip_continues_identically() -> None:
    venv = vmpe.vector_env("prey_predator_v1", 2)
    venv.seed(1)
    venv.reset()
    venv.step(np.full(venv.num_envs, 2))
    clone = pickle.loads(pickle.dumps(venv))
    actions = np.arange(venv.num_envs) % 5
    a, ra, _, _ = venv.step(actions)
    b, rb, _, _ = clone.step(actions)
    assert np.array_equal(a, b) and np.array_equal(ra, rb)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (("cooperative_navigation_v1", 0), "num_envs must be a positive int"),
        (("cooperative_navigation_v1", -3), "num_envs must be a positive int"),
        (("cooperative_navigation_v1", 2.5), "num_envs must be a positive int"),
        (("navigation", 2), "unknown vmpe task 'navigation'; tasks are"),
        ((np, 2), "unknown vmpe task"),
    ],
)
def test_bad_arguments_raise_value_error(args: tuple, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        vmpe.vector_env(*args)


def test_bad_actions_leave_the_vector_env_usable() -> None:
    venv = vmpe.vector_env("cooperative_navigation_v1", 2)
    twin = vmpe.vector_env("cooperative_navigation_v1", 2)
    venv.seed(0)
    twin.seed(0)
    venv.reset()
    twin.reset()
    for bad, match in [
        (np.zeros(5, dtype=np.int64), "shape"),
        (np.full(6, 5), "in 0..4"),
        (np.array([0, 1, 2, 3, 4, np.nan]), "integers"),
        (np.zeros((2, 3), dtype=np.int64), r"shape \(6,\)"),  # (arenas, agents): not slots
        ([[0, 1], [2]], "integers"),
    ]:
        with pytest.raises(ValueError, match=match):
            venv.step(bad)
    good = np.array([1, 2, 3, 4, 0, 1])
    a, ra, _, _ = venv.step(good)
    b, rb, _, _ = twin.step(good)
    assert np.array_equal(a, b) and np.array_equal(ra, rb)


def test_step_before_reset_is_refused() -> None:
    venv = vmpe.vector_env("prey_predator_v1", 2)
    with pytest.raises(RuntimeError, match="reset"):
        venv.step(np.zeros(venv.num_envs, dtype=np.int64))
    venv.reset()
    venv.step(np.zeros(venv.num_envs, dtype=np.int64))


def test_partial_set_attr_is_refused() -> None:
    venv = vmpe.vector_env("cooperative_navigation_v1", 1)
    with pytest.raises(ValueError, match="all slots at once"):
        venv.set_attr("max_cycles", 5, indices=[0])
    with pytest.raises(ValueError, match="all slots at once"):
        venv.env_method("reset", indices=[0])
    with pytest.raises(IndexError, match=r"slots are 0\.\.2"):
        venv.get_attr("max_cycles", indices=[3])
    assert venv.get_attr("max_cycles", indices=[-1]) == [25]
    assert len(venv.env_method("reset")) == venv.num_envs
    venv.set_attr("max_cycles", 5)
    assert venv.get_attr("max_cycles", indices=[1]) == [5]
    venv.reset()
    dones = [venv.step(np.zeros(venv.num_envs, dtype=np.int64))[2].all() for _ in range(5)]
    assert dones == [False, False, False, False, True]  # the episodes now end after 5 steps


@pytest.mark.parametrize("task", TASKS)
def test_palette_background_and_images_are_the_single_envs(task: str) -> None:
    venv = vmpe.vector_env(task, 2, N=3)
    venv.seed(5)
    observations = venv.reset()
    (env,) = single_envs(task, 1, 5, N=3)
    assert venv.palette == env.palette and venv.background == env.background
    images = venv.get_images()
    assert len(images) == venv.num_envs
    for slot, image in enumerate(images):
        assert np.array_equal(image, observations[slot])
    assert np.array_equal(images[0], env.state())
