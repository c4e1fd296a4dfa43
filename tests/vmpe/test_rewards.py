"""Team rewards on constructed states, against loop-based references and literal values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from vmpe_testing import TASKS, make, noop, place

from vmpe.physics import pairwise_distance


def norm(a: np.ndarray, b: np.ndarray) -> float:
    return math.hypot(*(np.asarray(a, float) - np.asarray(b, float)))


def touching(a: np.ndarray, b: np.ndarray, threshold: float) -> bool:
    """PIC's ``is_collision``: centres closer than the sum of the sizes."""
    return norm(a, b) < threshold


def pic_shared_reward(per_agent: list[float]) -> float:
    """PIC's ``MultiAgentEnv.step`` with ``shared_reward``: every agent gets the sum."""
    return float(sum(per_agent))


def navigation_reference(pos: np.ndarray, n: int, agent_radius: float = 0.15) -> float:
    """PIC's ``simple_spread_n3.py`` (agent 0 carries the vectorised team reward, the others 0;
    collisions ``(dist < th).sum() - N``) or, at N = 6, ``simple_spread_n6.py`` (MPE's
    per-agent reward; its loop over agents includes the agent itself), then the shared sum."""
    agents, landmarks = pos[:n], pos[n:]
    cover = sum(min(norm(a, lm) for a in agents) for lm in landmarks)
    th = 2 * agent_radius
    if n == 6:
        per_agent = [
            -cover - sum(touching(other, agent, th) for other in agents) for agent in agents
        ]
    else:
        ordered = sum(touching(a, b, th) for a in agents for b in agents) - n
        per_agent = [-cover - ordered] + [0.0] * (n - 1)
    return pic_shared_reward(per_agent)


