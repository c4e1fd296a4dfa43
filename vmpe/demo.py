"""Random-policy rollouts of every task, written as GIFs and PNG frames.

    python -m vmpe.demo --out runs/demo

For each task it writes ``<task>_N<N>.gif`` (one episode) and ``<task>_N<N>.png`` (its first
frame), upscaled with nearest-neighbour so single pixels stay visible, and prints the episode's
team return.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import imageio.v3 as iio
import numpy as np

import vmpe


def upscale(frame: np.ndarray, factor: int) -> np.ndarray:
    """Nearest-neighbour upscaling, so the agent's view is shown pixel for pixel."""
    return cv2.resize(frame, None, fx=factor, fy=factor, interpolation=cv2.INTER_NEAREST)


def rollout(task: str, n: int, seed: int, image_size: int) -> tuple[list[np.ndarray], float]:
    """One episode with uniformly random actions; returns its frames and its team return."""
    env = getattr(vmpe, task).parallel_env(N=n, image_size=image_size)
    observations, _ = env.reset(seed=seed)
    for i, agent in enumerate(env.possible_agents):
        env.action_space(agent).seed(seed + i)
    frames, team_return = [observations["agent_0"]], 0.0
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        observations, rewards, _, _, _ = env.step(actions)
        team_return += rewards["agent_0"]
        if observations:
            frames.append(observations["agent_0"])
    env.close()
    return frames, team_return


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Random-policy rollouts of every vmpe task.")
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output folder")
    parser.add_argument("--agents", type=int, nargs="+", default=[3], help="team sizes N")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--image-size", type=int, default=84)
    parser.add_argument("--scale", type=int, default=4, help="upscaling of the written images")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for task in vmpe.TASKS:
        for n in args.agents:
            if task == "prey_predator_v1" and n % 3:
                continue
            frames, team_return = rollout(task, n, args.seed, args.image_size)
            big = [upscale(f, args.scale) for f in frames]
            stem = args.out / f"{task}_N{n}"
            iio.imwrite(stem.with_suffix(".png"), big[0])
            iio.imwrite(stem.with_suffix(".gif"), np.stack(big), duration=100, loop=0)
            print(
                f"{task} N={n}: {len(frames) - 1} steps, team return {team_return:.1f}, "
                f"wrote {stem}.gif and .png"
            )


if __name__ == "__main__":
    main()
