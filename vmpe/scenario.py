"""What a task is: its entities at a team size, how they spawn, the team reward, scripted movers."""

from __future__ import annotations

import abc
import math
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np

from vmpe.physics import EntitySpec


def preset(n: int, at_3: float, at_6: float, *, grow_beyond_6: bool = False) -> float:
    """A constant at team size ``n`` from its values at ``N = 3`` and ``N = 6``.

    ``n <= 3`` takes the ``N = 3`` value, ``3 < n < 6`` interpolates linearly, ``n >= 6`` takes
    the ``N = 6`` value, times ``sqrt(n / 6)`` when ``grow_beyond_6`` (a world radius that keeps
    the density of entities constant as the team grows).
    """
    if n <= 3:
        return at_3
    if n < 6:
        return at_3 + (at_6 - at_3) * (n - 3) / 3
    return at_6 * (np.sqrt(n / 6) if grow_beyond_6 else 1.0)


def check_team_size(task: str, n: Any, multiple_of: int = 1) -> int:
    """Validate ``N``; raise ``ValueError`` saying what is allowed."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise ValueError(f"{task}: N must be an integer, got {n!r}")
    if n < 1 or n % multiple_of:
        allowed = "a positive integer" if multiple_of == 1 else f"a multiple of {multiple_of}"
        raise ValueError(f"{task}: N must be {allowed} (N >= {multiple_of}), got N={n}")
    return int(n)


def build_spec(num_agents: int, groups: Sequence[tuple[str, int, dict[str, Any]]]) -> EntitySpec:
    """Assemble an :class:`EntitySpec` from ``(role, count, constants)`` groups, agents first.

    Agents get the role of their own name (``agent_i``); every other entity the group's role.
    Missing constants default to MPE's: mass 1, no speed limit, movable, colliding, accel 5.
    """
    roles: list[str] = []
    columns: dict[str, list[Any]] = {k: [] for k in ("radius", "mass", "accel", "max_speed")}
    flags: dict[str, list[bool]] = {"movable": [], "collide": []}
    for role, count, constants in groups:
        for i in range(count):
            roles.append(f"agent_{i}" if role == "agent" else role)
            columns["radius"].append(constants["radius"])
            columns["mass"].append(constants.get("mass", 1.0))
            columns["accel"].append(constants.get("accel", 5.0))
            columns["max_speed"].append(constants.get("max_speed", np.inf))
            flags["movable"].append(constants.get("movable", True))
            flags["collide"].append(constants.get("collide", True))
    return EntitySpec(
        roles=tuple(roles),
        **{k: np.asarray(v, dtype=np.float64) for k, v in columns.items()},
        **{k: np.asarray(v, dtype=bool) for k, v in flags.items()},
        num_agents=num_agents,
    )


def poisson_disc(
    rng: np.random.Generator, width: float, height: float, r: float, k: int = 5
) -> np.ndarray:
    """Bridson's Poisson-disc sampling of ``[0, width) x [0, height)``: ``(n, 2)`` points, every
    two more than ``r`` apart.

    The variant of the ``bridson`` package that PIC's navigation scenarios use: the first point
    uniform; each point taken from the active list at random tries ``k`` candidates, uniform by
    area in the annulus ``[r, 2r]`` around it, keeps those inside the box and more than ``r``
    from every point so far, and leaves the list.
    """
    # A grid of cells of side r / sqrt(2) holds at most one point each, so a candidate is
    # checked against the 5 x 5 cells around its own (plain floats: the lists are tiny).
    cell = r / math.sqrt(2)
    cols, rows = math.ceil(width / cell), math.ceil(height / cell)
    grid: list[tuple[float, float] | None] = [None] * (cols * rows)
    r2 = r * r

    def place(x: float, y: float) -> None:
        grid[int(x / cell) + int(y / cell) * cols] = (x, y)

    def fits(x: float, y: float) -> bool:
        gx, gy = int(x / cell), int(y / cell)
        for cy in range(max(gy - 2, 0), min(gy + 3, rows)):
            for cx in range(max(gx - 2, 0), min(gx + 3, cols)):
                p = grid[cx + cy * cols]
                if p is not None and (p[0] - x) ** 2 + (p[1] - y) ** 2 <= r2:
                    return False
        return True

    first = rng.random(2)
    active = [(float(first[0]) * width, float(first[1]) * height)]
    place(*active[0])
    while active:
        draws = rng.random(2 * k + 1).tolist()
        i = int(draws[0] * len(active))
        qx, qy = active[i]
        active[i] = active[-1]
        active.pop()
        for a, u in zip(draws[1 : k + 1], draws[k + 1 :], strict=True):
            d = r * math.sqrt(3.0 * u + 1.0)
            x, y = qx + d * math.cos(2 * math.pi * a), qy + d * math.sin(2 * math.pi * a)
            if 0 <= x < width and 0 <= y < height and fits(x, y):
                active.append((x, y))
                place(x, y)
    return np.array([p for p in grid if p is not None], dtype=np.float64).reshape(-1, 2)


def count_pairs(touching: np.ndarray) -> np.ndarray:
    """Unordered touching pairs in a symmetric ``(B, n, n)`` boolean matrix, zero diagonal."""
    return touching.sum(axis=(1, 2)) // 2


class Scenario(abc.ABC):
    """One task at one team size ``N``: constants, spawn, reward and scripted entities."""

    name: ClassVar[str]
    roles: ClassVar[tuple[str, ...]]
    """The non-agent roles, in palette order."""
    episode_steps: ClassVar[int] = 25
    """The episode length of the task (the facades' ``max_cycles=None``)."""

    spec: EntitySpec
    view_half_extent: float
    """Half the side of the square of the world the fixed camera shows."""

    def __init__(self, N: int) -> None:
        self.num_agents = N

    @abc.abstractmethod
    def spawn(self, rng: np.random.Generator) -> np.ndarray:
        """Initial positions ``(entities, 2)`` of one env, drawn from ``rng`` only."""

    @abc.abstractmethod
    def reward(self, pos: np.ndarray, dist: np.ndarray) -> np.ndarray:
        """Team reward ``(batch,)`` from positions and pairwise distances after the step."""

    def scripted_force(
        self,
        pos: np.ndarray,
        delta: np.ndarray,
        dist: np.ndarray,
        rngs: Sequence[np.random.Generator],
    ) -> np.ndarray | None:
        """Forces ``(batch, entities, 2)`` on scripted non-agent entities, or ``None``.

        ``delta`` and ``dist`` are the pairwise offsets and distances of ``pos``.
        """
        return None

    def touching(self, dist: np.ndarray) -> np.ndarray:
        """``(B, E, E)``: centres closer than the sum of the two radii (and not the same entity)."""
        return (dist < self.spec.radius_sum) & self.spec.distinct_pairs
