"""Parameter-shared PPO baselines for vmpe and a reproduction of the paper's VMPE tables.

Command lines: ``python -m baselines.train`` (one run), ``python -m baselines.evaluate``
(a checkpoint's mean and std, a GIF with tracks), ``python -m baselines.reproduce`` (Table I
and II layouts, tiers ``smoke``, ``cpu``, ``large``) and ``python -m baselines.main_job``
(a few minutes of Tracklets+GCN, its curve and GIFs vs a random policy).

Modules: ``extractors`` (GCN, tracklet MLP, small CNN, vector MLP), ``representations``
(batched pixels, segmentation, tracklets over ``vmpe.vector_env``, and the ground-truth state
vectors as a reference), ``envs`` (construction, and the
generic PettingZoo path through SuperSuit), ``config`` (arguments and the shared PPO
hyperparameters), ``policies``, ``evaluation`` (protocol and reward convention),
``checkpoints``, ``results``, ``report``, ``paper`` (the paper's numbers), ``gif``.
"""

from baselines.config import BASELINES, REFERENCES, PPOConfig, TrainArgs
from baselines.envs import PixelObservation, make_pettingzoo_vec_env, make_vmpe_vec_env
from baselines.extractors import (
    GCNExtractor,
    GCNLayer,
    SmallCNN,
    TrackletMLPExtractor,
    VectorMLPExtractor,
)
from baselines.representations import (
    PixelsVecEnv,
    SegmentationVecEnv,
    StateVecEnv,
    TrackletVecEnv,
)

__all__ = [
    "BASELINES",
    "REFERENCES",
    "GCNExtractor",
    "GCNLayer",
    "PPOConfig",
    "PixelObservation",
    "PixelsVecEnv",
    "SegmentationVecEnv",
    "SmallCNN",
    "StateVecEnv",
    "TrackletMLPExtractor",
    "TrackletVecEnv",
    "TrainArgs",
    "VectorMLPExtractor",
    "make_pettingzoo_vec_env",
    "make_vmpe_vec_env",
]
