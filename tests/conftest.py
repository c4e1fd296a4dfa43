"""Shared test set-up.

- pygame must find SDL's dummy drivers (no display, no sound card).
- A skip fails the run unless its reason is on ``ALLOWED_SKIP_REASONS``: a test must never skip
  in silence because a declared dependency is missing or was renamed.
- ``tests/rllib`` (the RLlib engine) runs in the venv of the extra ``rllib`` (``.venv-rllib``,
  ``bash scripts/setup.sh --rllib``; ``.ci/run`` runs it there after the main suite). The main
  venv cannot hold Ray (it pins an older gymnasium), so there the folder is not collected at
  all, rather than skipped: ``.venv-rllib/bin/python -m pytest tests/rllib`` runs it, and a
  ``.venv-rllib`` without Ray collects nothing, which pytest fails (exit 5).
- ``tests/football`` (the GFootball adapter, ``football/``) likewise runs only in a venv with
  gfootball (``.venv-football``, ``bash scripts/setup_football.sh``; ``.ci/run`` runs it there):
  ``.venv-football/bin/python -m pytest tests/football``.
"""

from __future__ import annotations

import importlib.util
import os

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

collect_ignore = [] if importlib.util.find_spec("ray") else ["rllib"]
if not importlib.util.find_spec("gfootball"):
    collect_ignore.append("football")
"""Paths pytest leaves out: ``rllib`` in a venv without Ray, ``football`` in a venv without
gfootball (see the module docstring)."""

ALLOWED_SKIP_REASONS = ("needs a GPU",)
"""A skip is allowed only when its reason contains one of these."""

_unexplained_skips: list[str] = []


def _note_skip(report: pytest.CollectReport | pytest.TestReport) -> None:
    if not report.skipped or hasattr(report, "wasxfail"):
        return
    longrepr = report.longrepr
    reason = longrepr[2] if isinstance(longrepr, tuple) else str(longrepr)
    if not any(allowed in reason for allowed in ALLOWED_SKIP_REASONS):
        _unexplained_skips.append(f"{report.nodeid}: {reason}")


def pytest_runtest_logreport(report: pytest.TestReport) -> None:
    _note_skip(report)


def pytest_collectreport(report: pytest.CollectReport) -> None:
    _note_skip(report)


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    if _unexplained_skips:
        terminalreporter.section("skips without an allowed reason", red=True)
        for line in _unexplained_skips:
            terminalreporter.line(line)
        terminalreporter.line(f"allowed reasons: {ALLOWED_SKIP_REASONS}")


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    is_worker = hasattr(session.config, "workerinput")  # pytest-xdist reports to the controller
    if _unexplained_skips and not is_worker and exitstatus == pytest.ExitCode.OK:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
