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
from baselines.protocol import ProtocolBook
from baselines.reproduce import (
    CHECKPOINT_EVERY,
    CHECKPOINTS,
    TIERS,
    Tier,
    plan,
    print_plan,
    reproduce,
)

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


def test_a_paper_run_cut_off_loses_at_most_an_eighth_or_500k_agent_steps(tmp_path: Path) -> None:
    spacings = {}
    for args in plan(TIERS["paper"], tmp_path):
        book = ProtocolBook()
        book.open_book(args, None)
        spacing = book.checkpoint_every * args.eval_every() * args.agents * args.episode_steps
        spacings[args.task, args.agents] = spacing
        assert spacing <= max(CHECKPOINT_EVERY, args.total_timesteps() / CHECKPOINTS), args.out
    # push N = 3 (9M, an evaluation every 225,600) saves at every second evaluation
    assert spacings["push", 3] == 451_200, spacings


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


def test_the_paper_tier_gives_push_its_own_budgets_for_every_run_of_the_cell(
    tmp_path: Path,
) -> None:
    """Push N = 3 at the paper's 9M agent-steps, push N = 6 at 10M, every other cell at 1M; the
    same for every representation of a cell and for its Table II runs."""
    expected = {("push", 3): 9_000_000, ("push", 6): 10_000_000}
    runs = plan(TIERS["paper"], tmp_path)
    budgets: dict[tuple[str, int], set[int]] = {}
    for args in runs:
        budgets.setdefault((args.task, args.agents), set()).add(args.timesteps)
    assert len(budgets) == 6
    for cell, seen in budgets.items():
        assert seen == {expected.get(cell, 1_000_000)}, cell
    table2_push = [a for a in runs if a.task == "push" and (a.drop_rate > 0 or a.unseen == "blank")]
    assert len(table2_push) == 21 and {a.timesteps for a in table2_push} == {9_000_000}


def test_a_cell_s_own_ppo_values_reach_every_run_of_that_cell_and_no_other(
    tmp_path: Path,
) -> None:
    """The paper tier's push N = 6 trains every representation with learning rate 3e-4; every
    other run keeps the shared PPOConfig."""
    tier = TIERS["paper"]
    push6, others = [], []
    for args in plan(tier, tmp_path):
        (push6 if (args.task, args.agents) == ("push", 6) else others).append(args)
    assert len(push6) == 15
    assert {a.ppo for a in push6} == {dataclasses.replace(tier.ppo, learning_rate=3e-4)}
    assert {a.ppo for a in others} == {tier.ppo}
    assert tier.ppo_text().endswith("; push N=6: learning_rate=0.0003 (every representation alike)")
    assert "(every representation alike)" not in TIERS["cpu"].ppo_text()


def test_a_cell_s_ppo_value_for_a_field_that_does_not_exist_is_refused_by_name() -> None:
    with pytest.raises(
        ValueError, match=r"\['lr'\], which are not PPOConfig fields.*learning_rate"
    ):
        dataclasses.replace(BOTH, cell_ppo={("navigation", 3): {"lr": 3e-4}})


def test_the_report_names_a_cell_s_own_ppo_values(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    tier = dataclasses.replace(BOTH, cell_ppo={("navigation", 3): {"learning_rate": 3e-4}})
    reproduce(tier, Path("out"), jobs=1, log=io.StringIO(), report_only=True)
    report = Path("out", "results.md").read_text()
    assert "; navigation N=3: learning_rate=0.0003 (every representation alike)" in report
