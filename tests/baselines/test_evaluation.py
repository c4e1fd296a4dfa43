"""The evaluation protocol: sampled and most-likely actions, reproducible, apart from training,
and every task's own episode length."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from baselines_testing import TINY_PPO
from gymnasium import spaces

from baselines.config import EPISODE_STEPS
from baselines.envs import make_vmpe_vec_env
from baselines.evaluation import (
    EpisodeArenas,
    action_stream,
    evaluate_policy,
    final_metric,
    random_act,
    sampling_seed,
    team_returns,
)
from baselines.policies import make_model
from vmpe import cooperative_navigation_v1


def test_records_hold_both_evaluations(trained_run: Path) -> None:
    results = json.loads((trained_run / "results.json").read_text())
    assert "sampled" in results["eval_policy"] and "deterministic" in results["eval_policy"]
    for row in results["evaluations"]:
        for key in ("mean", "std", "team_mean", "team_std"):
            assert np.isfinite(row[key]) and np.isfinite(row[f"deterministic_{key}"])
    det = [e["deterministic_mean"] for e in results["evaluations"]]
    assert results["final_metric_deterministic"] == pytest.approx(np.mean(det))


@pytest.fixture(scope="module")
def model_and_env():
    venv = make_vmpe_vec_env("navigation", 4, representation="state", N=3)
    model = make_model("mlp", venv, TINY_PPO, seed=0, tensorboard_log=None, device="cpu")
    return model, venv


def test_sampled_evaluation_is_reproducible_and_leaves_training_rng_alone(
    model_and_env: tuple,
) -> None:
    model, venv = model_and_env
    torch.manual_seed(123)
    before = torch.get_rng_state()
    a = evaluate_policy(model, venv, 3, seed=50)
    assert torch.equal(torch.get_rng_state(), before), "evaluation moved training's stream"
    b = evaluate_policy(model, venv, 3, seed=50)
    np.testing.assert_array_equal(a["team"], b["team"])
    np.testing.assert_array_equal(a["deterministic_team"], b["deterministic_team"])
    assert a["mean"] == pytest.approx(3 * a["team"].mean())


def test_without_the_deterministic_pass_the_sampled_one_is_the_same(model_and_env: tuple) -> None:
    model, venv = model_and_env
    both = evaluate_policy(model, venv, 3, seed=50)
    torch.manual_seed(7)
    before = torch.get_rng_state()
    sampled = evaluate_policy(model, venv, 3, seed=50, deterministic=False)
    assert torch.equal(torch.get_rng_state(), before)
    assert set(sampled) == {"mean", "std", "team_mean", "team_std", "team"}
    np.testing.assert_array_equal(sampled["team"], both["team"])
    assert {k: sampled[k] for k in ("mean", "std")} == {k: both[k] for k in ("mean", "std")}


def test_sampled_actions_differ_from_the_most_likely(model_and_env: tuple) -> None:
    model, venv = model_and_env
    venv.seed(0)
    obs = venv.reset()
    with sampling_seed(0):
        sampled = np.stack([model.predict(obs, deterministic=False)[0] for _ in range(5)])
    likeliest = model.predict(obs, deterministic=True)[0]
    assert (sampled != likeliest).any()
    assert (sampled == likeliest).all(axis=0).mean() < 1


@pytest.mark.parametrize("task", ["navigation", "prey_predator", "push"])
def test_evaluation_episodes_are_the_tasks_own_length(task: str) -> None:
    venv = make_vmpe_vec_env(task, 2, representation="state", N=3)
    steps = 0

    def act(obs: np.ndarray) -> np.ndarray:
        nonlocal steps
        steps += 1
        return np.zeros(len(obs), dtype=np.int64)

    team_returns(act, venv, 3, seed=0)
    assert steps == EPISODE_STEPS[task] == (50 if task == "push" else 25)


def test_random_push_leaves_room_to_learn() -> None:
    """At push's 50 steps a random team scores far below what pushing the ball earns (the
    scripted pusher of scripts/push_scripted_policy.py: about -226 against -367)."""
    venv = make_vmpe_vec_env("push", 8, representation="state", N=3)
    team = team_returns(random_act(venv.num_envs, 5, 0), venv, 3, seed=0)
    assert 3 * team.mean() < -250


def test_random_actions_draw_apart_from_every_arena() -> None:
    """The random policy's generator (``evaluate --random-baseline``, the main job) is not one
    of the arenas' (arena j: ``seed + j``), so its actions are not the numbers that placed an
    arena's entities; the same seed gives the same actions."""
    actions = np.random.default_rng(action_stream(7)).bit_generator.random_raw(16)
    for j in range(200):
        arena = np.random.default_rng(7 + j).bit_generator.random_raw(16)
        assert not np.isin(actions, arena).any(), j
    again = random_act(6, 5, action_stream(7))
    once = random_act(6, 5, action_stream(7))
    assert [again(None).tolist() for _ in range(3)] == [once(None).tolist() for _ in range(3)]


