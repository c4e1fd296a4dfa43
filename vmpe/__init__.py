"""vmpe: the Visual Multi-Agent Particle Environment.

Three tasks of the paper "Semantic Tracklets" (Liu et al., IROS 2021) at any team size, rendered
to a shared top-down image, as PettingZoo envs (``parallel_env``, ``env``), Gymnasium envs (a
centralised view) and a batched vector env for training.
"""

from typing import Any

from vmpe import cooperative_navigation_v0, cooperative_push_v0, prey_predator_v0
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

__all__ = [
    "ENV_IDS",
    "TASKS",
    "CentralisedEnv",
    "__version__",
    "cooperative_navigation_v0",
    "cooperative_push_v0",
    "prey_predator_v0",
    "vector_env",
]
