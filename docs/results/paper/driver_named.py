"""The paper tier's runs named on the command line (their directory names under
docs/results/paper/runs), in that order: the same runs, arguments and directories as ``python -m
baselines.reproduce --tier paper --out docs/results/paper`` plans for them, each with one torch
thread (unless ``--threads``) and its arenas in-process, as the other drivers. A run already
finished is skipped; an interrupted one resumes from its newest checkpoint
(``reproduce.run_one``).

Run from the repository root of a clean worktree, with this file copied there as
``run_named.py``: ``SDL_VIDEODRIVER=dummy .venv/bin/python run_named.py [--threads T] NAME ...``
(``--threads 2`` for a run alone on the 2-core machine: its updates on both cores; the thread
count changes a run's last bits, not what it is). The records name the whole command. Used
from 2026-12-18 (the third session of that day) at ``ed40ffc``, two processes at once with
disjoint lists of names.

The first Table II runs (navigation N = 3, ``--unseen keep``) name ``run_driver_drop.py``: the
same loop over a fixed order, seed 0 at 10, 20 and 40 % first, then seed 1, then seed 2, and a
second process with ``reverse`` from the other end. That is this file with the names in that
order, e.g. ``run_named.py navigation_N3_tracklets_gcn_drop10_s0
navigation_N3_tracklets_gcn_drop20_s0 ...``.
"""

import dataclasses
import sys
from pathlib import Path

from baselines.config import to_dict
from baselines.reproduce import finished, run_one
from baselines.tiers import TIERS, plan

if __name__ == "__main__":
    out = Path("docs/results/paper")
    by_name = {Path(a.out).name: a for a in plan(TIERS["paper"], out)}
    names, threads = sys.argv[1:], 1
    if names[:1] == ["--threads"]:
        threads, names = int(names[1]), names[2:]
    for name in names:
        args = dataclasses.replace(by_name[name], threads=threads, env_workers=1)
        if finished(args) is None:
            r = run_one(to_dict(args))  # resumes an interrupted run
            print(f"{name}: {r['final_metric']:.1f} ({r['wall_time_s']:.0f} s)", flush=True)
