"""Centres of merged discs from a blob's pixels."""

from __future__ import annotations

import numpy as np
import pytest

from wrappers.blob_split import kmeans_centres, split_blob, two_disc_centres


def disc_union(centres: np.ndarray, radius: float) -> np.ndarray:
    rows, cols = np.mgrid[0:80, 0:80]
    inside = np.zeros(rows.shape, bool)
    for x, y in centres:
        inside |= (cols - x) ** 2 + (rows - y) ** 2 <= radius**2
    return np.stack((cols[inside], rows[inside]), axis=1).astype(float)


@pytest.mark.parametrize(("gap", "tolerance"), [(3.0, 0.8), (5.0, 0.6), (7.0, 0.3), (9.0, 0.15)])
@pytest.mark.parametrize("angle", [0.0, 0.7, 2.0])
def test_two_overlapping_discs_are_recovered_from_moments(
    gap: float, tolerance: float, angle: float
) -> None:
    # The overlap is counted once in the union, so heavy overlaps come out a little too close.
    centre = np.array([40.3, 39.6])
    offset = 0.5 * gap * np.array([np.cos(angle), np.sin(angle)])
    truth = np.stack((centre - offset, centre + offset))
    found = two_disc_centres(disc_union(truth, 5.0))
    dist = np.linalg.norm(found[:, None] - truth[None], axis=-1)
    paired = dist if dist[0, 0] + dist[1, 1] <= dist[0, 1] + dist[1, 0] else dist[:, ::-1]
    assert np.diag(paired).max() < tolerance


def test_kmeans_separates_a_row_of_three() -> None:
    truth = np.array([[20.0, 40.0], [28.0, 40.0], [36.0, 40.0]])
    found = kmeans_centres(disc_union(truth, 4.5), 3)
    assert np.sort(found[:, 0]) == pytest.approx(truth[:, 0], abs=0.8)
    assert split_blob(disc_union(truth, 4.5), 3).shape == (3, 2)
