"""Throughput of vmpe against the reference MPE (``mpe2``), measured side by side in one run.

    python benchmarks/throughput.py            # the full table (a few minutes)
    python benchmarks/throughput.py --quick    # a smoke run with tiny budgets

Every figure is the median of ``--repeats`` timed runs of ``--seconds`` each. Actions are drawn
before timing, so no side pays for action sampling; both sides run the same loop.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

import vmpe
from wrappers import SemanticTrackletWrapper

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tracklets  # the tracklet pipeline benchmark beside this file

IMAGE_SIZE = 84
VECTOR_SIZES = (1, 16, 64, 256)
TASKS = {
    "navigation": "cooperative_navigation_v1",
    "prey_predator": "prey_predator_v1",
    "push": "cooperative_push_v1",
}


@dataclass
class Budget:
    repeats: int
    seconds: float


def median_rate(run: Callable[[int], None], chunk: int, budget: Budget) -> float:
    """Median over repeats of (work units per second); ``run(chunk)`` does ``chunk`` units."""
    run(chunk)  # warm-up
    rates = []
    for _ in range(budget.repeats):
        done, start = 0, time.perf_counter()
        while time.perf_counter() - start < budget.seconds:
            run(chunk)
            done += chunk
        rates.append(done / (time.perf_counter() - start))
    return statistics.median(rates)


def parallel_loop(env, render: Callable[[], None] | None = None) -> Callable[[int], None]:
    """A step loop over a PettingZoo ParallelEnv with pre-drawn random actions."""
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    agents = list(env.possible_agents)
    sizes = [env.action_space(a).n for a in agents]
    actions = [
        {a: int(rng.integers(n)) for a, n in zip(agents, sizes, strict=True)} for _ in range(1000)
    ]
    state = {"i": 0}

    def run(steps: int) -> None:
        i = state["i"]
        for _ in range(steps):
            if not env.agents:
                env.reset()
            env.step(actions[i % 1000])
            if render is not None:
                render()
            i += 1
        state["i"] = i

    return run


def mpe2_rates(budget: Budget) -> dict[str, dict[str, float]]:
    """mpe2's vector-only step rate and its step + render + resize rate."""
    from mpe2 import simple_spread_v4, simple_tag_v4

    rates: dict[str, dict[str, float]] = {}
    for name, make in (
        ("simple_spread_v4 N=3", lambda **kw: simple_spread_v4.parallel_env(N=3, **kw)),
        ("simple_tag_v4 (3 vs 1)", lambda **kw: simple_tag_v4.parallel_env(**kw)),
    ):
        vectors = median_rate(parallel_loop(make()), 200, budget)
        env = make(render_mode="rgb_array")

        def render_resize(env=env) -> None:
            cv2.resize(env.render(), (IMAGE_SIZE, IMAGE_SIZE), interpolation=cv2.INTER_AREA)

        pixels = median_rate(parallel_loop(env, render_resize), 20, budget)
        env.close()
        rates[name] = {"vectors": vectors, "pixels": pixels}
    return rates


def vmpe_single_rates(budget: Budget) -> dict[str, float]:
    """Single ``parallel_env`` steps/s with pixels (the image is the observation)."""
    rates = {}
    for label, module in TASKS.items():
        for n in (3, 6):
            env = getattr(vmpe, module).parallel_env(N=n, image_size=IMAGE_SIZE)
            rates[f"{label} N={n}"] = median_rate(parallel_loop(env), 500, budget)
    return rates


def tracklet_rates(budget: Budget) -> tuple[dict[str, float], dict[str, float]]:
    """Per-frame cost (us) of detect + track + graph on navigation N=6 (the wrapper's default
    detector), and steps/s of each task at N=6 wrapped in ``SemanticTrackletWrapper``."""
    env, frames = tracklets.record(20 if budget.repeats == 1 else 250)
    costs = tracklets.pipeline(env, frames, single=True, repeats=max(budget.repeats, 1))
    wrapped = {}
    for label, module in TASKS.items():
        inner = getattr(vmpe, module).parallel_env(N=6, image_size=IMAGE_SIZE)
        wrapped[f"{label} N=6"] = median_rate(
            parallel_loop(SemanticTrackletWrapper(inner)), 250, budget
        )
    return costs, wrapped


