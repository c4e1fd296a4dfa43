"""The Detections container: validation and helpers."""

from __future__ import annotations

import numpy as np
import pytest

from wrappers import Detections


def test_from_labels_maps_names_to_indices() -> None:
    d = Detections.from_labels(["b", "a", "b"], [[1, 2], [3, 4], [5, 6]], ("a", "b"))
    assert d.roles.tolist() == [1, 0, 1]
    assert d.labels == ("b", "a", "b")
    assert d.xy.dtype == np.float64 and d.xy.shape == (3, 2)
    assert len(d) == 3


def test_select_keeps_order_and_confidences() -> None:
    d = Detections.from_labels(
        ["a", "b", "a"], np.arange(6).reshape(3, 2), ("a", "b"), [0.1, 0.2, 0.3]
    )
    sub = d.select(np.array([True, False, True]))
    assert sub.labels == ("a", "a")
    assert sub.xy.tolist() == [[0, 1], [4, 5]]
    assert sub.confidences.tolist() == [0.1, 0.3]


def test_empty_has_no_objects() -> None:
    d = Detections.empty(("a",))
    assert len(d) == 0 and d.xy.shape == (0, 2) and d.labels == ()


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"xy": np.zeros((2, 3))}, ValueError, "shape \\(M, 2\\)"),
        ({"xy": np.zeros((2, 2), np.float32)}, ValueError, "float64"),
        ({"roles": np.zeros(3, np.int64)}, ValueError, "shape \\(2,\\)"),
        ({"roles": np.zeros(2, np.int32)}, ValueError, "int64"),
        ({"roles": np.array([0, 5])}, ValueError, "index role_names"),
        ({"role_names": ["a", "b"]}, TypeError, "tuple of str"),
        ({"confidences": np.zeros(3)}, ValueError, "confidences"),
    ],
)
def test_malformed_detections_are_rejected(kwargs: dict, error: type, match: str) -> None:
    args = {"xy": np.zeros((2, 2)), "roles": np.zeros(2, np.int64), "role_names": ("a", "b")}
    args.update(kwargs)
    with pytest.raises(error, match=match):
        Detections(**args)


def test_unknown_label_is_rejected() -> None:
    with pytest.raises(ValueError, match="unknown roles \\['c'\\]"):
        Detections.from_labels(["c"], [[0, 0]], ("a", "b"))
