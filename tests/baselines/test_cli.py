"""Each command line at a tiny budget, in a subprocess; the generic PettingZoo path."""

from __future__ import annotations

import json
from pathlib import Path

from baselines_testing import TINY_CLI, run_cli


def test_train_and_evaluate_cli(tmp_path: Path) -> None:
    out = tmp_path / "run"
    train = run_cli(
        "baselines.train",
        "--task",
        "push",
        "--repr",
        "segmentation",
        "--arch",
        "cnn",
        "--timesteps",
        "150",
        "--evaluations",
        "1",
        "--eval-episodes",
        "2",
        "--out",
        str(out),
        *TINY_CLI,
    )
    assert train.returncode == 0, train.stderr
    assert "Segmentation+CNN on push" in train.stdout
    gif = tmp_path / "episode.gif"
    ev = run_cli(
        "baselines.evaluate",
        str(out),
        "--episodes",
        "3",
        "--random",
        "--gif",
        str(gif),
        "--json",
        str(tmp_path / "ev.json"),
    )
    assert ev.returncode == 0, ev.stderr
    assert "+-" in ev.stdout and "random policy" in ev.stdout
    assert gif.stat().st_size > 0
    data = json.loads((tmp_path / "ev.json").read_text())
    assert len(data["team_returns"]) == 3


def test_evaluate_cli_mismatch_and_corrupt(tmp_path: Path, trained_run: Path) -> None:
    mismatch = run_cli("baselines.evaluate", str(trained_run), "--task", "push", "--episodes", "1")
    assert mismatch.returncode == 2
    assert "does not fit this env" in mismatch.stderr and "Traceback" not in mismatch.stderr
    bad = tmp_path / "bad.zip"
    bad.write_bytes(b"\x00" * 64)
    corrupt = run_cli("baselines.evaluate", str(bad))
    assert corrupt.returncode == 2
    assert "not a stable-baselines3 checkpoint" in corrupt.stderr


def test_train_and_evaluate_the_state_reference(tmp_path: Path) -> None:
    out = tmp_path / "state"
    train = run_cli(
        "baselines.train",
        *("--repr", "state", "--arch", "mlp", "--timesteps", "150", "--evaluations", "1"),
        *("--eval-episodes", "2", "--out", str(out), *TINY_CLI),
    )
    assert train.returncode == 0, train.stderr
    assert "State+MLP on navigation" in train.stdout
    gif = tmp_path / "state.gif"
    ev = run_cli("baselines.evaluate", str(out), "--episodes", "2", "--gif", str(gif))
    assert ev.returncode == 0, ev.stderr
    assert gif.stat().st_size > 0


def test_train_cli_max_cycles_sets_the_episode_length(tmp_path: Path) -> None:
    out = tmp_path / "push10"
    train = run_cli(
        "baselines.train",
        *("--task", "push", "--repr", "state", "--arch", "mlp", "--max-cycles", "10"),
        *("--timesteps", "2400", "--evaluations", "1", "--eval-episodes", "2"),
        *("--out", str(out), *TINY_CLI),
    )
    assert train.returncode == 0, train.stderr
    results = json.loads((out / "results.json").read_text())
    assert results["config"]["max_cycles"] == 10
    # 2,400 agent-steps of 3 agents: 80 training episodes of 10 steps (50-step ones: 16)
    assert results["evaluations"][-1]["train_episodes"] == 80


def test_train_cli_refuses_pixels_with_gcn(tmp_path: Path) -> None:
    p = run_cli("baselines.train", "--repr", "pixels", "--arch", "gcn", "--out", str(tmp_path))
    assert p.returncode == 2
    assert "Allowed pairs" in p.stderr


def test_reproduce_smoke_tier(tmp_path: Path) -> None:
    out = tmp_path / "smoke"
    p = run_cli("baselines.reproduce", "--tier", "smoke", "--out", str(out), "--jobs", "1")
    assert p.returncode == 0, p.stderr
    text = (out / "results.md").read_text()
    assert "Table I layout" in text and "Table II layout" in text
    assert "-654.7 ± 21.8" in text  # the paper's None+CNN navigation N=3 beside ours
    assert "train agent-steps/s" in text
    assert (out / "curves.png").stat().st_size > 0
    summary = json.loads((out / "summary.json").read_text())
    # 4 baselines, 1 dropout run, 2 blank dropout runs (0 and 40 %), the State+MLP reference
    assert len(summary["runs"]) == 8
    assert "Table II layout, unseen frames blank" in text
    assert sum(r["unseen"] == "blank" for r in summary["runs"]) == 2
    assert "| State (reference) | MLP |" in text
    assert "| Random policy | — |" in text
    assert "Tracklets+GCN beats the random policy by more than the seed spread" in text
    (reference,) = summary["random_policy"]
    assert reference["task"] == "navigation" and reference["agents"] == 3
    assert reference["mean"] < 0 and reference["std"] == 0.0  # one seed
    again = run_cli("baselines.reproduce", "--tier", "smoke", "--out", str(out), "--jobs", "1")
    assert "0 to train" in again.stdout


