"""Run records: versions of everything, results JSON and the evaluations CSV."""

from __future__ import annotations

import csv
import json
import os
import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from typing import Any

PACKAGES = ("numpy", "torch", "stable-baselines3", "gymnasium", "pettingzoo", "supersuit", "vmpe")


def versions() -> dict[str, str]:
    """Python, the packages a result depends on, the git commit and the machine."""
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    out["commit"] = git_commit()
    out["machine"] = f"{platform.machine()} {platform.system()}, {os.cpu_count()} CPUs"
    out["processor"] = platform.processor() or platform.machine()
    return out


def git_commit() -> str:
    """The repository's HEAD commit (with ``-dirty`` if files changed), or ``unknown``."""
    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def write_json(path: str | Path, payload: dict[str, Any]) -> None:
    """Write ``payload`` as indented JSON, atomically (a reader never sees half a file)."""
    path = Path(path)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(payload, indent=2, sort_keys=False) + "\n")
    os.replace(tmp, path)


def read_json(path: str | Path) -> dict[str, Any]:
    """Read a JSON file written by :func:`write_json`."""
    return json.loads(Path(path).read_text())


def write_csv(path: str | Path, rows: list[dict[str, Any]]) -> None:
    """One row per evaluation, the columns of the first row."""
    path = Path(path)
    with path.open("w", newline="") as f:
        if not rows:
            return
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def command_line() -> str:
    """The command that started this process (``python -m baselines.X ...`` for our CLIs)."""
    argv = list(sys.argv)
    script = Path(argv[0]) if argv else Path()
    if script.suffix == ".py" and script.parent.name == "baselines":
        argv[0:1] = ["-m", f"baselines.{script.stem}"]
    return " ".join(["python", *argv])
