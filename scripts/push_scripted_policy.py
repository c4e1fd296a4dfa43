"""How much better than random can a team do on cooperative push in one episode (50 steps)?

Run: ``.venv/bin/python scripts/push_scripted_policy.py [--episodes 100] [--agents 3]
[--drop-rate 0.1] [--unseen keep|blank] [--latest-frame-only] [--max-cycles 100] [--k 7]``.

``scripted``: a hand-written policy that sees the true positions. Each agent heads for the point
just behind the ball (on the far side from the target), going around the ball when it is on the
wrong side, and pushes towards the target once it is there. ``tracklets``: the same pusher, each
agent reading its own, the ball's and the target's positions from its semantic-tracklet
observation (as ``baselines`` trains on: ``make_env``, the ``k`` and ``history`` of
``PPOConfig``, or the ``k`` of ``--k``, on the rendered image), mapped back to the world by the
camera; it shows whether the tracklets hold what the task needs. Each position comes from the
newest frame of the node's history that shows the object: the latest frame, except under
``--unseen blank``, where a frame whose detection was dropped is zeros and an older frame is read
(``--latest-frame-only`` reads the latest frame alone: an agent that finds itself, the ball or
the target missing there stays still). ``--drop-rate``, ``--unseen`` and ``--k`` are the tracklet
wrapper's options (Table II's study uses the first two); these options change only the
``tracklets`` row. The two pushers and a uniformly random policy play the same episodes
(``reset(seed=e)`` for ``e`` in ``0 .. episodes - 1``). Printed: the episode reward in the
paper's convention (the team reward summed over the episode's steps and over the N agents),
mean and std over episodes, and the ball's distance to the target at the start and at the end.
"""

from __future__ import annotations

import argparse

import numpy as np

from baselines.config import EPISODE_STEPS, PPOConfig
from baselines.evaluation import paper_reward
from vmpe import cooperative_push_v1
from vmpe.cooperative_push_v1 import BALL_RADIUS
from vmpe.physics import DISCRETE_DIRECTIONS
from vmpe.render import Camera
from wrappers import SemanticTrackletWrapper
from wrappers.graph import UNSEEN_MODES

POLICIES = ("scripted", "tracklets", "random")


def pusher_actions(pos: np.ndarray, n: int, agent_radius: float) -> list[int]:
    """Actions of the scripted pushers from world positions ``(N + 2, 2)`` (ball, target last)."""
    ball, target = pos[n], pos[n + 1]
    to_target = target - ball
    heading = to_target / max(float(np.linalg.norm(to_target)), 1e-9)
    behind = ball - heading * (BALL_RADIUS + agent_radius + 0.02)
    actions = []
    for agent in pos[:n]:
        offset = agent - ball
        along = float(offset @ heading)
        across = offset - along * heading
        if along < 0 and np.linalg.norm(across) < 0.5 * BALL_RADIUS:
            want = heading  # lined up behind the ball: push
        else:
            want = behind - agent
            if along > -BALL_RADIUS:  # beside or in front of the ball: go around it
                norm = float(np.linalg.norm(across))
                side = across / norm if norm > 1e-6 else np.array([-heading[1], heading[0]])
                want = want + 0.3 * side
        moving = np.linalg.norm(want) > 1e-3
        actions.append(int(np.argmax(DISCRETE_DIRECTIONS @ want)) if moving else 0)
    return actions


def tracklet_position(
    nodes: np.ndarray,
    mask: np.ndarray,
    role: str,
    names: tuple[str, ...],
    camera: Camera,
    frames: int,
) -> np.ndarray:
    """World ``(x, y)`` of the first real node that shows role ``role`` in one of its newest
    ``frames`` frames, read from the newest such frame's scaled pixel coordinates (``nan`` if no
    node shows it)."""
    for node, real in zip(nodes, mask, strict=True):
        if real < 0.5:
            continue
        for t in range(frames):
            if node[names.index(f"{role}@t-{t}")] > 0.5:
                x = names.index(f"x@t-{t}")
                half = 2.0 * camera.scale
                return np.array(
                    [node[x] * (camera.width - 1) / half, -node[x + 1] * (camera.height - 1) / half]
                )
    return np.full(2, np.nan)


