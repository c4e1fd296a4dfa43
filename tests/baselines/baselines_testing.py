"""Helpers of the baselines tests: tiny PPO settings, tiny run arguments, CLI runner."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import torch

from baselines.config import PPOConfig, TrainArgs

torch.set_num_threads(1)

REPO = Path(__file__).resolve().parents[2]
TINY_PPO = PPOConfig(num_arenas=2, n_steps=25, minibatches=2, n_epochs=1)
"""One rollout = 2 arenas x 3 agents x 25 steps = 150 agent-steps."""
TINY_CLI = [
    "--ppo",
    "num_arenas=2",
    "--ppo",
    "n_steps=25",
    "--ppo",
    "minibatches=2",
    "--ppo",
    "n_epochs=1",
    "--env-workers",
    "1",
    "--no-progress",
]


def tiny_args(out: Path, **changes: object) -> TrainArgs:
    """Arguments of a run of two rollouts with two evaluations of two episodes."""
    base = {
        "timesteps": 300,
        "evaluations": 2,
        "eval_episodes": 2,
        "checkpoints": 2,
        "progress": False,
        "out": str(out),
        "ppo": TINY_PPO,
        "env_workers": 1,  # in-process: worker start-up would dominate a tiny run
    }
    base.update(changes)
    return TrainArgs(**base)  # type: ignore[arg-type]


def run_cli(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """Run ``python -m ...`` in the repository root and return the finished process."""
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "OMP_NUM_THREADS": "1"}
    return subprocess.run(
        [sys.executable, "-m", *args],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
