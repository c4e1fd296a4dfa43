"""How the football tier's records here were made: its runs, one at a time per process, in this
order (the file the records call ``run_driver.py``).

Run from the repository root of a clean worktree of the commit the records name, with this file
copied there as ``run_driver.py``: ``SDL_VIDEODRIVER=dummy .venv-football/bin/python
run_driver.py STREAM`` for ``STREAM`` in ``gcn`` and ``cnn`` (two processes, one per core). Each
trains the same runs, with the same arguments and directories, as ``python -m
baselines.reproduce --tier football --out docs/results/football``, seed 0 of both tasks first;
``--report-only`` then builds the report (and measures the random policy once).
"""

import dataclasses
import sys
from pathlib import Path

from baselines.reproduce import finished
from baselines.tiers import TIERS, plan
from baselines.train import run

STREAMS = {"gcn": "Tracklets+GCN", "cnn": "None+CNN"}
out = Path("docs/results/football")
runs = [a for a in plan(TIERS["football"], out) if a.baseline == STREAMS[sys.argv[1]]]
runs.sort(key=lambda a: (a.seed, a.task != "football_3v1"))  # seed 0 of both tasks first
for args in runs:
    args = dataclasses.replace(args, threads=1)  # updates on one thread: two streams share 2 cores
    if finished(args) is None:
        resume = (Path(args.out) / "config.json").exists()
        r = run(args, resume=resume)
        print(
            f"{Path(args.out).name}: {r['final_metric']:.2f} ({r['wall_time_s']:.0f} s)", flush=True
        )
