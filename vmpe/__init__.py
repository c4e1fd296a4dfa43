"""vmpe: the Visual Multi-Agent Particle Environment.

Three tasks of the paper "Semantic Tracklets" (Liu et al., IROS 2021) at any team size, rendered
to a shared top-down image, as PettingZoo envs (``parallel_env``, ``env``), Gymnasium envs (a
centralised view) and a batched vector env for training.
"""

from typing import Any

from pettingzoo.utils.deprecated_module import DeprecatedEnv

from vmpe import cooperative_navigation_v1, cooperative_push_v1, prey_predator_v1
from vmpe.gym_env import CentralisedEnv
from vmpe.registration import ENV_IDS, TASKS, register_all

__version__ = "0.1.0"


def vector_env(task: Any, num_envs: int, **task_kwargs: Any) -> Any:
    """A stable-baselines3 ``VecEnv`` over ``num_envs`` envs of ``task``, one slot per agent.

    Needs stable-baselines3 (the ``baselines`` extra); see :class:`vmpe.sb3_vec_env.VmpeVecEnv`.
    """
    from vmpe.sb3_vec_env import vector_env as _vector_env

    return _vector_env(task, num_envs, **task_kwargs)


register_all()

DEPRECATED: dict[str, str] = {
    "cooperative_navigation_v0": "cooperative_navigation_v1",
    "prey_predator_v0": "prey_predator_v1",
    "cooperative_push_v0": "cooperative_push_v1",
}
"""Task versions that were replaced, and what replaced them (their cards' version history says
what changed)."""


class _DeprecatedTask:
    """Stands for a replaced task version: making one of its envs raises PettingZoo's
    ``DeprecatedEnv``, naming the version to use (PettingZoo's convention)."""

    def __init__(self, old: str, new: str) -> None:
        self.__name__ = f"vmpe.{old}"
        message = (
            f"vmpe.{old} is now deprecated, use vmpe.{new} instead (its card's version history "
            f"says what changed: help(vmpe.{new}))"
        )

        def make(*args: Any, **kwargs: Any) -> Any:
            raise DeprecatedEnv(message)

        self.env = self.parallel_env = self.raw_env = make


def __getattr__(name: str) -> Any:
    if name in DEPRECATED:
        return _DeprecatedTask(name, DEPRECATED[name])
    raise AttributeError(f"module 'vmpe' has no attribute {name!r}")


__all__ = [
    "ENV_IDS",
    "TASKS",
    "CentralisedEnv",
    "__version__",
    "cooperative_navigation_v1",
    "cooperative_push_v1",
    "prey_predator_v1",
    "vector_env",
]
