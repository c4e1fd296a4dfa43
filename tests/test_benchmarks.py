"""Smoke runs of the benchmark scripts at tiny budgets: they must keep working (no timing here)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_throughput_benchmark_quick_run_prints_its_table() -> None:
    out = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "throughput.py"), "--quick"],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    ).stdout
    assert "| vmpe vector env navigation N=3, num_envs=256, pixels |" in out
    assert "mpe2 simple_spread_v3 N=3: step only (vectors)" in out
    assert "peak resident memory" in out
