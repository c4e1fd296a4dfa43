"""The table of vmpe's tasks, and their registry entries in PettingZoo and Gymnasium (made on
``import vmpe``)."""

from __future__ import annotations

import gymnasium
import pettingzoo

TASK_TABLE: tuple[tuple[str, str, str], ...] = (
    # (task module, registry id, short name)
    ("cooperative_navigation_v1", "vmpe/CooperativeNavigation-v1", "navigation"),
    ("prey_predator_v1", "vmpe/PreyPredator-v1", "prey_predator"),
    ("cooperative_push_v1", "vmpe/CooperativePush-v1", "push"),
)
"""Every task once: its module in ``vmpe``, its id in both registries, and its short name (the
``--task`` of ``baselines``). Every other list of tasks is derived from it."""

TASKS: tuple[str, ...] = tuple(module for module, _, _ in TASK_TABLE)
"""The task modules' names."""

ENV_IDS: dict[str, str] = {env_id: module for module, env_id, _ in TASK_TABLE}
"""Registry id -> task module."""

SHORT_NAMES: dict[str, str] = {short: module for module, _, short in TASK_TABLE}
"""Short name -> task module."""


def register_all() -> None:
    """Register every task once in both registries (PettingZoo's parallel and AEC ones)."""
    for env_id, module in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id, entry_point="vmpe.gym_env:CentralisedEnv", kwargs={"task": module}
            )
        if env_id not in pettingzoo.parallel_registry:
            pettingzoo.register("parallel", env_id, entry_point=f"vmpe.{module}:parallel_env")
        if env_id not in pettingzoo.aec_registry:
            pettingzoo.register("aec", env_id, entry_point=f"vmpe.{module}:env")
