"""How far the tracks that an agent observes are from the truth when detections are dropped.

Run: ``python benchmarks/dropout_tracking.py [--episodes 200] [--agents 3]``. For each drop rate
of the paper's robustness study (0, 10, 20, 40 %), navigation episodes with random actions go
through ``SemanticTrackletWrapper(env, drop_rate=r)`` (its default detector and tracker, seeded
per episode), and every frame each track, seen or not (an unseen track is what the agent
observes: its last position), is compared with the ground truth in ``infos``: agents by their
own colour, landmarks by the assignment of least total distance. Printed per rate:

- the fraction of real tracks seen in the frame;
- the mean and 99th-percentile distance in pixels between track and truth, for agents and for
  landmarks;
- the fraction of landmark tracks nearer to another landmark than to their own (a swap);
- how far an agent moves per step: what a track kept at its last position falls behind by, per
  missed frame.
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.optimize import linear_sum_assignment

from vmpe import cooperative_navigation_v1
from wrappers import SemanticTrackletWrapper

RATES = (0.0, 0.1, 0.2, 0.4)


def measure(rate: float, episodes: int, agents: int) -> dict[str, float]:
    """Track-to-truth distances over ``episodes`` random-action episodes at drop ``rate``."""
    env = SemanticTrackletWrapper(cooperative_navigation_v1.parallel_env(N=agents), drop_rate=rate)
    names = env.roles
    rng = np.random.default_rng(0)
    seen, agent_err, landmark_err, swaps, landmark_frames = [], [], [], 0, 0
    moves: list[float] = []
    for episode in range(episodes):
        _, infos = env.reset(seed=episode)
        last = None
        while True:
            truth = next(iter(infos.values()))["objects"]
            is_agent = np.array([r != "landmark" for r in truth["role"]])
            if last is not None:
                moves.extend(np.linalg.norm(truth["xy"][is_agent] - last, axis=1).tolist())
            last = truth["xy"][is_agent]
            tracks = env.tracks
            roles = [names[r] for r in tracks.role.tolist()]
            seen.append(tracks.seen.mean())
            for i, role in enumerate(truth["role"]):
                if role != "landmark":
                    agent_err.append(np.linalg.norm(tracks.xy[roles.index(role)] - truth["xy"][i]))
            mine = np.array([r == "landmark" for r in roles])
            true_xy = truth["xy"][~is_agent]
            cost = np.linalg.norm(tracks.xy[mine][:, None] - true_xy[None], axis=2)
            rows, cols = linear_sum_assignment(cost)
            landmark_err.extend(cost[rows, cols].tolist())
            swaps += int(np.sum(cost[rows, cols] > cost[rows].min(axis=1)))
            landmark_frames += len(rows)
            if not env.agents:
                break
            _, _, _, _, infos = env.step({a: int(rng.integers(5)) for a in env.agents})
    return {
        "seen": float(np.mean(seen)),
        "agent_mean": float(np.mean(agent_err)),
        "agent_p99": float(np.percentile(agent_err, 99)),
        "landmark_mean": float(np.mean(landmark_err)),
        "landmark_p99": float(np.percentile(landmark_err, 99)),
        "swapped": swaps / max(landmark_frames, 1),
        "move_mean": float(np.mean(moves)),
        "move_p99": float(np.percentile(moves, 99)),
    }


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--agents", type=int, default=3)
    args = parser.parse_args()
    print(
        f"navigation N={args.agents}, 84x84, {args.episodes} random-action episodes per rate; "
        "distances in pixels (one pixel is 1/84 of the view)"
    )
    print(
        "| drop rate | tracks seen | agent error, mean / p99 | landmark error, mean / p99 "
        "| landmark tracks swapped | agent step length, mean / p99 |"
    )
    print("|---:|---:|---:|---:|---:|---:|")
    for rate in RATES:
        m = measure(rate, args.episodes, args.agents)
        print(
            f"| {rate:.0%} | {m['seen']:.1%} | {m['agent_mean']:.2f} / {m['agent_p99']:.2f} "
            f"| {m['landmark_mean']:.2f} / {m['landmark_p99']:.2f} | {m['swapped']:.2%} "
            f"| {m['move_mean']:.2f} / {m['move_p99']:.2f} |"
        )


if __name__ == "__main__":
    main()
