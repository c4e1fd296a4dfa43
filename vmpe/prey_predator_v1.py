"""Visual Prey and Predator: N predators chase N // 3 faster scripted prey, seen from pixels.

```python
from vmpe import prey_predator_v1

env = prey_predator_v1.parallel_env(N=3)
```

| | |
|---|---|
| Agents | `agent_0` ... `agent_{N-1}` (predators); `N // 3` prey, `N // 3 + 1` obstacles |
| Actions | `Discrete(5)`: no-op, left, right, down, up (force 3), or `Box(0, 1, (5,))` |
| Observation | the same top-down image for every agent, `Box(0, 255, (84, 84, 3), uint8)` |
| State | the same image (`env.state()`) |
| Episode | truncates after `max_cycles` steps (default 25), never terminates early |

**Reward** (the team reward, identical for every predator each step), as in PIC's scenario files
(`simple_tag_n3.py`, `simple_tag_n6.py`): `+10` per touching (predator, prey) pair (centres
closer than the sum of the radii), minus `0.1 *` the sum over predators of the distance to the
nearest prey. Predators that touch each other are not penalised: the paper's text says they are,
its code does not, and its numbers come from its code.

**Prey** are not learners. PIC's prey are a trained MADDPG policy, loaded from a checkpoint
that its repository does not hold (`scripted_agent_ckpt/simple_tag_n6_train_prey/agents_best.ckpt`),
so vmpe scripts them. `prey_policy="escape"` (default): each prey accelerates away from the
predators (each predator's push weighted by the inverse of its distance), away from obstacles it
is about to hit, back towards the arena when beyond `0.8 R` from the centre, plus Gaussian noise
(std 0.3) from the env's seeded generator. `prey_policy="random"`: a uniformly random
`Discrete(5)` action each step, from the same generator.

**Entities** (MPE constants of the PIC codebase at N = 3 and N = 6):

| | radius | mass | accel / max speed | collides | spawn |
|---|---|---|---|---|---|
| predator (agent) | 0.075 | 1 | 3.0 / 1.0 | yes | `U[-R, R]^2` |
| prey | 0.05 | 1 | 4.0 / 1.3 | yes | `U[-R, R]^2` |
| obstacle | 0.2 | - | fixed | yes | `U[-0.9, 0.9]^2` (N=3), `U[-(R - 0.1), R - 0.1]^2` (N>=6) |

`N` must be a multiple of 3. World radius `R` = 1 at N = 3 and 1.5 at N = 6; `3 < N < 6` cannot
occur; `N > 6` grows `R = 1.5 * sqrt(N / 6)`. The fixed camera shows `[-h, h]^2` with
`h = 1.1 R + 0.2`. Colours: `env.unwrapped.palette` (one per predator, prey dark red, obstacles
black).

**Arguments** (the task's own; those of every task follow)

| argument | default | meaning |
|---|---|---|
| `N` | 3 | number of predators, a positive multiple of 3 |
| `prey_policy` | `"escape"` | `"escape"` (scripted) or `"random"` |

**Version history**: v1: PIC's reward (no predator-collision term) and obstacle spawn
(`R - 0.1` from N = 6). v0 (vmpe 0.1.0): first release.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from vmpe.parallel_env import VmpeParallelEnv, make_env_functions, task_card
from vmpe.physics import discrete_to_force
from vmpe.scenario import Scenario, build_spec, check_team_size, preset

__doc__ = task_card(__doc__)

PREDATOR = {"radius": 0.075, "accel": 3.0, "max_speed": 1.0}
PREY = {"radius": 0.05, "accel": 4.0, "max_speed": 1.3}
OBSTACLE = {"radius": 0.2, "movable": False}
PREY_POLICIES = ("escape", "random")
ESCAPE_NOISE = 0.3
ARENA_FRACTION = 0.8
ARENA_PULL = 10.0
OBSTACLE_AVOIDANCE = 0.2


class PreyPredatorScenario(Scenario):
    """Prey and predator at team size ``N`` (a multiple of 3)."""

    name = "prey_predator_v1"
    roles: ClassVar[tuple[str, ...]] = ("prey", "obstacle")

    def __init__(self, N: int = 3, prey_policy: str = "escape") -> None:
        super().__init__(check_team_size(self.name, N, multiple_of=3))
        if prey_policy not in PREY_POLICIES:
            raise ValueError(
                f"{self.name}: prey_policy must be one of {PREY_POLICIES}, got {prey_policy!r}"
            )
        self.prey_policy = prey_policy
        n = self.num_agents
        self.num_prey, self.num_obstacles = n // 3, n // 3 + 1
        self.world_radius = preset(n, 1.0, 1.5, grow_beyond_6=True)
        self.spec = build_spec(
            n,
            [
                ("agent", n, PREDATOR),
                ("prey", self.num_prey, PREY),
                ("obstacle", self.num_obstacles, OBSTACLE),
            ],
        )
        self.prey = slice(n, n + self.num_prey)
        self.obstacles = slice(n + self.num_prey, None)
        # PIC: landmarks in U[-0.9, 0.9] at N = 3 (R = 1), U[-(R - 0.1), R - 0.1] at N = 6.
        self.obstacle_extent = 0.9 if n < 6 else self.world_radius - 0.1
        self.view_half_extent = 1.1 * self.world_radius + OBSTACLE["radius"]

    def spawn(self, rng: np.random.Generator) -> np.ndarray:
        r = self.world_radius
        movers = rng.uniform(-r, r, (self.num_agents + self.num_prey, 2))
        e = self.obstacle_extent
        obstacles = rng.uniform(-e, e, (self.num_obstacles, 2))
        return np.concatenate([movers, obstacles])

    def reward(self, pos: np.ndarray, dist: np.ndarray) -> np.ndarray:
        n = self.num_agents
        touching = self.touching(dist)
        catches = touching[:, :n, self.prey].sum(axis=(1, 2))
        chase = dist[:, :n, self.prey].min(axis=2).sum(axis=1)
        return 10.0 * catches - 0.1 * chase

    def scripted_force(
        self,
        pos: np.ndarray,
        delta: np.ndarray,
        dist: np.ndarray,
        rngs: Sequence[np.random.Generator],
    ) -> np.ndarray:
        force = np.zeros_like(pos)
        accel = self.spec.accel[self.prey][None, :, None]
        if self.prey_policy == "random":
            actions = np.stack([rng.integers(0, 5, self.num_prey) for rng in rngs])
            force[:, self.prey] = discrete_to_force(actions, accel[0, :, 0])
            return force
        noise = np.stack([rng.normal(0.0, ESCAPE_NOISE, (self.num_prey, 2)) for rng in rngs])
        n, prey, obstacles = self.num_agents, self.prey, self.obstacles
        # Each predator pushes with weight 1/d, each obstacle with 1/d^3 (felt only when close).
        flee = (delta[:, prey, :n] / _clamped(dist[:, prey, :n]) ** 2).sum(axis=2)
        direction = flee / _norm(flee)
        dodge = (delta[:, prey, obstacles] / _clamped(dist[:, prey, obstacles]) ** 4).sum(axis=2)
        direction += OBSTACLE_AVOIDANCE * dodge
        prey_pos = pos[:, prey]
        radius = _norm(prey_pos)
        excess = np.maximum(radius - ARENA_FRACTION * self.world_radius, 0.0) / self.world_radius
        direction -= ARENA_PULL * excess * prey_pos / radius
        direction += noise
        force[:, prey] = direction / _norm(direction) * accel
        return force


def _clamped(d: np.ndarray) -> np.ndarray:
    """Distances ``(...)`` as ``(..., 1)``, at least 1e-3 so that weights stay finite."""
    return np.maximum(d, 1e-3)[..., None]


def _norm(v: np.ndarray) -> np.ndarray:
    """Euclidean norms of ``(..., 2)`` vectors as ``(..., 1)``, at least 1e-9."""
    return np.maximum(np.sqrt(v[..., 0] ** 2 + v[..., 1] ** 2), 1e-9)[..., None]


class parallel_env(VmpeParallelEnv):
    scenario_cls = PreyPredatorScenario
    metadata: ClassVar[dict] = {**VmpeParallelEnv.metadata, "name": PreyPredatorScenario.name}


raw_env, env = make_env_functions(parallel_env, __doc__)
