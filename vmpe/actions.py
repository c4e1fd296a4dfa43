"""Validation of actions at the API edge: clear errors, and nothing is changed on failure."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

NUM_ACTIONS = 5


def gather(actions: Any, agents: Sequence[str], who: str) -> list[Any]:
    """Per-agent dict to a list in agent order; unknown or missing agents raise ``ValueError``."""
    if not isinstance(actions, Mapping):
        raise TypeError(
            f"{who}: actions must be a dict mapping agent names to actions, "
            f"got {type(actions).__name__}"
        )
    if actions.keys() != set(agents):  # one C-level comparison in the common case
        unknown = [a for a in actions if a not in agents]
        if unknown:
            raise ValueError(f"{who}: unknown agent(s) {unknown}; live agents are {list(agents)}")
        missing = [a for a in agents if a not in actions]
        raise ValueError(f"{who}: missing action(s) for {missing}; every live agent must act")
    return [actions[a] for a in agents]


def plain_discrete(values: Sequence[Any]) -> np.ndarray | None:
    """``values`` as ``int64`` when every one is a plain ``int`` in ``[0, 5)`` (the common case,
    checked in plain Python), else ``None``: then the full checks below say what is wrong."""
    if all(type(v) is int and 0 <= v < NUM_ACTIONS for v in values):
        return np.array(values, dtype=np.int64)
    return None


def check_each_shape(
    values: Sequence[Any], agents: Sequence[str], item_shape: tuple[int, ...], who: str
) -> None:
    """Every agent's action has ``item_shape`` (``()`` discrete, ``(5,)`` continuous)."""
    for agent, value in zip(agents, values, strict=True):
        if item_shape == () and isinstance(value, (int, np.integer)):
            continue  # the common case, without numpy's shape inspection
        try:
            shape = np.shape(value)
        except ValueError:  # a ragged nested sequence
            shape = None
        if shape != item_shape:
            kind = "a single integer" if item_shape == () else f"shape {item_shape}"
            raise ValueError(
                f"{who}: the action of {agent!r} must be {kind}, got {value!r}"
                + ("" if shape is None else f" of shape {shape}")
            )


def check_discrete(values: Any, shape: tuple[int, ...], who: str) -> np.ndarray:
    """Integer actions in ``[0, 5)`` of exactly ``shape``, as ``int64``."""
    try:
        arr = np.asarray(values)
    except (TypeError, ValueError):
        raise ValueError(f"{who}: discrete actions must be integers, got {values!r}") from None
    if arr.shape != shape:
        raise ValueError(f"{who}: discrete actions must have shape {shape}, got {arr.shape}")
    if arr.dtype.kind not in "iu":
        if arr.dtype.kind == "f" and np.all(np.isfinite(arr)) and np.all(arr == np.rint(arr)):
            arr = arr.astype(np.int64)
        else:
            raise ValueError(
                f"{who}: discrete actions must be integers in 0..{NUM_ACTIONS - 1} "
                f"(no-op, left, right, down, up), got {values!r}"
            )
    arr = arr.astype(np.int64, copy=False)
    if arr.size and (arr.min() < 0 or arr.max() >= NUM_ACTIONS):
        raise ValueError(
            f"{who}: discrete actions must be in 0..{NUM_ACTIONS - 1} "
            f"(no-op, left, right, down, up), got {values!r}"
        )
    return arr


def check_continuous(values: Any, shape: tuple[int, ...], who: str) -> np.ndarray:
    """Finite actions in ``[0, 1]`` of exactly ``shape`` (last axis 5), as ``float64``."""
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{who}: continuous actions must be numbers, got {values!r}") from None
    if arr.shape != shape:
        raise ValueError(
            f"{who}: continuous actions must have shape {shape} (MPE's Box(0, 1, (5,)) per "
            f"agent), got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{who}: continuous actions must be finite, got {values!r}")
    if arr.size and (arr.min() < 0.0 or arr.max() > 1.0):
        raise ValueError(f"{who}: continuous actions must lie in [0, 1], got {values!r}")
    return arr
