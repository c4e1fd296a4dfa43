"""A GIF of one episode of a policy, with the tracks drawn over the frames (tracklets runs): of a
vmpe representation env (:func:`record_gif`) or of any PettingZoo ParallelEnv, e.g. GFootball's
(:func:`record_parallel_gif`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv
from stable_baselines3.common.vec_env import VecEnv

from baselines.evaluation import ActFn
from baselines.representations import TrackletVecEnv
from wrappers import SemanticTrackletWrapper, draw_tracks, draw_wrapper, save_gif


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


def _batch(observations: dict[str, Any], agents: list[str]) -> Any:
    """The agents' observations as one batch, like the vector env's slots of one arena."""
    first = observations[agents[0]]
    if isinstance(first, dict):
        return {key: np.stack([observations[a][key] for a in agents]) for key in first}
    return np.stack([observations[a] for a in agents])


def record_parallel_gif(
    act: ActFn, env: ParallelEnv, path: str | Path, seed: int, agent: int = 0, scale: int = 2
) -> Path:
    """Play one episode of a PettingZoo ParallelEnv (e.g. ``baselines.envs.make_football_env``)
    into a GIF; ``act`` gets the agents' observations batched in ``possible_agents`` order.

    A ``SemanticTrackletWrapper`` env shows its tracks, their trails and agent ``agent``'s graph
    (``wrappers.draw_wrapper``); any other env its shared image (``env.unwrapped.state()``),
    upscaled.
    """
    agents = list(env.possible_agents)
    observations, _ = env.reset(seed=seed)

    def frame() -> np.ndarray:
        if isinstance(env, SemanticTrackletWrapper):
            return draw_wrapper(env, agents[agent], scale=scale)
        return draw_tracks(np.asarray(env.unwrapped.state()), [], scale=scale)

    frames = [frame()]
    while env.agents:
        actions = act(_batch(observations, agents))
        observations, _, terminations, truncations, _ = env.step(
            dict(zip(agents, actions, strict=True))
        )
        frames.append(frame())
        if any(terminations.values()) or any(truncations.values()):
            break
    env.close()
    return save_gif(path, frames, fps=10.0)
