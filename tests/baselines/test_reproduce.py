"""``baselines.reproduce`` with runs that play the sampled evaluation pass only
(``eval_deterministic`` off, the football tier): their plan, their report, and the records of
the same runs made with both passes."""

from __future__ import annotations

import dataclasses
import io
import json
from pathlib import Path

import pytest

from baselines.config import PPOConfig
from baselines.reproduce import print_plan, reproduce
from baselines.tiers import Tier

BOTH = Tier(
    "tiny",
    cells=(("navigation", 3),),
    seeds=(1,),
    timesteps=600,  # two rollouts of 4 arenas x 3 agents x 25 steps
    evaluations=2,
    eval_episodes=2,
    dropout_cells=(),
    references=False,
    pairs=(("state", "mlp"),),
    ppo=PPOConfig(num_arenas=4, n_steps=25, minibatches=2, n_epochs=1),
    random_repeats=1,
)
SAMPLED = dataclasses.replace(BOTH, seeds=(0, 1), eval_deterministic=False)
DETERMINISTIC_TABLE = "## Table I layout, most likely actions (deterministic evaluation)"


def record(out: Path, seed: int) -> dict:
    return json.loads(
        (out / "runs" / f"navigation_N3_state_mlp_s{seed}" / "results.json").read_text()
    )


def test_a_tier_without_the_deterministic_pass_reports_it_as_not_recorded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    out = Path("study")
    reproduce(dataclasses.replace(SAMPLED, seeds=(0,)), out, jobs=1, log=io.StringIO())
    report = (out / "results.md").read_text()
    assert record(out, 0)["config"]["eval_deterministic"] is False
    assert record(out, 0)["final_metric_deterministic"] is None
    assert "deterministic_mean" not in record(out, 0)["evaluations"][0]
    assert "nan" not in report.lower()
    section = report.split(DETERMINISTIC_TABLE, 1)[1]
    assert section.split("\n\n")[1].startswith("Not recorded: the runs play their evaluations")
    assert "one pass (the runs did not play the most likely actions" in report
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"][0]["final_metric_deterministic"] is None


def test_a_run_finished_with_both_passes_counts_for_the_sampled_pass_only(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Its training and sampled pass are the same (tests/baselines/test_train.py): not retrained;
    the report shows its most likely actions beside the runs without them."""
    monkeypatch.chdir(tmp_path)
    out = Path("study")
    reproduce(BOTH, out, jobs=1, log=io.StringIO())  # seed 1, both passes
    both = record(out, 1)
    assert both["config"]["eval_deterministic"] is True
    log = io.StringIO()
    reproduce(SAMPLED, out, jobs=1, log=log)  # seeds 0 and 1, the sampled pass only
    assert "2 runs, 1 finished, 1 to train" in log.getvalue()
    assert record(out, 1) == both and record(out, 0)["config"]["eval_deterministic"] is False
    report = (out / "results.md").read_text()
    assert "runs finished: 2 of 2" in report and "nan" not in report.lower()
    assert "1 of the 2 runs also played the same episodes with the most likely actions" in report
    assert "Not in this table: 1 of the 2 runs, which played sampled actions only." in report
    log = io.StringIO()
    print_plan(SAMPLED, out, jobs=1, log=log)
    assert "2 runs, 2 finished in study, 0 to train" in log.getvalue().splitlines()[0]
    # Not the other way: a run that asks for both passes is not finished by one that played one.
    log = io.StringIO()
    print_plan(dataclasses.replace(BOTH, seeds=(0,)), out, jobs=1, log=log)
    assert "1 runs, 0 finished in study, 1 to train" in log.getvalue().splitlines()[0]


def test_before_any_run_the_report_says_what_the_tier_records(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    for tier, name in ((SAMPLED, "sampled"), (BOTH, "both")):
        reproduce(tier, Path(name), jobs=1, log=io.StringIO(), report_only=True)
    sampled, both = (Path(name, "results.md").read_text() for name in ("sampled", "both"))
    assert "runs finished: 0 of 2" in sampled and "one pass (the runs did not play" in sampled
    assert sampled.split(DETERMINISTIC_TABLE, 1)[1].split("\n\n")[1].startswith("Not recorded")
    assert "most likely actions are in the last table" in both and "Not recorded" not in both


def test_the_report_names_a_cell_s_own_ppo_values(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    tier = dataclasses.replace(BOTH, cell_ppo={("navigation", 3): {"learning_rate": 3e-4}})
    reproduce(tier, Path("out"), jobs=1, log=io.StringIO(), report_only=True)
    report = Path("out", "results.md").read_text()
    assert "; navigation N=3: learning_rate=0.0003 (every representation alike)" in report


def test_the_plan_with_jobs_uses_the_rates_measured_with_that_many_runs_at_once() -> None:
    from baselines.config import TrainArgs
    from baselines.reproduce import estimate_hours

    runs = [TrainArgs(repr="state", arch="mlp", agents=3, timesteps=360_000, evaluations=0)]
    alone = {"state+mlp N=3": 100.0}
    assert estimate_hours(runs, alone) == [1.0]
    # Two runs at once trained 150 agent-steps/s together: each run gets 75.
    both = {**alone, "state+mlp N=3 jobs=2": 150.0}
    assert estimate_hours(runs, both, jobs=2) == pytest.approx([100 / 75])
    # Not measured with two at once: no gain assumed, each run twice as long beside another.
    assert estimate_hours(runs, alone, jobs=2) == [2.0]
    assert estimate_hours(runs, {}, jobs=2)[0] != estimate_hours(runs, {}, jobs=2)[0]  # nan


def test_the_plan_prints_the_wall_time_with_jobs_beside_one_run_at_a_time(tmp_path: Path) -> None:
    from baselines.tiers import TIERS

    log = io.StringIO()
    one = print_plan(TIERS["paper"], tmp_path, jobs=1, log=log)
    log = io.StringIO()
    two = print_plan(TIERS["paper"], tmp_path, jobs=2, log=log)
    last = log.getvalue().splitlines()[-1]
    assert f"{two:.1f} h with --jobs 2" in last and f"{one:.1f} h one run at a time" in last
    # The committed rates (docs/training_rates.json) have every row measured two at once, and
    # two 1-core runs at once train more in all than one run on both cores.
    assert "left out" not in last and two < one
    assert "at the rates measured with 2 runs at once" in last
    # No rate measured with three at once: no gain assumed, and the plan says so.
    log = io.StringIO()
    assert print_plan(TIERS["paper"], tmp_path, jobs=3, log=log) == pytest.approx(one)
    assert "171 runs with no rate measured with 3 at once" in log.getvalue().splitlines()[-1]
