"""The segmentation representation's one definition: channel tables and per-agent channels."""

from __future__ import annotations

import numpy as np
import pytest

from wrappers.segmentation import channel_ids, channel_names, channel_table, one_hot

CLASSES = ("background", "agent_0", "agent_1", "agent_2", "prey", "obstacle")
AGENTS = ("agent_0", "agent_1", "agent_2")


def test_ego_channels_are_self_teammate_and_the_other_roles() -> None:
    assert channel_names(CLASSES, AGENTS, ego=True) == ("self", "teammate", "prey", "obstacle")
    table = channel_table("T", CLASSES, AGENTS, ego=True)
    assert table.tolist() == [
        [-1, 0, 1, 1, 2, 3],
        [-1, 1, 0, 1, 2, 3],
        [-1, 1, 1, 0, 2, 3],
    ]


def test_absolute_channels_are_the_roles_for_every_agent() -> None:
    assert channel_names(CLASSES, AGENTS, ego=False) == CLASSES[1:]
    table = channel_table("T", CLASSES, AGENTS, ego=False)
    assert table.tolist() == [[-1, 0, 1, 2, 3, 4]] * 3


def test_one_hot_and_ids_agree_and_leave_the_background_out() -> None:
    rng = np.random.default_rng(0)
    labels = rng.integers(0, len(CLASSES), (2, 9, 7)).astype(np.uint8)
    for ego in (True, False):
        table = channel_table("T", CLASSES, AGENTS, ego)
        channels = len(channel_names(CLASSES, AGENTS, ego))
        hot = one_hot(labels, table, channels)
        ids = channel_ids(labels, table, np.dtype(np.uint8))
        assert hot.shape == (2, 3, channels, 9, 7) and hot.dtype == np.uint8
        assert ids.shape == (2, 3, 1, 9, 7) and ids.dtype == np.uint8
        assert set(np.unique(hot).tolist()) == {0, 255}
        # Every pixel but the background's is in exactly one channel, and its id says which.
        assert np.all(hot.sum(axis=2, dtype=np.int64) == 255 * (labels[:, None] > 0))
        expected = np.where(labels[:, None] > 0, hot.argmax(axis=2) + 1, 0)
        assert np.array_equal(ids[:, :, 0], expected)
    ego_ids = channel_ids(labels, channel_table("T", CLASSES, AGENTS, True), np.dtype(np.uint8))
    assert np.array_equal(ego_ids[:, 1, 0] == 1, labels == CLASSES.index("agent_1"))
    absolute = channel_ids(labels, channel_table("T", CLASSES, AGENTS, False), np.dtype(np.uint8))
    assert np.array_equal(absolute[:, 2, 0], labels)  # absolute ids are the class ids


def test_bad_classes_are_named() -> None:
    with pytest.raises(ValueError, match=r"T: class names .* must start with 'background'"):
        channel_table("T", CLASSES[1:], AGENTS, ego=False)
    with pytest.raises(ValueError, match="T: ego=True needs a class named like each agent"):
        channel_table("T", ("background", "agent", "landmark"), AGENTS, ego=True)
    channel_table("T", ("background", "agent", "landmark"), AGENTS, ego=False)  # fine
