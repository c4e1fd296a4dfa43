"""``baselines.config`` is plain data, and its tables are the ones every other module uses."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import vmpe
from baselines.config import (
    ARCHS,
    FOOTBALL_TASKS,
    PAIRS,
    REPRS,
    TASKS,
    VMPE_TASKS,
    TrainArgs,
    check_args,
    from_dict,
    to_dict,
)
from baselines.train import args_from_cli, build_parser

ROOT = Path(__file__).resolve().parents[2]


def test_importing_the_config_loads_no_torch_sb3_or_supersuit() -> None:
    code = (
        "import sys, baselines.config;"
        "print(sorted(m for m in ('stable_baselines3', 'supersuit', 'torch') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    ).stdout.strip()
    assert out == "[]"


def test_tables_are_derived_from_one_source() -> None:
    vmpe_part = {task: TASKS[task] for task in VMPE_TASKS}
    assert vmpe_part == {
        "navigation": "cooperative_navigation_v1",
        "prey_predator": "prey_predator_v1",
        "push": "cooperative_push_v1",
    }
    assert tuple(vmpe_part.values()) == vmpe.TASKS
    assert TASKS == {**vmpe_part, **{t: s for t, (s, _) in FOOTBALL_TASKS.items()}}
    assert REPRS == ("pixels", "segmentation", "tracklets", "state")
    assert ARCHS == ("cnn", "mlp", "gcn", "typed_gcn")
    assert {rep for rep, _ in PAIRS} == set(REPRS)
    actions = {a.dest: a for a in build_parser()._actions}
    assert tuple(actions["task"].choices) == tuple(TASKS)
    assert tuple(actions["repr"].choices) == REPRS
    assert tuple(actions["arch"].choices) == ARCHS


@pytest.mark.parametrize(
    ("rate", "error"), [(1.0, ValueError), (-0.1, ValueError), ("0.1", TypeError)]
)
def test_the_drop_rate_is_checked_by_the_one_function(rate: object, error: type) -> None:
    with pytest.raises(error, match=r"^--drop-rate must be a float in \[0, 1\)"):
        check_args(TrainArgs(drop_rate=rate))


def test_eval_every_episodes_overrides_the_spread_evaluations() -> None:
    spread = TrainArgs(timesteps=30_000, evaluations=5)
    assert spread.eval_every() == 96  # 13 rollouts of 2,400: 416 episodes, 5 evaluations: 3 x 32
    assert TrainArgs(timesteps=30_000, evaluations=5, eval_every_episodes=100).eval_every() == 100
    parsed = build_parser().parse_args(["--eval-every-episodes", "100"])
    assert parsed.eval_every_episodes == 100
    with pytest.raises(ValueError, match=r"^--eval-every-episodes must be >= 0 .*got -1"):
        check_args(TrainArgs(eval_every_episodes=-1))


def test_eval_deterministic_is_part_of_a_runs_identity_and_a_flag() -> None:
    both = TrainArgs()
    assert both.eval_deterministic is True
    assert TrainArgs(eval_deterministic=False).identity() != both.identity()
    assert TrainArgs(eval_deterministic=False).identity()["eval_deterministic"] is False
    assert args_from_cli([])[0].eval_deterministic is True
    assert args_from_cli(["--no-eval-deterministic"])[0].eval_deterministic is False


def test_max_cycles_sets_the_episode_length_of_a_run() -> None:
    args = TrainArgs(task="push", agents=6, repr="state", arch="mlp", max_cycles=100)
    assert args.episode_steps == 100 and TrainArgs(task="push").episode_steps == 50
    assert args.env_kwargs()["max_cycles"] == 100
    assert args.identity()["max_cycles"] == 100 != TrainArgs().identity()["max_cycles"]
    assert args_from_cli(["--task", "push", "--max-cycles", "100"])[0].max_cycles == 100
    assert "max_cycles" not in TrainArgs(task="football_3v1").env_kwargs()
    old_config = to_dict(TrainArgs(seed=4))
    del old_config["max_cycles"]  # config.json / results.json from before the field
    assert from_dict(old_config).identity() == TrainArgs(seed=4).identity()


@pytest.mark.parametrize(("task", "cycles"), [("push", 0), ("football_3v1", 100)])
def test_max_cycles_must_be_positive_and_for_a_vmpe_task(task: str, cycles: int) -> None:
    with pytest.raises(ValueError, match=r"^--max-cycles must be a positive number of steps"):
        check_args(TrainArgs(task=task, max_cycles=cycles))


def test_a_config_written_before_eval_deterministic_loads_with_both_passes() -> None:
    old_config = to_dict(TrainArgs(seed=4))
    del old_config["eval_deterministic"]  # config.json / results.json from before the field
    loaded = from_dict(old_config)
    assert loaded.eval_deterministic is True
    assert loaded.identity() == TrainArgs(seed=4).identity()
