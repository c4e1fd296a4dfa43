"""Refresh or check the locks, the fully pinned sets that set-up and CI install.

- ``requirements/lock.txt`` (``.venv``): pip-tools' ``pip-compile`` over pyproject.toml's
  dependencies and its extras ``test``, ``baselines``, ``bench`` and ``human``, plus
  ``requirements/torch-cpu.in`` (torch's CPU build).
- ``requirements/lock-rllib.txt`` (``.venv-rllib``, ``bash scripts/setup.sh --rllib``): the same
  with the extras ``test``, ``baselines`` and ``rllib``. Ray pins a gymnasium older than the
  main lock's, so the RLlib engine cannot share the main venv.
- ``requirements/lock-football.txt`` (``.venv-football``, ``bash scripts/setup_football.sh``):
  the main lock's extras plus ``football``, constrained to the main lock's versions, so the
  football venv is the main one plus gym (gfootball itself comes from a wheel the script builds).

Each lock's first line records a digest of its own inputs (the extras it is made from, not the
others), so a change to pyproject.toml's dependencies without a refreshed lock is caught by
``--check`` (a test runs it).

Usage::

    python scripts/lock.py                # re-resolve today's releases and rewrite every lock
    python scripts/lock.py --only rllib   # rewrite one lock (main, rllib or football)
    python scripts/lock.py --check        # exit 1 if the inputs changed since a lock was made

The library's own requirements stay ranges; only set-up and CI are pinned.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import venv
from dataclasses import dataclass
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"
TORCH_IN = ROOT / "requirements" / "torch-cpu.in"
PIP_TOOLS = "pip-tools==7.7.0"
TOOLS_VENV = ROOT / "build" / "lock-tools"
DIGEST_PREFIX = "# inputs-sha256: "


@dataclass(frozen=True)
class Lock:
    """One lock: its file, the extras of pyproject.toml it is resolved from, and the locks whose
    versions it keeps (``constraints``)."""

    name: str
    path: Path
    extras: tuple[str, ...]
    constraints: tuple[Path, ...] = ()


MAIN = Lock("main", ROOT / "requirements" / "lock.txt", ("test", "baselines", "bench", "human"))
RLLIB = Lock("rllib", ROOT / "requirements" / "lock-rllib.txt", ("test", "baselines", "rllib"))
FOOTBALL = Lock(
    "football",
    ROOT / "requirements" / "lock-football.txt",
    (*MAIN.extras, "football"),
    constraints=(MAIN.path,),
)
# In refresh order: the football lock is resolved against the main lock as it is then.
LOCKS = {lock.name: lock for lock in (MAIN, FOOTBALL, RLLIB)}


def inputs_digest(lock: Lock = MAIN) -> str:
    """SHA-256 of what ``lock`` is resolved from: the dependencies, its extras' tables, the
    torch pin and its constraint locks (another lock's extras do not change it)."""
    project = tomllib.loads(PYPROJECT.read_text())["project"]
    optional = project.get("optional-dependencies", {})
    inputs = {
        "requires-python": project.get("requires-python"),
        "dependencies": project.get("dependencies", []),
        "optional-dependencies": {k: v for k, v in optional.items() if k in lock.extras},
        "torch-cpu.in": [
            line.strip()
            for line in TORCH_IN.read_text().splitlines()
            if line.strip() and not line.startswith("#")
        ],
    }
    if lock.constraints:  # absent otherwise, so that adding the key left older digests valid
        inputs["constraints"] = [path.read_text() for path in lock.constraints]
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()


def recorded_digest(lock: Lock = MAIN) -> str | None:
    """The digest written in the first line of ``lock``, if any."""
    if not lock.path.exists():
        return None
    first = lock.path.read_text().splitlines()[:1]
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


def refresh(lock: Lock = MAIN) -> None:
    """Resolve the inputs against today's releases and rewrite ``lock`` with their digest."""
    extras = [f"--extra={extra}" for extra in lock.extras]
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
            *(f"--constraint={path.relative_to(ROOT)}" for path in lock.constraints),
            f"--output-file={lock.path.relative_to(ROOT)}",
            "pyproject.toml",
            str(TORCH_IN.relative_to(ROOT)),
        ],
        check=True,
        cwd=ROOT,
    )
    body = lock.path.read_text()
    lock.path.write_text(f"{DIGEST_PREFIX}{inputs_digest(lock)}\n{body}")
    print(f"wrote {lock.path.relative_to(ROOT)}")


def check(locks: tuple[Lock, ...] = tuple(LOCKS.values())) -> int:
    """0 if every lock was made from the current inputs, else 1 with what to run."""
    status = 0
    for lock in locks:
        path = lock.path.relative_to(ROOT)
        if recorded_digest(lock) == inputs_digest(lock):
            print(f"{path} is up to date with pyproject.toml")
            continue
        print(
            f"{path} was not made from the current pyproject.toml dependencies (extras "
            f"{', '.join(lock.extras)}) or {TORCH_IN.relative_to(ROOT)}; refresh it: "
            f"python scripts/lock.py --only {lock.name}",
            file=sys.stderr,
        )
        status = 1
    return status


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only check the locks' digests")
    parser.add_argument(
        "--only", choices=tuple(LOCKS), default=None, help="refresh or check this lock only"
    )
    args = parser.parse_args()
    locks = (LOCKS[args.only],) if args.only else tuple(LOCKS.values())
    if args.check:
        return check(locks)
    for lock in locks:
        refresh(lock)
    return 0


if __name__ == "__main__":
    sys.exit(main())
