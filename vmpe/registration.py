"""Registry entries in PettingZoo and Gymnasium, made on ``import vmpe``."""

from __future__ import annotations

import gymnasium
import pettingzoo

ENV_IDS = {
    "vmpe/CooperativeNavigation-v0": "cooperative_navigation_v0",
    "vmpe/PreyPredator-v0": "prey_predator_v0",
    "vmpe/CooperativePush-v0": "cooperative_push_v0",
}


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
