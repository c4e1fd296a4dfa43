"""The GFootball protocol end to end at a tiny budget: evaluations every N real training episodes,
the best evaluation as the final metric, a Table III report from the records, and a GIF of a
trained Tracklets+GCN team with its tracks drawn over the SMM image."""

from __future__ import annotations

import json
from pathlib import Path

import imageio.v3 as iio
import pytest

from baselines.config import PPOConfig
from baselines.evaluate import evaluate
from baselines.reproduce import reproduce
from baselines.tiers import Tier

TINY = Tier(
    "football_tiny",
    cells=(("football_pass_shoot", 2),),
    seeds=(0,),
    timesteps=2 * 2 * 40 * 2,  # two rollouts of 2 arenas x 2 agents x 40 steps
    evaluations=2,
    eval_episodes=2,
    eval_every_episodes=1,
    eval_deterministic=False,  # as the football tier: the sampled pass only
    dropout_cells=(),
    references=False,
    pairs=(("tracklets", "gcn"), ("pixels", "cnn")),
    ppo=PPOConfig(num_arenas=2, n_steps=40, minibatches=2, n_epochs=1),
)


@pytest.fixture(scope="module")
def tier_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("football_tier")
    reproduce(TINY, out, jobs=1)
    return out


def test_football_runs_count_real_episodes_and_keep_the_best_evaluation(tier_dir: Path) -> None:
    for name in ("tracklets_gcn", "pixels_cnn"):
        results = json.loads(
            (tier_dir / "runs" / f"football_pass_shoot_N2_{name}_s0" / "results.json").read_text()
        )
        rows = results["evaluations"]
        episodes = [row["train_episodes"] for row in rows]
        assert rows and episodes == sorted(episodes) and episodes[0] >= 1
        # Real episodes, not agent-steps / (N x 400): academy episodes are shorter than 400.
        assert results["train_episodes"] > results["agent_steps"] // (2 * 400)
        assert results["eval_every_episodes"] == 1
        assert results["final_metric"] == max(row["mean"] for row in rows)
        assert results["final_metric_last_ten"] == pytest.approx(
            sum(row["mean"] for row in rows[-10:]) / len(rows[-10:])
        )
        assert results["final_metric_note"].startswith("the best evaluation's mean")
        # One pass: no most likely actions recorded.
        assert results["final_metric_deterministic"] is None
        assert results["eval_policy"].startswith("stochastic only")
        assert not [key for row in rows for key in row if key.startswith("deterministic_")]


def test_the_football_report_has_the_table_iii_layout(tier_dir: Path) -> None:
    report = (tier_dir / "results.md").read_text()
    assert report.startswith("# GFootball baselines: football_tiny tier")
    assert "## Table III layout: the best evaluation's score difference, ours / paper" in report
    assert "Pass and shoot with keeper N=2: ours / paper" in report
    assert "evaluation episodes every 1 training episodes" in report
    assert "| Random policy | — |" in report and "Table I layout" not in report
    deterministic = report.split("## Most likely actions (deterministic evaluation)", 1)[1]
    assert deterministic.split("\n\n")[1].startswith("Not recorded: the runs play their")
    assert "nan" not in report.lower()
    before = report
    reproduce(TINY, tier_dir, jobs=1, report_only=True)
    assert (tier_dir / "results.md").read_text() == before  # from the records alone


def test_a_trained_football_team_makes_a_gif_with_its_tracks(tier_dir: Path) -> None:
    run = tier_dir / "runs" / "football_pass_shoot_N2_tracklets_gcn_s0"
    gif = run / "episode.gif"
    out = evaluate(run, episodes=2, gif=gif)
    frames = iio.imread(gif)
    assert out["gif"] == str(gif) and frames.ndim == 4 and len(frames) >= 2
    assert frames.shape[1:3] == (2 * 216, 2 * 288)  # the SMM image at scale 2
