"""Refresh or check ``requirements/lock.txt``, the fully pinned set that set-up and CI install.

The lock is pip-tools' ``pip-compile`` over pyproject.toml's dependencies and its extras
``test``, ``baselines``, ``bench`` and ``human``, plus ``requirements/torch-cpu.in`` (torch's
CPU build). Its first line records a digest of those inputs, so a change to pyproject.toml's
dependencies without a refreshed lock is caught by ``--check`` (a test runs it).

Usage::

    python scripts/lock.py           # re-resolve today's releases and rewrite the lock
    python scripts/lock.py --check   # exit 1 if the inputs changed since the lock was made

The library's own requirements stay ranges; only set-up and CI are pinned.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import venv
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"
TORCH_IN = ROOT / "requirements" / "torch-cpu.in"
LOCK = ROOT / "requirements" / "lock.txt"
EXTRAS = ("test", "baselines", "bench", "human")
PIP_TOOLS = "pip-tools==7.7.0"
TOOLS_VENV = ROOT / "build" / "lock-tools"
DIGEST_PREFIX = "# inputs-sha256: "


def inputs_digest() -> str:
    """SHA-256 of what the lock is resolved from: the dependency tables and the torch pin."""
    project = tomllib.loads(PYPROJECT.read_text())["project"]
    inputs = {
        "requires-python": project.get("requires-python"),
        "dependencies": project.get("dependencies", []),
        "optional-dependencies": project.get("optional-dependencies", {}),
        "torch-cpu.in": [
            line.strip()
            for line in TORCH_IN.read_text().splitlines()
            if line.strip() and not line.startswith("#")
        ],
    }
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def recorded_digest() -> str | None:
    """The digest written in the lock's first line, if any."""
    if not LOCK.exists():
        return None
    first = LOCK.read_text().splitlines()[:1]
    if first and first[0].startswith(DIGEST_PREFIX):
        return first[0].removeprefix(DIGEST_PREFIX).strip()
    return None


def pip_compile() -> Path:
    """The ``pip-compile`` of a tool venv of its own (pip-tools never enters ``.venv``)."""
    exe = TOOLS_VENV / "bin" / "pip-compile"
    if not exe.exists():
        venv.create(TOOLS_VENV, with_pip=True)
        subprocess.run(
            [str(TOOLS_VENV / "bin" / "python"), "-m", "pip", "install", "--quiet", PIP_TOOLS],
            check=True,
        )
    return exe


def refresh() -> None:
    """Resolve the inputs against today's releases and rewrite the lock with their digest."""
    extras = [f"--extra={extra}" for extra in EXTRAS]
    subprocess.run(
        [
            str(pip_compile()),
            "--quiet",
            "--strip-extras",
            "--no-emit-index-url",
            "--no-emit-find-links",
            "--upgrade",
            "--allow-unsafe",  # pins pip and setuptools too
            *extras,
            f"--output-file={LOCK.relative_to(ROOT)}",
            "pyproject.toml",
            str(TORCH_IN.relative_to(ROOT)),
        ],
        check=True,
        cwd=ROOT,
    )
    body = LOCK.read_text()
    LOCK.write_text(f"{DIGEST_PREFIX}{inputs_digest()}\n{body}")
    print(f"wrote {LOCK.relative_to(ROOT)}")


def check() -> int:
    """0 if the lock was made from the current inputs, else 1 with what to run."""
    if recorded_digest() == inputs_digest():
        print(f"{LOCK.relative_to(ROOT)} is up to date with pyproject.toml")
        return 0
    print(
        f"{LOCK.relative_to(ROOT)} was not made from the current pyproject.toml dependencies "
        f"(or {TORCH_IN.relative_to(ROOT)}); refresh it: python scripts/lock.py",
        file=sys.stderr,
    )
    return 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only check the lock's digest")
    args = parser.parse_args()
    if args.check:
        return check()
    refresh()
    return 0


if __name__ == "__main__":
    sys.exit(main())