def prey_predator_reference(pos: np.ndarray, n: int) -> float:
    """PIC's ``simple_tag_n3.py`` / ``_n6.py`` adversary reward: ``-0.1 *`` each predator's
    distance to its nearest prey, ``+10`` per touching (prey, predator) pair; no term for
    predators touching each other. (At N = 3 every predator computes it; at N = 6 agent 0 does
    and the shared sum hands it to all: the same value either way.)"""
    predators, prey = pos[:n], pos[n : n + n // 3]
    chase = sum(min(norm(p, q) for q in prey) for p in predators)
    catches = sum(touching(q, p, 0.075 + 0.05) for q in prey for p in predators)
    team = -0.1 * chase + 10.0 * catches
    return team if n == 3 else pic_shared_reward([team] + [0.0] * (n - 1))


def push_reference(pos: np.ndarray, n: int, agent_radius: float) -> float:
    """PIC's ``simple_coop_push_n3.py`` / ``_n6.py``: agent 0 carries ``-2 d(ball, target)
    - 0.1 min_i d(agent_i, ball) + 0.1`` per agent touching the ball; the shared sum."""
    agents, ball, target = pos[:n], pos[n], pos[n + 1]
    team = -2.0 * norm(ball, target)
    team -= 0.1 * min(norm(a, ball) for a in agents)
    team += 0.1 * sum(touching(ball, a, agent_radius + 0.1) for a in agents)
    return pic_shared_reward([team] + [0.0] * (n - 1))


REFERENCES = {
    "cooperative_navigation_v1": lambda pos, n: navigation_reference(pos, n),
    "prey_predator_v1": prey_predator_reference,
    "cooperative_push_v1": lambda pos, n: push_reference(pos, n, 0.06 if n <= 3 else 0.04),
}

# (task, N, positions, literal expected reward worked out by hand)
CASES = [
    pytest.param(
        "cooperative_navigation_v1",
        3,
        # agents A0 (0, .5), A1 (2, .3), A2 (.1, .6); landmarks (0, 0), (2, 0), (0, 2).
        # Nearest: 0.5 (A0), 0.3 (A1), |A2 - (0, 2)| = sqrt(1.97); A0-A2 at 0.141 < 0.3 collide,
        # which PIC counts twice (both ordered pairs).
        [[0, 0.5], [2, 0.3], [0.1, 0.6], [0, 0], [2, 0], [0, 2]],
        -(0.5 + 0.3 + math.sqrt(1.97)) - 2,
        id="navigation-collision",
    ),
    pytest.param(
        "cooperative_navigation_v1",
        3,
        # every agent on a landmark, far apart: the best possible reward, 0
        [[1, 1], [-1, 1], [0, -1], [1, 1], [-1, 1], [0, -1]],
        0.0,
        id="navigation-covered",
    ),
    pytest.param(
        "cooperative_navigation_v1",
        6,
        # all agents in one spot; landmarks at distance 1, 1, 1, 2, 2, 2 (cover 9). PIC's N = 6
        # form: each agent gets -9 minus the 6 agents it touches (itself too), summed: 6 * -15.
        [[0, 0]] * 6 + [[1, 0], [0, 1], [-1, 0], [2, 0], [0, 2], [-2, 0]],
        -90.0,
        id="navigation-pile",
    ),
    pytest.param(
        "prey_predator_v1",
        3,
        # predators (0.1, 0) touching the prey at (0, 0); (1, 0) and (0, -1) far; obstacles far.
        [[0.1, 0], [1, 0], [0, -1], [0, 0], [0.8, 0.8], [-0.8, 0.8]],
        10.0 - 0.1 * (0.1 + 1 + 1),
        id="prey-predator-catch",
    ),
    pytest.param(
        "prey_predator_v1",
        6,
        # prey P0 (0, 0), P1 (1, 0). A0 (.1, 0), A1 (0, -.1) touch P0, A2 (1, .12) touches P1:
        # 3 catches. A0-A1 at 0.141 < 0.15 and A3-A4 at 0.1 touch, which costs nothing.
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
        30.0 - 0.1 * (0.1 + 0.1 + 0.12 + math.sqrt(2) + math.sqrt(2.21) + math.sqrt(0.5)),
        id="prey-predator-six",
    ),
    pytest.param(
        "cooperative_push_v1",
        3,
        # ball (0, 0), target (.5, 0); A0 at 0.15 and A1 at 0.12 touch (< 0.16); A2 far.
        [[0.15, 0], [0, -0.12], [-0.5, -0.5], [0, 0], [0.5, 0]],
        -2 * 0.5 - 0.1 * 0.12 + 0.1 * 2,
        id="push-touching",
    ),
    pytest.param(
        "cooperative_push_v1",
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
def test_reward_matches_pic_along_random_rollouts(task: str, n: int) -> None:
    """Every step of random episodes: vmpe's team reward is PIC's shared reward."""
    rng = np.random.default_rng(1)
    collided = 0
    for seed in range(4):
        env = make(task, N=n)
        env.reset(seed=11 + seed)
        while env.agents:
            _, rewards, *_ = env.step({a: int(rng.integers(0, 5)) for a in env.agents})
            values = set(rewards.values())
            assert len(values) == 1
            pos = env.unwrapped.core.pos[0]
            expected = REFERENCES[task](pos, n)
            assert values.pop() == pytest.approx(expected, rel=1e-9, abs=1e-9)
            gaps = np.linalg.norm(pos[:n, None] - pos[None, :n], axis=-1) + 9 * np.eye(n)
            collided += bool((gaps < 2 * env.unwrapped.core.spec.radius[0]).any())
    if task == "cooperative_navigation_v1" and n == 6:
        assert collided, "the rollouts should exercise the collision term"


def test_prey_predator_catch_counts_per_pair() -> None:
    """Two predators on one prey score two contacts (+20), not one; they touch each other
    (0.1 apart) at no cost."""
    env = make("prey_predator_v1")
    env.reset(seed=0)
    pos = np.array([[0.05, 0], [-0.05, 0], [0, -1], [0, 0], [0.8, 0.8], [-0.8, 0.8]], float)
    place(env, pos)
    core = env.unwrapped.core
    _, dist = pairwise_distance(core.pos)
    expected = 20.0 - 0.1 * (0.05 + 0.05 + 1.0)
    assert core.scenario.reward(core.pos, dist)[0] == pytest.approx(expected, rel=1e-12)


def test_navigation_landmarks_do_not_collide_with_agents() -> None:
    """An agent on a landmark is not a collision: only agent pairs are penalised."""
    env = make("cooperative_navigation_v1", N=1)
    env.reset(seed=0)
    place(env, np.array([[0.3, 0.3], [0.3, 0.3]]))
    core = env.unwrapped.core
    _, dist = pairwise_distance(core.pos)
    assert core.scenario.reward(core.pos, dist)[0] == 0.0


def test_reward_is_batched() -> None:
    """``Scenario.reward`` maps a batch of states to a batch of rewards."""
    env = make("cooperative_push_v1")
    env.reset(seed=0)
    scenario = env.unwrapped.core.scenario
    states = np.array([CASES[5].values[2], [[0.9, 0.9], [0.9, -0.9], [-0.9, 0.9], [0, 0], [0, 1]]])
    _, dist = pairwise_distance(states.astype(float))
    rewards = scenario.reward(states.astype(float), dist)
    assert rewards.shape == (2,)
    assert rewards[0] == pytest.approx(CASES[5].values[3], rel=1e-12)
    expected = -2.0 - 0.1 * math.sqrt(1.62)
    assert rewards[1] == pytest.approx(expected, rel=1e-12)
