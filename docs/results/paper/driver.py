"""How the paper tier's records here were made: its Table I runs, one baseline and one cell at a
time, in this order (the file the records call ``run_driver.py``, reformatted).

Run from the repository root: ``SDL_VIDEODRIVER=dummy .venv/bin/python run_driver.py``, with
this file copied there. It trains the same runs, with the same arguments and directories, as
``python -m baselines.reproduce --tier paper --out docs/results/paper --tasks TASK --baselines
NAME``, without that cell's Table II runs. The first order was push N = 3 (Tracklets+GCN, then
State+MLP) at 1M agent-steps: those runs are docs/results/push_1m.

Later orders, each in a clean worktree of the commit its records name (``-dirty``: the
untracked driver and the new records), with only ``ORDER`` changed:

- ``00b62de``: prey and predator N = 6, then navigation N = 6 (Tracklets+GCN, State+MLP,
  Tracklets+MLP each); then, as ``run_driver_push.py``, push N = 3 and N = 6 at 3M (State+MLP,
  then Tracklets+GCN).
- ``99a15f3``: navigation N = 3, None+CNN then Segmentation+CNN.
- ``37d77f3``: push N = 3, Tracklets+GCN (seeds 1, 2) then Tracklets+MLP, with ``jobs=2`` (two
  runs at a time, one torch thread each) and the loop under ``if __name__ == "__main__":``
  (the spawned workers import this file).
- ``ed40ffc``: two processes at once, ``run_driver.py mlp`` (push N = 3 Tracklets+MLP seeds 1
  and 2, then push N = 6 Tracklets+MLP) and ``run_driver.py gcn`` (push N = 6 Tracklets+GCN),
  ``jobs=1`` each.
- ``Tracklets+TypedGCN``, the extension row (2026-12-25 on): run in place, from the root of a
  clean worktree, ``python docs/results/paper/driver.py STREAM /work/runs/typed`` (the runs'
  directories outside the worktree, so the records name a clean commit), two streams at once,
  as ``STREAMS`` below. ``typed_push6``'s seeds 1 and 2 were finished two at once, with
  ``2`` as a third argument (``JOBS``; from a copy of this loop, ``/work/probe/typed6_jobs2.py``,
  which the records name).
"""

import dataclasses
import sys
from pathlib import Path

import baselines.reproduce as rp
from baselines.reproduce import reproduce
from baselines.tiers import TIERS

TYPED = "Tracklets+TypedGCN"
STREAMS = {
    "mlp": [("push", 3, "Tracklets+MLP"), ("push", 6, "Tracklets+MLP")],
    "gcn": [("push", 6, "Tracklets+GCN")],
    "typed_long": [("push", 3, TYPED)],
    "typed_short": [(t, n, TYPED) for n in (3, 6) for t in ("navigation", "prey_predator")],
    "typed_push6": [("push", 6, TYPED)],
    "push6_k7": [("push", 6, "Tracklets+GCN"), ("push", 6, "Tracklets+MLP")],
}
if __name__ == "__main__":
    out = Path(sys.argv[2] if len(sys.argv) > 2 else "docs/results/paper")
    jobs = int(sys.argv[3]) if len(sys.argv) > 3 else 1  # runs at once
    rp.available_cores = lambda: jobs  # one update thread per run: the machine is shared
    for task, n, name in STREAMS[sys.argv[1]]:
        tier = dataclasses.replace(TIERS["paper"], cells=((task, n),), dropout_cells=())
        reproduce(tier, out, jobs=jobs, log=sys.stdout, only=(name,))
