"""Throughput of the semantic-tracklet pipeline (detect + track + graph) and of wrapped envs.

Run: ``python benchmarks/tracklets.py [--repeats 7] [--frames 250]``. Frames are recorded once
from ``cooperative_navigation_v1`` (N = 6, 84 x 84, random actions), then each stage is timed
over all of them, ``--repeats`` times; the figures printed are medians over the repeats of the
mean cost per frame. Pin to one core for the one-core figure: ``taskset -c 0 python ...``.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from vmpe import cooperative_navigation_v1, cooperative_push_v1, prey_predator_v1
from wrappers import ColorDetector, SemanticTrackletWrapper, Tracker
from wrappers.ego import EgoResolver
from wrappers.graph import TrackletGraphs


def record(n_frames: int, seed: int = 0) -> tuple[object, list[np.ndarray]]:
    """Frames of random-action navigation episodes (N = 6)."""
    env = cooperative_navigation_v1.parallel_env(N=6)
    rng = np.random.default_rng(seed)
    frames: list[np.ndarray] = []
    episode = 0
    while len(frames) < n_frames:
        obs, _ = env.reset(seed=seed + episode)
        episode += 1
        while env.agents and len(frames) < n_frames:
            frames.append(obs[env.agents[0]])
            obs, *_ = env.step({a: int(rng.integers(5)) for a in env.agents})
    return env, frames


def median_us(fn: Callable[[], None], n: int, repeats: int) -> float:
    """Median over ``repeats`` of the wall time of ``fn()`` divided by ``n``, in microseconds.

    The best repeat is kept in ``BEST`` too: on a machine shared with other work it is the
    closer estimate of the uncontended cost.
    """
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) / n * 1e6)
    BEST.append(min(times))
    return statistics.median(times)


BEST: list[float] = []


def pipeline(env: object, frames: list[np.ndarray], single: bool, repeats: int) -> dict[str, float]:
    """Per-frame cost of each stage and of the whole pipeline, in microseconds."""
    palette = env.unwrapped.palette
    agents = env.possible_agents
    detector = ColorDetector(palette, single=agents if single else ())
    roles = detector.roles
    tracker = Tracker()
    graphs = TrackletGraphs(roles, agents, k=6, history=4)
    ego = EgoResolver("bench", None, agents, roles)
    height, width = frames[0].shape[:2]
    detections = [detector(f) for f in frames]
    states = []
    tracker.reset()
    for d in detections:
        states.append(tracker.update(d))

    def detect() -> None:
        for f in frames:
            detector(f)

    def track() -> None:
        tracker.reset()
        for d in detections:
            tracker.update(d)

    def graph() -> None:
        graphs.reset(states[0], height, width)
        for s in states:
            graphs.push(s, height, width)
            graphs.build(s, ego.resolve(s), height, width)

    def everything() -> None:
        tracker.reset()
        first = True
        for f in frames:
            s = tracker.update(detector(f))
            if first:
                graphs.reset(s, height, width)
                first = False
            else:
                graphs.push(s, height, width)
            graphs.build(s, ego.resolve(s), height, width)

    n = len(frames)
    return {
        "detect": median_us(detect, n, repeats),
        "track": median_us(track, n, repeats),
        "graph": median_us(graph, n, repeats),
        "total": median_us(everything, n, repeats),
    }


def steps_per_second(make: Callable[[], object], steps: int, repeats: int) -> float:
    """Median steps/s of ``make()`` stepped with no-op actions (episodes reset as they end)."""
    env = make()
    env.reset(seed=0)

    def run() -> None:
        done = 0
        while done < steps:
            env.reset()
            while env.agents and done < steps:
                env.step({a: 0 for a in env.agents})
                done += 1

    return 1e6 / median_us(run, steps, repeats)


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--frames", type=int, default=250)
    parser.add_argument("--steps", type=int, default=1000)
    args = parser.parse_args()
    env, frames = record(args.frames)
    print(f"navigation N=6, 84x84, {len(frames)} frames, median of {args.repeats} repeats")
    for single in (False, True):
        name = "ColorDetector(palette, single=agents)" if single else "ColorDetector(palette)"
        BEST.clear()
        costs = pipeline(env, frames, single, args.repeats)
        best = dict(zip(costs, BEST, strict=True))
        print(
            f"  {name:40s} us/frame: detect {costs['detect']:6.1f}  track {costs['track']:5.1f}"
            f"  graph (6 agents) {costs['graph']:5.1f}  total {costs['total']:6.1f}"
            f"  (best repeat: total {best['total']:6.1f})"
        )
    for module in (cooperative_navigation_v1, prey_predator_v1, cooperative_push_v1):
        name = module.__name__.split(".")[-1]

        def raw(module: object = module) -> object:
            return module.parallel_env(N=6)

        def wrapped(module: object = module) -> object:
            inner = module.parallel_env(N=6)
            return SemanticTrackletWrapper(inner, ColorDetector(inner.unwrapped.palette))

        def wrapped_default(module: object = module) -> object:
            # The default detector: agent colours as single objects.
            return SemanticTrackletWrapper(module.parallel_env(N=6))

        BEST.clear()
        figures = [
            steps_per_second(make, args.steps, args.repeats)
            for make in (raw, wrapped, wrapped_default)
        ]
        best = [1e6 / b for b in BEST]
        print(
            f"  {name:26s} N=6 steps/s: raw {figures[0]:7.0f}"
            f"  wrapped(ColorDetector(palette)) {figures[1]:7.0f}"
            f"  wrapped(default detector) {figures[2]:7.0f}"
            f"  (best repeats: {best[0]:.0f} / {best[1]:.0f} / {best[2]:.0f})"
        )


if __name__ == "__main__":
    main()
