"""The lock that set-up and CI install from matches pyproject.toml (scripts/lock.py)."""

from __future__ import annotations

import re
import runpy
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
LOCK_SCRIPT = ROOT / "scripts" / "lock.py"


def locked_versions(lock: str = "requirements/lock.txt") -> dict[str, str]:
    """``{normalised name: version}`` of every pin in a lock file."""
    pins = re.findall(r"^([A-Za-z0-9_.\-]+)==(\S+)", (ROOT / lock).read_text(), re.M)
    return {re.sub(r"[-_.]+", "-", name).lower(): version for name, version in pins}


def test_the_lock_was_made_from_the_current_pyproject() -> None:
    result = subprocess.run(
        [sys.executable, str(LOCK_SCRIPT), "--check"], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr


def test_the_check_fails_when_a_dependency_changes(tmp_path: Path) -> None:
    lock = runpy.run_path(str(LOCK_SCRIPT))
    before = lock["inputs_digest"]()
    changed = tmp_path / "pyproject.toml"
    text = (ROOT / "pyproject.toml").read_text()
    changed.write_text(text.replace('"scipy>=1.10"', '"scipy>=1.11"'))
    assert changed.read_text() != text
    lock["inputs_digest"].__globals__["PYPROJECT"] = changed
    assert lock["inputs_digest"]() != before
    assert lock["check"]() == 1


def test_the_locks_cover_every_extra_and_only_rllibs_holds_ray() -> None:
    lock = runpy.run_path(str(LOCK_SCRIPT))
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    covered = {extra for spec in lock["LOCKS"].values() for extra in spec.extras}
    assert covered == set(project["optional-dependencies"])
    assert "rllib" not in lock["MAIN"].extras  # ray pins a gymnasium the main lock cannot have
    assert "ray" not in locked_versions() and "ray" in locked_versions(RLLIB_LOCK)


RLLIB_LOCK = "requirements/lock-rllib.txt"


def test_the_football_lock_is_the_main_lock_plus_gym() -> None:
    main, football = locked_versions(), locked_versions(FOOTBALL_LOCK)
    assert {name: football[name] for name in main} == main
    assert "gym" in football and "gym" not in main


FOOTBALL_LOCK = "requirements/lock-football.txt"


@pytest.mark.parametrize("name", ["main", "rllib", "football"])
def test_every_declared_requirement_is_pinned_within_its_range(name: str) -> None:
    spec = runpy.run_path(str(LOCK_SCRIPT))["LOCKS"][name]
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"]
    declared = [*project["dependencies"], *(r for extra in spec.extras for r in extras[extra])]
    pins = locked_versions(str(spec.path.relative_to(ROOT)))
    for line in declared:
        requirement = Requirement(line)
        name = re.sub(r"[-_.]+", "-", requirement.name).lower()
        assert name in pins, f"{name} is declared in pyproject.toml but not in the lock"
        assert requirement.specifier.contains(pins[name], prereleases=True), (line, pins[name])
