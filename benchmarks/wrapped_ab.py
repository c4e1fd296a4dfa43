"""Wrapped vs plain single-env step time of two checkouts, alternated (an A/B of a speed change).

    python benchmarks/wrapped_ab.py OLD_ROOT NEW_ROOT [--rounds 4] [--windows 12]

Each round runs one fresh process per root (``PYTHONPATH`` set to that root, old first). A
process steps ``SemanticTrackletWrapper(cooperative_navigation_v1.parallel_env(N=6))`` and the
plain env in alternating windows of 1,000 pre-drawn random-action steps, and prints the median
and the fastest window in microseconds per step. On a shared machine whose speed changes from
second to second, the fastest window is the steadier figure of the code's own cost.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

WINDOW = 1_000


def measure(windows: int) -> dict[str, tuple[float, float]]:
    """``{"wrapped": (median, fastest), "plain": (...)}`` in us per step, in this process."""
    import numpy as np

    import vmpe
    from wrappers import SemanticTrackletWrapper

    envs = {
        "wrapped": SemanticTrackletWrapper(vmpe.cooperative_navigation_v1.parallel_env(N=6)),
        "plain": vmpe.cooperative_navigation_v1.parallel_env(N=6),
    }
    rng = np.random.default_rng(0)
    agents = envs["plain"].possible_agents
    actions = [{a: int(rng.integers(5)) for a in agents} for _ in range(WINDOW)]

    def window(env, steps: int = WINDOW) -> float:
        start = time.perf_counter()
        for i in range(steps):
            if not env.agents:
                env.reset()
            env.step(actions[i % WINDOW])
        return (time.perf_counter() - start) / steps * 1e6

    for env in envs.values():
        env.reset(seed=0)
        window(env, 300)  # warm-up
    times: dict[str, list[float]] = {name: [] for name in envs}
    for _ in range(windows):
        for name, env in envs.items():
            times[name].append(window(env))
    return {name: (statistics.median(t), min(t)) for name, t in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("roots", nargs="*", help="checkouts to compare, in order")
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--windows", type=int, default=12)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        import vmpe

        print(os.path.dirname(os.path.dirname(os.path.abspath(vmpe.__file__))))
        for name, (median, fastest) in measure(args.windows).items():
            print(f"{name} {median:.1f} {fastest:.1f}")
        return
    if not args.roots:
        parser.error("give at least one checkout root")
    print("| round | checkout | wrapped median / fastest (us) | plain median / fastest (us) |")
    print("|---:|---|---:|---:|")
    for r in range(1, args.rounds + 1):
        for root in args.roots:
            env = {**os.environ, "PYTHONPATH": os.path.abspath(root)}
            out = subprocess.run(
                [sys.executable, __file__, "--child", "--windows", str(args.windows)],
                env=env,
                capture_output=True,
                text=True,
                check=True,
            ).stdout.split()
            if out[0] != os.path.abspath(root):  # vmpe must come from the checkout given
                raise RuntimeError(f"{root}: vmpe was imported from {out[0]}")
            wrapped, plain = out[2:4], out[5:7]
            print(f"| {r} | {root} | {wrapped[0]} / {wrapped[1]} | {plain[0]} / {plain[1]} |")


if __name__ == "__main__":
    main()
