"""Task presets at N = 3 and 6 (the issue's table), other team sizes, bad N, spawn rules."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from vmpe_testing import MODULES, TASKS, make, noop, place, seeded_actions

from vmpe.scenario import preset

INF = math.inf

# role -> (count, radius, mass, accel, max speed, movable, collides), per task and N.
TABLE: dict[tuple[str, int], dict[str, tuple[int, float, float, float, float, bool, bool]]] = {
    ("cooperative_navigation_v1", 3): {
        "agent": (3, 0.15, 1, 5, INF, True, True),
        "landmark": (3, 0.05, 1, 5, INF, False, False),
    },
    ("cooperative_navigation_v1", 6): {
        "agent": (6, 0.15, 1, 5, INF, True, True),
        "landmark": (6, 0.05, 1, 5, INF, False, False),
    },
    ("prey_predator_v1", 3): {
        "agent": (3, 0.075, 1, 3.0, 1.0, True, True),
        "prey": (1, 0.05, 1, 4.0, 1.3, True, True),
        "obstacle": (2, 0.2, 1, 5, INF, False, True),
    },
    ("prey_predator_v1", 6): {
        "agent": (6, 0.075, 1, 3.0, 1.0, True, True),
        "prey": (2, 0.05, 1, 4.0, 1.3, True, True),
        "obstacle": (3, 0.2, 1, 5, INF, False, True),
    },
    ("cooperative_push_v1", 3): {
        "agent": (3, 0.06, 1, 5, INF, True, True),
        "ball": (1, 0.1, 2, 0, INF, True, True),
        "target": (1, 0.05, 1, 5, INF, False, False),
    },
    ("cooperative_push_v1", 6): {
        "agent": (6, 0.04, 1, 5, INF, True, True),
        "ball": (1, 0.1, 4, 0, INF, True, True),
        "target": (1, 0.05, 1, 5, INF, False, False),
    },
}
WORLD_RADIUS = {
    ("cooperative_navigation_v1", 3): 3.0,
    ("cooperative_navigation_v1", 6): 1.5,
    ("prey_predator_v1", 3): 1.0,
    ("prey_predator_v1", 6): 1.5,
}


def role_of(name: str) -> str:
    return "agent" if name.startswith("agent_") else name


@pytest.mark.parametrize(("task", "n"), list(TABLE))
def test_preset_constants(task: str, n: int) -> None:
    env = make(task, N=n)
    spec = env.unwrapped.core.spec
    roles = [role_of(r) for r in spec.roles]
    assert spec.num_agents == n
    assert list(spec.roles[:n]) == env.possible_agents
    for role, (count, radius, mass, accel, speed, movable, collide) in TABLE[task, n].items():
        idx = [i for i, r in enumerate(roles) if r == role]
        assert len(idx) == count, role
        np.testing.assert_array_equal(spec.radius[idx], radius, err_msg=role)
        np.testing.assert_array_equal(spec.max_speed[idx], speed, err_msg=role)
        np.testing.assert_array_equal(spec.movable[idx], movable, err_msg=role)
        np.testing.assert_array_equal(spec.collide[idx], collide, err_msg=role)
        if movable:  # mass and accel mean nothing for fixed entities
            np.testing.assert_array_equal(spec.mass[idx], mass, err_msg=role)
            np.testing.assert_array_equal(spec.accel[idx], accel, err_msg=role)
    assert sum(c[0] for c in TABLE[task, n].values()) == spec.num_entities


@pytest.mark.parametrize(("task", "n"), list(WORLD_RADIUS))
def test_world_radius(task: str, n: int) -> None:
    scenario = make(task, N=n).unwrapped.core.scenario
    assert scenario.world_radius == WORLD_RADIUS[task, n]


def spawn_many(task: str, n: int, seeds: int = 30) -> np.ndarray:
    """Initial positions ``(seeds, E, 2)`` after ``reset(seed=s)`` for ``s < seeds``."""
    env = make(task, N=n)
    starts = []
    for seed in range(seeds):
        env.reset(seed=seed)
        starts.append(env.unwrapped.core.pos[0].copy())
    return np.stack(starts)


@pytest.mark.parametrize("n", [3, 6])
def test_navigation_spawn(n: int) -> None:
    r = WORLD_RADIUS["cooperative_navigation_v1", n]
    pos = spawn_many("cooperative_navigation_v1", n)
    assert np.abs(pos).max() <= r
    landmarks = pos[:, n:]
    gaps = np.linalg.norm(landmarks[:, :, None] - landmarks[:, None], axis=-1)
    gaps += np.eye(n) * 1e9
    if n == 6:  # PIC's simple_spread_n6: uniform landmarks, which do come close
        assert gaps.min() < 0.675
    else:  # PIC's Poisson disc of radius 4.5 agent sizes
        assert gaps.min() > 0.675
    assert np.abs(pos[:, :n]).max() > 0.8 * r  # agents use the whole arena
    assert np.abs(landmarks).max() > 0.8 * r


@pytest.mark.parametrize("n", [3, 6])
def test_prey_predator_spawn(n: int) -> None:
    r = WORLD_RADIUS["prey_predator_v1", n]
    pos = spawn_many("prey_predator_v1", n)
    movers = n + n // 3
    assert np.abs(pos[:, :movers]).max() <= r
    extent = 0.9 if n == 3 else r - 0.1  # PIC's obstacle spawn
    assert np.abs(pos[:, movers:]).max() <= extent
    assert np.abs(pos[:, movers:]).max() > 0.9 * extent
    assert np.abs(pos[:, :movers]).max() > 0.9 * r


@pytest.mark.parametrize("n", [3, 6])
def test_push_spawn(n: int) -> None:
    pos = spawn_many("cooperative_push_v1", n, seeds=60)
    assert np.abs(pos[:, :n]).max() <= 1.0
    assert np.abs(pos[:, n:]).max() <= 0.8
    assert np.linalg.norm(pos[:, n] - pos[:, n + 1], axis=-1).min() >= 0.8


VALID_N = [
    pytest.param(task, n, id=f"{task}-N{n}")
    for task in TASKS
    for n in ((3, 6, 9, 12) if task == "prey_predator_v1" else (1, 2, 4, 5, 9))
]


@pytest.mark.parametrize(("task", "n"), VALID_N)
def test_other_team_sizes_build_and_step(task: str, n: int) -> None:
    env = make(task, N=n, max_cycles=5)
    obs, infos = env.reset(seed=0)
    assert env.possible_agents == [f"agent_{i}" for i in range(n)]
    assert len(obs) == len(infos) == n
    assert infos["agent_0"]["objects"]["visible"].all()
    rng = np.random.default_rng(0)
    while env.agents:
        obs, rewards, *_ = env.step(seeded_actions(env, rng))
        assert len(set(rewards.values())) == 1 and np.isfinite(rewards["agent_0"])
    aec = MODULES[task].env(N=n)
    aec.reset(seed=0)
    aec.step(0)


@pytest.mark.parametrize(
    ("n", "agent_radius", "ball_mass"),
    [(1, 0.06, 2 / 3), (4, 0.06 - 0.02 / 3, 8 / 3), (9, 0.04, 6)],
)
def test_push_scaling_rule(n: int, agent_radius: float, ball_mass: float) -> None:
    """The card: ball mass 2 N / 3; agent radius 0.06 (N <= 3) .. linear .. 0.04 (N >= 6)."""
    spec = make("cooperative_push_v1", N=n).unwrapped.core.spec
    assert spec.radius[:n] == pytest.approx(agent_radius, rel=1e-12)
    assert spec.mass[n] == pytest.approx(ball_mass, rel=1e-12)


@pytest.mark.parametrize(
    ("task", "n", "radius"),
    [
        ("cooperative_navigation_v1", 1, 3.0),
        ("cooperative_navigation_v1", 4, 2.5),
        ("cooperative_navigation_v1", 5, 2.0),
        ("cooperative_navigation_v1", 9, 1.5 * math.sqrt(9 / 6)),
        ("prey_predator_v1", 9, 1.5 * math.sqrt(9 / 6)),
        ("prey_predator_v1", 12, 1.5 * math.sqrt(2)),
    ],
)
def test_world_radius_scaling_rule(task: str, n: int, radius: float) -> None:
    """The rule the cards document for team sizes other than 3 and 6."""
    assert make(task, N=n).unwrapped.core.scenario.world_radius == pytest.approx(radius)


@pytest.mark.parametrize("n", [9, 12])
def test_prey_predator_counts_for_bigger_teams(n: int) -> None:
    spec = make("prey_predator_v1", N=n).unwrapped.core.spec
    assert spec.roles.count("prey") == n // 3
    assert spec.roles.count("obstacle") == n // 3 + 1


def test_preset_helper() -> None:
    assert preset(1, 3.0, 1.5) == 3.0
    assert preset(3, 3.0, 1.5) == 3.0
    assert preset(4, 3.0, 1.5) == 2.5
    assert preset(6, 3.0, 1.5) == 1.5
    assert preset(24, 3.0, 1.5) == 1.5
    assert preset(24, 3.0, 1.5, grow_beyond_6=True) == pytest.approx(3.0)


BAD_N: list[Any] = [
    ("cooperative_navigation_v1", 0, "positive integer"),
    ("cooperative_navigation_v1", -1, "positive integer"),
    ("cooperative_navigation_v1", "3", "integer"),
    ("cooperative_navigation_v1", 2.0, "integer"),
    ("cooperative_navigation_v1", None, "integer"),
    ("cooperative_navigation_v1", True, "integer"),
    ("cooperative_push_v1", 0, "positive integer"),
    ("cooperative_push_v1", -3, "positive integer"),
    ("cooperative_push_v1", "3", "integer"),
    ("prey_predator_v1", 4, "multiple of 3"),
    ("prey_predator_v1", 0, "multiple of 3"),
    ("prey_predator_v1", 1, "multiple of 3"),
    ("prey_predator_v1", 2, "multiple of 3"),
    ("prey_predator_v1", -3, "multiple of 3"),
    ("prey_predator_v1", "6", "integer"),
]


@pytest.mark.parametrize(("task", "n", "allowed"), BAD_N)
def test_bad_team_size(task: str, n: Any, allowed: str) -> None:
    with pytest.raises(ValueError, match=allowed) as err:
        make(task, N=n)
    message = str(err.value)
    assert task in message and "N" in message
    with pytest.raises(ValueError, match=allowed):
        MODULES[task].env(N=n)


def test_numpy_integer_team_size() -> None:
    env = make("cooperative_push_v1", N=np.int64(4))
    env.reset(seed=0)
    env.step(noop(env))
    assert env.possible_agents == [f"agent_{i}" for i in range(4)]


@pytest.mark.parametrize(
    ("task", "n", "half_extent"),
    [
        ("cooperative_navigation_v1", 3, 1.1 * 3.0 + 0.15),
        ("cooperative_navigation_v1", 6, 1.1 * 1.5 + 0.15),
        ("prey_predator_v1", 3, 1.1 * 1.0 + 0.2),
        ("prey_predator_v1", 6, 1.1 * 1.5 + 0.2),
        ("cooperative_push_v1", 3, 1.2),
        ("cooperative_push_v1", 6, 1.2),
    ],
)
def test_camera_extent_as_in_the_card(task: str, n: int, half_extent: float) -> None:
    camera = make(task, N=n).unwrapped.camera
    assert camera.half_extent == pytest.approx(half_extent, rel=1e-12)
    assert (camera.height, camera.width) == (84, 84)
    assert camera.scale == pytest.approx(84 / (2 * half_extent), rel=1e-12)


def test_navigation_drawn_radii_as_in_the_card() -> None:
    """The card: at 84 px, agents are drawn 3.5 px and landmarks 2.5 px in radius."""
    core = make("cooperative_navigation_v1").unwrapped.core
    np.testing.assert_array_equal(core.radius_px, [3.5] * 3 + [2.5] * 3)


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("size", [32, 84, 256])
def test_drawn_radius_rule(task: str, size: int) -> None:
    """True radius in pixels, at least 2.5 px, each larger size at least 1 px above the next."""
    core = make(task, image_size=size).unwrapped.core
    radius, drawn = core.spec.radius, core.radius_px
    sizes = np.unique(radius)
    previous = -np.inf
    for r in sizes:
        d = drawn[radius == r]
        assert np.all(d == d[0])
        assert d[0] >= max(r * core.camera.scale, 2.5, previous + 1.0) - 1e-12
        previous = d[0]


@pytest.mark.parametrize("n", [3, 6])
def test_escaping_prey_stay_in_view(n: int) -> None:
    """The scripted prey keep near the arena: over long episodes they never leave the view."""
    env = make("prey_predator_v1", N=n, max_cycles=200)
    core = env.unwrapped.core
    for seed in range(4):
        env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        while env.agents:
            _, _, _, _, infos = env.step(seeded_actions(env, rng))
            prey = np.asarray(infos["agent_0"]["objects"]["role"]) == "prey"
            assert infos["agent_0"]["objects"]["visible"][prey].all()
        assert np.abs(core.pos[0, n : n + n // 3]).max() < core.camera.half_extent


@pytest.mark.parametrize("seed", range(5))
def test_prey_flee_the_nearest_predator(seed: int) -> None:
    env = make("prey_predator_v1")
    env.reset(seed=seed)
    # prey at the centre, one predator just left of it, the others and the obstacles far away
    pos = np.array([[-0.3, 0.0], [-0.9, 0.9], [-0.9, -0.9], [0.0, 0.0], [0.9, 0.9], [0.9, -0.9]])
    place(env, pos)
    env.step(noop(env))
    prey_vel = env.unwrapped.core.vel[0, 3]
    assert prey_vel[0] > 0.2  # 4.0 * 0.1 at most: it accelerates away (to the right)
