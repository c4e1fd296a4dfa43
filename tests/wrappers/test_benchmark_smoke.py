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


def test_dropout_tracking_benchmark_measures_what_dropping_costs() -> None:
    out = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "dropout_tracking.py"), "--episodes", "4"],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
        cwd=ROOT,
    ).stdout
    rows = [line.split("|")[1:-1] for line in out.splitlines() if line.startswith("| ")][1:]
    assert [r[0].strip() for r in rows] == ["0%", "10%", "20%", "40%"]
    seen = [float(r[1].strip().rstrip("%")) for r in rows]
    agent_error = [float(r[2].split("/")[0]) for r in rows]
    landmark_error = [float(r[3].split("/")[0]) for r in rows]
    assert seen[0] > 95.0 and 50.0 < seen[3] < 75.0, out
    assert agent_error[3] > agent_error[0], out  # stale agent tracks lag behind
    assert abs(landmark_error[3] - landmark_error[0]) < 0.1, out  # static: kept exactly