def test_main_job_cli(tmp_path: Path) -> None:
    out = tmp_path / "main"
    p = run_cli(
        "baselines.main_job",
        "--minutes",
        "1",
        "--timesteps",
        "2400",
        "--episodes",
        "4",
        "--out",
        str(out),
    )
    assert p.returncode == 0, p.stderr
    assert "vs random" in p.stdout
    for name in ("curve.png", "trained.gif", "random.gif", "summary.json"):
        assert (out / name).stat().st_size > 0


def test_random_reference_replays_the_runs_evaluation_episodes() -> None:
    from baselines.reproduce import random_reference
    from baselines.tiers import TIERS

    tier = TIERS["smoke"]
    first, second = random_reference(tier, repeats=2), random_reference(tier, repeats=2)
    assert first == second  # seeded: the same start states and the same random actions
    assert random_reference(tier, repeats=1) != first  # more repeats, another average
    longer = random_reference(tier, repeats=2, max_cycles=40)  # the smoke tier: 25-step tasks
    assert all(longer[cell][0] < first[cell][0] for cell in first if cell[0] == "navigation")


def test_finished_runs_from_before_a_new_field_are_reused(tmp_path: Path) -> None:
    from baselines.config import TrainArgs, to_dict
    from baselines.reproduce import finished

    args = TrainArgs(out=str(tmp_path / "run"))
    Path(args.out).mkdir()
    old_config = to_dict(args)
    del old_config["unseen"]  # written before the field existed: it had the default
    (Path(args.out) / "results.json").write_text(
        json.dumps({"config": old_config, "status": "done"})
    )
    assert finished(args) is not None
    assert finished(TrainArgs(out=args.out, unseen="blank")) is None
    (Path(args.out) / "results.json").write_text(
        json.dumps({"config": {**old_config, "gone": 1}, "status": "done"})
    )
    assert finished(args) is None


def test_plan_estimates_every_run_of_the_paper_tier(tmp_path: Path) -> None:
    import io

    from baselines.reproduce import print_plan
    from baselines.tiers import TIERS, plan

    log = io.StringIO()
    hours = print_plan(TIERS["paper"], tmp_path, jobs=1, log=log)
    lines = log.getvalue().splitlines()
    # Table I: 6 columns x 6 pairs (the paper's 4, State+MLP, Tracklets+TypedGCN) x 3 seeds;
    # Table II: 3 rows x (3 rates kept + 4 blank) x 3
    assert len(lines) == len(plan(TIERS["paper"], tmp_path)) + 2 == 108 + 63 + 2
    assert "left out" not in lines[-1]  # every representation and team size was measured
    assert 0 < hours < float("inf")
    assert all(line.strip().endswith(" min") for line in lines[1:-1])
    # A finished run shows its record's wall time and leaves the estimate.
    from baselines.config import to_dict

    first = plan(TIERS["paper"], tmp_path)[0]
    Path(first.out).mkdir(parents=True)
    record = {"config": to_dict(first), "status": "done", "wall_time_s": 600.0}
    (Path(first.out) / "results.json").write_text(json.dumps(record))
    log = io.StringIO()
    left = print_plan(TIERS["paper"], tmp_path, jobs=1, log=log)
    lines = log.getvalue().splitlines()
    assert "171 runs, 1 finished" in lines[0] and lines[1].endswith("finished (10 min)")
    assert 0 < left < hours and "of the 170 runs to train" in lines[-1]
    # An interrupted run counts only what is left after its newest checkpoint.
    from baselines.checkpoints import checkpoint_folder, mark_latest

    second = plan(TIERS["paper"], tmp_path)[1]
    folder = checkpoint_folder(Path(second.out), second.total_timesteps() // 2)
    (folder / "model.zip").write_bytes(b"")
    mark_latest(Path(second.out), folder, {"num_timesteps": second.total_timesteps() // 2})
    log = io.StringIO()
    assert print_plan(TIERS["paper"], tmp_path, jobs=1, log=log) < left
    before = int(lines[2].rsplit("~", 1)[1].split()[0])
    line = log.getvalue().splitlines()[2]
    half = f"{second.total_timesteps() // 2:,}"
    assert line.endswith(f"min (resumes from its checkpoint at {half})"), line
    assert abs(int(line.rsplit("~", 1)[1].split()[0]) - before / 2) <= 1, (line, before)


def test_plan_of_the_committed_paper_tier_leaves_only_the_runs_it_grew_by() -> None:
    """The paper's rows, State+MLP and Table II are all in; what is left (if anything) is
    Tracklets+TypedGCN's (EXTENSIONS) and push N = 6's tracklet runs at K = 7, which later
    sittings train."""
    import io

    from baselines.config import EXTENSIONS
    from baselines.reproduce import finished, print_plan
    from baselines.tiers import TIERS, plan

    log = io.StringIO()
    out = Path(__file__).parents[2] / "docs" / "results" / "paper"
    left = print_plan(TIERS["paper"], out, jobs=1, log=log)
    todo = [a for a in plan(TIERS["paper"], out) if finished(a) is None]
    grown = [
        a
        for a in todo
        if (a.repr, a.arch) in EXTENSIONS or (a.task, a.agents, a.repr) == ("push", 6, "tracklets")
    ]
    assert grown == todo, [Path(a.out).name for a in todo]
    if todo:
        assert left > 0 and f"of the {len(todo)} run" in log.getvalue().splitlines()[-1]
    else:
        assert log.getvalue().splitlines()[-1] == "nothing left to train: all 171 runs are finished"
