"""A GFootball task in a Python without gfootball (the main venv): a clear error naming the
set-up script, and ``baselines`` imports and runs vmpe tasks without it."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest
from baselines_testing import run_cli

from baselines.config import FOOTBALL_SETUP, FOOTBALL_TASKS, TASKS, TrainArgs, check_args

REPO = Path(__file__).resolve().parents[2]

no_gfootball = pytest.mark.skipif(
    importlib.util.find_spec("gfootball") is not None, reason="gfootball is installed here"
)


def test_football_tasks_are_in_the_one_table() -> None:
    assert {"football_3v1", "football_pass_shoot"} <= set(TASKS)
    assert TASKS["football_3v1"] == "academy_3_vs_1_with_keeper"
    assert TASKS["football_pass_shoot"] == "academy_pass_and_shoot_with_keeper"
    assert set(FOOTBALL_TASKS) <= set(TASKS)


@no_gfootball
def test_check_args_names_the_setup_script() -> None:
    with pytest.raises(ValueError, match=re.escape(FOOTBALL_SETUP)):
        check_args(TrainArgs(task="football_3v1", agents=3))


@no_gfootball
def test_train_cli_without_gfootball(tmp_path: Path) -> None:
    done = run_cli(
        "baselines.train", "--task", "football_3v1", "--out", str(tmp_path / "r"), "--no-progress"
    )
    assert done.returncode == 2
    assert FOOTBALL_SETUP in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "r").exists()


def test_baselines_imports_no_football() -> None:
    code = (
        "import sys, baselines.config, baselines.envs, baselines.train, baselines.evaluate;"
        "print(sorted(m for m in ('football', 'gfootball') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=REPO
    ).stdout.strip()
    assert out == "[]"


def test_football_tier_plan(tmp_path: Path) -> None:
    from baselines.tiers import TIERS, plan

    runs = plan(TIERS["football"], tmp_path)
    assert len(runs) == 2 * 2 * 3  # two cells, Tracklets+GCN and None+CNN, three seeds
    assert {(r.task, r.agents) for r in runs} == {("football_3v1", 3), ("football_pass_shoot", 2)}
    assert {r.baseline for r in runs} == {"Tracklets+GCN", "None+CNN"}
    done = run_cli("baselines.reproduce", "--tier", "football", "--plan", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert "football tier: 12 runs" in done.stdout and "no measured rate" in done.stdout


@no_gfootball
def test_football_tier_without_gfootball(tmp_path: Path) -> None:
    done = run_cli("baselines.reproduce", "--tier", "football", "--out", str(tmp_path))
    assert done.returncode == 2
    assert FOOTBALL_SETUP in done.stderr and "Traceback" not in done.stderr
