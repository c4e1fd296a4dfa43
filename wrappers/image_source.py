"""Where a wrapper takes the shared image from: an observation, ``render()`` or ``state()``."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

IMAGE_SOURCES = ("observation", "render", "state")

ImageSource = str | Callable[[Any, Mapping[str, Any]], np.ndarray]
"""A name in ``IMAGE_SOURCES`` or a callable ``(env, observations) -> image``."""


def is_image_space(space: object) -> bool:
    """Whether ``space`` is a ``Box`` of ``(H, W, 3)`` uint8 images."""
    return (
        isinstance(space, spaces.Box)
        and space.dtype == np.uint8
        and len(space.shape) == 3
        and space.shape[2] == 3
    )


def check_image_source(who: str, env: Any, source: object) -> None:
    """Raise if ``source`` cannot give images for ``env``, naming what is allowed."""
    if callable(source):
        return
    if source not in IMAGE_SOURCES:
        raise ValueError(
            f"{who}: image_source must be one of {IMAGE_SOURCES} or a callable "
            f"(env, observations) -> image, got {source!r}"
        )
    if source == "observation":
        for agent in env.possible_agents:
            space = env.observation_space(agent)
            if not is_image_space(space):
                raise TypeError(
                    f"{who}: observations of {agent!r} are {space}, not RGB images "
                    f"(a uint8 Box of shape (H, W, 3)); pass image_source='render' or 'state'"
                )
    elif source == "render":
        mode = getattr(env, "render_mode", None)
        if mode != "rgb_array":
            raise ValueError(
                f"{who}: image_source='render' needs an env made with render_mode='rgb_array', "
                f"got render_mode={mode!r}"
            )
    elif source == "state":
        if not callable(getattr(env, "state", None)):
            raise TypeError(f"{who}: image_source='state' but {type(env).__name__} has no state()")
        space = getattr(env, "state_space", None)
        if space is not None and not is_image_space(space):
            raise TypeError(
                f"{who}: the state space is {space}, not RGB images (a uint8 Box of shape "
                f"(H, W, 3)); pass image_source='observation' or 'render'"
            )


def grab_image(who: str, env: Any, source: ImageSource, obs: Mapping[str, Any]) -> np.ndarray:
    """The current shared image, checked to be ``(H, W, 3)`` uint8."""
    if callable(source):
        image = source(env, obs)
    elif source == "observation":
        image = next(iter(obs.values()))
    elif source == "render":
        image = env.render()
    else:
        image = env.state()
    if (
        not isinstance(image, np.ndarray)
        or image.ndim != 3
        or image.shape[2] != 3
        or image.dtype != np.uint8
    ):
        raise TypeError(
            f"{who}: image_source={source!r} gave {type(image).__name__} "
            f"{getattr(image, 'shape', '')} {getattr(image, 'dtype', '')}; allowed: an RGB "
            f"ndarray of shape (H, W, 3) and dtype uint8"
        )
    return image
