"""Centres of the objects inside one blob of merged same-colour discs."""

from __future__ import annotations

import numpy as np


def split_blob(points: np.ndarray, n: int) -> np.ndarray:
    """``(n, 2)`` centres of ``n`` equal discs whose union is the pixels ``points`` ``(m, 2)``."""
    return two_disc_centres(points) if n == 2 else kmeans_centres(points, n)


def two_disc_centres(points: np.ndarray) -> np.ndarray:
    """Centres of two equal discs whose union is ``points`` ``(n, 2)``, from its moments.

    Along the line through both centres the variance is ``r^2 / 4 + h^2`` (``h`` half their
    distance), across it ``r^2 / 4``: so ``h^2`` is the difference of the two eigenvalues of the
    pixel covariance, whatever the overlap and without knowing ``r``.
    """
    centre = points.mean(axis=0)
    values, vectors = np.linalg.eigh(np.cov(points, rowvar=False))
    half = np.sqrt(max(values[1] - values[0], 0.0))
    return centre + np.array([[-half], [half]]) * vectors[:, 1]


def kmeans_centres(points: np.ndarray, k: int, iterations: int = 10) -> np.ndarray:
    """Centres of ``k`` clusters of ``points`` ``(n, 2)``, seeded along the principal axis."""
    centre = points.mean(axis=0)
    offsets = points - centre
    _, _, vt = np.linalg.svd(offsets, full_matrices=False)
    along = offsets @ vt[0]
    quantiles = (np.arange(k) + 0.5) / k
    centres = centre + np.quantile(along, quantiles)[:, None] * vt[0][None, :]
    for _ in range(iterations):
        nearest = np.argmin(((points[:, None, :] - centres[None]) ** 2).sum(-1), axis=1)
        counts = np.bincount(nearest, minlength=k)
        if np.any(counts == 0):
            break
        updated = np.stack(
            [np.bincount(nearest, points[:, d], minlength=k) / counts for d in range(2)], axis=1
        )
        if np.allclose(updated, centres):
            break
        centres = updated
    return centres
