"""MPE physics against hand-computed values: contact force, damping, speed clip, actions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from vmpe_testing import make, noop, place

from vmpe import physics
from vmpe.physics import EntitySpec

K = 1e-3  # contact margin
DT = 0.1


def soft_contact(d: float, d_min: float) -> float:
    """MPE's soft contact force magnitude, written out: 100 * k * log(1 + exp(-(d - d_min) / k))."""
    return 100.0 * K * math.log(1.0 + math.exp(-(d - d_min) / K))


def spec_of(
    radius: list[float],
    mass: list[float] | None = None,
    collide: list[bool] | None = None,
    movable: list[bool] | None = None,
    max_speed: list[float] | None = None,
) -> EntitySpec:
    n = len(radius)
    return EntitySpec(
        roles=tuple(f"agent_{i}" for i in range(n)),
        radius=np.asarray(radius, float),
        mass=np.asarray(mass or [1.0] * n, float),
        accel=np.full(n, 5.0),
        max_speed=np.asarray(max_speed or [np.inf] * n, float),
        movable=np.asarray(movable or [True] * n, bool),
        collide=np.asarray(collide or [True] * n, bool),
        num_agents=n,
    )


def test_world_constants() -> None:
    assert physics.DT == 0.1
    assert physics.DAMPING == 0.25
    assert physics.CONTACT_FORCE == 100.0
    assert physics.CONTACT_MARGIN == 1e-3
    assert physics.ACTION_SENSITIVITY == 5.0


# d: centre distance; radii 0.15 and 0.1 so d_min = 0.25. Deep overlap, 0.5 k of overlap,
# and 2 k of separation (a small but non-zero force: the contact is soft).
@pytest.mark.parametrize("d", [0.15, 0.25 - 0.0005, 0.25 + 0.002])
def test_one_contact_hand_computed(d: float) -> None:
    direction = np.array([0.6, 0.8])  # unit vector from entity 0 to entity 1
    p0 = np.array([0.1, -0.2])
    p1 = p0 + d * direction
    spec = spec_of([0.15, 0.1], mass=[1.0, 2.0])
    pos = np.array([[p0, p1]])
    vel = np.zeros_like(pos)

    f = soft_contact(d, 0.25)
    expected_force = np.array([-f * direction, f * direction])  # pushes them apart
    np.testing.assert_allclose(physics.contact_forces(pos, spec)[0], expected_force, rtol=1e-9)

    new_pos, new_vel = physics.step(pos, vel, np.zeros_like(pos), spec)
    v0 = -f * direction / 1.0 * DT  # v += F / m * dt, mass 1
    v1 = f * direction / 2.0 * DT  # mass 2
    np.testing.assert_allclose(new_vel[0], [v0, v1], rtol=1e-9)
    np.testing.assert_allclose(new_pos[0], [p0 + v0 * DT, p1 + v1 * DT], rtol=1e-9)


