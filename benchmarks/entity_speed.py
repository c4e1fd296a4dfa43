"""The fastest per-step move of any entity, in pixels, per task and team size (random actions).

    python benchmarks/entity_speed.py [--episodes 100]

What the tracker's default distance gate (``wrappers.tracker.DEFAULT_MAX_DISTANCE``) is
measured against: the largest displacement of any entity's ground-truth pixel centre between
two consecutive frames, at vmpe's default 84 px image.
"""

from __future__ import annotations

import argparse

import numpy as np

import vmpe


def fastest_step(task: str, n: int, episodes: int) -> float:
    """Largest per-step displacement (px) of any entity over ``episodes`` random episodes."""
    env = getattr(vmpe, task).parallel_env(N=n, obs_type="state")
    rng = np.random.default_rng(0)
    fastest = 0.0
    for episode in range(episodes):
        _, infos = env.reset(seed=episode)
        before = infos["agent_0"]["objects"]["xy"]
        while env.agents:
            _, _, _, _, infos = env.step({a: int(rng.integers(5)) for a in env.agents})
            now = infos["agent_0"]["objects"]["xy"]
            fastest = max(fastest, float(np.linalg.norm(now - before, axis=1).max()))
            before = now
    return fastest


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--episodes", type=int, default=100)
    args = parser.parse_args()
    print("| task | N = 3 | N = 6 |")
    print("|---|---:|---:|")
    for task in vmpe.TASKS:
        cells = [f"{fastest_step(task, n, args.episodes):.2f} px" for n in (3, 6)]
        print(f"| {task} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
