"""Fixed top-down camera and the batched disc renderer (OpenCV, sub-pixel centres)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import cv2
import numpy as np

MIN_RADIUS_PX = 2.5
SIZE_STEP_PX = 1.0
_SHIFT = 4  # OpenCV fixed-point bits: centres and radii in 1/16 px
_SCALE = 1 << _SHIFT
_COORD_LIMIT = 1 << 20  # keeps far-away entities inside OpenCV's int32 coordinates


@dataclass(frozen=True)
class Camera:
    """Fixed world-to-pixel map: the square ``[-half_extent, half_extent]^2`` fills the image.

    Pixel coordinates are ``(x, y)`` = (column, row) with pixel centres at integers; the world's
    ``+y`` points up the image. The scale is the same on both axes.
    """

    half_extent: float
    height: int
    width: int

    @property
    def scale(self) -> float:
        """Pixels per world unit."""
        return min(self.height, self.width) / (2.0 * self.half_extent)

    @cached_property
    def _pixel_map(self) -> tuple[np.ndarray, np.ndarray]:
        """Per-axis scale and offset of ``world_to_pixel`` (built once: it runs every step)."""
        scale = self.scale
        offset = ((self.width - 1) / 2.0, (self.height - 1) / 2.0)
        return np.array([scale, -scale]), np.array(offset)

    def world_to_pixel(self, xy: np.ndarray) -> np.ndarray:
        """Map world coordinates ``(..., 2)`` to pixel coordinates ``(..., 2)``."""
        scale, offset = self._pixel_map
        return np.asarray(xy, dtype=np.float64) * scale + offset

    def pixel_radius(self, radius: np.ndarray) -> np.ndarray:
        """Drawn radius in pixels of each entity: its true radius, but at least
        ``MIN_RADIUS_PX``, and sizes keep their order: each larger physical radius is drawn at
        least ``SIZE_STEP_PX`` bigger than the next smaller one, so that a small entity drawn on
        top of a bigger one (a landmark on its agent) never hides it."""
        radius = np.asarray(radius, dtype=np.float64)
        drawn = np.empty_like(radius)
        previous = -np.inf
        for size in np.unique(radius):  # ascending
            previous = max(size * self.scale, MIN_RADIUS_PX, previous + SIZE_STEP_PX)
            drawn[radius == size] = previous
        return drawn

    def visible(self, xy_px: np.ndarray, radius_px: np.ndarray) -> np.ndarray:
        """Whether any pixel of each disc is in the image: its centre is within its radius of
        the nearest pixel centre of the image (what the renderer draws)."""
        xy_px = np.asarray(xy_px, dtype=np.float64)
        # Offset from the nearest pixel centre of the image: zero inside it.
        gap = xy_px - np.minimum(np.maximum(xy_px, 0.0), self._last_pixel)
        gap *= gap
        radius = np.asarray(radius_px)
        return gap[..., 0] + gap[..., 1] <= radius * radius

    @cached_property
    def _last_pixel(self) -> np.ndarray:
        return np.array([self.width - 1.0, self.height - 1.0])


def draw_order(radius_px: np.ndarray) -> list[int]:
    """Largest discs first, so smaller entities are drawn on top and stay visible."""
    return np.argsort(-radius_px, kind="stable").tolist()


class DiscRenderer:
    """Draws filled discs, one ink per entity, for a whole batch of envs.

    ``radius_px`` and ``inks`` have one entry per entity (an RGB colour for images, a 1-tuple
    class id for label maps). No anti-aliasing, so every pixel is exactly the background or one
    ink. Each env costs one ``cv2.circle`` per entity: at these image sizes that beats any numpy
    rasteriser we measured, and it draws sub-pixel centres in 1/16 px.
    """

    def __init__(
        self,
        height: int,
        width: int,
        radius_px: np.ndarray,
        inks: list[tuple[int, ...]],
        background: tuple[int, ...],
    ) -> None:
        self.order = draw_order(radius_px)
        self._radii = np.rint(np.asarray(radius_px) * _SCALE).astype(np.int64).tolist()
        self._inks = [tuple(int(v) for v in ink) for ink in inks]
        self._background = np.empty((height, width, len(background)), np.uint8)
        self._background[...] = background

    def __call__(self, centres_px: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Draw ``centres_px`` (``(batch, entities, 2)``) into ``out`` (``(batch, H, W, C)``)."""
        out[:] = self._background
        fixed = np.rint(centres_px * _SCALE)
        # Two ufuncs cost a fraction of np.clip's dispatch on arrays this small.
        np.minimum(fixed, _COORD_LIMIT, out=fixed)
        np.maximum(fixed, -_COORD_LIMIT, out=fixed)
        radii, inks, order = self._radii, self._inks, self.order
        for b, centres in enumerate(fixed.astype(np.int64).tolist()):
            image = out[b]
            for e in order:
                x, y = centres[e]
                cv2.circle(image, (x, y), radii[e], inks[e], -1, cv2.LINE_8, _SHIFT)
        return out
