"""Visual Cooperative Navigation: N agents spread out to cover N landmarks, seen from pixels.

```python
from vmpe import cooperative_navigation_v1

env = cooperative_navigation_v1.parallel_env(N=3)
```

| | |
|---|---|
| Agents | `agent_0` ... `agent_{N-1}` (learners), `N` landmarks |
| Actions | `Discrete(5)`: no-op, left, right, down, up (force 5), or `Box(0, 1, (5,))` |
| Observation | the same top-down image for every agent, `Box(0, 255, (84, 84, 3), uint8)` |
| State | the same image (`env.state()`) |
| Episode | truncates after `max_cycles` steps (default 25), never terminates early |

**Reward** (the team reward, identical for every agent each step), as in PIC's scenario files:

- `N != 6` (`simple_spread_n3.py`): minus the sum over landmarks of the distance to the nearest
  agent, minus 2 per colliding agent pair (PIC counts both ordered pairs);
- `N = 6` (`simple_spread_n6.py`, MPE's original per-agent form, summed over agents by the shared
  reward): `N` times that distance term, minus 2 per colliding pair, minus `N` (MPE's collision
  loop counts each agent as touching itself, a constant `-1` per agent).

Colliding: centres closer than the sum of the radii.

**Entities** (MPE constants of the PIC codebase at N = 3 and N = 6):

| | radius | mass | accel / max speed | collides | spawn |
|---|---|---|---|---|---|
| agent | 0.15 | 1 | 5 / none | yes | `U[-R, R]^2` |
| landmark | 0.05 | - | fixed | no | `N != 6`: Poisson disc; `N = 6`: `U[-R, R]^2` |

Poisson disc (PIC, `N != 6`): Bridson's sampling of `[-R, R)^2` with radius 4.5 x 0.15 = 0.675
(the `bridson` package's variant, 5 candidates per point), redrawn until it has at least `N`
points, then `N` of its points uniformly at random.
World radius `R` = 3 at N = 3 and 1.5 at N = 6. Other team sizes: `N < 3` uses the N = 3 values,
`3 < N < 6` interpolates linearly (R = 2.5 at N = 4, 2.0 at N = 5), `N > 6` keeps the N = 6 radii
and grows `R = 1.5 * sqrt(N / 6)` so the density of entities stays constant.
The fixed camera shows `[-h, h]^2` with `h = 1.1 R + 0.15`. At 84 px, agents are drawn 3.5 px
and landmarks 2.5 px in radius. Colours: `env.unwrapped.palette` (one per agent, landmarks dark
grey).

**Arguments** (the task's own; those of every task follow)

| argument | default | meaning |
|---|---|---|
| `N` | 3 | number of agents and of landmarks, `N >= 1` |

**Version history**: v1: PIC's rewards (collisions 2 per pair; the per-agent form at `N = 6`)
and landmark spawn (Poisson disc; uniform at `N = 6`). v0 (vmpe 0.1.0): first release.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from vmpe.parallel_env import VmpeParallelEnv, make_env_functions, task_card
from vmpe.scenario import (
    Scenario,
    build_spec,
    check_team_size,
    count_pairs,
    poisson_disc,
    preset,
)

__doc__ = task_card(__doc__)

AGENT_RADIUS = 0.15
LANDMARK_RADIUS = 0.05
LANDMARK_SPACING = 4.5 * AGENT_RADIUS
"""PIC's Poisson-disc radius for the landmarks (``r=self.agent_size * 4.5``)."""
PER_AGENT_FORM_AT = 6
"""The team size whose PIC scenario file uses MPE's per-agent reward (``simple_spread_n6``)."""


class NavigationScenario(Scenario):
    """Cooperative navigation at team size ``N``."""

    name = "cooperative_navigation_v1"
    roles: ClassVar[tuple[str, ...]] = ("landmark",)

    def __init__(self, N: int = 3) -> None:
        super().__init__(check_team_size(self.name, N))
        self.world_radius = preset(self.num_agents, 3.0, 1.5, grow_beyond_6=True)
        self.spec = build_spec(
            self.num_agents,
            [
                ("agent", self.num_agents, {"radius": AGENT_RADIUS}),
                (
                    "landmark",
                    self.num_agents,
                    {"radius": LANDMARK_RADIUS, "movable": False, "collide": False},
                ),
            ],
        )
        self.per_agent_form = self.num_agents == PER_AGENT_FORM_AT
        self.view_half_extent = 1.1 * self.world_radius + AGENT_RADIUS

    def spawn(self, rng: np.random.Generator) -> np.ndarray:
        r, n = self.world_radius, self.num_agents
        agents = rng.uniform(-r, r, (n, 2))
        if self.per_agent_form:
            return np.concatenate([agents, rng.uniform(-r, r, (n, 2))])
        samples = np.empty((0, 2))
        while len(samples) < n:  # PIC redraws a sample with too few points
            samples = poisson_disc(rng, 2 * r, 2 * r, LANDMARK_SPACING)
        landmarks = samples[rng.choice(len(samples), n, replace=False)] - r
        return np.concatenate([agents, landmarks])

    def reward(self, pos: np.ndarray, dist: np.ndarray) -> np.ndarray:
        n = self.num_agents
        cover = dist[:, :n, n:].min(axis=1).sum(axis=1)
        collisions = 2 * count_pairs(self.touching(dist)[:, :n, :n])
        if self.per_agent_form:
            return -n * cover - collisions - n
        return -cover - collisions


class parallel_env(VmpeParallelEnv):
    scenario_cls = NavigationScenario
    metadata: ClassVar[dict] = {**VmpeParallelEnv.metadata, "name": NavigationScenario.name}


raw_env, env = make_env_functions(parallel_env, __doc__)
