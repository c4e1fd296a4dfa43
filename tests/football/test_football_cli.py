"""``python -m baselines.train --task football_...`` at a tiny budget, in a subprocess: the run
writes the same records as a vmpe run, with the football reward convention (score difference)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

TINY = ["--ppo", "num_arenas=2", "--ppo", "n_steps=16", "--ppo", "minibatches=2"]
TINY += ["--ppo", "n_epochs=1", "--evaluations", "1", "--eval-episodes", "2", "--no-progress"]


def train(*args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "OMP_NUM_THREADS": "1"}
    return subprocess.run(
        [sys.executable, "-m", "baselines.train", *args, *TINY],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.parametrize(
    ("task", "agents", "rep", "arch", "name"),
    [
        ("football_3v1", 3, "tracklets", "gcn", "Tracklets+GCN"),
        ("football_pass_shoot", 2, "pixels", "cnn", "None+CNN"),
    ],
)
def test_train_cli_writes_the_records(
    tmp_path: Path, task: str, agents: int, rep: str, arch: str, name: str
) -> None:
    out = tmp_path / "run"
    done = train("--task", task, "--agents", str(agents), "--repr", rep, "--arch", arch,
                 "--timesteps", "200", "--out", str(out))  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert f"{name} on {task} N={agents}" in done.stdout
    results = json.loads((out / "results.json").read_text())
    assert results["task"] == task and results["agents"] == agents
    assert results["status"] == "done" and results["agent_steps"] >= 200
    assert results["reward_convention"].startswith("GFootball: ")
    row = results["evaluations"][-1]
    assert row["mean"] == row["team_mean"]  # the score difference, counted once
    assert -1.0 <= row["mean"] <= 1.0
    assert (out / "evaluations.csv").read_text().startswith("evaluation,")
    assert (out / "model.zip").exists()


def test_bad_football_arguments_are_clear_errors(tmp_path: Path) -> None:
    wrong_n = train("--task", "football_3v1", "--agents", "2", "--out", str(tmp_path / "a"))
    assert wrong_n.returncode == 2 and "allows --agents in (3,)" in wrong_n.stderr
    seg = train("--task", "football_3v1", "--repr", "segmentation", "--arch", "cnn",
                "--out", str(tmp_path / "b"))  # fmt: skip
    assert seg.returncode == 2 and "--repr in ('pixels', 'tracklets')" in seg.stderr
    assert "Traceback" not in wrong_n.stderr + seg.stderr