def tracklet_actions(
    obs: dict, env: SemanticTrackletWrapper, n: int, radius: float, frames: int
) -> list[int]:
    """The scripted pushers' actions, each agent from the newest ``frames`` frames of its own
    nodes."""
    names = env.feature_names()
    actions = []
    for i, agent in enumerate(env.possible_agents):
        nodes, mask = obs[agent]["nodes"], obs[agent]["mask"]
        pos = np.zeros((n + 2, 2))
        for row, role in ((i, "self"), (n, "ball"), (n + 1, "target")):
            pos[row] = tracklet_position(nodes, mask, role, names, env.unwrapped.camera, frames)
        actions.append(0 if np.isnan(pos).any() else pusher_actions(pos, n, radius)[i])
    return actions


def make_env(
    agents: int,
    drop_rate: float = 0.0,
    unseen: str = "keep",
    max_cycles: int | None = None,
    k: int | None = None,
) -> SemanticTrackletWrapper:
    """Push with the tracklet wrapper at the baselines' ``history`` and ``k`` (``PPOConfig``;
    ``k`` if given)."""
    ppo = PPOConfig()
    return SemanticTrackletWrapper(
        cooperative_push_v1.parallel_env(N=agents, max_cycles=max_cycles),
        k=ppo.k if k is None else k,
        history=ppo.history,
        drop_rate=drop_rate,
        unseen=unseen,
    )


def play(
    policy: str,
    episodes: int,
    agents: int,
    drop_rate: float = 0.0,
    unseen: str = "keep",
    latest_frame_only: bool = False,
    max_cycles: int | None = None,
    k: int | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Paper-convention episode rewards and the ball's start and end distances to the target."""
    env = make_env(agents, drop_rate, unseen, max_cycles, k)
    frames = 1 if latest_frame_only else env.history
    core = env.unwrapped.core
    radius = core.scenario.agent_radius
    rng = np.random.default_rng(0)
    rewards, start, end = [], [], []
    for episode in range(episodes):
        obs, _ = env.reset(seed=episode)
        start.append(np.linalg.norm(core.pos[0, agents] - core.pos[0, agents + 1]))
        total = 0.0
        while env.agents:
            if policy == "scripted":
                chosen = pusher_actions(core.pos[0], agents, radius)
            elif policy == "tracklets":
                chosen = tracklet_actions(obs, env, agents, radius, frames)
            else:
                chosen = rng.integers(5, size=agents).tolist()
            obs, reward, *_ = env.step(dict(zip(env.agents, chosen, strict=True)))
            total += reward[env.possible_agents[0]]
        end.append(np.linalg.norm(core.pos[0, agents] - core.pos[0, agents + 1]))
        rewards.append(paper_reward(total, agents))
    return np.array(rewards), np.array(start), np.array(end)


def main() -> None:
    """Print the comparison."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--agents", type=int, default=3)
    parser.add_argument("--drop-rate", type=float, default=0.0, help="tracklets row only")
    parser.add_argument("--unseen", choices=UNSEEN_MODES, default="keep", help="tracklets only")
    parser.add_argument("--latest-frame-only", action="store_true", help="tracklets only")
    parser.add_argument(
        "--max-cycles", type=int, default=None, help="steps per episode (default: the task's own)"
    )
    parser.add_argument(
        "--k", type=int, default=None, help="tracklets only: nearest objects (default: PPOConfig's)"
    )
    args = parser.parse_args()
    print(
        f"cooperative_push_v1 N={args.agents}, "
        f"{args.max_cycles or EPISODE_STEPS['push']}-step episodes, "
        f"{args.episodes} episodes (seeds 0..), "
        f"drop rate {args.drop_rate:g}, unseen {args.unseen}, "
        f"k {PPOConfig().k if args.k is None else args.k}"
        + (", the tracklet pusher reads the latest frame only" if args.latest_frame_only else "")
    )
    print("| policy | episode reward (paper convention) | ball to target: start -> end |")
    print("|---|---:|---:|")
    for policy in POLICIES:
        rewards, start, end = play(
            policy,
            args.episodes,
            args.agents,
            args.drop_rate,
            args.unseen,
            args.latest_frame_only,
            args.max_cycles,
            args.k,
        )
        print(
            f"| {policy} | {rewards.mean():.1f} ± {rewards.std():.1f} "
            f"| {start.mean():.2f} -> {end.mean():.2f} |"
        )


if __name__ == "__main__":
    main()
