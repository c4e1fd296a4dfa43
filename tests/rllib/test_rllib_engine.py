"""The RLlib engine on a local Ray: every representation for one iteration, the same records as
the SB3 engine's, evaluation of its policy through the SB3 code, resume, and Ray's files."""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path
from typing import Any

import pytest
from baselines_testing import tiny_args

from baselines.config import PAIRS
from baselines.results import read_json

PAIR_IDS = [f"{rep}+{arch}" for rep, arch in PAIRS]


def rllib_args(out: Path, **changes: Any) -> Any:
    """One rollout (150 agent-steps: 2 arenas x 3 agents x 25 steps), one evaluation."""
    return tiny_args(out, **{"engine": "rllib", "timesteps": 150, "evaluations": 1, **changes})


@pytest.fixture(scope="module")
def sb3_record(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny SB3 run's directory, the record format to match."""
    from baselines.train import run

    out = tmp_path_factory.mktemp("sb3") / "run"
    run(dataclasses.replace(rllib_args(out), engine="sb3"))
    return out


def csv_header(path: Path) -> list[str]:
    with path.open() as f:
        return next(csv.reader(f))


@pytest.mark.parametrize(("rep", "arch"), list(PAIRS), ids=PAIR_IDS)
def test_each_representation_trains_an_iteration_into_the_sb3_record(
    rep: str, arch: str, tmp_path: Path, sb3_record: Path
) -> None:
    from baselines.train import run

    results = run(rllib_args(tmp_path / "run", repr=rep, arch=arch))
    assert results["status"] == "done"
    assert results["agent_steps"] == 150 and results["train_episodes"] == 2
    assert len(results["evaluations"]) == 1
    assert results["config"]["engine"] == "rllib"
    sb3 = read_json(sb3_record / "results.json")
    assert list(results) == list(sb3)  # the same record, field for field
    assert list(results["evaluations"][0]) == list(sb3["evaluations"][0])
    assert csv_header(tmp_path / "run" / "evaluations.csv") == csv_header(
        sb3_record / "evaluations.csv"
    )
    assert results["versions"]["ray"].startswith("2.")
    assert sum(results["versions"]["sampling_nodes"].values()) == 150


@pytest.fixture(scope="module")
def gcn_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from baselines.train import run

    out = tmp_path_factory.mktemp("rllib") / "gcn"
    run(rllib_args(out))
    return out


def test_its_policy_evaluates_through_the_sb3_code_to_the_recorded_numbers(
    gcn_run: Path, tmp_path: Path
) -> None:
    from baselines.evaluate import evaluate
    from baselines.train import EVAL_SEED

    recorded = read_json(gcn_run / "results.json")["evaluations"][-1]
    gif = tmp_path / "episode.gif"
    out = evaluate(gcn_run, episodes=2, seed=EVAL_SEED, gif=gif)
    assert out["baseline"] == "Tracklets+GCN"
    for key in ("mean", "deterministic_mean", "team_mean"):
        assert out[key] == pytest.approx(recorded[key], rel=1e-6), key
    assert gif.stat().st_size > 0


def test_a_run_resumes_from_its_rllib_checkpoint(gcn_run: Path, tmp_path: Path) -> None:
    import shutil

    from baselines.train import run

    out = tmp_path / "gcn"
    shutil.copytree(gcn_run, out)
    first = read_json(out / "results.json")["evaluations"]
    results = run(rllib_args(out, timesteps=300), resume=True)
    assert results["agent_steps"] == 300 and len(results["evaluations"]) == 2
    assert results["evaluations"][0] == first[0]
    assert results["evaluations"][1]["agent_steps"] == 300
    assert [s["from_agent_steps"] for s in results["segments"]] == [0, 150]


def test_rays_files_stay_in_the_tests_temporary_directory(gcn_run: Path, ray_home: Path) -> None:
    import ray

    session = Path(ray._private.worker._global_node.get_session_dir_path())
    assert ray_home in session.parents
    assert (ray_home / ".ray" / "auth_token").exists()  # token auth is on, in HOME


def test_ppo_config_maps_onto_rllibs_ppo() -> None:
    from baselines import rllib_glue as glue
    from baselines.config import PPOConfig, TrainArgs, to_dict

    ppo = PPOConfig()
    args = TrainArgs(num_env_runners=2, engine="rllib")
    env_config = {"args": to_dict(args), "arenas": glue.arenas_per_runner(args)}
    config = glue.rllib_config(args, env_config)
    assert env_config["arenas"] == 16  # 32 arenas over 2 runners
    assert config.train_batch_size_per_learner == args.rollout_steps == 2400
    assert config.rollout_fragment_length == 25 * 16 * 3  # agent-steps of one runner
    assert config.count_steps_by == "agent_steps"
    # 4 minibatches per epoch of the rollout and its 96 value-bootstrap steps
    assert config.minibatch_size == (2400 + 96) // 4
    expected = {
        "lr": ppo.learning_rate,
        "gamma": ppo.gamma,
        "lambda_": ppo.gae_lambda,
        "clip_param": ppo.clip_range,
        "entropy_coeff": ppo.ent_coef,
        "vf_loss_coeff": ppo.vf_coef,
        "grad_clip": ppo.max_grad_norm,
        "num_epochs": ppo.n_epochs,
        "use_kl_loss": False,
        "vf_clip_param": float("inf"),
    }
    assert {key: getattr(config, key) for key in expected} == expected
    assert config.learner_class is glue.SB3AdamLearner


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"num_env_runners": 3}, "more than the rollout's 2 arenas"),
        ({"device": "cuda"}, "updates on the driver's CPU"),
    ],
)
def test_what_the_engine_cannot_do_is_refused_before_ray_starts(
    changes: dict[str, Any], message: str, tmp_path: Path
) -> None:
    from baselines.train import run

    with pytest.raises(ValueError, match=message):
        run(rllib_args(tmp_path / "run", **changes))
    assert not (tmp_path / "run").exists()
