"""The SB3 and RLlib engines on the same runs: learning curves and throughput, side by side.

    .venv-rllib/bin/python benchmarks/engine_comparison.py --out docs/rllib/comparison \\
        [--timesteps 200000] [--seed 0] [--threads 0] [--plot-only]

Trains State+MLP and Tracklets+GCN on navigation N = 3 with each engine (``baselines.train.run``
in this process, one run at a time, the default ``PPOConfig``, 20 evaluations of 20 episodes),
keeps each run's record (``results.json``, ``evaluations.csv``) under ``OUT/records/``, and writes
``OUT/curves.png`` (sampled and most-likely-action evaluations against agent-steps) and
``OUT/summary.md``. A run whose record is finished is not trained again. Ray's files go to a
temporary HOME.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

PAIRS = (("state", "mlp"), ("tracklets", "gcn"))
ENGINES = ("sb3", "rllib")
RECORDS = ("results.json", "evaluations.csv")


def train_missing(out: Path, timesteps: int, seed: int, threads: int, work: Path) -> None:
    """Train every run of the comparison without a finished record in ``out``."""
    from baselines.config import TrainArgs
    from baselines.results import read_json
    from baselines.train import run

    for rep, arch in PAIRS:
        for engine in ENGINES:
            name = f"navigation_N3_{rep}_{arch}_{engine}_s{seed}"
            record = out / "records" / name
            if (record / "results.json").exists():
                if read_json(record / "results.json")["status"] == "done":
                    continue
            args = TrainArgs(
                repr=rep,
                arch=arch,
                timesteps=timesteps,
                seed=seed,
                evaluations=20,
                eval_episodes=20,
                checkpoints=1,
                progress=False,
                out=str(work / name),
                engine=engine,
                threads=threads,
            )
            results = run(args)
            record.mkdir(parents=True, exist_ok=True)
            for file in RECORDS:
                shutil.copy2(work / name / file, record / file)
            print(
                f"{results['baseline']} {engine}: final {results['final_metric']:.1f} "
                f"({results['agent_steps_per_s']:.0f} agent-steps/s)",
                flush=True,
            )


def plot(out: Path) -> None:
    """``curves.png`` and ``summary.md`` from the records in ``out/records``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from baselines.results import read_json

    records = [read_json(p) for p in sorted((out / "records").glob("*/results.json"))]
    fig, axes = plt.subplots(1, len(PAIRS), figsize=(11, 4), sharey=False)
    lines = [
        "| baseline | engine | final metric, sampled | final metric, most likely | "
        "train agent-steps/s | wall time, s | commit |",
        "|---|---|---|---|---|---|---|",
    ]
    for ax, (rep, arch) in zip(axes, PAIRS, strict=True):
        for r in records:
            if (r["repr"], r["arch"]) != (rep, arch):
                continue
            engine = r["config"].get("engine", "sb3")
            steps = [e["agent_steps"] for e in r["evaluations"]]
            colour = "tab:blue" if engine == "sb3" else "tab:orange"
            ax.plot(steps, [e["mean"] for e in r["evaluations"]], color=colour, label=engine)
            ax.plot(
                steps,
                [e["deterministic_mean"] for e in r["evaluations"]],
                color=colour,
                linestyle="--",
                label=f"{engine}, most likely actions",
            )
            ax.set_title(f"{r['baseline']}, navigation N=3")
            lines.append(
                f"| {r['baseline']} | {engine} | {r['final_metric']:.1f} | "
                f"{r['final_metric_deterministic']:.1f} | {r['agent_steps_per_s']:.0f} | "
                f"{r['wall_time_s']:.0f} | `{r['versions']['commit'][:12]}` |"
            )
        ax.xaxis.set_major_formatter(lambda x, _: f"{x / 1000:.0f}k")
        ax.set_xlabel("agent-steps")
        ax.set_ylabel("evaluation reward (paper convention)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=100)
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="docs/rllib/comparison")
    p.add_argument("--timesteps", type=int, default=200_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--threads", type=int, default=0, help="torch update threads of every run (0: all cores)"
    )
    p.add_argument("--plot-only", action="store_true", help="train nothing, redraw the figure")
    ns = p.parse_args()
    out = Path(ns.out)
    if not ns.plot_only:
        home = tempfile.mkdtemp(prefix="ray")
        os.environ["HOME"] = os.environ["RAY_TMPDIR"] = home
        with tempfile.TemporaryDirectory() as work:
            train_missing(out, ns.timesteps, ns.seed, ns.threads, Path(work))
    plot(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
