"""The detector output: an unordered set of objects, each a role and a pixel position."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, slots=True, eq=False)
class Detections:
    """Objects found in one image, in no particular order.

    Any callable ``image -> Detections`` is a detector for the wrappers.

    Attributes:
        xy: ``(M, 2)`` float64 pixel coordinates, ``x`` = column and ``y`` = row, pixel centres at
            integers.
        roles: ``(M,)`` int64 indices into ``role_names``.
        role_names: the detector's role vocabulary, the same tuple on every frame.
        confidences: optional ``(M,)`` float64 scores in ``[0, 1]``.
    """

    xy: np.ndarray
    roles: np.ndarray
    role_names: tuple[str, ...]
    confidences: np.ndarray | None = None

    def __post_init__(self) -> None:
        xy, roles = self.xy, self.roles
        if not isinstance(xy, np.ndarray) or xy.ndim != 2 or xy.shape[1] != 2:
            raise ValueError(
                f"Detections: xy must be a float ndarray of shape (M, 2), got {_describe(xy)}"
            )
        if xy.dtype != np.float64:
            raise ValueError(f"Detections: xy must have dtype float64, got {xy.dtype}")
        if not isinstance(roles, np.ndarray) or roles.shape != (xy.shape[0],):
            raise ValueError(
                f"Detections: roles must be an int ndarray of shape ({xy.shape[0]},), "
                f"got {_describe(roles)}"
            )
        if roles.dtype != np.int64:
            raise ValueError(f"Detections: roles must have dtype int64, got {roles.dtype}")
        if not isinstance(self.role_names, tuple) or not all(
            isinstance(n, str) for n in self.role_names
        ):
            raise TypeError(
                f"Detections: role_names must be a tuple of str, got {self.role_names!r}"
            )
        if roles.size and (roles.min() < 0 or roles.max() >= len(self.role_names)):
            raise ValueError(
                f"Detections: roles must index role_names (0..{len(self.role_names) - 1}), "
                f"got values in [{roles.min()}, {roles.max()}]"
            )
        conf = self.confidences
        if conf is not None and (not isinstance(conf, np.ndarray) or conf.shape != roles.shape):
            raise ValueError(
                f"Detections: confidences must be None or an ndarray of shape ({roles.size},), "
                f"got {_describe(conf)}"
            )

    @classmethod
    def from_labels(
        cls,
        labels: Sequence[str],
        xy: np.typing.ArrayLike,
        role_names: Sequence[str],
        confidences: np.typing.ArrayLike | None = None,
    ) -> Detections:
        """Build detections from role names (one per object) instead of role indices."""
        names = tuple(role_names)
        index = {name: i for i, name in enumerate(names)}
        unknown = [label for label in labels if label not in index]
        if unknown:
            raise ValueError(f"Detections: unknown roles {unknown!r}; allowed roles are {names!r}")
        roles = np.fromiter((index[label] for label in labels), np.int64, len(labels))
        points = np.asarray(xy, dtype=np.float64).reshape(len(labels), 2)
        conf = None if confidences is None else np.asarray(confidences, dtype=np.float64)
        return cls(points, roles, names, conf)

    @classmethod
    def trusted(cls, xy: np.ndarray, roles: np.ndarray, role_names: tuple[str, ...]) -> Detections:
        """Build without validation, for detectors whose output is correct by construction."""
        out = object.__new__(cls)
        object.__setattr__(out, "xy", xy)
        object.__setattr__(out, "roles", roles)
        object.__setattr__(out, "role_names", role_names)
        object.__setattr__(out, "confidences", None)
        return out

    @classmethod
    def empty(cls, role_names: Sequence[str]) -> Detections:
        """No objects."""
        return cls(np.zeros((0, 2)), np.zeros(0, np.int64), tuple(role_names))

    def __len__(self) -> int:
        return int(self.roles.shape[0])

    @property
    def labels(self) -> tuple[str, ...]:
        """The role name of each object."""
        return tuple(self.role_names[r] for r in self.roles.tolist())

    def select(self, keep: np.ndarray) -> Detections:
        """The subset picked by a boolean mask or an index array (order kept)."""
        conf = None if self.confidences is None else self.confidences[keep]
        return Detections(self.xy[keep], self.roles[keep], self.role_names, conf)


def _describe(value: object) -> str:
    if isinstance(value, np.ndarray):
        return f"ndarray of shape {value.shape} and dtype {value.dtype}"
    return f"{type(value).__name__} {value!r}"[:120]
