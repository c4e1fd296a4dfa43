"""The segmentation representation: per-agent channels of a class-id label map.

One definition, shared by :class:`wrappers.SegmentationWrapper` (one env) and the baselines'
batched ``SegmentationVecEnv``, so that both give the same observations. A label map holds
class ids ``0..K-1`` into class names ``("background", *roles)``; each agent sees it as channels:

- ego-centric (``ego=True``, the default): ``("self", "teammate", *other roles)``, where "self"
  is the class named like the agent, "teammate" every other class named like an agent, and each
  remaining role has its own channel (the categories of a tracklet node, ``wrappers.graph``).
  All agents see one shared image, so this is how a CNN knows which agent it is;
- absolute (``ego=False``): one channel per role, in class order, the same for every agent.

The background has no channel. One-hot entries are 0 or :data:`ON` (255), so a one-hot
observation is a uint8 image that Stable-Baselines3 scales to [0, 1] like pixels; as ids, the
pixels of channel ``c`` hold ``c + 1`` and the background 0.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wrappers.graph import SELF, TEAMMATE

BACKGROUND = "background"
ON = 255
"""The value of a set one-hot entry."""


def channel_names(classes: Sequence[str], agents: Sequence[str], ego: bool) -> tuple[str, ...]:
    """The channels every agent sees for label classes ``classes`` (``classes[0]`` the
    background)."""
    roles = tuple(classes[1:])
    if not ego:
        return roles
    return (SELF, TEAMMATE, *(c for c in roles if c not in set(agents)))


def channel_table(who: str, classes: Sequence[str], agents: Sequence[str], ego: bool) -> np.ndarray:
    """``(A, K)`` int64: the channel of class id ``k`` for agent ``i``, -1 for none.

    Raises a ``ValueError`` naming ``who`` when ``classes`` does not start with the background,
    or, for ``ego=True``, when an agent has no class named like it.
    """
    classes, agents = tuple(classes), tuple(agents)
    if not classes or classes[0] != BACKGROUND:
        raise ValueError(f"{who}: class names {classes!r} must start with {BACKGROUND!r}")
    if ego:
        missing = [a for a in agents if a not in classes]
        if missing:
            raise ValueError(
                f"{who}: ego=True needs a class named like each agent (its own colour), but "
                f"{missing!r} are not among the classes {classes[1:]!r}; pass ego=False for "
                f"absolute classes"
            )
    channels = channel_names(classes, agents, ego)
    table = np.full((len(agents), len(classes)), -1, dtype=np.int64)
    for i, agent in enumerate(agents):
        for k, name in enumerate(classes[1:], start=1):
            if not ego:
                table[i, k] = k - 1
            elif name == agent:
                table[i, k] = 0
            elif name in agents:
                table[i, k] = 1
            else:
                table[i, k] = channels.index(name)
    return table


def one_hot(labels: np.ndarray, table: np.ndarray, channels: int) -> np.ndarray:
    """``(B, H, W)`` class ids to ``(B, A, channels, H, W)`` uint8 one-hot channels (0 or 255)
    of the ``A`` agents of ``table`` (:func:`channel_table`)."""
    b, (h, w), a = labels.shape[0], labels.shape[1:], table.shape[0]
    out = np.zeros((b, a, channels, h, w), np.uint8)
    for i in range(a):
        chan = table[i][labels]  # (B, H, W)
        for c in range(channels):
            out[:, i, c] = (chan == c).view(np.uint8) * np.uint8(ON)
    return out


def channel_ids(labels: np.ndarray, table: np.ndarray, dtype: np.dtype) -> np.ndarray:
    """``(B, H, W)`` class ids to ``(B, A, 1, H, W)`` per-agent ids: ``c + 1`` on channel
    ``c``, 0 on the background."""
    return (table + 1).astype(dtype)[:, labels].transpose(1, 0, 2, 3)[:, :, None]
