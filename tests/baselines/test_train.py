"""Training: results, determinism, resuming, checkpoints, and clear errors."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import pytest
import torch
from baselines_testing import tiny_args

from baselines.checkpoints import CheckpointError, load_model
from baselines.config import TrainArgs, check_args
from baselines.train import main, run


def test_results_record_every_evaluation(trained_run: Path) -> None:
    results = json.loads((trained_run / "results.json").read_text())
    assert results["status"] == "done"
    assert results["baseline"] == "Tracklets+GCN"
    assert len(results["evaluations"]) == 2
    assert results["agent_steps"] == 300
    assert results["final_metric"] == pytest.approx(
        sum(e["mean"] for e in results["evaluations"]) / 2
    )
    for key in ("wall_time_s", "agent_steps_per_s", "seed", "versions", "reward_convention"):
        assert key in results
    assert results["versions"]["torch"].startswith("2.")
    assert (trained_run / "evaluations.csv").read_text().count("\n") == 3
    assert (trained_run / "model.zip").exists()
    assert list((trained_run / "tb").glob("ppo_*/events.*"))


def test_two_runs_with_one_seed_are_identical(tmp_path: Path) -> None:
    metrics = []
    for name in ("a", "b"):
        r = run(tiny_args(tmp_path / name, repr="pixels", arch="cnn", seed=3))
        metrics.append((r["final_metric"], [(e["mean"], e["std"]) for e in r["evaluations"]]))
    assert metrics[0] == metrics[1]


SAMPLED = ("evaluation", "train_episodes", "agent_steps", "mean", "std", "team_mean", "team_std")
"""An evaluation row's fields that do not depend on the deterministic pass (nor the clock)."""


def test_a_run_without_the_deterministic_pass_trains_and_samples_the_same(tmp_path: Path) -> None:
    """The most likely actions play after the sampled ones and feed no random stream that
    training (torch's, numpy's minibatch order, the arenas' detection dropping) or the next
    evaluation's sampled pass uses: leaving them out changes nothing else, bit for bit."""
    kwargs = {"timesteps": 450, "evaluations": 3, "drop_rate": 0.2, "seed": 1}
    both = run(tiny_args(tmp_path / "both", **kwargs))
    one = run(tiny_args(tmp_path / "one", eval_deterministic=False, **kwargs))
    assert len(one["evaluations"]) == len(both["evaluations"]) == 3
    for row, full in zip(one["evaluations"], both["evaluations"], strict=True):
        assert not [key for key in row if key.startswith("deterministic_")]
        assert {k: row[k] for k in SAMPLED} == {k: full[k] for k in SAMPLED}
    for key in ("final_metric", "final_metric_team", "agent_steps", "train_episodes"):
        assert one[key] == both[key], key
    assert isinstance(both["final_metric_deterministic"], float)
    assert one["final_metric_deterministic"] is None
    assert one["eval_policy"].startswith("stochastic only") and "not played" in one["eval_policy"]
    assert one["config"]["eval_deterministic"] is False
    header, *rows = (tmp_path / "one" / "evaluations.csv").read_text().splitlines()
    assert header == "evaluation,train_episodes,agent_steps,wall_time_s,mean,std,team_mean,team_std"
    assert len(rows) == 3 and all(row.count(",") == header.count(",") for row in rows)
    weights = [
        load_model(tmp_path / name / "model.zip").policy.state_dict() for name in ("one", "both")
    ]
    assert weights[0].keys() == weights[1].keys()
    assert all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])


