"""Visual Cooperative Push: N agents push one heavy ball onto a target, seen from pixels.

```python
from vmpe import cooperative_push_v1

env = cooperative_push_v1.parallel_env(N=3)
```

| | |
|---|---|
| Agents | `agent_0` ... `agent_{N-1}` (learners), one ball, one target |
| Actions | `Discrete(5)`: no-op, left, right, down, up (force 5), or `Box(0, 1, (5,))` |
| Observation | the same top-down image for every agent, `Box(0, 255, (84, 84, 3), uint8)` |
| State | the same image (`env.state()`) |
| Episode | truncates after `max_cycles` steps (default 50, the paper's), never terminates early |

**Reward** (the team reward, identical for every agent each step), as in PIC's scenario files
(`simple_coop_push_n3.py`, `simple_coop_push_n6.py`):
`-2 * d(ball, target) - 0.1 * min over agents of d(agent, ball) + 0.1 * (agents touching the ball)`,
touching meaning centres closer than the sum of the radii.

**Entities** (MPE constants of the PIC codebase at N = 3 and N = 6):

| | radius | mass | accel / max speed | collides | spawn |
|---|---|---|---|---|---|
| agent | 0.06 (N=3), 0.04 (N=6) | 1 | 5 / none | yes | `U[-1, 1]^2` |
| ball | 0.1 | 2 (N=3), 4 (N=6) | movable, no motor | yes | `U[-0.8, 0.8]^2` |
| target | 0.05 | - | fixed | no | `U[-0.8, 0.8]^2`, at least 0.8 from the ball |

Other team sizes: the ball's mass is `2 N / 3` (which gives both presets: heavier for bigger
teams); the agent radius is 0.06 for `N <= 3`, interpolated linearly for `3 < N < 6`, 0.04 for
`N >= 6`. The arena does not grow. The fixed camera shows `[-1.2, 1.2]^2`. Colours:
`env.unwrapped.palette` (one per agent, ball dark green, target light grey).

**Arguments** (the task's own; those of every task follow)

| argument | default | meaning |
|---|---|---|
| `N` | 3 | number of agents, `N >= 1` |

**Version history**: v1: 50-step episodes (the paper's; 25 left almost no room to learn).
v0 (vmpe 0.1.0): first release.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from vmpe.parallel_env import VmpeParallelEnv, make_env_functions, task_card
from vmpe.scenario import Scenario, build_spec, check_team_size, preset

__doc__ = task_card(__doc__)

BALL_RADIUS = 0.1
TARGET_RADIUS = 0.05
SPAWN_RADIUS = 1.0
OBJECT_SPAWN_RADIUS = 0.8
MIN_TARGET_DISTANCE = 0.8
_MAX_TRIES = 100


class PushScenario(Scenario):
    """Cooperative push at team size ``N``."""

    name = "cooperative_push_v1"
    roles: ClassVar[tuple[str, ...]] = ("ball", "target")
    episode_steps: ClassVar[int] = 50

    def __init__(self, N: int = 3) -> None:
        super().__init__(check_team_size(self.name, N))
        n = self.num_agents
        self.agent_radius = preset(n, 0.06, 0.04)
        self.spec = build_spec(
            n,
            [
                ("agent", n, {"radius": self.agent_radius}),
                ("ball", 1, {"radius": BALL_RADIUS, "mass": 2.0 * n / 3.0, "accel": 0.0}),
                ("target", 1, {"radius": TARGET_RADIUS, "movable": False, "collide": False}),
            ],
        )
        self.ball, self.target = n, n + 1
        self.view_half_extent = 1.1 * SPAWN_RADIUS + BALL_RADIUS

    def spawn(self, rng: np.random.Generator) -> np.ndarray:
        agents = rng.uniform(-SPAWN_RADIUS, SPAWN_RADIUS, (self.num_agents, 2))
        ball = rng.uniform(-OBJECT_SPAWN_RADIUS, OBJECT_SPAWN_RADIUS, 2)
        for _ in range(_MAX_TRIES):
            target = rng.uniform(-OBJECT_SPAWN_RADIUS, OBJECT_SPAWN_RADIUS, 2)
            if np.linalg.norm(target - ball) >= MIN_TARGET_DISTANCE:
                break
        return np.concatenate([agents, ball[None], target[None]])

    def reward(self, pos: np.ndarray, dist: np.ndarray) -> np.ndarray:
        n, ball = self.num_agents, self.ball
        to_target = dist[:, ball, self.target]
        nearest = dist[:, :n, ball].min(axis=1)
        touching = self.touching(dist)[:, :n, ball].sum(axis=1)
        return -2.0 * to_target - 0.1 * nearest + 0.1 * touching


class parallel_env(VmpeParallelEnv):
    scenario_cls = PushScenario
    metadata: ClassVar[dict] = {**VmpeParallelEnv.metadata, "name": PushScenario.name}


raw_env, env = make_env_functions(parallel_env, __doc__)
