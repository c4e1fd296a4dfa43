"""Sampling throughput of the RLlib engine with 1 and 2 env runners on a two-node Ray cluster.

    .venv-rllib/bin/python benchmarks/rllib_scaling.py [--repr tracklets --arch gcn]
        [--rounds 8] [--json FILE]

A ``ray.cluster_utils.Cluster`` of two nodes of one CPU each, on 127.0.0.1 (the set-up of
``tests/rllib/test_cluster.py``), with Ray's files in a temporary HOME. For 1 and then 2 env
runners (one per node), the engine's PPO (``baselines.rllib_glue.rllib_config``, the default
``PPOConfig``: 32 arenas split over the runners) samples ``--rounds`` rollouts in the runners
alone (``EnvRunner.sample`` on every runner at once, nothing learnt), then trains
``--rounds`` iterations (sampling, then the PPO update in the driver). Prints sampling
agent-steps/s, the time of one update, and what Amdahl's law predicts for 16 and 64 runners
from the two: sampling splits over the runners, the update (and the evaluations) stay serial
in the driver. ``--report FILE`` prints a saved ``--json`` again.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"  # keep Ray on 127.0.0.1
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def timed_sample(runner: object) -> float:
    """One rollout of an env runner (in its process); its CPU seconds."""
    c0 = time.process_time()
    runner.sample()  # type: ignore[attr-defined]
    return time.process_time() - c0


def measure(args: argparse.Namespace, runners: int) -> dict[str, float]:
    """Sampling agent-steps/s and seconds per update with ``runners`` env runners."""
    import torch

    from baselines import rllib_glue as glue
    from baselines.config import TrainArgs, to_dict

    run = TrainArgs(task=args.task, agents=args.agents, repr=args.repr, arch=args.arch)
    run.num_env_runners = runners
    env_config = {"args": to_dict(run), "arenas": glue.arenas_per_runner(run)}
    algo = glue.rllib_config(run, env_config).build_algo()
    try:
        group = algo.env_runner_group
        group.foreach_env_runner(timed_sample, local_env_runner=False)  # warm up
        per_round, cpu = [], []
        for _ in range(args.rounds):
            t0 = time.perf_counter()
            cpu.append(group.foreach_env_runner(timed_sample, local_env_runner=False))
            per_round.append(time.perf_counter() - t0)
        steps = run.ppo.n_steps * env_config["arenas"] * run.agents * runners
        torch.set_num_threads(1)
        iterations = []
        for _ in range(args.rounds):
            t0 = time.perf_counter()
            algo.train()
            iterations.append(time.perf_counter() - t0)
    finally:
        algo.stop()
    sample_s = statistics.median(per_round)
    iteration_s = statistics.median(iterations)
    return {
        "runners": runners,
        "agent_steps_per_round": steps,
        "sample_s": sample_s,
        "sampling_agent_steps_per_s": steps / sample_s,
        # CPU seconds of a rollout, summed over the runners and on the busiest runner: what a
        # rollout costs, and how long it takes when every runner has a core of its own.
        "sample_cpu_s": statistics.median(sum(c) for c in cpu),
        "busiest_runner_cpu_s": statistics.median(max(c) for c in cpu),
        "iteration_s": iteration_s,
        "update_s": max(iteration_s - sample_s, 0.0),
    }


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--task", default="navigation")
    p.add_argument("--agents", type=int, default=3)
    p.add_argument("--repr", default="tracklets")
    p.add_argument("--arch", default="gcn")
    p.add_argument("--rounds", type=int, default=8)
    p.add_argument("--json", default=None, help="also write the figures to this JSON file")
    p.add_argument("--report", default=None, help="measure nothing: print this JSON's figures")
    args = p.parse_args()
    if args.report:
        saved = json.loads(Path(args.report).read_text())
        report(saved["rows"], saved["load_average"], saved.get("what", "?"), None)
        return 0
    load = os.getloadavg()
    home = tempfile.mkdtemp(prefix="ray")
    os.environ["HOME"] = os.environ["RAY_TMPDIR"] = home

    import ray
    from ray.cluster_utils import Cluster

    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    cluster.add_node(num_cpus=1)
    cluster.wait_for_nodes()
    ray.init(address=cluster.address, log_to_driver=False)
    try:
        rows = [measure(args, runners) for runners in (1, 2)]
    finally:
        ray.shutdown()
        cluster.shutdown()
    report(rows, load, f"{args.repr}+{args.arch} on {args.task} N={args.agents}", args.json)
    return 0


def report(rows: list[dict[str, float]], load: Any, what: str, path: str | None) -> None:
    """Print the measurements and the predictions (and write them to ``path``).

    Prediction: with ``R`` runners, a core each, a rollout takes ``a + b / R`` seconds on the
    busiest runner (``b`` the work that splits over the runners, ``a`` what every runner pays
    whatever its share: per-step module calls, RLlib's per-sample overhead), fitted to the two
    measurements; an iteration adds the serial update, measured as iteration minus sampling.
    """
    one, two = rows
    speedup = two["sampling_agent_steps_per_s"] / one["sampling_agent_steps_per_s"]
    rollout = two["agent_steps_per_round"]
    split_part = 2 * (one["busiest_runner_cpu_s"] - two["busiest_runner_cpu_s"])
    fixed = max(one["busiest_runner_cpu_s"] - split_part, 0.0)
    update = statistics.mean(r["update_s"] for r in rows)
    print(f"{what}, rollout {rollout} agent-steps")
    print(f"load average before: {load[0]:.2f} (1 min), {os.cpu_count()} CPUs")
    print(
        "| env runners | sampling agent-steps/s (wall) | rollout wall, s | rollout CPU, s "
        "(all runners) | busiest runner CPU, s | iteration wall, s |"
    )
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['runners']} | {r['sampling_agent_steps_per_s']:.0f} | {r['sample_s']:.2f} | "
            f"{r['sample_cpu_s']:.2f} | {r['busiest_runner_cpu_s']:.2f} | "
            f"{r['iteration_s']:.2f} |"
        )
    ratio = one["busiest_runner_cpu_s"] / two["busiest_runner_cpu_s"]
    print(
        f"sampling speed-up 1 -> 2 runners: {speedup:.2f}x wall on this machine, {ratio:.2f}x "
        f"on the busiest runner's CPU time (a core per runner); per rollout: {split_part:.3f} s "
        f"that splits over the runners, {fixed:.3f} s that every runner pays; serial update "
        f"{update:.2f} s"
    )
    predictions = {}
    for runners in (16, 64):
        sample = fixed + split_part / runners
        predictions[runners] = {
            "sampling_agent_steps_per_s": rollout / sample,
            "training_agent_steps_per_s": rollout / (sample + update),
        }
        print(
            f"predicted {runners} runners (a core each): {rollout / sample:.0f} sampling "
            f"agent-steps/s, {rollout / (sample + update):.0f} training agent-steps/s (the "
            f"serial update's ceiling: {rollout / update:.0f})"
        )
    if path:
        payload = {"what": what, "load_average": list(load), "rows": rows}
        payload |= {"speedup": speedup, "update_s": update, "predicted": predictions}
        Path(path).write_text(json.dumps(payload, indent=2) + "\n")


if __name__ == "__main__":
    raise SystemExit(main())
