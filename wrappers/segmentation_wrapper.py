"""``SegmentationWrapper``: the shared image as each agent's segmentation channels."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from wrappers import segmentation
from wrappers.base import ObservationWrapperBase
from wrappers.color_detector import ColorDetector
from wrappers.image_source import ImageSource, check_image_source, grab_image, is_image_space
from wrappers.palette import check_palette, env_palette
from wrappers.segmentation import BACKGROUND, ON

LabelFn = Callable[[], tuple[np.ndarray, Sequence[str]]]
"""``() -> (labels (H, W) uint8, class names)`` with ``names[0] == "background"``."""


class SegmentationWrapper(ObservationWrapperBase):
    """Replace each agent's observation by its segmentation of the shared image.

    The representation is :mod:`wrappers.segmentation`'s, the one the baselines train on
    (``baselines.representations.SegmentationVecEnv`` gives bit-identical observations):
    per agent, channels ``("self", "teammate", *other roles)`` (``ego=True``, the default:
    every agent sees the same image, so a CNN needs them to know which agent it is) or one
    channel per palette role (``ego=False``), the background in none. The label map of classes
    ``("background", *palette)`` comes from the env's ground truth when it has one
    (``label_fn``, by default ``env.unwrapped.render_labels`` where it exists, as in vmpe),
    else from colour thresholds of the palette on the shared image.

    Observation space of every agent (channel-first), with ``C = len(channels)``:

    - ``one_hot=True`` (the default): ``Box(0, 255, (C, H, W), uint8)``, 255 where a pixel
      is of that channel; Stable-Baselines3 treats it as an image (and scales it to [0, 1]);
    - ``one_hot=False``: ``Box(0, C, (1, H, W))``, ``c + 1`` where a pixel is of channel
      ``c``, 0 on the background (uint16 beyond 255 channels).

    Args:
        env: a PettingZoo ParallelEnv.
        palette: ``{role: (r, g, b)}``; default ``env.unwrapped.palette``.
        ego: ego-centric channels (each agent's own class must be named like the agent) or
            absolute classes.
        one_hot: one channel per category instead of one channel of ids.
        label_fn: ``"auto"`` (the env's ``render_labels`` if any, else colours), ``None``
            (always colours), or a callable ``() -> (labels, names)``.
        image_source: where the image for colour thresholds comes from (see
            ``SemanticTrackletWrapper``).
        tolerance: per-channel colour tolerance of the thresholds.
        image_shape: ``(H, W)``; needed only when neither the observation nor the state space
            is an image space.
    """

    def __init__(
        self,
        env: ParallelEnv,
        palette: Mapping[str, Sequence[int]] | None = None,
        *,
        ego: bool = True,
        one_hot: bool = True,
        label_fn: LabelFn | str | None = "auto",
        image_source: ImageSource = "observation",
        tolerance: int = 0,
        image_shape: tuple[int, int] | None = None,
    ) -> None:
        super().__init__(env)
        who = type(self).__name__
        if palette is None:
            palette = env_palette(who, env, "; pass palette={role: (r, g, b)}")
        colours = check_palette(who, palette)
        if BACKGROUND in colours:
            raise ValueError(f"{who}: {BACKGROUND!r} is reserved for class 0; rename that role")
        self.classes: tuple[str, ...] = (BACKGROUND, *colours)
        for name, value in (("ego", ego), ("one_hot", one_hot)):
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{who}: {name} must be True or False, got {value!r}")
        self.ego, self.one_hot = bool(ego), bool(one_hot)
        self.channels = segmentation.channel_names(self.classes, self.possible_agents, self.ego)
        self._table = segmentation.channel_table(who, self.classes, self.possible_agents, self.ego)
        if label_fn == "auto":
            fn = getattr(env.unwrapped, "render_labels", None)
            label_fn = fn if callable(fn) else None
        elif label_fn is not None and not callable(label_fn):
            raise TypeError(
                f"{who}: label_fn must be 'auto', None or a callable () -> (labels, names), "
                f"got {label_fn!r}"
            )
        self.label_fn: LabelFn | None = label_fn
        self.image_source = image_source
        self._detector: ColorDetector | None = None
        if label_fn is None:
            check_image_source(who, env, image_source)
            self._detector = ColorDetector(colours, tolerance=tolerance, background=None)
        self.height, self.width = self._image_shape(who, image_shape)
        # Class ids fit uint8 up to 256 classes, uint16 beyond (as vmpe's label maps do).
        self.dtype = np.dtype(np.uint8 if len(self.classes) <= 256 else np.uint16)
        self._ids_dtype = np.dtype(np.uint8 if len(self.channels) <= 255 else np.uint16)
        self._lut_names: tuple[str, ...] | None = None
        self._lut = np.zeros(0, dtype=self.dtype)
        self._row = {a: i for i, a in enumerate(self.possible_agents)}
        self.metadata["name"] = f"{self.metadata.get('name', type(env).__name__)}_segmentation"
        c, shape = len(self.channels), (self.height, self.width)
        for agent in self.possible_agents:
            if self.one_hot:
                space = spaces.Box(0, ON, (c, *shape), np.uint8)
            else:
                space = spaces.Box(0, c, (1, *shape), self._ids_dtype)
            self._observation_spaces[agent] = space

    def _image_shape(self, who: str, image_shape: tuple[int, int] | None) -> tuple[int, int]:
        if image_shape is not None:
            ok = len(image_shape) == 2 and all(
                isinstance(s, (int, np.integer)) and s > 0 for s in image_shape
            )
            if not ok:
                raise ValueError(f"{who}: image_shape must be (H, W) > 0, got {image_shape!r}")
            return int(image_shape[0]), int(image_shape[1])
        candidates = [self.env.observation_space(a) for a in self.possible_agents[:1]]
        candidates.append(getattr(self.env, "state_space", None))
        for space in candidates:
            if is_image_space(space):
                return int(space.shape[0]), int(space.shape[1])
        raise ValueError(
            f"{who}: neither the observation nor the state space is an image space, so the "
            f"image size is unknown; pass image_shape=(H, W)"
        )

    def labels(self, obs: Mapping[str, Any]) -> np.ndarray:
        """Class ids ``(H, W)`` uint8 of the current frame."""
        who = type(self).__name__
        if self.label_fn is None:
            assert self._detector is not None
            labels = self._detector.classify(grab_image(who, self.env, self.image_source, obs))
        else:
            raw, names = self.label_fn()
            if self._remap(who, tuple(names)):
                labels = self._lut[raw]
            else:
                labels = raw.astype(self.dtype, copy=False)
        if labels.shape != (self.height, self.width):
            raise ValueError(
                f"{who}: labels have shape {labels.shape}, but the observation space says "
                f"{(self.height, self.width)}; pass image_shape=(H, W)"
            )
        return labels

    def _remap(self, who: str, names: tuple[str, ...]) -> bool:
        """Prepare the lookup from the label function's ids to ours; whether one is needed."""
        if names != self._lut_names:
            index = {c: i for i, c in enumerate(self.classes)}
            unknown = [n for n in names if n not in index]
            if unknown or not names or names[0] != BACKGROUND:
                raise ValueError(
                    f"{who}: label_fn class names {names!r} must start with {BACKGROUND!r} and "
                    f"use only {self.classes!r}; unknown: {unknown!r}"
                )
            self._lut = np.array([index[n] for n in names], dtype=self.dtype)
            self._lut_names = names
            self._identity = names == self.classes[: len(names)]
        return not self._identity

    def _observe(self, obs: Mapping[str, Any]) -> dict[str, np.ndarray]:
        labels = self.labels(obs)[None]
        if self.one_hot:
            out = segmentation.one_hot(labels, self._table, len(self.channels))[0]
        else:
            out = segmentation.channel_ids(labels, self._table, self._ids_dtype)[0]
        return {agent: np.ascontiguousarray(out[self._row[agent]]) for agent in obs}

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        """Reset the env; observations are segmentations."""
        obs, infos = self.env.reset(seed=seed, options=options)
        return (self._observe(obs) if obs else {}), infos

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, Any], ...]:
        """Step the env; observations are segmentations."""
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        return (self._observe(obs) if obs else {}), rewards, terminations, truncations, infos
