"""End-to-end training A/B of checkouts in alternated rounds, every run printed.

    OMP_WAIT_POLICY=PASSIVE python benchmarks/training_ab.py OLD NEW [--rounds 8] \
        [--agent-steps 24000] [--pair tracklets+gcn] [--agents 3]

Each run is a fresh process with ``PYTHONPATH`` set to one checkout that trains as
``benchmarks/training.py`` does (``child_train``: ``baselines.train.run`` at a fixed budget,
navigation) and reports its training rate (agent-steps/s of wall time, evaluation excluded, as
in ``results.json``) and the CPU seconds of the whole ``run()`` (all threads). Rounds alternate
which checkout goes first. On a machine that others load, every run's figures show the noise,
and the CPU seconds are the steadier figure (``OMP_WAIT_POLICY=PASSIVE`` keeps torch's idle
threads from spinning, which otherwise bills contention as work).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.abspath(__file__)


def child(pair: str, agents: int, steps: int) -> None:
    """One fixed-budget training run in this process; prints its figures as JSON."""
    import tempfile

    import vmpe

    sys.path.insert(0, os.path.join(os.path.dirname(HERE), "..", "benchmarks"))
    from training import child_train

    repr_, arch = pair.split("+")
    with tempfile.TemporaryDirectory() as tmp:
        cpu = time.process_time()
        result = child_train(repr_, arch, agents, steps, f"{tmp}/run")
        result["cpu_s"] = time.process_time() - cpu
    result["vmpe"] = os.path.dirname(os.path.dirname(os.path.abspath(vmpe.__file__)))
    print(json.dumps(result))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("roots", nargs="*", help="checkouts to compare, the first the base")
    parser.add_argument("--rounds", type=int, default=8)
    parser.add_argument("--agent-steps", type=int, default=12_000)
    parser.add_argument("--pair", default="tracklets+gcn")
    parser.add_argument("--agents", type=int, default=3)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.pair, args.agents, args.agent_steps)
        return
    if not args.roots:
        parser.error("give at least one checkout root")
    rates: dict[str, list[float]] = {r: [] for r in args.roots}
    cpus: dict[str, list[float]] = {r: [] for r in args.roots}
    print(f"# {args.pair} N={args.agents}, {args.agent_steps:,} agent-steps per run, navigation")
    print("# cell: training agent-steps/s (wall) / CPU s of run()")
    print("| round | " + " | ".join(args.roots) + " | load avg (1 min) |")
    print("|---:|" + "---:|" * len(args.roots) + "---:|", flush=True)
    for k in range(1, args.rounds + 1):
        order = args.roots if k % 2 else args.roots[::-1]
        row = {}
        for root in order:
            env = {**os.environ, "PYTHONPATH": os.path.abspath(root)}
            cmd = [
                sys.executable,
                HERE,
                "--child",
                "--pair",
                args.pair,
                "--agents",
                str(args.agents),
                "--agent-steps",
                str(args.agent_steps),
            ]
            out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
            r = json.loads(out.strip().splitlines()[-1])
            if r["vmpe"] != os.path.abspath(root):
                raise RuntimeError(f"{root}: vmpe was imported from {r['vmpe']}")
            row[root] = r
            rates[root].append(r["rate"])
            cpus[root].append(r["cpu_s"])
        load = os.getloadavg()[0]
        cells = [f"{row[r]['rate']:,.0f} / {row[r]['cpu_s']:.1f}" for r in args.roots]
        print(f"| {k} | " + " | ".join(cells) + f" | {load:.2f} |", flush=True)
    median_rate = {r: statistics.median(v) for r, v in rates.items()}
    median_cpu = {r: statistics.median(v) for r, v in cpus.items()}
    base = args.roots[0]
    cells = [f"{median_rate[base]:,.0f} / {median_cpu[base]:.1f}"]
    for r in args.roots[1:]:
        speed, work = median_rate[r] / median_rate[base], median_cpu[r] / median_cpu[base]
        cells.append(f"{median_rate[r]:,.0f} / {median_cpu[r]:.1f} ({speed:.3f}x / {work:.3f}x)")
    print("| median | " + " | ".join(cells) + " | |")


if __name__ == "__main__":
    main()
