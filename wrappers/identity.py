"""The agent-identity plane for CNNs: a mask of the agent's own body in the shared image.

Every agent sees the same image, so a CNN needs one more input plane to know which agent it
is and where that agent is. This module is the one definition of that plane, used by the
baselines on vmpe (``baselines.representations.PixelsVecEnv``) and on any PettingZoo env
(``baselines.envs.PixelObservation``).
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np

ON = 255
"""The value of the plane on the agent's body."""


def identity_plane(
    image: np.ndarray,
    colour: Sequence[int],
    xy: Sequence[float] | None = None,
    *,
    tolerance: int = 0,
    connectivity: int = 8,
) -> np.ndarray:
    """``(H, W)`` uint8: :data:`ON` on the agent's own body in ``image``, 0 elsewhere.

    The body is the pixels of the agent's colour (each channel within ``tolerance``). Where the
    agent has a colour of its own (vmpe), that is all of it: the mask is exact, whatever covers
    the body. Where several objects share the colour (mpe2 draws every agent alike), pass
    ``xy``, the agent's own tracked position (the tracker's own node, e.g. from
    ``wrappers.ego_by_order``): the body is then the one connected blob of that colour whose
    centroid is nearest ``xy``, which is the blob the track was matched to when ``tolerance``
    and ``connectivity`` are the detector's. An agent not in view has an empty plane.

    Args:
        image: ``(H, W, 3)`` uint8 RGB.
        colour: the agent's ``(r, g, b)``.
        xy: the agent's pixel position ``(x, y)``, or ``None`` when the colour is its own.
        tolerance: per-channel colour tolerance, as ``ColorDetector``'s.
        connectivity: 4 or 8, the neighbourhood that joins a blob, as ``ColorDetector``'s.
    """
    rgb = np.asarray(colour, dtype=np.int64)
    low = np.clip(rgb - tolerance, 0, 255).astype(np.uint8)
    high = np.clip(rgb + tolerance, 0, 255).astype(np.uint8)
    mask = cv2.inRange(image, low, high)  # 0 or 255
    if xy is None:
        return mask
    n, blobs, _, centroids = cv2.connectedComponentsWithStats(mask, connectivity=connectivity)
    if n == 1:  # no pixel of the colour
        return mask
    nearest = 1 + int(np.argmin(((centroids[1:] - np.asarray(xy, np.float64)) ** 2).sum(axis=1)))
    return (blobs == nearest).view(np.uint8) * np.uint8(ON)
