"""Random play on every column of the paper's Table I, beside the paper's rows.

Run: ``.venv/bin/python scripts/random_levels.py [--episodes 100] [--max-cycles 100]``
(``--max-cycles``: every task at that episode length instead of its own).

Uniformly random actions on the evaluation episodes (seeds 10,000 onwards), in the paper's
convention (the team reward summed over the episode's steps and the N agents). A check of the
tasks' scales against the paper's numbers: random play should land near its weakest rows.
"""

from __future__ import annotations

import argparse

from baselines.envs import make_vmpe_vec_env
from baselines.evaluation import paper_reward, random_act, team_returns
from baselines.paper import TABLE1, TABLE1_COLUMNS, TASK_TITLES
from baselines.train import EVAL_SEED


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument(
        "--max-cycles", type=int, default=None, help="steps per episode (default: each task's)"
    )
    args = parser.parse_args()
    names = " / ".join(TABLE1)
    length = f", {args.max_cycles}-step episodes" if args.max_cycles else ""
    print(f"| column | random policy (vmpe{length}) | paper: {names} |")
    print("|---|---:|---|")
    for task, n in TABLE1_COLUMNS:
        venv = make_vmpe_vec_env(
            task, args.episodes, representation="state", N=n, max_cycles=args.max_cycles
        )
        team = team_returns(random_act(venv.num_envs, 5, 0), venv, n, seed=EVAL_SEED)
        paper = paper_reward(team, n)
        rows = " / ".join(f"{TABLE1[name][(task, n)][0]:.1f}" for name in TABLE1)
        title = TASK_TITLES[task].removeprefix("Visual ")
        print(f"| {title} N={n} | {paper.mean():.1f} ± {paper.std():.1f} | {rows} |")
        venv.close()


if __name__ == "__main__":
    main()
