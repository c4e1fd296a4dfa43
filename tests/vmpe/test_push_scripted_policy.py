"""Push is solvable: a scripted pusher (scripts/push_scripted_policy.py) moves the ball to the
target and beats random actions on the same episodes (a few episodes; no timing asserted)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_a_scripted_pusher_beats_random_on_push() -> None:
    out = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "push_scripted_policy.py"), "--episodes", "20"],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
        cwd=ROOT,
    ).stdout
    rows = {
        cells[0]: cells[1:]
        for cells in ([c.strip() for c in line.split("|")[1:-1]] for line in out.splitlines()[3:])
    }
    scripted, random = (float(rows[p][0].split(" ± ")[0]) for p in ("scripted", "random"))
    start, end = (float(v) for v in rows["scripted"][1].split(" -> "))
    assert scripted > random + 5.0, out
    assert end < start - 0.2, out  # the ball gets closer to the target
