"""``baselines.reproduce`` with runs that play the sampled evaluation pass only
(``eval_deterministic`` off, the football tier): their plan, their report, and the records of
the same runs made with both passes."""

from __future__ import annotations

import dataclasses
import io
import json
import shutil
from pathlib import Path

import pytest

from baselines.config import PPOConfig
from baselines.reproduce import TIERS, OtherRunsError, Tier, plan, print_plan, reproduce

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
SAMPLED_KEYS = ("evaluation", "train_episodes", "agent_steps", "mean", "std", "team_mean")
DETERMINISTIC_TABLE = "## Table I layout, most likely actions (deterministic evaluation)"


def test_only_the_football_tier_plays_the_sampled_pass_only(tmp_path: Path) -> None:
    for name, tier in TIERS.items():
        runs = plan(tier, tmp_path)
        assert runs and {a.eval_deterministic for a in runs} == {name != "football"}, name
        assert tier.eval_deterministic is (name != "football")


def record(out: Path, seed: int) -> dict:
    return json.loads(
        (out / "runs" / f"navigation_N3_state_mlp_s{seed}" / "results.json").read_text()
    )


def test_a_tier_without_the_deterministic_pass_reports_it_as_not_recorded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    out = Path("study")
    reproduce(BOTH, out, jobs=1, log=io.StringIO())  # seed 1, both passes
    both = record(out, 1)
    assert both["config"]["eval_deterministic"] is True

    reproduce(dataclasses.replace(SAMPLED, seeds=(0,)), out, jobs=1, log=io.StringIO())
    report = (out / "results.md").read_text()
    assert record(out, 0)["final_metric_deterministic"] is None
    assert "nan" not in report.lower()
    section = report.split(DETERMINISTIC_TABLE, 1)[1]
    assert section.split("\n\n")[1].startswith("Not recorded: the runs play their evaluations")
    assert "one pass (the runs did not play the most likely actions" in report
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"][0]["final_metric_deterministic"] is None

    # Seed 1's record of both passes is the report's until seed 1 is trained again.
    log = io.StringIO()
    reproduce(SAMPLED, out, jobs=1, log=log, report_only=True)
    assert "2 runs, 1 finished (1 more finished with both evaluation passes" in log.getvalue()
    assert ", 0 to train" in log.getvalue()
    report = (out / "results.md").read_text()
    assert "runs finished: 2 of 2" in report and "nan" not in report.lower()
    assert "1 of the 2 runs also played the same episodes with the most likely actions" in report
    assert "Not in this table: 1 of the 2 runs, which played sampled actions only." in report
    log = io.StringIO()
    print_plan(SAMPLED, out, jobs=1, log=log)
    lines = log.getvalue().splitlines()
    assert "2 runs, 1 finished in study, 1 to train" in lines[0]
    assert lines[2].startswith("  navigation_N3_state_mlp_s1:")
    assert "(finished with both evaluation passes in " in lines[2]

    # Its directory still holds that run (config.json, checkpoints): refused before training.
    seed1 = out / "runs" / "navigation_N3_state_mlp_s1"
    with pytest.raises(OtherRunsError, match=r"1 run directories hold other runs") as err:
        reproduce(SAMPLED, out, jobs=1, log=io.StringIO())
    assert str(seed1) in str(err.value) and "'eval_deterministic': (True, False)" in str(err.value)
    assert record(out, 0)["status"] == "done" and record(out, 1) == both  # nothing trained
    for path in seed1.iterdir():  # keep only the record, as docs/results commits it
        if path.name not in ("results.json", "evaluations.csv"):
            shutil.rmtree(path) if path.is_dir() else path.unlink()
    log = io.StringIO()
    reproduce(SAMPLED, out, jobs=1, log=log)
    assert "2 runs, 1 finished (1 more finished with both evaluation passes" in log.getvalue()
    assert ", 1 to train" in log.getvalue()
    again = record(out, 1)
    assert again["config"]["eval_deterministic"] is False
    # The same training and sampled pass as the record of both passes, bit for bit.
    for row, full in zip(again["evaluations"], both["evaluations"], strict=True):
        assert {k: row[k] for k in SAMPLED_KEYS} == {k: full[k] for k in SAMPLED_KEYS}
        assert "deterministic_mean" not in row and "deterministic_mean" in full
    assert again["final_metric"] == both["final_metric"]
    report = (out / "results.md").read_text()
    assert "Not recorded: the runs play their evaluations" in report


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
