"""The evaluation protocol: sampled and most-likely actions, reproducible, apart from training,
and every task's own episode length."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from baselines_testing import TINY_PPO

from baselines.config import EPISODE_STEPS
from baselines.envs import make_vmpe_vec_env
from baselines.evaluation import (
    evaluate_policy,
    final_metric,
    random_act,
    sampling_seed,
    team_returns,
)
from baselines.policies import make_model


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
