"""Tiny-budget PPO on GFootball through the baselines' generic PettingZoo path (as for mpe2):
Tracklets+GCN on the SMM image, and None+CNN on the same image with each agent's identity plane.

This checks the code, not the learning. ``baselines.train --task football_...`` goes through
``baselines.envs.make_football_vec_env`` (the same path; test_football_cli.py), whose arenas env
workers step as one process does (tested here).
"""

from __future__ import annotations

import numpy as np
import pytest
from football_testing import make

from baselines.config import PPOConfig, TrainArgs
from baselines.envs import PixelObservation, make_pettingzoo_vec_env, make_task_vec_env
from baselines.policies import make_model
from baselines.train import run
from wrappers import SemanticTrackletWrapper


def tracklets() -> SemanticTrackletWrapper:
    return SemanticTrackletWrapper(make(max_cycles=20), k=5)


def pixels() -> PixelObservation:
    return PixelObservation(make(max_cycles=20), image_source="observation", image_size=84)


@pytest.mark.parametrize(("arch", "make_env"), [("gcn", tracklets), ("cnn", pixels)])
def test_ppo_trains_a_few_steps(arch: str, make_env) -> None:
    venv = make_pettingzoo_vec_env(make_env, num_envs=1, seed=0)
    assert venv.num_envs == 3
    model = make_model(arch, venv, PPOConfig(n_steps=16, minibatches=2, n_epochs=1), seed=0)
    model.learn(total_timesteps=96)
    assert model.num_timesteps >= 96
    venv.close()


def test_env_workers_step_football_arenas_as_one_process_does() -> None:
    kwargs = {"representation": "tracklets", "N": 3}
    one = make_task_vec_env("football_3v1", 2, seed=5, **kwargs)
    sharded = make_task_vec_env("football_3v1", 2, seed=5, workers=2, **kwargs)
    try:
        a, b = one.reset(), sharded.reset()
        assert all(np.array_equal(a[key], b[key]) for key in a)
        gen = np.random.default_rng(0)
        for _ in range(30):
            actions = gen.integers(0, 19, one.num_envs)
            (oa, ra, da, _), (ob, rb, db, _) = one.step(actions), sharded.step(actions)
            assert all(np.array_equal(oa[key], ob[key]) for key in oa)
            assert np.array_equal(ra, rb) and np.array_equal(da, db)
    finally:
        one.close()
        sharded.close()


SAMPLED = ("evaluation", "train_episodes", "agent_steps", "mean", "std", "team_mean", "team_std")


def test_without_the_deterministic_pass_a_football_run_trains_and_samples_the_same(
    tmp_path,
) -> None:
    """The engines of the evaluation arenas share no random state with the training arenas or
    with the next evaluation's sampled pass: leaving the most likely actions out changes
    nothing else, bit for bit."""
    results = {}
    for deterministic in (True, False):
        args = TrainArgs(
            task="football_pass_shoot",
            agents=2,
            repr="tracklets",
            arch="gcn",
            timesteps=2 * 2 * 2 * 40,  # two rollouts of 2 arenas x 2 agents x 40 steps
            seed=2,
            out=str(tmp_path / str(deterministic)),
            evaluations=2,
            eval_episodes=2,
            eval_every_episodes=1,
            eval_deterministic=deterministic,
            progress=False,
            env_workers=1,
            ppo=PPOConfig(num_arenas=2, n_steps=40, minibatches=2, n_epochs=1),
        )
        results[deterministic] = run(args)
    both, one = results[True], results[False]
    # An evaluation when the first training episode ends, PPO updates after it, a final one.
    assert len(one["evaluations"]) == len(both["evaluations"]) >= 2
    for row, full in zip(one["evaluations"], both["evaluations"], strict=True):
        assert {k: row[k] for k in SAMPLED} == {k: full[k] for k in SAMPLED}
        assert "deterministic_mean" not in row and "deterministic_mean" in full
    assert one["final_metric"] == both["final_metric"]
    assert one["final_metric_deterministic"] is None
