"""The batched representations: spaces, identity channels, and equality with the wrappers."""

from __future__ import annotations

import numpy as np
import pytest

import vmpe
from baselines.config import VMPE_TASKS
from baselines.envs import PixelObservation, make_vmpe_vec_env
from baselines.representations import PixelsVecEnv, SegmentationVecEnv, TrackletVecEnv
from wrappers import SegmentationWrapper, SemanticTrackletWrapper

STEPS = 30  # crosses the end of the first 25-step episode


def _step_all(venv, steps: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(steps):
        actions = rng.integers(0, 5, venv.num_envs)
        out.append((actions, *venv.step(actions)))
    return out


@pytest.mark.parametrize("task", list(VMPE_TASKS))
@pytest.mark.parametrize("rep", ["pixels", "segmentation", "tracklets"])
def test_observations_fit_their_space(task: str, rep: str) -> None:
    venv = make_vmpe_vec_env(task, 2, representation=rep, seed=0)
    obs = venv.reset()
    for _, obs, _, dones, infos in _step_all(venv, 26):
        assert venv.observation_space.contains(_slot(obs, 0))
        for i, info in enumerate(infos):
            if dones[i]:
                assert venv.observation_space.contains(info["terminal_observation"])


def _slot(obs, k):
    return {key: v[k] for key, v in obs.items()} if isinstance(obs, dict) else obs[k]


def test_pixel_identity_channel_is_the_agents_body() -> None:
    base = vmpe.vector_env("cooperative_navigation_v1", 2, N=3)
    venv = PixelsVecEnv(base)
    venv.seed(3)
    obs = venv.reset()
    labels, names = base.render_labels()
    for b in range(2):
        for i in range(3):
            slot = obs[b * 3 + i]
            own = labels[b] == names.index(f"agent_{i}")
            assert np.array_equal(slot[3] == 255, own)
            assert np.array_equal(slot[:3].transpose(1, 2, 0), base.core.render()[b])


def test_segmentation_channels_and_terminal_frames() -> None:
    base = vmpe.vector_env("prey_predator_v1", 2, N=3)
    venv = SegmentationVecEnv(base)
    assert venv.channels == ("self", "teammate", "prey", "obstacle")
    venv.seed(0)
    obs = venv.reset()
    labels, names = base.render_labels()
    assert np.array_equal(obs[1, 0] == 255, labels[0] == names.index("agent_1"))
    teammates = np.isin(labels[0], [names.index("agent_0"), names.index("agent_2")])
    assert np.array_equal(obs[1, 1] == 255, teammates)
    assert np.array_equal(obs[1, 2] == 255, labels[0] == names.index("prey"))
    # Exact colour classes (terminal frames) equal the ground-truth label map.
    for _ in range(40):
        venv.step(np.random.default_rng(0).integers(0, 5, venv.num_envs))
        images = base.core.render()
        gt, _ = base.render_labels()
        for b in range(2):
            assert np.array_equal(venv.detector.classify(images[b]), gt[b])


def _assert_equal_per_agent(make_env, venv, n: int) -> None:
    """Arena ``b`` of ``venv`` (seeded 5) gives what ``make_env()`` reset with ``5 + b`` gives,
    frame by frame, terminal frames included."""
    arenas, seed = venv.num_arenas, 5
    venv.seed(seed)
    batch_obs = venv.reset()
    steps = _step_all(venv, STEPS, seed=1)
    for b in range(arenas):
        env = make_env()
        obs, _ = env.reset(seed=seed + b)
        for i in range(n):
            np.testing.assert_array_equal(obs[f"agent_{i}"], batch_obs[b * n + i])
        for t, (actions, batch_obs_t, _, dones, infos) in enumerate(steps):
            obs, *_ = env.step({f"agent_{i}": int(actions[b * n + i]) for i in range(n)})
            if dones[b * n]:
                for i in range(n):
                    terminal = infos[b * n + i]["terminal_observation"]
                    np.testing.assert_array_equal(obs[f"agent_{i}"], terminal)
                obs, _ = env.reset()
                assert t == 24
            for i in range(n):
                np.testing.assert_array_equal(obs[f"agent_{i}"], batch_obs_t[b * n + i])


SEGMENTATION_CASES = [
    ("cooperative_navigation_v1", 3, True),
    ("prey_predator_v1", 3, True),
    ("cooperative_push_v1", 3, True),
    ("prey_predator_v1", 6, True),
    ("cooperative_push_v1", 3, False),
]


@pytest.mark.parametrize(("task", "n", "ego"), SEGMENTATION_CASES)
def test_segmentation_equals_the_pettingzoo_wrapper(task: str, n: int, ego: bool) -> None:
    venv = SegmentationVecEnv(vmpe.vector_env(task, 2, N=n), ego=ego)
    make = lambda: SegmentationWrapper(getattr(vmpe, task).parallel_env(N=n), ego=ego)  # noqa: E731
    assert make().channels == venv.channels
    assert make().observation_space("agent_0") == venv.observation_space
    _assert_equal_per_agent(make, venv, n)


@pytest.mark.parametrize("task", ["prey_predator_v1", "cooperative_push_v1"])
def test_pixels_equal_the_generic_path(task: str) -> None:
    venv = PixelsVecEnv(vmpe.vector_env(task, 2, N=3))
    env_fn = getattr(vmpe, task).parallel_env
    make = lambda: PixelObservation(env_fn(N=3), image_source="observation")  # noqa: E731
    _assert_equal_per_agent(make, venv, 3)


@pytest.mark.parametrize(("drop_rate", "unseen"), [(0.0, "keep"), (0.3, "keep"), (0.3, "blank")])
@pytest.mark.parametrize("task", ["cooperative_navigation_v1", "cooperative_push_v1"])
def test_tracklets_equal_the_pettingzoo_wrapper(task: str, drop_rate: float, unseen: str) -> None:
    arenas, seed = 2, 5
    venv = TrackletVecEnv(vmpe.vector_env(task, arenas, N=3), drop_rate=drop_rate, unseen=unseen)
    venv.seed(seed)
    batch_obs = venv.reset()
    steps = _step_all(venv, STEPS, seed=1)
    for b in range(arenas):
        env = SemanticTrackletWrapper(
            getattr(vmpe, task).parallel_env(N=3),
            venv.detector,
            k=6,
            drop_rate=drop_rate,
            unseen=unseen,
        )
        obs, _ = env.reset(seed=seed + b)
        _assert_same(obs, batch_obs, b)
        for t, (actions, batch_obs_t, _, dones, infos) in enumerate(steps):
            act = {f"agent_{i}": int(actions[b * 3 + i]) for i in range(3)}
            obs, *_ = env.step(act)
            if dones[b * 3]:
                terminal = {
                    k: {
                        "nodes": infos[b * 3 + i]["terminal_observation"]["nodes"],
                        "mask": infos[b * 3 + i]["terminal_observation"]["mask"],
                    }
                    for i, k in enumerate(obs)
                }
                for agent in obs:
                    np.testing.assert_array_equal(obs[agent]["nodes"], terminal[agent]["nodes"])
                    np.testing.assert_array_equal(obs[agent]["mask"], terminal[agent]["mask"])
                obs, _ = env.reset()
                assert t == 24
            _assert_same(obs, batch_obs_t, b)


def _assert_same(obs: dict, batch: dict, b: int) -> None:
    for i in range(3):
        single = obs[f"agent_{i}"]
        np.testing.assert_array_equal(single["nodes"], batch["nodes"][b * 3 + i])
        np.testing.assert_array_equal(single["mask"], batch["mask"][b * 3 + i])


@pytest.mark.parametrize(("cycles", "first_end"), [(None, 50), (7, 7)])
def test_max_cycles_sets_where_episodes_end(cycles: int | None, first_end: int) -> None:
    venv = make_vmpe_vec_env("push", 2, representation="state", max_cycles=cycles, seed=0)
    venv.reset()
    dones = [step[3].all() for step in _step_all(venv, 2 * first_end)]
    assert [t + 1 for t, done in enumerate(dones) if done] == [first_end, 2 * first_end]
    assert not any(step[3].any() for step in _step_all(venv, first_end - 1))
    venv.close()


def test_drop_rate_and_unseen_need_tracklets() -> None:
    with pytest.raises(ValueError, match="tracklets"):
        make_vmpe_vec_env("navigation", 1, representation="pixels", drop_rate=0.1)
    with pytest.raises(ValueError, match=r"unseen='blank' \(--unseen\) is a tracklets option"):
        make_vmpe_vec_env("navigation", 1, representation="segmentation", unseen="blank")


def test_unknown_task_and_representation() -> None:
    with pytest.raises(ValueError, match="allowed"):
        make_vmpe_vec_env("football", 1, representation="pixels")
    with pytest.raises(ValueError, match="allowed"):
        make_vmpe_vec_env("navigation", 1, representation="depth")


def test_representation_rejects_non_vmpe_env() -> None:
    import gymnasium
    from stable_baselines3.common.vec_env import DummyVecEnv

    venv = DummyVecEnv([lambda: gymnasium.make("CartPole-v1")])
    with pytest.raises(TypeError, match=r"vmpe\.vector_env"):
        PixelsVecEnv(venv)