def test_how_often_a_run_checkpoints_changes_nothing_it_trains(tmp_path: Path) -> None:
    """Saving reads the model and draws from no random stream: a run saved at every evaluation
    trains and evaluates as the one saved once, bit for bit, and either resumes the other."""
    kwargs = {"timesteps": 450, "evaluations": 3, "drop_rate": 0.2, "seed": 1}
    once = run(tiny_args(tmp_path / "once", checkpoints=1, **kwargs))
    often = run(tiny_args(tmp_path / "often", checkpoints=3, **kwargs))
    saved = [len(list((tmp_path / n / "checkpoints").glob("step_*"))) for n in ("once", "often")]
    assert saved == [1, 3], saved  # the often run saved at each evaluation (the last is final)
    for row, other in zip(once["evaluations"], often["evaluations"], strict=True):
        assert {k: v for k, v in row.items() if k != "wall_time_s"} == {
            k: v for k, v in other.items() if k != "wall_time_s"
        }
    weights = [
        load_model(tmp_path / name / "model.zip").policy.state_dict() for name in ("once", "often")
    ]
    assert all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])
    assert TrainArgs(checkpoints=2).identity() == TrainArgs(checkpoints=8).identity()
    longer = run(tiny_args(tmp_path / "once", checkpoints=5, **{**kwargs, "timesteps": 600}), True)
    assert longer["agent_steps"] == 600


def test_resume_continues_the_protocol(tmp_path: Path) -> None:
    out = tmp_path / "run"
    run(tiny_args(out, timesteps=150, evaluations=1))
    with pytest.raises(FileExistsError, match="--resume"):
        run(tiny_args(out, timesteps=300, evaluations=1))
    first = json.loads((out / "results.json").read_text())["segments"]
    assert [s["from_agent_steps"] for s in first] == [0]
    r = run(tiny_args(out, timesteps=300, evaluations=1), resume=True)
    assert r["agent_steps"] == 300
    assert [e["agent_steps"] for e in r["evaluations"]] == [150, 300]
    # the record says the run was resumed, where, and with which code
    assert [s["from_agent_steps"] for s in r["segments"]] == [0, 150]
    assert all(s["commit"] == r["versions"]["commit"] for s in r["segments"])


def test_resume_with_other_arguments_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "run"
    run(tiny_args(out, timesteps=150, evaluations=1))
    with pytest.raises(ValueError, match="different run"):
        run(tiny_args(out, timesteps=300, evaluations=1, seed=9), resume=True)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"repr": "pixels", "arch": "gcn"}, "cannot be used with --arch gcn"),
        ({"repr": "tracklets", "arch": "cnn"}, "Allowed pairs"),
        ({"repr": "segmentation", "arch": "cnn", "drop_rate": 0.1}, "only the tracklets"),
        ({"task": "prey_predator", "agents": 4}, "multiple of 3"),
        ({"repr": "state", "arch": "gcn"}, "state vectors to the MLP"),
        ({"repr": "state", "arch": "mlp", "drop_rate": 0.2}, "only the tracklets"),
        ({"repr": "pixels", "arch": "cnn", "unseen": "blank"}, "is a tracklets option"),
        ({"unseen": "zero"}, "--unseen must be one of"),
    ],
)
def test_incompatible_choices(tmp_path: Path, changes: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        check_args(tiny_args(tmp_path, **changes))


def test_cli_error_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["--repr", "pixels", "--arch", "mlp", "--out", str(tmp_path / "x")])
    assert code == 2
    err = capsys.readouterr().err
    assert "Allowed pairs" in err and "Traceback" not in err


def test_corrupt_checkpoint(tmp_path: Path) -> None:
    bad = tmp_path / "model.zip"
    bad.write_bytes(b"not a zip at all")
    with pytest.raises(CheckpointError, match="not a stable-baselines3 checkpoint"):
        load_model(bad)


def test_truncated_checkpoint(tmp_path: Path, trained_run: Path) -> None:
    bad = tmp_path / "model.zip"
    with zipfile.ZipFile(trained_run / "model.zip") as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            if item.filename != "policy.pth":
                dst.writestr(item, src.read(item))
    with pytest.raises(CheckpointError, match="could not be loaded"):
        load_model(bad)


def test_missing_checkpoint(tmp_path: Path) -> None:
    with pytest.raises(CheckpointError, match="does not exist"):
        load_model(tmp_path / "nothing.zip")
    with pytest.raises(CheckpointError, match=r"no model\.zip"):
        load_model(tmp_path)
