"""SegmentationWrapper: label maps or colour thresholds, ego or absolute, one-hot or ids."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test
from vmpe_tasks import TASKS, make_task
from wrappers_testing import PALETTE, DiscEnv, VectorEnv

from wrappers import SegmentationWrapper


@pytest.mark.parametrize(("ego", "one_hot"), [(True, True), (True, False), (False, True)])
@pytest.mark.parametrize("task", TASKS)
def test_parallel_api_on_every_vmpe_task(task: str, ego: bool, one_hot: bool) -> None:
    env = SegmentationWrapper(make_task(task, N=6), ego=ego, one_hot=one_hot)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        parallel_api_test(env, num_cycles=30)
    assert [str(w.message) for w in caught if not issubclass(w.category, DeprecationWarning)] == []


@pytest.mark.parametrize("task", TASKS)
def test_label_map_and_colour_thresholds_agree_with_the_image(task: str) -> None:
    labelled = SegmentationWrapper(make_task(task, N=6))
    coloured = SegmentationWrapper(make_task(task, N=6), label_fn=None)
    assert labelled.label_fn == labelled.unwrapped.render_labels  # "auto" found the label map
    assert labelled.classes == ("background", *labelled.unwrapped.palette)
    a, _ = labelled.reset(seed=4)
    b, _ = coloured.reset(seed=4)
    for _ in range(4):
        x = a["agent_0"]
        assert x.shape == (len(labelled.channels), 84, 84) and x.dtype == np.uint8
        assert np.array_equal(x, b["agent_0"])
        assert labelled.observation_space("agent_0").contains(x)
        assert np.count_nonzero(x.any(axis=(1, 2))) >= 3
        a, *_ = labelled.step(dict.fromkeys(labelled.agents, 3))
        b, *_ = coloured.step(dict.fromkeys(coloured.agents, 3))


def test_default_is_ego_centric_one_hot_at_255() -> None:
    env = SegmentationWrapper(make_task("prey_predator_v1", N=3))
    assert env.channels == ("self", "teammate", "prey", "obstacle")
    obs, _ = env.reset(seed=0)
    labels = env.labels(obs)
    for agent in env.possible_agents:
        x = obs[agent]
        assert x.shape == (4, 84, 84) and x.dtype == np.uint8
        assert set(np.unique(x).tolist()) == {0, 255}
        assert np.array_equal(x[0] == 255, labels == env.classes.index(agent))
        mates = [env.classes.index(a) for a in env.possible_agents if a != agent]
        assert np.array_equal(x[1] == 255, np.isin(labels, mates))
        assert np.array_equal(x[2] == 255, labels == env.classes.index("prey"))
        # The background is in no channel, every other pixel in exactly one.
        assert np.array_equal(x.sum(axis=0, dtype=np.int64), 255 * (labels > 0))
        assert env.observation_space(agent).contains(x)
    assert not np.array_equal(obs["agent_0"], obs["agent_1"])


def test_absolute_classes_and_ids() -> None:
    ids = SegmentationWrapper(make_task("cooperative_push_v1", N=3), ego=False, one_hot=False)
    hot = SegmentationWrapper(make_task("cooperative_push_v1", N=3), ego=False)
    assert hot.channels == ids.channels == hot.classes[1:]
    a, _ = ids.reset(seed=0)
    b, _ = hot.reset(seed=0)
    labels = ids.labels(a)
    for agent in ids.possible_agents:
        # Absolute ids are the label map's class ids, the same for every agent.
        assert a[agent].shape == (1, 84, 84) and np.array_equal(a[agent][0], labels)
        assert ids.observation_space(agent).contains(a[agent])
        assert np.array_equal(b[agent], b["agent_0"])
        assert np.array_equal(np.where(labels > 0, b[agent].argmax(axis=0) + 1, 0), labels)
    ego_ids = SegmentationWrapper(make_task("cooperative_push_v1", N=3), one_hot=False)
    c, _ = ego_ids.reset(seed=0)
    assert np.array_equal(c["agent_1"][0] == 1, labels == ids.classes.index("agent_1"))
    assert ego_ids.observation_space("agent_1") == ego_ids.observation_space("agent_0")


def test_label_fn_names_are_remapped_to_the_palette_order() -> None:
    inner = DiscEnv()
    reversed_names = ("background", "landmark", "agent_2", "agent_1", "agent_0")

    def labels() -> tuple[np.ndarray, tuple[str, ...]]:
        own = SegmentationWrapper(inner, label_fn=None).labels({"a": inner.render()})
        lut = np.array([0, 4, 3, 2, 1], np.uint8)  # our ids -> reversed ids
        return lut[own], reversed_names

    env = SegmentationWrapper(inner, ego=False, one_hot=False, label_fn=labels)
    obs, _ = env.reset(seed=2)
    direct = SegmentationWrapper(inner, label_fn=None).labels({"a": inner.render()})
    assert np.array_equal(obs["agent_0"][0], direct)
    assert set(np.unique(direct).tolist()) == {0, 1, 2, 3, 4}


def test_bad_arguments_are_named() -> None:
    with pytest.raises(ValueError, match=r"SegmentationWrapper: VectorEnv has no \.palette"):
        SegmentationWrapper(VectorEnv())
    with pytest.raises(TypeError, match="SegmentationWrapper: observations of 'agent_0' are"):
        SegmentationWrapper(VectorEnv(), PALETTE)
    with pytest.raises(ValueError, match="SegmentationWrapper: colour of 'a' is \\(1, 2, 300\\)"):
        SegmentationWrapper(DiscEnv(), {"a": (1, 2, 300)})
    with pytest.raises(ValueError, match="'background' is reserved"):
        SegmentationWrapper(DiscEnv(), {"background": (1, 2, 3)})
    with pytest.raises(TypeError, match="on_value"):  # one scale: 0 or 255
        SegmentationWrapper(DiscEnv(), on_value=1)  # type: ignore[call-arg]
    with pytest.raises(TypeError, match="SegmentationWrapper: ego must be True or False"):
        SegmentationWrapper(DiscEnv(), ego="self")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="SegmentationWrapper: ego=True needs a class named"):
        SegmentationWrapper(DiscEnv(), {"agent": (1, 2, 3), "landmark": (64, 64, 64)})
    with pytest.raises(TypeError, match="label_fn must be 'auto', None or a callable"):
        SegmentationWrapper(DiscEnv(), label_fn="labels")
    bad = SegmentationWrapper(DiscEnv(), label_fn=lambda: (np.zeros((84, 84), np.uint8), ("x",)))
    with pytest.raises(ValueError, match="must start with 'background'"):
        bad.reset(seed=0)
    wrong = SegmentationWrapper(
        DiscEnv(), label_fn=lambda: (np.zeros((8, 8), np.uint8), ("background",))
    )
    with pytest.raises(ValueError, match="labels have shape \\(8, 8\\)"):
        wrong.reset(seed=0)


def test_more_than_256_classes_use_uint16_ids() -> None:
    palette = {f"role_{i}": (i % 250, (i // 250) * 10, 7) for i in range(299)}
    names = ("background", *palette)
    labels = (np.arange(84 * 84) % 300).reshape(84, 84).astype(np.uint16)
    env = SegmentationWrapper(
        DiscEnv(), palette, ego=False, one_hot=False, label_fn=lambda: (labels, names)
    )
    obs, _ = env.reset(seed=0)
    assert env.observation_space("agent_0").dtype == np.uint16
    assert obs["agent_0"].dtype == np.uint16 and np.array_equal(obs["agent_0"][0], labels)
    assert env.observation_space("agent_0").contains(obs["agent_0"])
