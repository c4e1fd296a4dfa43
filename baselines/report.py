"""Markdown tables (the paper's Table I and II layouts) and training-curve figures of a study."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from baselines.config import EXTENSIONS, PAIRS
from baselines.paper import TABLE1, TABLE1_COLUMNS, TABLE2, TABLE3, TABLE3_COLUMNS, TASK_TITLES

Key = tuple[str, int]
ARCH_TITLES = {"typed_gcn": "GCN, one W_other per role"}
"""Table I's Arch. column where it is not the arch's name in capitals."""


def _fmt(mean: float, spread: float, digits: int = 1) -> str:
    return f"{mean:.{digits}f} ± {spread:.{digits}f}"


def _ours(runs: list[dict[str, Any]], metric: str = "final_metric", digits: int = 1) -> str:
    """A cell's figure over the seeds of ``runs``: mean ± std, or the one seed's value marked
    as such (its std would read as a spread of 0)."""
    mean, spread = seed_stats(runs, metric)
    if len(runs) < 2:
        return f"{mean:.{digits}f} (1 seed)"
    return _fmt(mean, spread, digits)


def unseen_of(result: dict[str, Any]) -> str:
    """A run's ``--unseen`` mode (``keep`` for runs written before the option existed)."""
    return result.get("unseen", "keep")


def group(results: Iterable[dict[str, Any]]) -> dict[tuple[str, str, int, float], list[dict]]:
    """Results by (baseline, task, N, drop rate), over seeds.

    The two ``--unseen`` modes never mix: only the ``keep`` runs (the paper's tracker) count
    when there are any, else the ``blank`` ones.
    """
    results = list(results)
    modes = {unseen_of(r) for r in results}
    wanted = "keep" if "keep" in modes else "blank"
    out: dict[tuple[str, str, int, float], list[dict]] = defaultdict(list)
    for r in results:
        if unseen_of(r) == wanted:
            out[(r["baseline"], r["task"], r["agents"], float(r["drop_rate"]))].append(r)
    return out


def seed_stats(runs: list[dict[str, Any]], metric: str = "final_metric") -> tuple[float, float]:
    """Mean and std over seeds of the final metric (``nan`` where a run lacks ``metric``)."""
    finals = np.array([r.get(metric, np.nan) for r in runs], dtype=np.float64)
    return float(finals.mean()), float(finals.std())


def few_seeds(*groups: list[dict[str, Any]]) -> str:
    """``""``, or a note for a check when one of its groups has fewer than two seeds: its
    ``±`` is then 0, and no spread can back the verdict yet."""
    fewest = min(len(g) for g in groups)
    return "" if fewest >= 2 else f"; {fewest} seed only: no spread yet"


def played_deterministic(result: dict[str, Any]) -> bool:
    """Whether a run also played its evaluations with the most likely actions
    (``TrainArgs.eval_deterministic``; every run recorded before the option existed did): its
    ``final_metric_deterministic`` is a number, not ``None``."""
    return result.get("final_metric_deterministic") is not None


Reference = dict[tuple[str, int], tuple[float, float]]
"""``{(task, N): (mean, std over seeds)}`` of the random policy."""


def table1(
    results: list[dict[str, Any]],
    reference: Reference | None = None,
    metric: str = "final_metric",
) -> str:
    """Table I layout: rows = baselines, columns = (task, N); each cell ours, then the paper's.

    Rows beyond the paper's (``EXTENSIONS``) and reference runs (``REFERENCES``, e.g.
    State+MLP) follow the paper's rows where they have runs, and ``reference``, the random
    policy's figures, is the last row (the paper has none of these). ``metric``: the runs'
    field to show.
    """
    groups = group(results)
    head = ["Inter. Rep.", "Arch."]
    for task, n in TABLE1_COLUMNS:
        head.append(f"{TASK_TITLES[task].removeprefix('Visual ')} N={n}: ours / paper")
    head.append("train agent-steps/s (ours)")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (rep, arch), name in PAIRS.items():
        paper_row = TABLE1.get(name)  # None for the references, which the paper does not have
        runs_by_cell = [groups.get((name, task, n, 0.0), []) for task, n in TABLE1_COLUMNS]
        if paper_row is None and not any(runs_by_cell):
            continue
        label = {"pixels": "None"}.get(rep, rep.capitalize())
        if not paper_row:
            label += " (beyond the paper)" if (rep, arch) in EXTENSIONS else " (reference)"
        cells = [label, ARCH_TITLES.get(arch, arch.upper())]
        speeds = []
        for (task, n), runs in zip(TABLE1_COLUMNS, runs_by_cell, strict=True):
            paper = _fmt(*paper_row[(task, n)]) if paper_row else "—"
            ours = _ours(runs, metric) if runs else "—"
            cells.append(f"**{ours}** / {paper}" if runs and paper_row else f"{ours} / {paper}")
            speeds += [r["agent_steps_per_s"] for r in runs]
        cells.append(f"{np.mean(speeds):,.0f}" if speeds else "—")
        lines.append("| " + " | ".join(cells) + " |")
    if reference:
        cells = ["Random policy", "—"]
        for task, n in TABLE1_COLUMNS:
            ref = reference.get((task, n))
            cells.append(f"{_fmt(*ref)} / —" if ref else "— / —")
        lines.append("| " + " | ".join([*cells, "—"]) + " |")
    return "\n".join(lines)


