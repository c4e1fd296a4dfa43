"""The tracklet benchmark must keep running (tiny budget; no timing asserted)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_tracklet_benchmark_prints_its_figures() -> None:
    out = subprocess.run(
        [
            sys.executable,
            str(ROOT / "benchmarks" / "tracklets.py"),
            "--repeats",
            "1",
            "--frames",
            "20",
            "--steps",
            "30",
        ],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
        cwd=ROOT,
    ).stdout
    assert "us/frame: detect" in out and "total" in out
    assert out.count("steps/s: raw") == 3
