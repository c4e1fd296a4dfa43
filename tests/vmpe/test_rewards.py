"""Team rewards on constructed states, against loop-based references and literal values."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from vmpe_testing import TASKS, make, noop, place

from vmpe.physics import pairwise_distance


def norm(a: np.ndarray, b: np.ndarray) -> float:
    return math.hypot(*(np.asarray(a, float) - np.asarray(b, float)))


def navigation_reference(pos: np.ndarray, n: int, agent_radius: float = 0.15) -> float:
    """-(sum over landmarks of the distance to the nearest agent) - colliding agent pairs."""
    agents, landmarks = pos[:n], pos[n:]
    cover = sum(min(norm(a, lm) for a in agents) for lm in landmarks)
    pairs = sum(
        norm(agents[i], agents[j]) < 2 * agent_radius
        for i, j in itertools.combinations(range(n), 2)
    )
    return -cover - pairs


def prey_predator_reference(pos: np.ndarray, n: int) -> float:
    """+10 per touching (predator, prey) - 0.1 sum of nearest-prey distances - predator pairs."""
    predators, prey = pos[:n], pos[n : n + n // 3]
    catches = sum(norm(p, q) < 0.075 + 0.05 for p in predators for q in prey)
    chase = sum(min(norm(p, q) for q in prey) for p in predators)
    pairs = sum(
        norm(predators[i], predators[j]) < 0.15 for i, j in itertools.combinations(range(n), 2)
    )
    return 10.0 * catches - 0.1 * chase - pairs


def push_reference(pos: np.ndarray, n: int, agent_radius: float) -> float:
    """-2 d(ball, target) - 0.1 min_i d(agent_i, ball) + 0.1 (agents touching the ball)."""
    agents, ball, target = pos[:n], pos[n], pos[n + 1]
    touching = sum(norm(a, ball) < agent_radius + 0.1 for a in agents)
    return -2.0 * norm(ball, target) - 0.1 * min(norm(a, ball) for a in agents) + 0.1 * touching


REFERENCES = {
    "cooperative_navigation_v0": lambda pos, n: navigation_reference(pos, n),
    "prey_predator_v0": prey_predator_reference,
    "cooperative_push_v0": lambda pos, n: push_reference(pos, n, 0.06 if n <= 3 else 0.04),
}

# (task, N, positions, literal expected reward worked out by hand)
CASES = [
    pytest.param(
        "cooperative_navigation_v0",
        3,
        # agents A0 (0, .5), A1 (2, .3), A2 (.1, .6); landmarks (0, 0), (2, 0), (0, 2).
        # Nearest: 0.5 (A0), 0.3 (A1), |A2 - (0, 2)| = sqrt(1.97); A0-A2 at 0.141 < 0.3 collide.
        [[0, 0.5], [2, 0.3], [0.1, 0.6], [0, 0], [2, 0], [0, 2]],
        -(0.5 + 0.3 + math.sqrt(1.97)) - 1,
        id="navigation-collision",
    ),
    pytest.param(
        "cooperative_navigation_v0",
        3,
        # every agent on a landmark, far apart: the best possible reward, 0
        [[1, 1], [-1, 1], [0, -1], [1, 1], [-1, 1], [0, -1]],
        0.0,
        id="navigation-covered",
    ),
    pytest.param(
        "cooperative_navigation_v0",
        6,
        # all agents in one spot: 15 colliding pairs; landmarks at distance 1, 1, 1, 2, 2, 2.
        [[0, 0]] * 6 + [[1, 0], [0, 1], [-1, 0], [2, 0], [0, 2], [-2, 0]],
        -9.0 - 15,
        id="navigation-pile",
    ),
    pytest.param(
        "prey_predator_v0",
        3,
        # predators (0.1, 0) touching the prey at (0, 0); (1, 0) and (0, -1) far; obstacles far.
        [[0.1, 0], [1, 0], [0, -1], [0, 0], [0.8, 0.8], [-0.8, 0.8]],
        10.0 - 0.1 * (0.1 + 1 + 1),
        id="prey-predator-catch",
    ),
    pytest.param(
        "prey_predator_v0",
        6,
        # prey P0 (0, 0), P1 (1, 0). A0 (.1, 0), A1 (0, -.1) touch P0, A2 (1, .12) touches P1:
        # 3 catches. A0-A1 at 0.141 < 0.15 and A3-A4 at 0.1 collide: 2 pairs.
        [
            [0.1, 0],
            [0, -0.1],
            [1, 0.12],
            [-1, -1],
            [-1, -1.1],
            [0.5, 0.5],
            [0, 0],
            [1, 0],
            [1.2, 1.2],
            [-1.2, 1.2],
            [1.2, -1.2],
        ],
        30.0 - 0.1 * (0.1 + 0.1 + 0.12 + math.sqrt(2) + math.sqrt(2.21) + math.sqrt(0.5)) - 2,
        id="prey-predator-six",
    ),
    pytest.param(
        "cooperative_push_v0",
        3,
        # ball (0, 0), target (.5, 0); A0 at 0.15 and A1 at 0.12 touch (< 0.16); A2 far.
        [[0.15, 0], [0, -0.12], [-0.5, -0.5], [0, 0], [0.5, 0]],
        -2 * 0.5 - 0.1 * 0.12 + 0.1 * 2,
        id="push-touching",
    ),
    pytest.param(
        "cooperative_push_v0",
        6,
        # agents radius 0.04: touching below 0.14. A0 at 0.13 touches, A1 at 0.145 does not.
        [
            *([0.13, 0], [0, 0.145], [0.9, 0.9], [-0.9, 0.9], [0.9, -0.9], [-0.9, -0.9]),
            *([0.0, 0.0], [0.0, -0.6]),  # ball, target
        ],
        -2 * 0.6 - 0.1 * 0.13 + 0.1 * 1,
        id="push-six",
    ),
]


@pytest.mark.parametrize(("task", "n", "pos", "expected"), CASES)
def test_reward_of_constructed_state(task: str, n: int, pos: list, expected: float) -> None:
    env = make(task, N=n)
    env.reset(seed=0)
    pos_arr = np.asarray(pos, float)
    place(env, pos_arr)
    core = env.unwrapped.core
    _, dist = pairwise_distance(core.pos)
    reward = core.scenario.reward(core.pos, dist)
    assert reward.shape == (1,)
    assert reward[0] == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert REFERENCES[task](pos_arr, n) == pytest.approx(expected, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize(("task", "n", "pos", "expected"), CASES)
def test_reward_of_a_real_step(task: str, n: int, pos: list, expected: float) -> None:
    """Zero velocity, no-op actions: the step's reward is the reward of the state after it."""
    env = make(task, N=n)
    env.reset(seed=0)
    place(env, np.asarray(pos, float))
    _, rewards, *_ = env.step(noop(env))
    after = env.unwrapped.core.pos[0]
    assert set(rewards) == set(env.possible_agents)
    assert len(set(rewards.values())) == 1, "every agent gets the identical team reward"
    reward = rewards["agent_0"]
    assert isinstance(reward, float)
    assert reward == pytest.approx(REFERENCES[task](after, n), rel=1e-9, abs=1e-9)
    moved = np.abs(after - np.asarray(pos, float)).max()
    if moved < 1e-9:  # nothing touched, nothing scripted moved: the literal value holds
        assert reward == pytest.approx(expected, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("n", [3, 6])
def test_reward_matches_reference_along_rollouts(task: str, n: int) -> None:
    env = make(task, N=n, max_cycles=40)
    env.reset(seed=11)
    rng = np.random.default_rng(1)
    while env.agents:
        _, rewards, *_ = env.step({a: int(rng.integers(0, 5)) for a in env.agents})
        values = set(rewards.values())
        assert len(values) == 1
        expected = REFERENCES[task](env.unwrapped.core.pos[0], n)
        assert values.pop() == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_prey_predator_catch_counts_per_pair() -> None:
    """Two predators on one prey score two contacts (+20), not one."""
    env = make("prey_predator_v0")
    env.reset(seed=0)
    pos = np.array([[0.1, 0], [-0.1, 0], [0, -1], [0, 0], [0.8, 0.8], [-0.8, 0.8]], float)
    place(env, pos)
    core = env.unwrapped.core
    _, dist = pairwise_distance(core.pos)
    # A0-A1 at 0.2: no predator collision.
    expected = 20.0 - 0.1 * (0.1 + 0.1 + 1.0)
    assert core.scenario.reward(core.pos, dist)[0] == pytest.approx(expected, rel=1e-12)


def test_navigation_landmarks_do_not_collide_with_agents() -> None:
    """An agent on a landmark is not a collision: only agent pairs are penalised."""
    env = make("cooperative_navigation_v0", N=1)
    env.reset(seed=0)
    place(env, np.array([[0.3, 0.3], [0.3, 0.3]]))
    core = env.unwrapped.core
    _, dist = pairwise_distance(core.pos)
    assert core.scenario.reward(core.pos, dist)[0] == 0.0


def test_reward_is_batched() -> None:
    """``Scenario.reward`` maps a batch of states to a batch of rewards."""
    env = make("cooperative_push_v0")
    env.reset(seed=0)
    scenario = env.unwrapped.core.scenario
    states = np.array([CASES[5].values[2], [[0.9, 0.9], [0.9, -0.9], [-0.9, 0.9], [0, 0], [0, 1]]])
    _, dist = pairwise_distance(states.astype(float))
    rewards = scenario.reward(states.astype(float), dist)
    assert rewards.shape == (2,)
    assert rewards[0] == pytest.approx(CASES[5].values[3], rel=1e-12)
    expected = -2.0 - 0.1 * math.sqrt(1.62)
    assert rewards[1] == pytest.approx(expected, rel=1e-12)
