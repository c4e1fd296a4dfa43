"""End-to-end PPO training throughput of every representation, against peers, in one run.

    python benchmarks/training.py [ROOT ...] [--agents 3] [--agent-steps 12000] [--repeats 3]

Each measurement is a fresh process that trains with ``baselines.train.run`` (the real loop:
rollouts, PPO updates, logging, checkpoints) for a fixed number of agent-steps and reports its
training agent-steps/s (evaluation time excluded, as in ``results.json``) and its peak resident
memory (its peak resident set, or the proportional set sizes of the process and its env
workers together, sampled once a second from the measuring process, whichever is larger).
Every ``ROOT`` (a checkout; default this one) is measured in turn, round-robin, so an A/B of a
speed change shares the machine's phases. In the same run, two peers with the same rollout
shape (8 copies, 100 steps per rollout, 4 minibatches, 4 epochs):

- SB3 + SuperSuit (``pettingzoo_env_to_vec_env_v1`` + ``concat_vec_envs_v1``), SB3's default
  ``MlpPolicy``, on mpe2 ``simple_spread_v4`` vectors (N = 3);
- SB3's default ``CnnPolicy`` (NatureCNN) on vmpe's images (``vmpe.vector_env``, navigation).

Prints medians over ``--repeats`` and the ratios against the first root and the peers.

``--jobs J`` measures what ``baselines.reproduce --jobs J`` runs: each measurement trains J runs
at once (seeds 0 to J - 1), each on the share of the cores that ``reproduce`` gives a run
(``cores // J`` update threads and env workers), and reports their training agent-steps/s
summed, with the peak memory of all of them together. ``--json`` stores those rates under
``"REPR+ARCH N=n jobs=J"`` keys, which ``--plan`` reads for ``--jobs J``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from baselines.config import PAIRS  # (representation, arch) -> the paper's row name

PEERS = ("sb3-mlp-mpe2", "sb3-cnn-vmpe")
ARENAS, N_STEPS, MINIBATCHES, EPOCHS = 8, 100, 4, 4


def peak_rss_mib() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def tree_pss_mib(pid: int) -> float:
    """Memory of process ``pid`` and all its descendants now: the sum of their proportional set
    sizes (Linux ``/proc``; pages that forked workers share with their parent count once)."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                parent = int(f.read().rsplit(")", 1)[1].split()[1])
        except OSError:
            continue
        children.setdefault(parent, []).append(int(entry))
    total_kib, todo = 0, [pid]
    while todo:
        p = todo.pop()
        todo.extend(children.get(p, []))
        try:
            with open(f"/proc/{p}/smaps_rollup") as f:
                total_kib += next(int(line.split()[1]) for line in f if line.startswith("Pss:"))
        except (OSError, StopIteration):
            continue
    return total_kib / 1024


def child_train(
    repr_: str, arch: str, agents: int, agent_steps: int, out: str, seed: int = 0, cores: int = 0
) -> dict:
    """One ``baselines.train.run`` at a fixed budget (works on older checkouts too); ``cores``
    > 0 gives it that many update threads and env workers, as ``reproduce`` gives each of its
    parallel runs (0: the command line's defaults)."""
    from baselines.train import TrainArgs, run

    fields = TrainArgs.__dataclass_fields__
    if cores:
        share = {"threads": cores, "env_workers": cores}
    else:  # what the command line trains with (one env worker per core), where the field exists
        share = {"env_workers": 0} if "env_workers" in fields else {}
    args = TrainArgs(
        task="navigation",
        agents=agents,
        repr=repr_,
        arch=arch,
        timesteps=agent_steps,
        seed=seed,
        out=out,
        evaluations=1,
        eval_episodes=1,
        checkpoints=1,
        progress=False,
        **{key: value for key, value in share.items() if key in fields},
    )
    results = run(args)
    return {"rate": results["agent_steps_per_s"], "rss_mib": peak_rss_mib()}


