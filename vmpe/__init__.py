"""vmpe: the Visual Multi-Agent Particle Environment.

Three tasks of the paper "Semantic Tracklets" (Liu et al., IROS 2021) at any team size, rendered
to a shared top-down image, as PettingZoo envs (``parallel_env``, ``env``), Gymnasium envs (a
centralised view) and a batched vector env for training.
"""

from vmpe import cooperative_navigation_v0, cooperative_push_v0, prey_predator_v0
from vmpe.gym_env import TASKS, CentralisedEnv
from vmpe.registration import ENV_IDS, register_all

__version__ = "0.1.0"

register_all()

__all__ = [
    "ENV_IDS",
    "TASKS",
    "CentralisedEnv",
    "__version__",
    "cooperative_navigation_v0",
    "cooperative_push_v0",
    "prey_predator_v0",
]
