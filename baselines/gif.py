"""A GIF of one episode of a policy, with the tracks drawn over the frames (tracklets runs)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from baselines.evaluation import ActFn
from baselines.representations import TrackletVecEnv
from wrappers import draw_tracks, save_gif


def _frame(venv: VecEnv, agent: int, scale: int) -> np.ndarray:
    image = venv.get_images()[0]  # arena 0's image
    if isinstance(venv, TrackletVecEnv) and venv.tracks[0] is not None:
        neighbours = [int(j) for j in venv.neighbours[0, agent] if j >= 0]
        return draw_tracks(
            image,
            venv.trails[0],
            seen=venv.tracks[0].seen,
            ego=int(venv.ego_tracks[0, agent]),
            neighbours=neighbours,
            scale=scale,
        )
    return draw_tracks(image, [], scale=scale)


def record_gif(
    act: ActFn, venv: VecEnv, path: str | Path, seed: int, agent: int = 0, scale: int = 4
) -> Path:
    """Play one episode in arena 0 of ``venv`` (a one-arena representation env) into a GIF.

    For tracklet envs each frame shows the tracks, their trails and agent ``agent``'s graph
    (``wrappers.draw_tracks``); other representations show the plain frames, upscaled.
    """
    if not hasattr(venv, "num_arenas"):
        raise TypeError("record_gif: venv must be a baselines representation over vmpe.vector_env")
    venv.seed(seed)
    obs = venv.reset()
    frames = [_frame(venv, agent, scale)]
    while True:
        obs, _, dones, _ = venv.step(act(obs))
        if dones.any():
            break  # the env has reset itself; the last frame is the terminal one
        frames.append(_frame(venv, agent, scale))
    return save_gif(path, frames, fps=10.0)