def table3(
    results: list[dict[str, Any]],
    reference: Reference | None = None,
    metric: str = "final_metric",
    digits: int = 2,
) -> str:
    """Table III layout (GFootball): rows = None+CNN and Tracklets+GCN, columns = the paper's six
    tasks; each cell ours, then the paper's (``—`` where a task was not run). ``reference``: the
    random policy's row. ``metric``: the runs' field to show."""
    groups = group(results)
    head = ["Inter. Rep.", "Arch."]
    head += [f"{TASK_TITLES[task]} N={n}: ours / paper" for task, n in TABLE3_COLUMNS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, paper_row in TABLE3.items():
        label, arch = name.split("+")
        cells = [label, arch]
        for task, n in TABLE3_COLUMNS:
            runs = groups.get((name, task, n, 0.0), [])
            paper = _fmt(*paper_row[(task, n)], digits=digits)
            ours = f"**{_ours(runs, metric, digits)}**" if runs else "—"
            cells.append(f"{ours} / {paper}")
        lines.append("| " + " | ".join(cells) + " |")
    if reference:
        cells = ["Random policy", "—"]
        for key in TABLE3_COLUMNS:
            ref = reference.get(key)
            cells.append(f"{_fmt(*ref, digits=digits)} / —" if ref else "— / —")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table2(results: list[dict[str, Any]], rates: Iterable[float] = (0.0, 0.1, 0.2, 0.4)) -> str:
    """Table II layout: rows = (task, N), columns = drop rates; Tracklets+GCN, ours / paper."""
    groups = group(results)
    rates = tuple(rates)
    head = ["Dropout rate", *[f"{round(100 * r)}%: ours / paper" for r in rates]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (task, n), paper in TABLE2.items():
        cells = [f"{TASK_TITLES[task]} (N={n})"]
        for rate in rates:
            runs = groups.get(("Tracklets+GCN", task, n, rate), [])
            ref = _fmt(*paper[rate], digits=1) if rate in paper else "—"
            cells.append(f"**{_ours(runs)}** / {ref}" if runs else f"— / {ref}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def claims(results: list[dict[str, Any]], reference: Reference | None = None) -> list[str]:
    """The issue's acceptance checks, one line each, with the numbers; with ``reference``,
    also whether each baseline beats the random policy by more than the seed spread."""
    groups = group(results)
    out = []
    for task, n in TABLE1_COLUMNS:
        gcn = groups.get(("Tracklets+GCN", task, n, 0.0))
        if not gcn:
            continue
        g_mean, g_std = seed_stats(gcn)
        if reference and (task, n) in reference:
            r_mean, r_std = reference[(task, n)]
            for name in PAIRS.values():
                runs = groups.get((name, task, n, 0.0))
                if not runs:
                    continue
                b_mean, b_std = seed_stats(runs)
                gap, spread = b_mean - r_mean, max(b_std, r_std)
                verdict = "yes" if gap > spread else "no"
                out.append(
                    f"- {task} N={n}: {name} beats the random policy by more than the seed "
                    f"spread: {verdict} ({b_mean:.1f} ± {b_std:.1f} vs {r_mean:.1f} ± "
                    f"{r_std:.1f}, gap {gap:+.1f}{few_seeds(runs)})"
                )
        for other in ("None+CNN", "Segmentation+CNN", "Tracklets+MLP"):
            runs = groups.get((other, task, n, 0.0))
            if not runs:
                continue
            o_mean, o_std = seed_stats(runs)
            gap, spread = g_mean - o_mean, max(g_std, o_std)
            if other == "Tracklets+MLP":
                verdict = "holds" if gap >= 0 else "does NOT hold"
                claim = "GCN >= MLP"
            else:
                verdict = "holds" if gap > spread else "does NOT hold"
                claim = f"GCN beats {other} by more than the seed spread"
            out.append(
                f"- {task} N={n}: {claim}: {verdict} (GCN {g_mean:.1f} ± {g_std:.1f}, "
                f"{other} {o_mean:.1f} ± {o_std:.1f}, gap {gap:+.1f}, spread {spread:.1f}"
                f"{few_seeds(gcn, runs)})"
            )
    return out


def football_claims(results: list[dict[str, Any]], reference: Reference | None = None) -> list[str]:
    """Table III's checks, one line each, with the numbers: Tracklets+GCN vs None+CNN on the
    paper's metric (the best evaluation), and each against the random policy on the mean of the
    last ten evaluations (a maximum over evaluations would favour any policy over one mean)."""
    groups = group(results)
    out = []
    for task, n in TABLE3_COLUMNS:
        gcn, cnn = (groups.get((name, task, n, 0.0)) for name in ("Tracklets+GCN", "None+CNN"))
        if gcn and cnn:
            (g, gs), (c, cs) = seed_stats(gcn), seed_stats(cnn)
            verdict = "holds" if g - c > max(gs, cs) else "does NOT hold"
            out.append(
                f"- {TASK_TITLES[task]} N={n}: GCN beats None+CNN by more than the seed spread "
                f"(best evaluation): {verdict} (GCN {g:.2f} ± {gs:.2f}, CNN {c:.2f} ± {cs:.2f}"
                f"{few_seeds(gcn, cnn)})"
            )
        if not reference or (task, n) not in reference:
            continue
        r_mean, r_std = reference[(task, n)]
        for name, runs in (("Tracklets+GCN", gcn), ("None+CNN", cnn)):
            if not runs:
                continue
            m, sd = seed_stats(runs, "final_metric_last_ten")
            verdict = "yes" if m - r_mean > max(sd, r_std) else "no"
            out.append(
                f"- {TASK_TITLES[task]} N={n}: {name} beats the random policy by more than the "
                f"seed spread (mean of the last ten evaluations): {verdict} ({m:.2f} ± {sd:.2f} "
                f"vs {r_mean:.2f} ± {r_std:.2f}{few_seeds(runs)})"
            )
    return out


def curves_png(
    results: list[dict[str, Any]], path: str | Path, reference: Reference | None = None
) -> Path:
    """Evaluation reward vs agent-steps: mean over seeds and the min-max band, per study cell;
    the random policy's level (``reference``) as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = group(results)
    panels = sorted({(task, n) for (_, task, n, rate) in groups if rate == 0.0})
    dropout = sorted({(task, n) for (_, task, n, rate) in groups if rate > 0.0})
    items = [(task, n, False) for task, n in panels] + [(task, n, True) for task, n in dropout]
    cols = min(3, max(1, len(items)))
    rows = max(1, -(-len(items) // cols))  # one empty panel when no run has finished
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.6 * rows), squeeze=False)
    for ax, (task, n, is_drop) in zip(axes.flat, items, strict=False):
        for (name, t, k, rate), runs in sorted(groups.items()):
            if (t, k) != (task, n) or (is_drop and name != "Tracklets+GCN"):
                continue
            if not is_drop and rate != 0.0:
                continue
            label = f"drop {round(100 * rate)}%" if is_drop else name
            length = min(len(r["evaluations"]) for r in runs)
            if length == 0:
                continue
            # Mean over seeds: GFootball's evaluations fall at different agent-steps per seed.
            steps = np.array(
                [[e["agent_steps"] for e in r["evaluations"][:length]] for r in runs]
            ).mean(axis=0)
            values = np.array([[e["mean"] for e in r["evaluations"][:length]] for r in runs])
            ax.plot(steps, values.mean(axis=0), label=label)
            ax.fill_between(steps, values.min(axis=0), values.max(axis=0), alpha=0.2)
        if reference and (task, n) in reference:
            ax.axhline(reference[(task, n)][0], color="grey", ls="--", lw=1, label="random policy")
        title = f"{TASK_TITLES[task]} N={n}" + (" (Tracklets+GCN dropout)" if is_drop else "")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("agent-steps")
        ax.set_ylabel("evaluation reward")
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(items) :]:
        ax.axis("off")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
