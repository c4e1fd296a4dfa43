"""The main job (until the baselines land): random-policy rollouts written as GIF and PNG."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio


def test_demo_writes_a_gif_and_png_per_task(tmp_path: Path) -> None:
    subprocess.run(
        [sys.executable, "-m", "vmpe.demo", "--out", str(tmp_path), "--scale", "2"],
        check=True,
        capture_output=True,
        timeout=120,
    )
    for task in ("cooperative_navigation_v1", "prey_predator_v1", "cooperative_push_v1"):
        frames = iio.imread(tmp_path / f"{task}_N3.gif")
        assert frames.shape[0] == (51 if "push" in task else 26) and frames.shape[1:3] == (168, 168)
        assert iio.imread(tmp_path / f"{task}_N3.png").shape == (168, 168, 3)
