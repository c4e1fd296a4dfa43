"""Shared fixture: one tiny trained run per session."""

from __future__ import annotations

from pathlib import Path

import pytest
from baselines_testing import tiny_args


@pytest.fixture(scope="session")
def trained_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny Tracklets+GCN run on navigation N=3 (in-process), its directory."""
    from baselines.train import run

    out = tmp_path_factory.mktemp("runs") / "gcn"
    run(tiny_args(out))
    return out
