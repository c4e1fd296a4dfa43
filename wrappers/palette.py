"""Validation of role palettes: names mapped to RGB colours."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

RGB = tuple[int, int, int]


def check_color(who: str, name: str, value: object) -> RGB:
    """Return ``value`` as an RGB tuple, or raise naming ``who``, the entry and what is allowed."""
    try:
        items = tuple(value)  # type: ignore[arg-type]
    except TypeError:
        items = ()
    ok = len(items) == 3 and all(
        isinstance(c, (int, np.integer)) and not isinstance(c, (bool, np.bool_)) and 0 <= c <= 255
        for c in items
    )
    if not ok:
        raise ValueError(
            f"{who}: colour of {name!r} is {value!r}; allowed: three integers in 0..255 (RGB)"
        )
    return (int(items[0]), int(items[1]), int(items[2]))


def check_palette(who: str, palette: object) -> dict[str, RGB]:
    """Validate a ``{role name: RGB}`` mapping and return a plain ordered copy."""
    if not isinstance(palette, Mapping):
        raise TypeError(
            f"{who}: palette must be a mapping of role name to RGB colour, got "
            f"{type(palette).__name__}"
        )
    if len(palette) == 0:
        raise ValueError(f"{who}: palette is empty; give at least one role name and colour")
    out: dict[str, RGB] = {}
    for name, value in palette.items():
        if not isinstance(name, str) or not name:
            raise TypeError(f"{who}: palette keys must be non-empty str role names, got {name!r}")
        out[name] = check_color(who, name, value)
    return out


def check_separated(who: str, colours: Mapping[str, RGB], tolerance: int) -> None:
    """Raise if two colours are so close that their tolerance boxes overlap (ambiguous pixels)."""
    names = list(colours)
    values = np.array([colours[n] for n in names], dtype=np.int64).reshape(-1, 3)
    gap = np.abs(values[:, None, :] - values[None, :, :]).max(axis=-1)
    np.fill_diagonal(gap, 256)
    i, j = np.unravel_index(np.argmin(gap), gap.shape)
    if gap[i, j] <= 2 * tolerance:
        raise ValueError(
            f"{who}: colours of {names[i]!r} {colours[names[i]]} and {names[j]!r} "
            f"{colours[names[j]]} are {gap[i, j]} apart per channel, which tolerance={tolerance} "
            f"makes ambiguous; allowed: colours more than 2 * tolerance apart (lower tolerance)"
        )


def env_palette(who: str, env: object, hint: str) -> Mapping[str, object]:
    """The palette an env offers as ``env.unwrapped.palette``; a ``ValueError`` ending in
    ``hint`` (what to pass instead) when it has none."""
    inner = getattr(env, "unwrapped", env)
    palette = getattr(inner, "palette", None)
    if palette is None:
        raise ValueError(f"{who}: {type(inner).__name__} has no .palette{hint}")
    return palette