def vmpe_vector_rates(budget: Budget) -> dict[int, float]:
    """Vector env env-steps/s with pixels (navigation N=3); one frame per env-step."""
    rates = {}
    for num_envs in VECTOR_SIZES:
        venv = vmpe.vector_env("cooperative_navigation_v1", num_envs, image_size=IMAGE_SIZE)
        venv.seed(0)
        venv.reset()
        rng = np.random.default_rng(0)
        actions = rng.integers(0, 5, (64, venv.num_envs))
        state = {"i": 0}

        def run(steps: int, venv=venv, actions=actions, state=state) -> None:
            for _ in range(steps):
                venv.step(actions[state["i"] % 64])
                state["i"] += 1

        chunk = max(1, 2000 // num_envs)
        rates[num_envs] = median_rate(run, chunk, budget) * num_envs
    return rates


def memory_probe() -> None:
    """Print the peak resident memory (MiB) of a process that runs 256 envs for 100 steps."""
    venv = vmpe.vector_env("cooperative_navigation_v1", 256, image_size=IMAGE_SIZE)
    venv.reset()
    actions = np.zeros(venv.num_envs, dtype=np.int64)
    for _ in range(100):
        venv.step(actions)
    with open("/proc/self/status") as status:
        peak_kib = next(int(line.split()[1]) for line in status if line.startswith("VmHWM"))
    print(peak_kib / 1024)


def measure_memory() -> float:
    out = subprocess.run(
        [sys.executable, __file__, "--memory-probe"], capture_output=True, text=True, check=True
    )
    return float(out.stdout.strip().splitlines()[-1])


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as info:
            cpu = next(line.split(":", 1)[1].strip() for line in info if "model name" in line)
    except (OSError, StopIteration):
        pass
    return f"{os.cpu_count()} cores ({cpu}), Python {platform.python_version()}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--quick", action="store_true", help="tiny budget smoke run")
    parser.add_argument("--memory-probe", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.memory_probe:
        memory_probe()
        return
    budget = Budget(1, 0.05) if args.quick else Budget(args.repeats, args.seconds)

    peer = mpe2_rates(budget)
    single = vmpe_single_rates(budget)
    vector = vmpe_vector_rates(budget)
    pipeline_us, wrapped = tracklet_rates(budget)
    memory = measure_memory()
    spread = peer["simple_spread_v4 N=3"]

    print(f"# vmpe throughput, {datetime.date.today()}, {machine()}")
    print(
        f"medians of {budget.repeats} runs of {budget.seconds:g} s; images {IMAGE_SIZE}x"
        f"{IMAGE_SIZE}; vmpe {vmpe.__version__}, numpy {np.__version__}, "
        f"opencv {cv2.__version__}\n"
    )
    print("| what | steps/s (frames/s) |\n|---|---:|")
    for name, r in peer.items():
        print(f"| mpe2 {name}: step only (vectors) | {r['vectors']:,.0f} |")
        print(f"| mpe2 {name}: step + render + resize to {IMAGE_SIZE} px | {r['pixels']:,.0f} |")
    for name, rate in single.items():
        print(f"| vmpe single env {name}, pixels | {rate:,.0f} |")
    for num_envs, rate in vector.items():
        print(f"| vmpe vector env navigation N=3, num_envs={num_envs}, pixels | {rate:,.0f} |")
    print(
        f"| tracklet pipeline, navigation N=6: detect + track + graph of all 6 agents "
        f"(us per frame) | {pipeline_us['total']:,.0f} (detect {pipeline_us['detect']:.0f}, "
        f"track {pipeline_us['track']:.0f}, graph {pipeline_us['graph']:.0f}) |"
    )
    for name, rate in wrapped.items():
        print(f"| vmpe single env {name} in SemanticTrackletWrapper | {rate:,.0f} |")
    nav3 = single["navigation N=3"]
    tag = peer["simple_tag_v4 (3 vs 1)"]
    print("\n| ratio | value | target |\n|---|---:|---:|")
    print(
        f"| single env pixels / mpe2 pixels (navigation vs simple_spread N=3) | "
        f"{nav3 / spread['pixels']:,.1f}x | >= 25x |"
    )
    print(
        f"| single env pixels / mpe2 vectors (navigation vs simple_spread N=3) | "
        f"{nav3 / spread['vectors']:,.2f}x | >= 2x |"
    )
    print(
        f"| single env pixels / mpe2 pixels (prey-predator vs simple_tag N=3) | "
        f"{single['prey_predator N=3'] / tag['pixels']:,.1f}x | |"
    )
    print(
        f"| single env pixels / mpe2 vectors (prey-predator vs simple_tag N=3) | "
        f"{single['prey_predator N=3'] / tag['vectors']:,.2f}x | |"
    )
    print(f"| vector env (64) frames/s | {vector[64]:,.0f} | >= 40,000 |")
    print(
        f"| vector env (64) frames/s / mpe2 rendered frames/s | "
        f"{vector[64] / spread['pixels']:,.0f}x | >= 100x |"
    )
    print(
        f"| tracklet pipeline per frame (navigation N=6), us | "
        f"{pipeline_us['total']:,.0f} | < 150 |"
    )
    print(
        f"| wrapped single env (navigation N=6), steps/s | "
        f"{wrapped['navigation N=6']:,.0f} | >= 4,000 |"
    )
    print(f"| peak resident memory, vector env num_envs=256 (MiB) | {memory:,.0f} | < 1024 |")


if __name__ == "__main__":
    main()
