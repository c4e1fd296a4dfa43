"""Set-up of the RLlib engine's tests (run in ``.venv-rllib``: ``bash scripts/setup.sh --rllib``).

- Ray keeps to loopback (``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0``, read when Ray is imported):
  without it Ray swaps 127.0.0.1 for the machine's interface address.
- Ray's files stay in the session's temporary directory: ``HOME`` (Ray's auth token,
  ``~/.ray``, and RLlib's ``~/ray_results``) and ``RAY_TMPDIR`` (sessions, sockets, logs) point
  there before any Ray starts, so no test reads or leaves a token or a ``ray_current_cluster``
  file of the machine's.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "baselines"))  # baselines_testing


@pytest.fixture(scope="session", autouse=True)
def ray_home(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """HOME and RAY_TMPDIR in a temporary directory (short: Ray's socket paths must stay
    under 107 characters); Ray is shut down at the end."""
    home = tmp_path_factory.mktemp("ray")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("HOME", str(home))
        mp.setenv("RAY_TMPDIR", str(home))
        yield home
        import ray

        ray.shutdown()