class _UnevenEpisodes:
    """A stand-in VecEnv of 3 arenas x 2 slots whose episodes end after 2, 4 and 3 steps (as
    GFootball's do, when the engine says), then restart; each slot gets reward 1 a step."""

    num_envs = 6
    lengths = np.array([2, 4, 3])

    def seed(self, seed: int) -> None:
        pass

    def reset(self) -> np.ndarray:
        self.t = np.zeros(3, np.int64)
        return np.zeros((6, 1))

    def step(self, actions: np.ndarray) -> tuple:
        self.t += 1
        done = self.t >= self.lengths
        self.t[done] = 0
        return np.zeros((6, 1)), np.ones(6, np.float32), np.repeat(done, 2), [{}] * 6


def test_team_returns_count_each_arenas_first_episode() -> None:
    team = team_returns(lambda obs: np.zeros(len(obs)), _UnevenEpisodes(), 2, seed=0)
    assert team.tolist() == [2.0, 4.0, 3.0]


def test_final_metric_is_the_last_ten_mean_or_the_best_evaluation() -> None:
    rows = [{"mean": float(m)} for m in (5, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 0)]
    assert final_metric(rows) == np.mean([2, 3, 4, 5, 6, 7, 8, 9, 10, 0])  # the VMPE protocol
    assert final_metric(rows, best=True) == 10.0  # GFootball's: the best policy's average
    assert np.isnan(final_metric([], best=True))


class _UnevenParallelEnv:
    """A ParallelEnv-shaped double: its episode lasts ``length`` steps, reward 1 per step."""

    def __init__(self, length: int) -> None:
        self.possible_agents = ["a", "b"]
        self.length, self.steps = length, 0

    def observation_space(self, agent: str) -> spaces.Box:
        return spaces.Box(0, 1, (1,))

    def action_space(self, agent: str) -> spaces.Discrete:
        return spaces.Discrete(2)

    def reset(self, seed: int | None = None) -> tuple[dict, dict]:
        self.t = 0
        return {a: np.zeros(1) for a in self.possible_agents}, {}

    def step(self, actions: dict) -> tuple:
        self.t, self.steps = self.t + 1, self.steps + 1
        end = dict.fromkeys(self.possible_agents, self.t >= self.length)
        obs = {a: np.zeros(1) for a in self.possible_agents}
        return obs, dict.fromkeys(self.possible_agents, 1.0), end, end, {}

    def close(self) -> None:
        pass


def test_episode_arenas_step_each_episode_only_while_it_runs() -> None:
    lengths = iter([2, 5, 3])
    arenas = EpisodeArenas(lambda: _UnevenParallelEnv(next(lengths)), 3)
    assert arenas.num_envs == 6 and arenas.action_space == spaces.Discrete(2)
    slots = []
    team = team_returns(lambda obs: slots.append(len(obs)) or np.zeros(len(obs)), arenas, 2, 0)
    assert team.tolist() == [2.0, 5.0, 3.0]
    assert [env.steps for env in arenas.envs] == [2, 5, 3]  # no step after an episode's end
    assert slots == [6, 6, 4, 2, 2]  # the policy sees the live arenas' slots only


def test_episode_arenas_match_the_vector_env_on_fixed_length_episodes() -> None:
    venv = make_vmpe_vec_env("navigation", 3, representation="state", N=3)
    arenas = EpisodeArenas(lambda: cooperative_navigation_v1.parallel_env(N=3), 3)
    vector = team_returns(random_act(9, 5, seed=1), venv, 3, seed=50)
    separate = team_returns(random_act(9, 5, seed=1), arenas, 3, seed=50)
    np.testing.assert_allclose(separate, vector, rtol=1e-5)
