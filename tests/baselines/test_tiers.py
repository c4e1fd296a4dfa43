"""``baselines.tiers``: the runs each tier plans (budgets, PPO values per cell, checkpoint
spacing, evaluation passes) and the checks on a tier's definition."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from baselines.protocol import ProtocolBook
from baselines.tiers import CHECKPOINT_EVERY, CHECKPOINTS, TIERS, Tier, plan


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
    """The paper tier's push N = 6 trains every representation with learning rate 3e-4, and
    its tracklets with K = 7 (a field the other representations do not read, so their runs
    keep K = 6 and their identity); every other run keeps the shared PPOConfig."""
    tier = TIERS["paper"]
    push6, others = [], []
    for args in plan(tier, tmp_path):
        (push6 if (args.task, args.agents) == ("push", 6) else others).append(args)
    assert len(push6) == 18  # 6 pairs (the paper's 4, State+MLP, Tracklets+TypedGCN) x 3 seeds
    lr = dataclasses.replace(tier.ppo, learning_rate=3e-4)
    assert {a.ppo for a in push6 if a.repr == "tracklets"} == {dataclasses.replace(lr, k=7)}
    assert {a.ppo for a in push6 if a.repr != "tracklets"} == {lr}
    assert {a.ppo for a in others} == {tier.ppo}
    assert tier.ppo_text().endswith(
        "; push N=6: k=7 (tracklets), learning_rate=0.0003 (every representation alike)"
    )
    assert "(every representation alike)" not in TIERS["cpu"].ppo_text()


def test_a_cell_s_ppo_value_for_a_field_that_does_not_exist_is_refused_by_name() -> None:
    with pytest.raises(
        ValueError, match=r"\['lr'\], which are not PPOConfig fields.*learning_rate"
    ):
        Tier(
            "tiny",
            cells=(("navigation", 3),),
            seeds=(0,),
            timesteps=600,
            evaluations=1,
            eval_episodes=1,
            dropout_cells=(),
            cell_ppo={("navigation", 3): {"lr": 3e-4}},
        )


def test_the_paper_tier_runs_the_extension_on_table_i_only(tmp_path: Path) -> None:
    runs = plan(TIERS["paper"], tmp_path)
    typed = [a for a in runs if a.arch == "typed_gcn"]
    cells = {(a.task, a.agents) for a in typed}
    assert len(typed) == 18 and cells == set(TIERS["paper"].cells)
    assert all(a.drop_rate == 0 and a.unseen == "keep" for a in typed)
    assert {Path(a.out).name for a in typed} >= {"push_N6_tracklets_typed_gcn_s2"}
    assert not any(a.arch == "typed_gcn" for a in plan(TIERS["cpu"], tmp_path))
