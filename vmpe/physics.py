"""Batched MPE physics: pure functions over ``(batch, entities, 2)`` arrays.

The constants and the update follow the multi-agent particle environment of the PIC codebase:
soft contact forces between colliding entities, then damping, force integration, a speed clip
and position integration, in that order.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

DT = 0.1
DAMPING = 0.25
CONTACT_FORCE = 100.0
CONTACT_MARGIN = 1e-3
ACTION_SENSITIVITY = 5.0
DISCRETE_DIRECTIONS = np.array([[0, 0], [-1, 0], [1, 0], [0, -1], [0, 1]], dtype=np.float64)
"""Unit force of each ``Discrete(5)`` action: no-op, left, right, down, up (read-only)."""
DISCRETE_DIRECTIONS.flags.writeable = False


@dataclass(frozen=True)
class EntitySpec:
    """Per-entity constants of one task instance, each an array of shape ``(entities,)``.

    Entities ``0 .. num_agents - 1`` are the learning agents; the others follow in palette order.
    ``max_speed`` is ``inf`` where an entity has no speed limit.
    """

    roles: tuple[str, ...]
    radius: np.ndarray
    mass: np.ndarray
    accel: np.ndarray
    max_speed: np.ndarray
    movable: np.ndarray
    collide: np.ndarray
    num_agents: int
    radius_sum: np.ndarray = field(init=False, repr=False)
    contact_pairs: np.ndarray = field(init=False, repr=False)
    distinct_pairs: np.ndarray = field(init=False, repr=False)
    contact_scale: np.ndarray = field(init=False, repr=False)
    speed_limited: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = len(self.roles)
        for name in ("radius", "mass", "accel", "max_speed", "movable", "collide"):
            if getattr(self, name).shape != (n,):
                raise ValueError(f"EntitySpec.{name} must have shape ({n},)")
        object.__setattr__(self, "radius_sum", self.radius[:, None] + self.radius[None, :])
        object.__setattr__(self, "speed_limited", bool(np.isfinite(self.max_speed).any()))
        distinct = ~np.eye(n, dtype=bool)
        object.__setattr__(self, "distinct_pairs", distinct)
        object.__setattr__(
            self, "contact_pairs", self.collide[:, None] & self.collide[None, :] & distinct
        )
        # The contact force's constant factor per pair (0 where a pair does not collide).
        object.__setattr__(self, "contact_scale", CONTACT_FORCE * self.contact_pairs)

    @property
    def num_entities(self) -> int:
        return len(self.roles)


def pairwise_distance(pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return ``delta[b, i, j] = pos[b, i] - pos[b, j]`` and its Euclidean norm."""
    delta = pos[:, :, None, :] - pos[:, None, :, :]
    square = delta * delta
    return delta, np.sqrt(square[..., 0] + square[..., 1])


def contact_forces(
    pos: np.ndarray,
    spec: EntitySpec,
    pairwise: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Soft contact force on every entity, ``(batch, entities, 2)``.

    For each colliding pair, ``F = c * dir * k * log(1 + exp(-(d - d_min) / k))`` with
    ``d_min`` the sum of the two radii; non-colliding pairs contribute nothing. ``pairwise`` is
    ``pairwise_distance(pos)`` when the caller already has it.
    """
    delta, dist = pairwise_distance(pos) if pairwise is None else pairwise
    k = CONTACT_MARGIN
    penetration = np.logaddexp(0.0, (spec.radius_sum - dist) / k) * k
    # dist == 0 gives delta == 0, so the clamp only avoids 0/0, not a real force.
    magnitude = spec.contact_scale * penetration / np.maximum(dist, 1e-12)
    return (delta * magnitude[..., None]).sum(axis=2)


def discrete_to_force(actions: np.ndarray, accel: np.ndarray) -> np.ndarray:
    """Map ``Discrete(5)`` actions (no-op, left, right, down, up) to forces scaled by ``accel``.

    ``actions`` has shape ``(batch, agents)``; ``accel`` has shape ``(agents,)``.
    """
    return DISCRETE_DIRECTIONS.take(actions, axis=0) * accel[:, None]


def continuous_to_force(actions: np.ndarray, accel: np.ndarray) -> np.ndarray:
    """Map MPE's ``Box(0, 1, (5,))`` actions to forces: ``(a2 - a1, a4 - a3) * accel``."""
    a = actions.astype(np.float64)
    u = np.stack([a[..., 2] - a[..., 1], a[..., 4] - a[..., 3]], axis=-1)
    return u * accel[None, :, None]


def integrate(
    pos: np.ndarray, vel: np.ndarray, force: np.ndarray, spec: EntitySpec
) -> tuple[np.ndarray, np.ndarray]:
    """One MPE integration step; returns new ``(pos, vel)``, leaving the inputs untouched.

    ``v <- v * (1 - damping); v += F / m * dt; |v| clipped to max_speed; p += v * dt``.
    Entities that are not movable keep zero velocity and their position.
    """
    vel = vel * (1.0 - DAMPING) + force / spec.mass[None, :, None] * DT
    if spec.speed_limited:
        speed = np.sqrt(vel[..., 0] ** 2 + vel[..., 1] ** 2)
        # 1 where under the limit (inf / speed >= 1 too), else the factor that brings |v| to it.
        clip = np.minimum(1.0, spec.max_speed[None, :] / np.maximum(speed, 1e-12))
        vel = vel * (clip * spec.movable[None, :])[..., None]
    else:
        vel = vel * spec.movable[None, :, None]
    return pos + vel * DT, vel


def step(
    pos: np.ndarray,
    vel: np.ndarray,
    action_force: np.ndarray,
    spec: EntitySpec,
    pairwise: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Apply action forces plus contact forces and integrate one step of ``DT``."""
    return integrate(pos, vel, action_force + contact_forces(pos, spec, pairwise), spec)
