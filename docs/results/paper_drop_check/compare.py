"""Each finished run here against the paper tier's record of the same name: the final metric
before (the tier) and with the detection dropping's own random stream (here), paired by seed.

``.venv/bin/python docs/results/paper_drop_check/compare.py`` from the repository root prints
the Markdown table of this folder's README.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
TIER = HERE.parent / "paper"


def final_metrics() -> dict[str, list[tuple[int, float, float]]]:
    """Per cell (a run name without its seed): (seed, tier's final metric, this run's)."""
    cells: dict[str, list[tuple[int, float, float]]] = {}
    for path in sorted((HERE / "runs").glob("*/results.json")):
        new = json.loads(path.read_text())
        if new["status"] != "done":
            continue
        old = json.loads((TIER / "runs" / path.parent.name / "results.json").read_text())
        cell = path.parent.name.rsplit("_s", 1)[0]
        cells.setdefault(cell, []).append((new["seed"], old["final_metric"], new["final_metric"]))
    return cells


def main() -> None:
    print("| run | seeds | tier (before) | here (own stream) | paired difference |")
    print("|---|---|---:|---:|---:|")
    for cell, runs in final_metrics().items():
        runs.sort()
        old = np.array([r[1] for r in runs])
        new = np.array([r[2] for r in runs])
        paired = ", ".join(f"{d:+.1f}" for d in new - old)
        print(
            f"| {cell} | {', '.join(str(r[0]) for r in runs)} | {old.mean():.1f} ± {old.std():.1f}"
            f" | {new.mean():.1f} ± {new.std():.1f} | {(new - old).mean():+.1f} ({paired}) |"
        )


if __name__ == "__main__":
    main()
