"""Parameter-shared PPO baselines for vmpe and a reproduction of the paper's VMPE tables.

Command lines: ``python -m baselines.train`` (one run), ``python -m baselines.evaluate``
(a checkpoint's mean and std, a GIF with tracks), ``python -m baselines.reproduce`` (Table I
and II layouts, tiers ``smoke``, ``cpu``, ``paper``, ``large``, ``football``) and
``python -m baselines.main_job`` (a few minutes of Tracklets+GCN, its curve and GIFs vs a random
policy).

Modules: ``networks`` (GCN, tracklet MLP, small CNN, vector MLP as plain torch modules),
``extractors`` (those as SB3 features extractors), ``representations``
(batched pixels, segmentation, tracklets over ``vmpe.vector_env``, and the ground-truth state
vectors as a reference), ``envs`` (construction, and the
generic PettingZoo path through SuperSuit), ``config`` (arguments and the shared PPO
hyperparameters), ``policies``, ``ppo`` (SB3's PPO update, each minibatch split over two
threads, for the GCN networks), ``evaluation`` (protocol and reward convention),
``checkpoints``, ``results``, ``report``, ``paper`` (the paper's numbers), ``gif``.

The names below load their module on first use, so that ``import baselines.config`` (plain data)
does not pull in torch, stable-baselines3 or SuperSuit.
"""

from __future__ import annotations

import importlib
from typing import Any

_HOMES = {
    "BASELINES": "config",
    "REFERENCES": "config",
    "PPOConfig": "config",
    "TrainArgs": "config",
    "PixelObservation": "envs",
    "make_football_vec_env": "envs",
    "make_pettingzoo_vec_env": "envs",
    "make_task_vec_env": "envs",
    "make_vmpe_vec_env": "envs",
    "GCNExtractor": "extractors",
    "GCNLayer": "networks",
    "SmallCNN": "extractors",
    "TrackletMLPExtractor": "extractors",
    "VectorMLPExtractor": "extractors",
    "PixelsVecEnv": "representations",
    "SegmentationVecEnv": "representations",
    "StateVecEnv": "representations",
    "TrackletVecEnv": "representations",
}
"""Each public name and the ``baselines`` module it lives in."""

__all__ = sorted(_HOMES)


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module 'baselines' has no attribute {name!r}")
    return getattr(importlib.import_module(f"baselines.{_HOMES[name]}"), name)


def __dir__() -> list[str]:
    return sorted({*globals(), *_HOMES})
