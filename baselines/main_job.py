"""The main job: train Tracklets+GCN on navigation N=3, then show what it learnt.

Example::

    python -m baselines.main_job --out runs/main

Steps: (1) ``baselines.train`` with ``--repr tracklets --arch gcn`` on ``navigation`` N=3 for a
fixed agent-step budget (``--timesteps``; the scores do not depend on the machine's speed, and
the same command gives them bit for bit on the same CPU type, its GCN updating on one thread
by default;
``--minutes`` can cap the wall time instead); (2) evaluation of the trained team and of a
uniformly random policy on the same episodes; (3) ``curve.png``, the learning curve with the
random policy's level; (4) ``trained.gif`` and ``random.gif``, one episode each, the tracks and
agent 0's graph drawn over the frames; (5) ``summary.json``. All of it goes to ``--out``.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from baselines.config import DEVICES, TrainArgs
from baselines.envs import make_vmpe_vec_env
from baselines.evaluate import evaluate
from baselines.evaluation import action_stream, random_act
from baselines.gif import record_gif
from baselines.results import write_json
from baselines.train import EVAL_SEED, run

BUDGET = 750_000
"""Default training budget in agent-steps: about 5 minutes in all on this project's 2-core
machine (docs/results/main_job)."""


@dataclass
class MainJobArgs:
    """Arguments of the main job.

    Attributes:
        timesteps: agent-step budget of the training.
        minutes: optional wall-time cap of the training (0: none); a capped run trains fewer
            agent-steps on a slower machine, so its scores depend on the machine.
        out: output directory.
        seed: training seed.
        episodes: evaluation episodes for the trained-vs-random comparison.
        device: ``auto``, ``cpu`` or ``cuda``.
        threads: the cores the PPO updates may use (``TrainArgs.threads``; 0: every core);
            the GCN's update computes the same on any (``baselines.ppo.SplitUpdatePPO``).
        env_workers: processes that step the training arenas (``TrainArgs.env_workers``; 0:
            one per core; the command line's default); the scores do not depend on it.
    """

    timesteps: int = BUDGET
    minutes: float = 0.0
    out: str = "runs/main"
    seed: int = 0
    episodes: int = 100
    device: str = "auto"
    threads: int = 0
    env_workers: int = 1


def curve_png(results: dict[str, Any], random_mean: float, path: Path) -> Path:
    """The evaluation reward over training, with the random policy's level."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    evals = results["evaluations"]
    fig, ax = plt.subplots(figsize=(6, 3.8))
    x = [e["agent_steps"] for e in evals]
    y = [e["mean"] for e in evals]
    lo = [e["mean"] - e["std"] for e in evals]
    hi = [e["mean"] + e["std"] for e in evals]
    ax.plot(x, y, marker="o", ms=3, label="Tracklets+GCN (PPO), sampled actions")
    ax.plot(
        x,
        [e["deterministic_mean"] for e in evals],
        ls=":",
        color="C0",
        label="most likely actions",
    )
    ax.fill_between(x, lo, hi, alpha=0.2)
    ax.axhline(random_mean, color="grey", ls="--", label="random policy")
    ax.set_xlabel("agent-steps")
    ax.set_ylabel("evaluation reward (paper convention)")
    ax.set_title("Visual cooperative navigation, N=3")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main_job(a: MainJobArgs) -> dict[str, Any]:
    """Train, evaluate against a random policy, and write the curve, the GIFs and a summary."""
    out = Path(a.out)
    train_args = TrainArgs(
        task="navigation",
        agents=3,
        repr="tracklets",
        arch="gcn",
        timesteps=a.timesteps,
        seed=a.seed,
        out=str(out / "train"),
        evaluations=30,
        eval_episodes=20,
        max_minutes=a.minutes,
        progress=sys.stderr.isatty(),
        device=a.device,
        threads=a.threads,
        env_workers=a.env_workers,
    )
    results = run(train_args, resume=(out / "train" / "config.json").exists())
    ev = evaluate(
        out / "train",
        episodes=a.episodes,
        gif=out / "trained.gif",
        random_baseline=True,
        device=a.device,
    )
    one = make_vmpe_vec_env(num_arenas=1, **train_args.env_kwargs())
    record_gif(
        random_act(one.num_envs, 5, action_stream(EVAL_SEED)),
        one,
        out / "random.gif",
        seed=EVAL_SEED,
    )
    one.close()
    curve_png(results, ev["random"]["mean"], out / "curve.png")
    summary = {
        "trained": {
            k: ev[k]
            for k in ("mean", "std", "team_mean", "team_std")
            for k in (k, f"deterministic_{k}")
        },
        "random": ev["random"],
        "episodes": a.episodes,
        "final_metric": results["final_metric"],
        "agent_steps": results["agent_steps"],
        "wall_time_s": results["wall_time_s"],
        "agent_steps_per_s": results["agent_steps_per_s"],
        "files": {name: str(out / name) for name in ("curve.png", "trained.gif", "random.gif")},
    }
    write_json(out / "summary.json", summary)
    return summary


def main(argv: list[str] | None = None) -> int:
    """Entry point."""
    p = argparse.ArgumentParser(
        prog="python -m baselines.main_job", description=__doc__.split("\n\n")[0]
    )
    d = MainJobArgs()
    p.add_argument("--timesteps", type=int, default=d.timesteps, help="agent-step budget")
    p.add_argument(
        "--minutes", type=float, default=d.minutes, help="optional training wall-time cap"
    )
    p.add_argument("--out", default=d.out)
    p.add_argument("--seed", type=int, default=d.seed)
    p.add_argument("--episodes", type=int, default=d.episodes)
    p.add_argument("--device", choices=DEVICES, default=d.device, help="auto: a GPU if any")
    p.add_argument(
        "--threads",
        type=int,
        default=d.threads,
        help="cores the PPO updates may use (0: every core; the scores do not depend on it)",
    )
    p.add_argument(
        "--env-workers",
        type=int,
        default=0,
        help="processes that step the training arenas (0: one per core; same scores)",
    )
    ns = p.parse_args(argv)
    if ns.minutes < 0 or ns.timesteps < 1:
        print(
            "baselines.main_job: error: --timesteps must be >= 1 and --minutes >= 0 (0: no cap)",
            file=sys.stderr,
        )
        return 2
    try:
        s = main_job(
            MainJobArgs(
                ns.timesteps,
                ns.minutes,
                ns.out,
                ns.seed,
                ns.episodes,
                ns.device,
                ns.threads,
                ns.env_workers,
            )
        )
    except (ValueError, FileExistsError) as err:
        print(f"baselines.main_job: error: {err}", file=sys.stderr)
        return 2
    t, r = s["trained"], s["random"]
    print(
        f"Tracklets+GCN, navigation N=3, {s['agent_steps']} agent-steps in "
        f"{s['wall_time_s']:.0f} s: trained {t['mean']:.1f} ± {t['std']:.1f} vs random "
        f"{r['mean']:.1f} ± {r['std']:.1f} over the same {s['episodes']} episodes "
        f"(higher is better; sampled actions, the protocol; most likely actions: "
        f"{t['deterministic_mean']:.1f} ± {t['deterministic_std']:.1f})"
    )
    print(
        f"curve: {s['files']['curve.png']}; GIFs: {s['files']['trained.gif']}, "
        f"{s['files']['random.gif']}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
