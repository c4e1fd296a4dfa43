"""``python -m baselines.reproduce --tier smoke --engine rllib`` writes the SB3 engine's tables."""

from __future__ import annotations

import re
from pathlib import Path

from baselines_testing import run_cli

NUMBER = re.compile(r"[-+]?\d[\d,]*(\.\d+)?%?")
VERDICT = re.compile(r": (yes|no|holds|does NOT hold) \(")
"""The checks' verdicts, which follow the numbers."""


def layout(text: str, out: Path) -> str:
    """A report with its numbers, verdicts and output directory masked."""
    text = text.replace(str(out), "OUT").replace(" --engine rllib", "")
    return NUMBER.sub("#", VERDICT.sub(": VERDICT (", text))


def test_the_smoke_tier_on_rllib_writes_the_tables_of_the_sb3_engine(tmp_path: Path) -> None:
    reports = {}
    for engine in ("sb3", "rllib"):
        out = tmp_path / engine / "smoke"
        done = run_cli(
            "baselines.reproduce",
            "--tier",
            "smoke",
            "--engine",
            engine,
            "--out",
            str(out),
            timeout=600,
        )
        assert done.returncode == 0, done.stderr[-3000:]
        assert "8 runs, 0 finished, 8 to train" in done.stdout
        reports[engine] = layout((out / "results.md").read_text(), out)
        assert (out / "curves.png").stat().st_size > 0
    assert "--engine rllib" in (tmp_path / "rllib" / "smoke" / "results.md").read_text()
    assert reports["rllib"] == reports["sb3"]
