"""``image="render"``: the engine's rendered frame, one short episode under ``xvfb-run`` (smoke
only: the engine's OpenGL renderer needs a display; scripts/setup_football.sh installs xvfb)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

CODE = """
import numpy as np
import football

env = football.parallel_env(image="render", render_resolution=(320, 180), max_cycles=3)
obs, infos = env.reset(seed=0)
first = obs["player_0"]
assert env.observation_space("player_0").contains(first), first.shape
assert first.std() > 5  # a picture, not a blank frame
while env.agents:
    obs, _, _, _, infos = env.step(dict.fromkeys(env.agents, 5))
assert infos["player_0"]["objects"]["xy"].shape == (7, 2)  # ground truth on the SMM grid
print("frame", first.shape, first.dtype)
"""


def test_one_rendered_episode_under_xvfb() -> None:
    # tests/conftest.py sets SDL's dummy video driver, under which the engine gets no GL context
    env = {k: v for k, v in os.environ.items() if k != "SDL_VIDEODRIVER"}
    result = subprocess.run(
        ["xvfb-run", "-a", sys.executable, "-c", CODE],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert "frame (180, 320, 3) uint8" in result.stdout