def child_peer(peer: str, agent_steps: int) -> dict:
    """A peer: SB3 defaults (policy, threads) with the baselines' rollout shape."""
    from stable_baselines3 import PPO

    if peer == "sb3-mlp-mpe2":
        from mpe2 import simple_spread_v4
        from supersuit import concat_vec_envs_v1, pettingzoo_env_to_vec_env_v1

        vec = pettingzoo_env_to_vec_env_v1(simple_spread_v4.parallel_env(N=3))
        venv = concat_vec_envs_v1(vec, ARENAS, num_cpus=0, base_class="stable_baselines3")
        policy = "MlpPolicy"
    else:
        import vmpe

        venv = vmpe.vector_env("cooperative_navigation_v1", ARENAS, N=3)
        policy = "CnnPolicy"
    batch = venv.num_envs * N_STEPS // MINIBATCHES
    # No seed: SuperSuit's SB3 adapter has no seed() for SB3 to call (speed needs none).
    model = PPO(policy, venv, n_steps=N_STEPS, batch_size=batch, n_epochs=EPOCHS)
    start = time.perf_counter()
    model.learn(total_timesteps=agent_steps)
    rate = model.num_timesteps / (time.perf_counter() - start)
    return {"rate": round(rate, 1), "rss_mib": peak_rss_mib()}


