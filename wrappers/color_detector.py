"""Colour-threshold detector: one detection per same-colour connected blob."""

from __future__ import annotations

from collections.abc import Collection, Iterable, Mapping, Sequence
from typing import Any

import cv2
import numpy as np

from wrappers.blob_split import split_blob
from wrappers.detections import Detections
from wrappers.palette import RGB, check_color, check_palette, check_separated

SINGLE_THREAD_PIXELS = 1 << 16
"""Images of up to this many pixels are labelled on one OpenCV thread: see
``connected_components``."""

SPLIT_AREA_RATIO = 1.3
"""A ``split_area`` role's blob is split above this many single-object areas. The pixel count of
one small disc varies by up to about 20% above its median with the sub-pixel centre (vmpe's
2.5 px prey: 23 to 32 px, median 27), so whole discs stay whole; pairs that overlap so much that
their union is smaller stay one detection."""


class ColorDetector:
    """Detect objects by colour thresholding and connected components.

    A pixel belongs to a role when every channel is within ``tolerance`` of that role's colour
    (Chebyshev distance), so anti-aliased edges and outlines are ignored rather than misread.
    Each connected blob of one role's pixels is one detection at the blob's pixel centroid.
    Blobs of different roles never merge, however they touch; two touching or overlapping blobs
    of the same role are one detection (the detector cannot tell them apart), and an object
    partly covered by another has the centroid of its visible part. Roles listed in ``single``
    have at most one object (each agent's own colour, say): all their pixels are one detection,
    even when an occluder cuts the blob in two, and they skip the connected-components pass.

    Args:
        palette: ``{role name: (r, g, b)}``; the order defines the role indices.
        tolerance: per-channel colour tolerance, ``0`` (exact, for renderers without
            anti-aliasing) to 127.
        min_area: blobs with fewer pixels are ignored.
        background: the background colour (more than ``2 * tolerance`` from every role's
            colour, checked), whose pixels are skipped before classification; ``None``
            classifies every pixel.
        single: roles with at most one object each.
        connectivity: 4 or 8, the pixel neighbourhood that joins a blob.
        split_area: ``{role: pixels of one object as drawn}`` for roles whose objects can overlap
            each other (not ``single`` ones), e.g. from :func:`typical_areas`: a blob
            with more than ``SPLIT_AREA_RATIO`` times that area is split into as many
            detections as the area ratio says (at least two; two from the blob's moments, more
            by k-means), so the tracker keeps both identities.
    """

    def __init__(
        self,
        palette: Mapping[str, Sequence[int]],
        *,
        tolerance: int = 0,
        min_area: int = 1,
        background: Sequence[int] | None = (255, 255, 255),
        single: Collection[str] = (),
        connectivity: int = 8,
        split_area: Mapping[str, float] | None = None,
    ) -> None:
        who = type(self).__name__
        colours = check_palette(who, palette)
        if isinstance(tolerance, bool) or not isinstance(tolerance, (int, np.integer)):
            raise TypeError(f"{who}: tolerance must be an int in 0..127, got {tolerance!r}")
        if not 0 <= tolerance <= 127:
            raise ValueError(f"{who}: tolerance must be an int in 0..127, got {tolerance!r}")
        if isinstance(min_area, bool) or not isinstance(min_area, (int, np.integer)):
            raise TypeError(f"{who}: min_area must be an int >= 1, got {min_area!r}")
        if min_area < 1:
            raise ValueError(f"{who}: min_area must be an int >= 1, got {min_area!r}")
        if connectivity not in (4, 8):
            raise ValueError(f"{who}: connectivity must be 4 or 8, got {connectivity!r}")
        if isinstance(single, str) or not all(isinstance(r, str) for r in single):
            raise TypeError(f"{who}: single must be a collection of role names, got {single!r}")
        unknown = sorted(set(single) - set(colours))
        if unknown:
            raise ValueError(
                f"{who}: single names roles {unknown!r} that are not in the palette; "
                f"allowed: {tuple(colours)!r}"
            )
        split = {} if split_area is None else dict(split_area)
        for role, area in split.items():
            if role not in colours or role in single:
                raise ValueError(
                    f"{who}: split_area names role {role!r}; allowed: palette roles not in "
                    f"single {tuple(r for r in colours if r not in single)!r}"
                )
            if isinstance(area, bool) or not isinstance(area, (int, float, np.number)):
                raise TypeError(
                    f"{who}: split_area of {role!r} must be a number of pixels, got {area!r}"
                )
            if not area >= 1.0:
                raise ValueError(f"{who}: split_area of {role!r} must be >= 1 pixel, got {area!r}")
        check_separated(who, colours, int(tolerance))
        self.palette: dict[str, RGB] = colours
        self.roles: tuple[str, ...] = tuple(colours)
        self.tolerance = int(tolerance)
        self.min_area = int(min_area)
        self.connectivity = int(connectivity)
        self.single: frozenset[str] = frozenset(single)
        self._has_single = bool(self.single)
        # Class ids: 0 for no role, 1 + role index; uint16 once they outgrow uint8.
        self.class_dtype: type[np.unsignedinteger] = (
            np.uint8 if len(self.roles) < 256 else np.uint16
        )
        multi = np.array([False] + [r not in self.single for r in self.roles])
        ids = np.arange(len(self.roles) + 1)
        # Class id for the connected-components pass, 0 for single-object roles; the base added
        # to a pixel's component label: its class id (single roles) or after them (the others).
        self._cc_class = np.where(multi, ids, 0).astype(self.class_dtype)
        self._label_base = np.where(multi, len(self.roles) + 1, ids)
        self._n_multi = int(multi.sum())
        self.split_area: dict[str, float] = {r: float(v) for r, v in split.items()}
        # Area of one object of each role (class id), and the area above which a blob is split.
        self._unit_area = np.zeros(len(self.roles) + 1)
        for role, area in self.split_area.items():
            self._unit_area[1 + self.roles.index(role)] = area
        self._split_above = np.where(
            self._unit_area > 0, SPLIT_AREA_RATIO * self._unit_area, np.inf
        )
        self.background: RGB | None = None
        if background is not None:
            self.background = check_color(who, "background", background)
            check_separated(who, {**colours, "background": self.background}, self.tolerance)
            bg = np.array(self.background, dtype=np.int64)
            self._background_low = np.clip(bg - self.tolerance, 0, 255).astype(np.uint8)
            self._background_high = np.clip(bg + self.tolerance, 0, 255).astype(np.uint8)
        self._class_of_colour = self._colour_table()
        self._empty = Detections.empty(self.roles)
        self._none = np.zeros(0, dtype=np.int32)
        self._none_cls = np.zeros(0, dtype=self.class_dtype)

    def _colour_table(self) -> np.ndarray:
        """``(256, 256, 256)`` class id of every RGB colour: each role's box of colours within
        ``tolerance`` in every channel (disjoint, checked), 0 elsewhere. ``np.zeros`` maps its
        16 MiB lazily: only the pages that role colours or looked-up pixels touch are resident."""
        table = np.zeros((256, 256, 256), dtype=self.class_dtype)
        for c, colour in enumerate(self.palette.values(), start=1):
            lo = [max(0, v - self.tolerance) for v in colour]
            hi = [min(255, v + self.tolerance) + 1 for v in colour]
            table[lo[0] : hi[0], lo[1] : hi[1], lo[2] : hi[2]] = c
        return table

    def __getstate__(self) -> dict[str, Any]:
        # The colour table is rebuilt, not pickled: a copy would make all 16 MiB resident.
        state = self.__dict__.copy()
        del state["_class_of_colour"]
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._class_of_colour = self._colour_table()

    def __repr__(self) -> str:
        return (
            f"ColorDetector(roles={self.roles!r}, tolerance={self.tolerance}, "
            f"min_area={self.min_area}, background={self.background!r}, "
            f"single={sorted(self.single)!r}, connectivity={self.connectivity})"
        )

    def classify(self, image: np.ndarray) -> np.ndarray:
        """Per-pixel class ids ``(H, W)``: 0 for no role, ``i`` for ``roles[i - 1]``.

        ``uint8``, or ``uint16`` for palettes of 256 roles or more (``class_dtype``).
        """
        idx, _, _, cls = self._role_pixels(image)
        return self._label_image(idx, cls, image.shape[:2])

    def _role_pixels(
        self, image: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Flat indices, columns, rows and class ids (1 + role index) of the role pixels, in
        raster order."""
        _check_image(type(self).__name__, image)
        image = np.ascontiguousarray(image)  # as OpenCV takes it
        height, width = image.shape[:2]
        if self.background is None:
            idx = np.arange(height * width)
            y, x = np.divmod(idx, width)
        else:
            # Skips the background, most of a frame: saves 11 % of Tracklets+GCN training CPU.
            background = cv2.inRange(image, self._background_low, self._background_high)
            points = cv2.findNonZero(cv2.bitwise_not(background))
            if points is None:
                return self._none, self._none, self._none, self._none_cls
            points = points.reshape(-1, 2)  # (N, 1, 2) in some OpenCV versions
            x, y = points[:, 0], points[:, 1]
            idx = y * width + x
        rgb = image.reshape(-1, 3).take(idx, axis=0).T
        cls = self._class_of_colour[tuple(rgb)]
        if np.count_nonzero(cls) < cls.size:  # some pixels have no role's colour
            keep = np.flatnonzero(cls)
            idx, x, y, cls = idx[keep], x[keep], y[keep], cls[keep]
        return idx, x, y, cls

    def _label_image(self, idx: np.ndarray, cls: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
        """``(H, W)`` class ids: ``cls`` at flat indices ``idx``, 0 elsewhere."""
        labels = np.zeros(shape[0] * shape[1], dtype=self.class_dtype)
        labels[idx] = cls
        return labels.reshape(shape)

    def __call__(self, image: np.ndarray) -> Detections:
        """Detect the objects in an ``(H, W, 3)`` uint8 RGB image."""
        blobs = self._blobs(image)
        if blobs is None:
            return self._empty
        comp, x, y, area, sums, role, keep = blobs
        if self.split_area:
            big = np.flatnonzero(keep & (area > self._split_above[role]))
            if big.size:
                return self._split_blobs(sums, role, keep, big, comp, x, y, area)
        xy = sums[keep]
        xy /= area[keep][:, None]
        return Detections.trusted(xy, role[keep] - 1, self.roles)

    def blob_areas(self, image: np.ndarray) -> dict[str, list[int]]:
        """Pixel area of every blob (before any split) by role, e.g. to choose ``split_area``."""
        out: dict[str, list[int]] = {r: [] for r in self.roles}
        blobs = self._blobs(image)
        if blobs is not None:
            _, _, _, area, _, role, keep = blobs
            for r, a in zip(role[keep].tolist(), area[keep].tolist(), strict=True):
                out[self.roles[r - 1]].append(int(a))
        return out

    def _blobs(self, image: np.ndarray) -> tuple[np.ndarray, ...] | None:
        """Label, x, y of each role pixel; area, coordinate sums, class id, kept flag per label."""
        idx, x, y, cls = self._role_pixels(image)
        if cls.size == 0:
            return None
        if self._has_single:
            # Single-object roles skip the connected components (class 0 there) and keep their
            # class id as label; the other roles' components are numbered after them.
            in_cc = self._cc_class.take(cls)
            n = len(self.roles) + 1
            if np.count_nonzero(in_cc):
                cc, m = self._components(idx, x, y, in_cc, image.shape[:2])
                comp = cc + self._label_base.take(cls)
                n += m
            else:
                comp = cls
        else:
            comp, n = self._components(idx, x, y, cls, image.shape[:2])
        area = np.bincount(comp, minlength=n)
        sums = np.empty((n, 2))
        sums[:, 0] = np.bincount(comp, weights=x, minlength=n)
        sums[:, 1] = np.bincount(comp, weights=y, minlength=n)
        role = np.zeros(n, dtype=np.int64)
        role[comp] = cls
        # Labels that hold no pixel have area 0, below min_area >= 1.
        return comp, x, y, area, sums, role, area >= self.min_area

    def _split_blobs(
        self,
        sums: np.ndarray,
        role: np.ndarray,
        keep: np.ndarray,
        big: np.ndarray,
        comp: np.ndarray,
        x: np.ndarray,
        y: np.ndarray,
        area: np.ndarray,
    ) -> Detections:
        """Replace each oversized blob by as many detections as objects it holds."""
        keep = keep.copy()
        keep[big] = False
        parts_xy, parts_role = [sums[keep] / area[keep][:, None]], [role[keep]]
        for c in big.tolist():
            n_parts = max(2, int(np.rint(area[c] / self._unit_area[role[c]])))
            pixels = np.stack((x[comp == c], y[comp == c]), axis=1).astype(np.float64)
            parts_xy.append(split_blob(pixels, n_parts))
            parts_role.append(np.full(n_parts, role[c]))
        return Detections.trusted(
            np.concatenate(parts_xy), np.concatenate(parts_role) - 1, self.roles
        )

    def _components(
        self,
        idx: np.ndarray,
        x: np.ndarray,
        y: np.ndarray,
        cls: np.ndarray,
        shape: tuple[int, int],
    ) -> tuple[np.ndarray, int]:
        """Connected component of each role pixel, per role; returns labels and their count.

        Pixels of class 0 are left out (label 0).
        """
        labels = self._label_image(idx, cls, shape)
        # Kept: this one labelling (split where roles touch) fixes the detection order tracks use.
        # One pass over all roles' pixels at once; only blobs where two roles touch need a
        # second, per-role pass. OpenCV labels 8-bit images: wider class ids go in as a mask.
        binary = labels if labels.dtype == np.uint8 else (labels > 0).view(np.uint8)
        n, components = connected_components(binary, self.connectivity)
        comp = components.reshape(-1).take(idx)
        if self._n_multi < 2:
            return comp, n
        stride = len(self.roles) + 1
        per_comp = np.bincount(comp * stride + cls, minlength=n * stride).reshape(n, stride)
        mixed = np.count_nonzero(per_comp, axis=1) > 1
        if mixed.any():
            # Per-role components of the mixed blobs' bounding box, in one pass: each role's
            # mask of the box sits in its own column band, bands one empty column apart.
            inside = mixed[comp]
            ys, xs, inside_cls = y[inside], x[inside], cls[inside]
            y0, x0 = int(ys.min()), int(xs.min())
            crop = labels[y0 : int(ys.max()) + 1, x0 : int(xs.max()) + 1]
            roles = np.flatnonzero(per_comp[mixed].any(axis=0)).astype(self.class_dtype)
            h, w = crop.shape
            bands = np.zeros((h, roles.size, w + 1), dtype=np.uint8)
            np.equal(crop[:, None, :], roles[None, :, None], out=bands[:, :, :w].view(bool))
            m, sub = connected_components(bands.reshape(h, -1), self.connectivity)
            band = np.searchsorted(roles, inside_cls)
            comp[inside] = n + sub[ys - y0, band * (w + 1) + xs - x0]
            n += m
        return comp, n


def connected_components(binary: np.ndarray, connectivity: int) -> tuple[int, np.ndarray]:
    """``cv2.connectedComponents`` of a uint8 image, on one thread for small images.

    OpenCV labels in parallel whenever it has more than one thread; on an image of a few
    thousand pixels, waking its thread pool costs several times the labelling itself (figures:
    docs/benchmarks.md, "Earlier speed work"). The thread count
    is lowered for this call only and restored after it (a concurrent ``cv2.setNumThreads`` in
    another thread during the call can be undone; results never depend on it).
    """
    threads = cv2.getNumThreads()
    if threads <= 1 or binary.size > SINGLE_THREAD_PIXELS:
        return cv2.connectedComponents(binary, connectivity=connectivity)
    cv2.setNumThreads(1)
    try:
        return cv2.connectedComponents(binary, connectivity=connectivity)
    finally:
        cv2.setNumThreads(threads)


def typical_areas(detector: ColorDetector, images: Iterable[np.ndarray]) -> dict[str, float]:
    """Median blob area of each role that is not ``single``, over ``images``.

    A value for ``ColorDetector(split_area=...)``: the median ignores the rarer merged,
    occluded or clipped blobs. Roles never seen are left out.
    """
    areas: dict[str, list[int]] = {r: [] for r in detector.roles if r not in detector.single}
    for image in images:
        for role, values in detector.blob_areas(image).items():
            if role in areas:
                areas[role].extend(values)
    return {role: float(np.median(v)) for role, v in areas.items() if v}


def _check_image(who: str, image: object) -> None:
    if not isinstance(image, np.ndarray) or image.ndim != 3 or image.shape[2] != 3:
        shape = getattr(image, "shape", None)
        raise TypeError(
            f"{who}: image must be an RGB ndarray of shape (H, W, 3), got "
            f"{type(image).__name__} with shape {shape}"
        )
    if image.dtype != np.uint8:
        raise TypeError(f"{who}: image must have dtype uint8, got {image.dtype}")
