"""The batched core: state arrays of ``B`` envs of one task, stepped and rendered together.

Every facade (PettingZoo parallel and AEC, the Gymnasium view, the vector env) drives this one
class; a single env is a batch of one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from vmpe import physics
from vmpe.palette import BACKGROUND, make_palette
from vmpe.render import Camera, DiscRenderer
from vmpe.scenario import Scenario

OBS_TYPES = ("rgb", "state")


def parse_image_size(image_size: Any) -> tuple[int, int]:
    """``int`` or ``(height, width)`` to ``(height, width)``; each side must be an int >= 32."""
    size = (image_size, image_size) if isinstance(image_size, (int, np.integer)) else image_size
    try:
        height, width = (int(s) for s in size)
        ok = all(isinstance(s, (int, np.integer)) and not isinstance(s, bool) for s in size)
    except (TypeError, ValueError):
        ok = False
    if not ok or height < 32 or width < 32:
        raise ValueError(
            f"image_size must be an int or a (height, width) pair of ints >= 32, got {image_size!r}"
        )
    return height, width


class BatchedCore:
    """``num_envs`` environments of one scenario, as arrays ``pos``, ``vel`` of ``(B, E, 2)``.

    Each env has its own ``np.random.Generator``, so env ``b`` of a batch draws exactly what a
    single env with the same seed draws: batches are bit-identical to single envs.
    """

    def __init__(self, scenario: Scenario, num_envs: int, image_size: Any = 84) -> None:
        self.scenario = scenario
        self.spec = scenario.spec
        self.num_envs = num_envs
        self.num_agents = scenario.num_agents
        self.agent_names = [f"agent_{i}" for i in range(self.num_agents)]
        height, width = parse_image_size(image_size)
        self.camera = Camera(scenario.view_half_extent, height, width)
        self.radius_px = self.camera.pixel_radius(self.spec.radius)
        self.palette = make_palette(self.agent_names, scenario.roles)
        self.background = BACKGROUND
        self.class_names: tuple[str, ...] = ("background", *self.palette)
        height, width = self.camera.height, self.camera.width
        colours = [self.palette[role] for role in self.spec.roles]
        class_ids = [(self.class_names.index(role),) for role in self.spec.roles]
        self._draw_rgb = DiscRenderer(height, width, self.radius_px, colours, self.background)
        self._draw_labels = DiscRenderer(height, width, self.radius_px, class_ids, (0,))
        shape = (num_envs, self.spec.num_entities, 2)
        self.pos = np.zeros(shape)
        self.vel = np.zeros(shape)
        self.steps = np.zeros(num_envs, dtype=np.int64)
        # Values computed from ``pos`` (pairwise distances, pixel centres) and the bytes of the
        # ``pos`` they were computed from: see ``_of_positions``.
        self._derived_key: bytes | None = None
        self._derived: dict[str, Any] = {}
        self.rngs: list[np.random.Generator | None] = [None] * num_envs
        self._ids = np.arange(self.spec.num_entities)

    # ----------------------------------------------------------------------------- episode
    def reset(self, env_ids: Sequence[int], seeds: Sequence[int | None]) -> None:
        """Start new episodes in ``env_ids``; a seed re-creates that env's generator."""
        for b, seed in zip(env_ids, seeds, strict=True):
            if seed is not None or self.rngs[b] is None:
                self.rngs[b] = np.random.default_rng(seed)
            self.pos[b] = self.scenario.spawn(self.rngs[b])
            self.vel[b] = 0.0
            self.steps[b] = 0

    def step(self, agent_force: np.ndarray) -> np.ndarray:
        """Advance every env by one step under agent forces ``(B, N, 2)``; return team rewards."""
        force = np.zeros(self.pos.shape)  # (np.zeros_like costs a Python-level dispatch)
        force[:, : self.num_agents] = agent_force
        # The distances after the last step, unless a reset or a hand-made change came since.
        pairwise = self._of_positions("pairwise", physics.pairwise_distance)
        scripted = self.scenario.scripted_force(self.pos, *pairwise, self.rngs)
        if scripted is not None:
            force += scripted
        self.pos, self.vel = physics.step(self.pos, self.vel, force, self.spec, pairwise)
        self.steps += 1
        pairwise = self._of_positions("pairwise", physics.pairwise_distance)
        return self.scenario.reward(self.pos, pairwise[1])

    def _of_positions(self, name: str, compute: Callable[[np.ndarray], Any]) -> Any:
        """``compute(self.pos)``, shared (not to be written), computed once while ``pos`` holds
        the same values: a step starts from the last step's distances, and a frame's render and
        ground truth map the same positions to pixels. Keyed on the bytes of ``pos``, so a
        reset or a change in place is seen."""
        key = self.pos.tobytes()
        if key != self._derived_key:
            self._derived_key, self._derived = key, {}
        if name not in self._derived:
            self._derived[name] = compute(self.pos)
        return self._derived[name]

    def action_force(self, actions: np.ndarray, continuous: bool) -> np.ndarray:
        """Forces ``(B, N, 2)`` from validated actions (``(B, N)`` ints or ``(B, N, 5)`` floats)."""
        accel = self.spec.accel[: self.num_agents]
        if continuous:
            return physics.continuous_to_force(actions, accel)
        return physics.discrete_to_force(actions, accel)

    # ---------------------------------------------------------------------------- rendering
    def pixel_positions(self) -> np.ndarray:
        """Entity centres in pixel coordinates, ``(B, E, 2)``."""
        return self._pixels().copy()

    def _pixels(self) -> np.ndarray:
        """``camera.world_to_pixel(self.pos)``, shared (not to be written)."""
        return self._of_positions("pixels", self.camera.world_to_pixel)

    def render(self, out: np.ndarray | None = None) -> np.ndarray:
        """RGB images of every env, ``(B, H, W, 3)`` uint8 (into ``out`` when given)."""
        if out is None:
            out = np.empty((self.num_envs, self.camera.height, self.camera.width, 3), np.uint8)
        return self._draw_rgb(self._pixels(), out)

    def render_labels(self) -> np.ndarray:
        """Per-pixel class ids ``(B, H, W)`` (index into ``class_names``), same rasteriser.

        ``uint8``, or ``uint16`` when a team is so big that there are more than 256 classes.
        """
        out = np.empty((self.num_envs, self.camera.height, self.camera.width, 1), self.label_dtype)
        return self._draw_labels(self._pixels(), out)[..., 0]

    @property
    def label_dtype(self) -> type[np.unsignedinteger]:
        """The dtype of label maps: the smallest that holds every class id."""
        return np.uint8 if len(self.class_names) <= 256 else np.uint16

    def objects(self, b: int) -> dict[str, Any]:
        """Ground truth of env ``b``: ids, roles, pixel centres and visibility of every entity."""
        xy = self._pixels()[b].copy()
        return {
            "id": self._ids.copy(),
            "role": self.spec.roles,
            "xy": xy,
            "visible": self.camera.visible(xy, self.radius_px),
        }

    def state_observations(self) -> np.ndarray:
        """MPE-style vectors ``(B, N, D)``: own velocity and position, every other entity's
        position relative to the agent, and every other movable entity's velocity."""
        n, e = self.num_agents, self.spec.num_entities
        movable = np.flatnonzero(self.spec.movable)
        rows = []
        for i in range(n):
            others = [j for j in range(e) if j != i]
            moving_others = [j for j in movable if j != i]
            rel = self.pos[:, others] - self.pos[:, i : i + 1]
            rows.append(
                np.concatenate(
                    [
                        self.vel[:, i],
                        self.pos[:, i],
                        rel.reshape(self.num_envs, -1),
                        self.vel[:, moving_others].reshape(self.num_envs, -1),
                    ],
                    axis=1,
                )
            )
        return np.stack(rows, axis=1).astype(np.float32)

    @property
    def state_dim(self) -> int:
        """Length of one agent's state vector."""
        e, m = self.spec.num_entities, int(self.spec.movable.sum())
        return 4 + 2 * (e - 1) + 2 * (m - 1)