def measure(root: str | None, job: list[str], copies: int = 1) -> dict:
    """Run ``job`` in ``copies`` fresh processes at once (the i-th with ``i`` appended to its
    arguments) with ``root`` first on the path (None: this checkout); their rates summed, and
    the peak of their memory together.

    The memory is sampled from here, once a second: a sampling thread in the measured process
    would take the interpreter lock from the threads of its PPO update, and each sample costs
    about 40 ms of a core (every 0.2 s it took a sixth of one from the update's two threads).
    """
    env = dict(os.environ)
    if root is not None:
        env["PYTHONPATH"] = os.path.abspath(root)
    command = [sys.executable, os.path.abspath(__file__), "--child", *job]
    extra = [[str(i)] if copies > 1 else [] for i in range(copies)]
    children = [
        subprocess.Popen([*command, *e], env=env, stdout=subprocess.PIPE, text=True) for e in extra
    ]
    peak = 0.0
    while any(child.poll() is None for child in children):
        peak = max(peak, sum(tree_pss_mib(child.pid) for child in children))
        time.sleep(1.0)
    results = []
    for child in children:
        out = child.stdout.read() if child.stdout else ""
        child.wait()
        if child.returncode:
            raise subprocess.CalledProcessError(child.returncode, child.args)
        results.append(json.loads(out.strip().splitlines()[-1]))
    rss = max(sum(r["rss_mib"] for r in results), peak)
    return {"rate": sum(r["rate"] for r in results), "rss_mib": rss}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("roots", nargs="*", help="checkouts to compare (default: this one)")
    parser.add_argument("--agents", type=int, nargs="+", default=[3])
    parser.add_argument("--agent-steps", type=int, default=12_000)
    parser.add_argument("--repeats", type=int, default=3)
    pairs = [f"{r}+{a}" for r, a in PAIRS]
    parser.add_argument("--reprs", nargs="+", choices=pairs, default=pairs, metavar="REPR+ARCH")
    parser.add_argument("--no-peers", action="store_true")
    parser.add_argument(
        "--jobs",
        type=int,
        default=1,
        help="runs trained at once per measurement, each on its share of the cores, as "
        "baselines.reproduce --jobs runs them; their rates are summed (default 1)",
    )
    parser.add_argument(
        "--json",
        default=None,
        help="merge the last root's medians into this file (docs/training_rates.json is what "
        "baselines.reproduce --plan reads)",
    )
    parser.add_argument("--child", nargs="+", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        kind, *rest = args.child
        if kind == "peer":
            result = child_peer(rest[0], int(rest[1]))
        else:
            import tempfile

            repr_, arch = kind.split("+")
            agents, agent_steps, cores, *seed = (int(x) for x in rest)
            with tempfile.TemporaryDirectory() as tmp:
                result = child_train(
                    repr_, arch, agents, agent_steps, f"{tmp}/run", *seed[:1], cores=cores
                )
        print(json.dumps(result))
        return

    if args.jobs < 1:
        parser.error(f"--jobs must be >= 1, got {args.jobs}")
    roots: list[str | None] = list(args.roots) or [None]
    # reproduce's share of the cores for each of its --jobs runs (0: the command line's own)
    cores = max(1, len(os.sched_getaffinity(0)) // args.jobs) if args.jobs > 1 else 0
    suffix = f" jobs={args.jobs}" if args.jobs > 1 else ""
    jobs: list[tuple[str, list[str]]] = []
    for agents in args.agents:
        for pair in args.reprs:
            job = [pair, str(agents), str(args.agent_steps), str(cores)]
            jobs.append((f"{pair} N={agents}{suffix}", job))
    peers = [] if args.no_peers else [(p, ["peer", p, str(args.agent_steps)]) for p in PEERS]
    rates: dict[tuple[str, str], list[float]] = {}
    memory: dict[tuple[str, str], float] = {}
    for _ in range(args.repeats):
        for label, job in jobs:
            for root in roots:
                r = measure(root, job, args.jobs)
                rates.setdefault((label, str(root)), []).append(r["rate"])
                memory[(label, str(root))] = max(memory.get((label, str(root)), 0.0), r["rss_mib"])
        for label, job in peers:
            r = measure(None, job)
            rates.setdefault((label, "peer"), []).append(r["rate"])
            memory[(label, "peer")] = max(memory.get((label, "peer"), 0.0), r["rss_mib"])

    median = {key: statistics.median(v) for key, v in rates.items()}
    together = f", {args.jobs} runs at once, summed" if args.jobs > 1 else ""
    print(f"# training agent-steps/s, medians of {args.repeats} fresh processes{together}, ")
    print(f"# {args.agent_steps:,} agent-steps each, navigation, {time.strftime('%Y-%m-%d')}")
    names = [str(r) if r is not None else "this checkout" for r in roots]
    print("| run | " + " | ".join(names) + " | peak RSS (MiB) |")
    print("|---|" + "---:|" * len(roots) + "---:|")
    for label, _ in jobs:
        cells = [f"{median[(label, str(r))]:,.0f}" for r in roots]
        if len(roots) > 1:
            base = median[(label, str(roots[0]))]
            cells[1:] = [
                f"{median[(label, str(r))]:,.0f} ({median[(label, str(r))] / base:.2f}x)"
                for r in roots[1:]
            ]
        rss = max(memory[(label, str(r))] for r in roots)
        pair = label.split(" ")[0]
        name = PAIRS.get(tuple(pair.split("+")), pair)  # type: ignore[arg-type]
        print(
            f"| {name} {' '.join(label.split(' ')[1:])} | " + " | ".join(cells) + f" | {rss:.0f} |"
        )
    for label, _ in peers:
        print(f"| peer {label} | {median[(label, 'peer')]:,.0f} | {memory[(label, 'peer')]:.0f} |")
    if args.json:
        path = Path(args.json)
        record = json.loads(path.read_text()) if path.exists() else {"rates": {}}
        last = str(roots[-1])
        for label, _ in jobs:
            record["rates"][label] = median[(label, last)]
        record.setdefault("measurements", []).append(
            {
                "date": time.strftime("%Y-%m-%d"),
                "command": " ".join(["python", *sys.argv]),
                "runs": [label for label, _ in jobs],
            }
        )
        path.write_text(json.dumps(record, indent=2, sort_keys=True) + "\n")
    if peers and 3 in args.agents and args.jobs == 1:
        last = str(roots[-1])
        for ours, peer in (
            ("tracklets+gcn N=3", "sb3-mlp-mpe2"),
            ("pixels+cnn N=3", "sb3-cnn-vmpe"),
        ):
            if (ours, last) in median:
                ratio = median[(ours, last)] / median[(peer, "peer")]
                print(f"ratio {ours} ({names[-1]}) / {peer}: {ratio:.2f}x")


if __name__ == "__main__":
    main()
