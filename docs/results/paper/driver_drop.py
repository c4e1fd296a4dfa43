"""The paper tier's Table II runs on navigation N = 3 with ``--unseen keep`` (the paper's
tracker), seed 0 at every drop rate first, then seed 1, then seed 2: the same runs, arguments
and directories as ``python -m baselines.reproduce --tier paper --out docs/results/paper``
plans for them, each with one torch thread and its arenas in-process, as the other drivers.

Run from the repository root of a clean worktree: ``SDL_VIDEODRIVER=dummy .venv/bin/python
run_driver_drop.py``; a second process at once with ``reverse`` takes the runs from the other
end (seed 2 at 40 % first); stop one before they meet (neither knows what the other is
training).
"""

import dataclasses
import sys
from pathlib import Path

from baselines.reproduce import TIERS, finished, plan, run_one, to_dict

if __name__ == "__main__":
    out = Path("docs/results/paper")
    tier = dataclasses.replace(
        TIERS["paper"], cells=(), dropout_cells=(("navigation", 3),), dropout_unseen=("keep",)
    )
    runs = sorted(plan(tier, out), key=lambda a: a.seed)  # stable: rates in order per seed
    if sys.argv[1:] == ["reverse"]:
        runs.reverse()
    for args in runs:
        args = dataclasses.replace(args, threads=1, env_workers=1)
        if finished(args) is None:
            r = run_one(to_dict(args))  # resumes an interrupted run
            print(
                f"{Path(args.out).name}: {r['final_metric']:.1f} ({r['wall_time_s']:.0f} s)",
                flush=True,
            )