def test_one_contact_literal_value() -> None:
    # d = 0.2, d_min = 0.3: k log(1 + e^100) = 0.1 (to 1e-40), F = 100 * 0.1 = 10 along -x.
    spec = spec_of([0.15, 0.15])
    pos = np.array([[[0.0, 0.0], [0.2, 0.0]]])
    force = physics.contact_forces(pos, spec)[0]
    np.testing.assert_allclose(force, [[-10.0, 0.0], [10.0, 0.0]], rtol=1e-12, atol=1e-12)
    new_pos, new_vel = physics.step(pos, np.zeros_like(pos), np.zeros_like(pos), spec)
    np.testing.assert_allclose(new_vel[0], [[-1.0, 0.0], [1.0, 0.0]], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(new_pos[0], [[-0.1, 0.0], [0.3, 0.0]], rtol=1e-12, atol=1e-12)


def test_contact_in_navigation_env() -> None:
    """Two agents (radius 0.15) overlapping in a real env: the true radii give d_min = 0.3."""
    env = make("cooperative_navigation_v1")
    env.reset(seed=0)
    pos = np.array(
        [[0.0, 0.0], [0.0, 0.29], [2.0, 2.0], [-2.0, 2.0], [-2.0, -2.0], [2.0, -2.0]], float
    )
    place(env, pos)
    env.step(noop(env))
    core = env.unwrapped.core
    f = soft_contact(0.29, 0.3)
    v = np.array([0.0, f * DT])  # agent_1 pushed up (+y), agent_0 down
    np.testing.assert_allclose(core.vel[0, :2], [-v, v], rtol=1e-9)
    np.testing.assert_allclose(core.pos[0, :2], [pos[0] - v * DT, pos[1] + v * DT], rtol=1e-9)
    np.testing.assert_array_equal(core.pos[0, 2:], pos[2:])  # nobody else moved


def test_damping_alone() -> None:
    spec = spec_of([0.1, 0.1])
    pos = np.array([[[-1.0, 0.0], [1.0, 0.0]]])
    vel = np.array([[[1.0, -0.5], [0.0, 2.0]]])
    new_pos, new_vel = physics.integrate(pos, vel, np.zeros_like(pos), spec)
    np.testing.assert_allclose(new_vel, vel * 0.75, rtol=1e-12)
    np.testing.assert_allclose(new_pos, pos + vel * 0.75 * DT, rtol=1e-12)


def test_damping_in_env() -> None:
    env = make("cooperative_navigation_v1")
    env.reset(seed=0)
    pos = np.array([[0, 0], [2, 2], [-2, 2], [1, -2], [-2, -2], [2, -2]], float)
    vel = np.zeros_like(pos)
    vel[0] = [1.0, -0.5]
    place(env, pos, vel)
    env.step(noop(env))
    core = env.unwrapped.core
    np.testing.assert_allclose(core.vel[0, 0], [0.75, -0.375], rtol=1e-12)
    np.testing.assert_allclose(core.pos[0, 0], [0.075, -0.0375], rtol=1e-12)


def test_integration_order() -> None:
    """v <- 0.75 v; v += F/m dt; clip; p += v dt (the clip acts after the force)."""
    spec = spec_of([0.1], mass=[2.0], max_speed=[1.0])
    pos = np.zeros((1, 1, 2))
    vel = np.array([[[0.8, 0.0]]])
    force = np.array([[[6.0, 0.0]]])
    # 0.8 * 0.75 + 6 / 2 * 0.1 = 0.9 (below the limit); then 0.9 * 0.75 + 0.3 = 0.975.
    pos, vel = physics.integrate(pos, vel, force, spec)
    np.testing.assert_allclose(vel[0, 0], [0.9, 0.0], rtol=1e-12)
    np.testing.assert_allclose(pos[0, 0], [0.09, 0.0], rtol=1e-12)
    pos, vel = physics.integrate(pos, vel, force, spec)
    np.testing.assert_allclose(vel[0, 0], [0.975, 0.0], rtol=1e-12)
    # Once more: 0.975 * 0.75 + 0.3 = 1.03125 > 1, clipped to 1.0 before moving.
    pos, vel = physics.integrate(pos, vel, force, spec)
    np.testing.assert_allclose(vel[0, 0], [1.0, 0.0], rtol=1e-12)
    np.testing.assert_allclose(pos[0, 0], [0.09 + 0.0975 + 0.1, 0.0], rtol=1e-12)


@pytest.mark.parametrize(("entity", "limit"), [(0, 1.0), (3, 1.3)])  # predator, prey
def test_speed_clip_in_prey_predator(entity: int, limit: float) -> None:
    env = make("prey_predator_v1")
    env.reset(seed=0)
    core = env.unwrapped.core
    assert core.spec.roles[entity] == ("agent_0" if entity == 0 else "prey")
    pos = np.array([[-0.8, -0.8], [0.8, -0.8], [0.8, 0.8], [-0.8, 0.8], [0.0, 0.7], [0.0, -0.7]])
    vel = np.zeros_like(pos)
    vel[entity] = [3.0, 4.0]  # |v| = 5, 0.75 * 5 = 3.75: well above either limit
    place(env, pos, vel)
    env.step(noop(env))
    speed = np.linalg.norm(core.vel[0, entity])
    assert speed == pytest.approx(limit, rel=1e-12)
    if entity == 0:  # no force on a no-op predator: the direction is kept exactly
        # (far-away colliding entities still feel a soft force of order 1e-200)
        np.testing.assert_allclose(core.vel[0, 0], [0.6, 0.8], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(core.pos[0, 0], pos[0] + [0.06, 0.08], rtol=1e-12)


def test_speed_clip_only_above_the_limit() -> None:
    env = make("prey_predator_v1")
    env.reset(seed=0)
    core = env.unwrapped.core
    pos = np.array([[-0.8, -0.8], [0.8, -0.8], [0.8, 0.8], [-0.8, 0.8], [0.0, 0.7], [0.0, -0.7]])
    vel = np.zeros_like(pos)
    vel[0] = [1.2, 0.0]  # 0.9 after damping: under the predator's 1.0
    place(env, pos, vel)
    env.step(noop(env))
    np.testing.assert_allclose(core.vel[0, 0], [0.9, 0.0], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("task", ["cooperative_navigation_v1", "cooperative_push_v1"])
def test_no_speed_limit_for_agents(task: str) -> None:
    env = make(task)
    env.reset(seed=0)
    core = env.unwrapped.core
    pos = core.pos[0].copy()
    pos[0] = [50.0, 50.0]  # far from everything
    vel = np.zeros_like(pos)
    vel[0] = [40.0, 0.0]
    place(env, pos, vel)
    env.step(noop(env))
    np.testing.assert_allclose(core.vel[0, 0], [30.0, 0.0], rtol=1e-12)


def test_non_colliding_pairs_feel_nothing() -> None:
    spec = spec_of([0.15, 0.05, 0.15], collide=[True, False, True])
    pos = np.array([[[0.0, 0.0], [0.01, 0.0], [5.0, 0.0]]])  # 0 and 1 overlap deeply
    np.testing.assert_array_equal(physics.contact_forces(pos, spec), np.zeros_like(pos))


@pytest.mark.parametrize(
    ("task", "pos"),
    [
        # agent_0 sits on landmark 0 (no collision between agents and landmarks)
        (
            "cooperative_navigation_v1",
            [[0.5, 0.5], [2, 2], [-2, 2], [0.5, 0.5], [-2, -2], [2, -2]],
        ),
        # the ball sits on the target (the target never collides)
        ("cooperative_push_v1", [[-0.9, -0.9], [0.9, -0.9], [0.9, 0.9], [0.2, 0.1], [0.22, 0.1]]),
    ],
)
def test_non_colliding_pairs_in_env(task: str, pos: list[list[float]]) -> None:
    env = make(task)
    env.reset(seed=0)
    place(env, np.asarray(pos, float))
    env.step(noop(env))
    core = env.unwrapped.core
    np.testing.assert_array_equal(core.vel[0], 0.0)
    np.testing.assert_array_equal(core.pos[0], pos)


def test_immovable_obstacle() -> None:
    """A predator driven into an obstacle is pushed back; the obstacle stays where it is."""
    env = make("prey_predator_v1")
    env.reset(seed=0)
    core = env.unwrapped.core
    assert core.spec.roles[4:] == ("obstacle", "obstacle")
    obstacle = np.array([0.3, 0.0])
    pos = np.array([[0.3 - 0.2, 0.0], [0.8, -0.8], [0.8, 0.8], [-0.8, 0.8], obstacle, [-0.5, -0.5]])
    vel = np.zeros_like(pos)
    vel[0] = [1.0, 0.0]  # into the obstacle
    place(env, pos, vel)
    for _ in range(5):
        env.step({"agent_0": 2, "agent_1": 0, "agent_2": 0})  # keep pushing right
        np.testing.assert_array_equal(core.pos[0, 4], obstacle)
        np.testing.assert_array_equal(core.vel[0, 4:], 0.0)
    # d = 0.1, d_min = 0.275: the first step's contact force alone is 100 * 0.175 = 17.5.
    assert core.pos[0, 0, 0] < 0.3 - 0.2


@pytest.mark.parametrize("task", ["cooperative_navigation_v1", "prey_predator_v1"])
def test_fixed_entities_never_move(task: str) -> None:
    env = make(task, N=6, max_cycles=30)
    env.reset(seed=3)
    core = env.unwrapped.core
    fixed = ~core.spec.movable
    assert fixed.sum() == (6 if task == "cooperative_navigation_v1" else 3)
    start = core.pos[0, fixed].copy()
    rng = np.random.default_rng(0)
    while env.agents:
        env.step({a: int(rng.integers(0, 5)) for a in env.agents})
        np.testing.assert_array_equal(core.pos[0, fixed], start)


def test_push_target_never_moves_and_ball_is_pushed() -> None:
    env = make("cooperative_push_v1")
    env.reset(seed=0)
    core = env.unwrapped.core
    # agent_0 just left of the ball, pushing right; target far away.
    pos = np.array([[-0.15, 0.0], [0.9, -0.9], [0.9, 0.9], [0.0, 0.0], [-0.7, 0.7]])
    place(env, pos)
    for _ in range(5):
        env.step({"agent_0": 2, "agent_1": 0, "agent_2": 0})
    np.testing.assert_array_equal(core.pos[0, 4], pos[4])
    assert core.pos[0, 3, 0] > 0.0  # the ball moved right


DIRECTIONS = {0: (0, 0), 1: (-1, 0), 2: (1, 0), 3: (0, -1), 4: (0, 1)}


@pytest.mark.parametrize("action", sorted(DIRECTIONS))
def test_discrete_to_force(action: int) -> None:
    accel = np.array([5.0, 3.0])
    force = physics.discrete_to_force(np.array([[action, action]]), accel)
    np.testing.assert_array_equal(force[0], np.outer(accel, DIRECTIONS[action]))


@pytest.mark.parametrize(
    ("task", "accel"),
    [("cooperative_navigation_v1", 5.0), ("prey_predator_v1", 3.0), ("cooperative_push_v1", 5.0)],
)
@pytest.mark.parametrize("action", sorted(DIRECTIONS))
def test_discrete_action_in_env(task: str, accel: float, action: int) -> None:
    """From rest, one step of action k gives v = direction(k) * accel / m * dt."""
    env = make(task)
    env.reset(seed=0)
    core = env.unwrapped.core
    pos = core.pos[0].copy()
    pos[0] = [0.0, -40.0]  # far from everything, inside no other disc
    place(env, pos)
    actions = noop(env)
    actions["agent_0"] = action
    env.step(actions)
    expected = np.array(DIRECTIONS[action], float) * accel * DT
    np.testing.assert_allclose(core.vel[0, 0], expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(core.pos[0, 0], pos[0] + expected * DT, rtol=1e-12)


def test_continuous_to_force() -> None:
    a = np.array([[[0.9, 0.2, 0.7, 0.1, 0.4], [0.0, 1.0, 0.0, 0.0, 1.0]]])
    force = physics.continuous_to_force(a, np.array([5.0, 3.0]))
    # (a2 - a1, a4 - a3) * accel; a0 (no-op) is ignored.
    np.testing.assert_allclose(force[0], [[2.5, 1.5], [-3.0, 3.0]], rtol=1e-12)


@pytest.mark.parametrize(
    ("task", "accel"),
    [("cooperative_navigation_v1", 5.0), ("prey_predator_v1", 3.0), ("cooperative_push_v1", 5.0)],
)
def test_continuous_action_in_env(task: str, accel: float) -> None:
    env = make(task, continuous_actions=True)
    env.reset(seed=0)
    core = env.unwrapped.core
    pos = core.pos[0].copy()
    pos[0] = [0.0, -40.0]
    place(env, pos)
    actions = noop(env)
    actions["agent_0"] = np.array([1.0, 0.25, 0.75, 0.5, 0.0], np.float32)
    env.step(actions)
    expected = np.array([0.75 - 0.25, 0.0 - 0.5]) * accel * DT
    np.testing.assert_allclose(core.vel[0, 0], expected, rtol=1e-6)


def test_discrete_and_continuous_agree() -> None:
    """A one-hot continuous action moves an agent exactly like the discrete one."""
    for action in range(1, 5):
        envs = [make("cooperative_navigation_v1", continuous_actions=c) for c in (False, True)]
        for env in envs:
            env.reset(seed=4)
        one_hot = np.eye(5, dtype=np.float32)[action]
        envs[0].step(dict.fromkeys(envs[0].agents, action))
        envs[1].step(dict.fromkeys(envs[1].agents, one_hot))
        np.testing.assert_array_equal(envs[0].unwrapped.core.pos, envs[1].unwrapped.core.pos)


def test_pairwise_distance() -> None:
    pos = np.array([[[0.0, 0.0], [3.0, 4.0]], [[1.0, 1.0], [1.0, -1.0]]])
    delta, dist = physics.pairwise_distance(pos)
    np.testing.assert_array_equal(delta[0, 1, 0], [3.0, 4.0])
    np.testing.assert_array_equal(dist, [[[0, 5], [5, 0]], [[0, 2], [2, 0]]])


def test_step_is_batched() -> None:
    """A batch of two worlds steps exactly like each world alone."""
    rng = np.random.default_rng(0)
    spec = spec_of([0.15, 0.1, 0.2, 0.05], mass=[1, 2, 1, 1], max_speed=[1, np.inf, 2, 0.5])
    pos = rng.uniform(-0.3, 0.3, (2, 4, 2))
    vel = rng.normal(size=(2, 4, 2))
    force = rng.normal(size=(2, 4, 2))
    batch_pos, batch_vel = physics.step(pos, vel, force, spec)
    for b in range(2):
        one_pos, one_vel = physics.step(pos[b : b + 1], vel[b : b + 1], force[b : b + 1], spec)
        np.testing.assert_array_equal(batch_pos[b], one_pos[0])
        np.testing.assert_array_equal(batch_vel[b], one_vel[0])
