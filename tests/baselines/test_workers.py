"""ShardedVecEnv: arenas in worker processes give the one-process env's steps bit for bit, a
training run does not depend on the number of workers, and errors say what went wrong."""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
from baselines_testing import TINY_CLI, run_cli, tiny_args

from baselines.checkpoints import load_model
from baselines.config import TrainArgs, available_cores, check_args
from baselines.envs import make_task_vec_env, make_vmpe_vec_env
from baselines.train import args_from_cli, main, run
from baselines.workers import ShardedVecEnv, WorkerError


def same(a: Any, b: Any) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    return np.array_equal(a, b)


@pytest.mark.parametrize(
    ("representation", "task"), [("tracklets", "prey_predator"), ("pixels", "navigation")]
)
def test_sharded_steps_equal_one_process_bit_for_bit(representation: str, task: str) -> None:
    kwargs = {"representation": representation, "N": 3, "drop_rate": 0.0}
    if representation == "tracklets":
        kwargs["drop_rate"] = 0.2  # each arena's dropping generator is seeded as in one process
    one = make_task_vec_env(task, 3, seed=7, **kwargs)
    sharded = make_task_vec_env(task, 3, seed=7, workers=2, **kwargs)
    try:
        assert isinstance(sharded, ShardedVecEnv) and sharded.arenas == [2, 1]
        assert (
            sharded.num_envs == one.num_envs and sharded.observation_space == one.observation_space
        )
        assert same(one.reset(), sharded.reset())
        gen = np.random.default_rng(0)
        terminal = 0
        for _ in range(30):  # past the first episode's end (25 steps)
            actions = gen.integers(0, 5, one.num_envs)
            a, b = one.step(actions), sharded.step(actions)
            assert same(a[0], b[0]) and np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])
            for info_a, info_b in zip(a[3], b[3], strict=True):
                assert info_a.keys() == info_b.keys()
                if "terminal_observation" in info_a:
                    terminal += 1
                    assert same(info_a["terminal_observation"], info_b["terminal_observation"])
        assert terminal == one.num_envs
        assert sharded.get_attr("render_mode") == one.get_attr("render_mode")
        assert sharded.env_is_wrapped(object, indices=[0, 8]) == [False, False]
    finally:
        one.close()
        sharded.close()


def test_a_run_is_the_same_with_two_workers(tmp_path: Path) -> None:
    one = run(tiny_args(tmp_path / "one", repr="tracklets", arch="gcn"))
    two = run(tiny_args(tmp_path / "two", repr="tracklets", arch="gcn", env_workers=2))
    assert one["final_metric"] == two["final_metric"]
    params = [load_model(tmp_path / r / "model.zip").policy.parameters() for r in ("one", "two")]
    assert all(torch.equal(a, b) for a, b in zip(*params, strict=True))


def test_a_worker_error_is_raised_as_itself_with_its_traceback_and_the_env_stays_usable() -> None:
    venv = make_task_vec_env("navigation", 2, seed=0, workers=2, representation="state", N=3)
    try:
        venv.reset()
        with pytest.raises(ValueError, match="action") as raised:
            venv.step(np.full(venv.num_envs, 9))
        assert isinstance(raised.value.__cause__, WorkerError)
        assert "ShardedVecEnv worker 0:" in str(raised.value.__cause__)
        venv.step(np.zeros(venv.num_envs, dtype=np.int64))
    finally:
        venv.close()
    broken = functools.partial(make_vmpe_vec_env, "navigation", representation="no-such")
    with pytest.raises(ValueError, match="unknown representation 'no-such'"):
        ShardedVecEnv(broken, 2, 2)


def test_bad_worker_counts_are_refused_with_what_is_allowed(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"workers must be an int in 1\.\.2"):
        make_task_vec_env("navigation", 2, workers=3, representation="state")
    with pytest.raises(TypeError, match="workers must be an int"):
        make_task_vec_env("navigation", 2, workers=1.5, representation="state")
    with pytest.raises(ValueError, match=r"--env-workers must be in 0\.\.2"):
        check_args(tiny_args(tmp_path, env_workers=3))
    assert tiny_args(tmp_path, env_workers=0).workers() == min(2, available_cores())
    with pytest.raises(ValueError, match="--num-env-runners"):
        check_args(tiny_args(tmp_path, env_workers=2, engine="rllib"))
    assert main(["--env-workers", "-1", "--timesteps", "100", "--out", str(tmp_path / "x")]) == 2


def test_the_command_line_uses_workers_and_the_api_one_process(tmp_path: Path) -> None:
    assert TrainArgs().env_workers == 1  # a script needs a main guard for workers
    assert args_from_cli(["--out", str(tmp_path)])[0].env_workers == 0  # one per core
    done = run_cli(
        "baselines.train",
        *TINY_CLI[:-3],
        "--no-progress",
        "--env-workers",
        "2",
        "--timesteps",
        "150",
        "--evaluations",
        "1",
        "--eval-episodes",
        "1",
        "--out",
        str(tmp_path / "cli"),
    )
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "cli" / "results.json").read_text())["agent_steps"] == 150
