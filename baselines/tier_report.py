"""The report of a tier's finished runs: ``results.md`` (the paper's table layouts beside the
paper's numbers, checks), ``curves.png`` and ``summary.json``, written from the records alone
(``baselines.reproduce`` plans, trains and calls :func:`write_report`)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from baselines.report import (
    Reference,
    claims,
    curves_png,
    football_claims,
    played_deterministic,
    table1,
    table2,
    table3,
    unseen_of,
)
from baselines.results import write_json

if TYPE_CHECKING:
    from baselines.tiers import Tier


def write_report(
    tier: Tier,
    out: Path,
    results: list[dict[str, Any]],
    reference: Reference,
    planned: int | None = None,
    command: str | None = None,
) -> dict[str, Any]:
    """``results.md``, ``curves.png`` and ``summary.json`` in ``out``, of the finished runs
    ``results`` and the random policy's ``reference`` (task, N) -> (mean, std).

    Everything in them comes from the runs' records and ``random_policy.json``, so the same
    records give the same files, byte for byte, on any machine and at any later commit.
    """
    curves_png(results, out / "curves.png", reference)
    first = results[0] if results else {}
    command = command or f"python -m baselines.reproduce --tier {tier.name} --out {out}"
    commits = _counts(r.get("versions", {}).get("commit", "unknown") for r in results)
    machines = _counts(
        f"{r['versions']['machine']} ({r['versions']['processor']}), torch {r['versions']['torch']}"
        for r in results
        if "versions" in r
    )
    wall = sum(r["wall_time_s"] for r in results)
    planned = len(results) if planned is None else planned
    head = [
        f"# {'GFootball' if tier.football else 'VMPE'} baselines: {tier.name} tier",
        "",
        f"- runs finished: {len(results)} of {planned}; train the missing ones with "
        f"`{command}`, rebuild this report from the records with `{command} --report-only`",
        f"- commits of the runs: {commits or '—'}",
        f"- machines of the runs: {machines or '—'}",
        f"- wall time of the runs, summed: {wall / 3600:.1f} h (each run's command, commit, "
        f"machine and wall time are in its record, runs/NAME/results.json)",
    ]
    body = (
        _football_body(tier, results, reference, first)
        if tier.football
        else _vmpe_body(tier, results, reference, first)
    )
    (out / "results.md").write_text("\n".join(head + body))
    summary = {
        "tier": tier.name,
        "runs_finished": len(results),
        "runs_planned": planned,
        "wall_time_of_runs_s": round(wall, 1),
        "random_policy": [
            {"task": task, "agents": n, "mean": m, "std": sd}
            for (task, n), (m, sd) in reference.items()
        ],
        "commits": commits,
        "command": command,
        "runs": [
            {
                k: r.get(k)
                for k in (
                    "baseline",
                    "task",
                    "agents",
                    "seed",
                    "drop_rate",
                    "final_metric",
                    "final_metric_team",
                    "final_metric_deterministic",
                    "agent_steps",
                    "agent_steps_per_s",
                    "wall_time_s",
                )
            }
            | {"unseen": unseen_of(r)}
            for r in results
        ],
    }
    write_json(out / "summary.json", summary)
    return summary


def _vmpe_body(
    tier: Tier, results: list[dict[str, Any]], reference: Reference, first: dict[str, Any]
) -> list[str]:
    """The report below its head for a vmpe tier: Table I and II layouts, checks, curves."""
    return [
        f"- budget: {tier.budget_text()}, seeds "
        f"{list(tier.seeds)}, {tier.evaluations} evaluations of {tier.eval_episodes} episodes "
        f"per run; final metric = mean of the last ten evaluations; ± = std over seeds",
        "- evaluation: actions sampled from the policy, as PIC evaluates with its exploration "
        "noise on" + _deterministic_text(results, tier),
        f"- reward: {first.get('reward_convention', '')}",
        "- the paper trained MADDPG for 60,000 episodes; ours is parameter-shared PPO with "
        "one set of hyperparameters for all representations: " + tier.ppo_text(),
        "",
        "## Table I layout: final metric, ours / paper",
        "",
        table1(results, reference),
        "",
        "The random-policy row: uniformly random actions on the same evaluation episodes "
        f"({tier.random_repeats} repeats per seed, like the final metric's ten evaluations).",
        "",
        "## Table II layout: Tracklets+GCN vs detection drop rate, ours / paper",
        "",
        table2(results, (0.0, *tier.drop_rates)),
        "",
        "A detection is dropped before tracking; the tracker keeps the missed track's last role "
        "and position (the seen flag is 0).",
        "",
        *_blank_table(results, tier),
        *_checks_and_curves(
            claims(results, reference),
            results,
            tier,
            "## Table I layout, most likely actions (deterministic evaluation), ours / paper",
            lambda played: table1(played, None, metric="final_metric_deterministic"),
        ),
    ]


def _football_body(
    tier: Tier, results: list[dict[str, Any]], reference: Reference, first: dict[str, Any]
) -> list[str]:
    """The report below its head for a GFootball tier: the Table III layout, checks, curves."""
    return [
        f"- budget: {tier.budget_text()}, seeds {list(tier.seeds)}; {tier.eval_episodes} "
        f"evaluation episodes every {tier.eval_every_episodes} training episodes (the paper's "
        "schedule); final metric = the best evaluation's mean score difference (the paper's "
        "absolute metric); ± = std over seeds",
        "- evaluation: actions sampled from the policy" + _deterministic_text(results, tier),
        f"- reward: {first.get('reward_convention', '')}",
        "- images: the CNN and the detector see the super mini-map drawn as an RGB image "
        "(docs/football.md); the paper's CNN saw rendered frames, and its detector was a YOLOv3",
        "- PPO: one set of hyperparameters for both representations, vmpe's: " + tier.ppo_text(),
        "",
        "## Table III layout: the best evaluation's score difference, ours / paper",
        "",
        table3(results, reference),
        "",
        "The random-policy row: uniformly random actions on the same evaluation episodes "
        f"({tier.random_repeats} repeats per seed): one mean, not the best of many evaluations.",
        "",
        "## The mean of the last ten evaluations (vmpe's final metric), ours / paper's best",
        "",
        table3(results, reference, metric="final_metric_last_ten"),
        "",
        *_checks_and_curves(
            football_claims(results, reference),
            results,
            tier,
            "## Most likely actions (deterministic evaluation): the best evaluation, ours / paper",
            lambda played: table3(played, None, metric="final_metric_deterministic"),
        ),
    ]


def _checks_and_curves(
    checks: list[str],
    results: list[dict[str, Any]],
    tier: Tier,
    heading: str,
    table: Callable[[list[dict[str, Any]]], str],
) -> list[str]:
    """The report's tail: its checks, the most-likely-actions table under ``heading`` (see
    ``_deterministic_section``) and the training curves."""
    return [
        "## Checks",
        "",
        *(checks or ["- no comparable runs"]),
        "",
        *_deterministic_section(results, tier, heading, table),
        "![training curves](curves.png)",
        "",
    ]


def _deterministic_text(results: list[dict[str, Any]], tier: Tier) -> str:
    """How the report's runs played the most likely actions, after the evaluation bullet's
    first clause (before any run has finished: how the tier's runs play them)."""
    played = sum(played_deterministic(r) for r in results)
    if (results and played == len(results)) or (not results and tier.eval_deterministic):
        return "; the same episodes with the most likely actions are in the last table"
    if not played:
        return (
            ", one pass (the runs did not play the most likely actions: `eval_deterministic` "
            "off, as in the paper's GFootball protocol)"
        )
    return (
        f"; {played} of the {len(results)} runs also played the same episodes with the most "
        f"likely actions, in the last table"
    )


def _deterministic_section(
    results: list[dict[str, Any]],
    tier: Tier,
    heading: str,
    table: Callable[[list[dict[str, Any]]], str],
) -> list[str]:
    """The report's table of the most likely actions (``table`` of the runs that played them),
    or a line saying that no run recorded them (nor will, before any run of a tier without
    them has finished)."""
    played = [r for r in results if played_deterministic(r)]
    if not played and (results or not tier.eval_deterministic):
        return [
            heading,
            "",
            "Not recorded: the runs play their evaluations with sampled actions only "
            "(`eval_deterministic` off, `--no-eval-deterministic`).",
            "",
        ]
    lines = [heading, "", table(played), ""]
    if len(played) < len(results):
        lines += [
            f"Not in this table: {len(results) - len(played)} of the {len(results)} runs, which "
            f"played sampled actions only.",
            "",
        ]
    return lines


def _counts(values: Any) -> str:
    """``a (3 runs), b (1 run)`` of the distinct values, in sorted order."""
    counted: dict[str, int] = {}
    for v in values:
        counted[v] = counted.get(v, 0) + 1
    return ", ".join(f"`{v}` ({c} run{'s' if c > 1 else ''})" for v, c in sorted(counted.items()))


def _blank_table(results: list[dict[str, Any]], tier: Tier) -> list[str]:
    """The Table II section of the ``--unseen blank`` runs (none if there are none)."""
    blank = [r for r in results if unseen_of(r) == "blank"]
    if not blank:
        return []
    return [
        "## Table II layout, unseen frames blank: Tracklets+GCN vs drop rate, ours / paper",
        "",
        table2(blank, (0.0, *tier.drop_rates)),
        "",
        "The same study with `--unseen blank`: a node's frame in which its track was not seen "
        "is all zeros, so a dropped object's location and role are gone from that frame (the "
        "paper: 'randomly dropping objects' information, i.e., location and role'). The 0 % "
        "column is its own runs.",
        "",
    ]
