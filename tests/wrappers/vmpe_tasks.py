"""The vmpe tasks as the wrappers tests see them: through the documented contract only."""

from __future__ import annotations

import importlib
from typing import Any

TASKS = ("cooperative_navigation_v1", "prey_predator_v1", "cooperative_push_v1")


def make_task(task: str, **kwargs: Any) -> Any:
    """``vmpe.<task>.parallel_env(**kwargs)``."""
    return importlib.import_module(f"vmpe.{task}").parallel_env(**kwargs)
