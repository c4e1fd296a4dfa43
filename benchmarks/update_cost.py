"""The PPO update's own cost per representation, and the floor it puts under a results table.

    python benchmarks/update_cost.py [--agents 3] [--repeats 3] [--threads T] [--baselines ...]

For each baseline and State+MLP, the model and training env of ``baselines.train``
(navigation, the shared ``PPOConfig``) collect a rollout and ``PPO.train()`` (4 epochs x 4
minibatches over it) is timed on it, ``--repeats`` times after one to warm up. Printed per
baseline: the median seconds per update, the update's milliseconds per 1,000 agent-steps, the
training rate the update alone allows (a free rollout), and the hours its update alone needs for
its row of the issue's full Table I (6 columns x 3 seeds x 1M agent-steps = 18M agent-steps). A
table cannot train faster than the sum of those hours on this machine, with these networks and
this ``PPOConfig``, however cheap the rollout.

Also printed: the update's floating-point work (matrix products and convolutions, counted by
``torch.utils.flop_counter`` over one more update) per 1,000 agent-steps, and the time that work
alone would take at this machine's rate for a plain matrix product of the GCN's shape
(``4,200 x 128 @ 128 x 128``, on the same threads): how far the update is from the arithmetic
it cannot avoid.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time

import torch
from stable_baselines3.common.callbacks import CallbackList
from stable_baselines3.common.utils import configure_logger
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize
from torch.utils.flop_counter import FlopCounterMode

from baselines.allocator import keep_freed_memory
from baselines.config import PAIRS, TrainArgs
from baselines.envs import make_task_vec_env
from baselines.policies import make_model
from baselines.train import halves_at_once, update_threads

TABLE_AGENT_STEPS = 6 * 3 * 1_000_000  # one row of the full Table I: 6 columns x 3 seeds x 1M


def update_seconds(
    repr_: str, arch: str, agents: int, repeats: int, concurrently: bool = True
) -> tuple[list[float], int]:
    """Seconds of each of ``repeats`` updates over one collected rollout of ``repr_ + arch``, and
    the floating-point operations of one more update."""
    with tempfile.TemporaryDirectory() as tmp:
        args = TrainArgs(
            task="navigation", agents=agents, repr=repr_, arch=arch, seed=0, out=f"{tmp}/run"
        )
        kwargs = args.env_kwargs()
        venv = VecNormalize(
            VecMonitor(make_task_vec_env(num_arenas=args.ppo.num_arenas, seed=0, **kwargs)),
            norm_obs=False,
            norm_reward=True,
            gamma=args.ppo.gamma,
        )
        model = make_model(arch, venv, args.ppo, 0, device="cpu")
        model.update_concurrently = concurrently  # its two halves at once, as baselines.train
        rollout = args.ppo.num_arenas * agents * args.ppo.n_steps
        model._setup_learn(rollout, None)
        model.set_logger(configure_logger(0, None, "", False))
        callback = model._init_callback(CallbackList([]))
        times = []
        for _ in range(repeats + 1):  # the first one warms up
            model.collect_rollouts(model.env, callback, model.rollout_buffer, model.n_steps)
            start = time.perf_counter()
            model.train()
            times.append(time.perf_counter() - start)
        # Torch's flop counter sees only its own thread: count with the halves in turn (the
        # same operations, and the same bits).
        model.update_concurrently = False
        counter = FlopCounterMode(display=False)
        with counter:
            model.train()
        venv.close()
    return times[1:], counter.get_total_flops()


def product_flops_per_second(repeats: int) -> float:
    """This machine's rate for a plain matrix product of the GCN's shape, median of ``repeats``
    rounds of 100 products (on torch's current threads)."""
    nodes, weight = torch.randn(4200, 128), torch.randn(128, 128)
    for _ in range(10):
        nodes @ weight
    rates = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(100):
            nodes @ weight
        rates.append(100 * 2 * 4200 * 128 * 128 / (time.perf_counter() - start))
    return statistics.median(rates)


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agents", type=int, default=3)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--threads",
        type=int,
        default=0,
        help="update cores (0: as baselines.train, every core; torch threads: every core for the "
        "CNN, one per half for the GCN networks, one for the MLP)",
    )
    parser.add_argument(
        "--baselines",
        nargs="+",
        choices=list(PAIRS.values()),
        default=list(PAIRS.values()),
        metavar="NAME",
        help=f"only these (of {', '.join(PAIRS.values())})",
    )
    ns = parser.parse_args()
    keep_freed_memory()  # as baselines.train.run does
    rollout = TrainArgs().ppo.num_arenas * ns.agents * TrainArgs().ppo.n_steps
    rates: dict[int, float] = {}
    print(
        f"# PPO update over one rollout ({rollout:,} agent-steps, 4 epochs x 4 minibatches), "
        f"navigation N={ns.agents}, median of {ns.repeats}"
    )
    print(
        "| baseline | torch threads (per half for the GCN) | s per update "
        "| ms per 1,000 agent-steps "
        "| agent-steps/s with a free rollout | h for 18M agent-steps (its Table I row) "
        "| GFLOP per 1,000 agent-steps | plain matrix product GFLOP/s "
        "| ms per 1,000 agent-steps at that rate |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    total = 0.0
    for (repr_, arch), baseline in PAIRS.items():
        if baseline not in ns.baselines:
            continue
        args = TrainArgs(arch=arch, repr=repr_, threads=ns.threads)
        threads = update_threads(args)
        torch.set_num_threads(threads)
        if threads not in rates:
            rates[threads] = product_flops_per_second(max(ns.repeats, 3))
        rate = rates[threads]
        times, flops = update_seconds(
            repr_, arch, ns.agents, ns.repeats, concurrently=halves_at_once(args)
        )
        seconds = statistics.median(times)
        per_step, flops_per_step = seconds / rollout, flops / rollout
        hours = per_step * TABLE_AGENT_STEPS / 3600
        total += hours
        print(
            f"| {baseline} | {threads} | {seconds:.3f} | {per_step * 1e6:,.0f} "
            f"| {1 / per_step:,.0f} | {hours:.1f} | {flops_per_step * 1e-6:.2f} "
            f"| {rate / 1e9:.0f} | {flops_per_step / rate * 1e6:,.0f} |"
        )
    if len(ns.baselines) == len(PAIRS):
        print(f"| the full Table I's updates | | | | | {total:.1f} | | | |")


if __name__ == "__main__":
    main()
