"""The engine options of the CLIs, checked without Ray: a missing extra, bad addresses, and the
engine in a run's identity (the RLlib engine itself is tested in tests/rllib, in its venv)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from baselines_testing import REPO, run_cli

from baselines.config import TrainArgs, check_engine, from_dict, to_dict

WITHOUT_RAY = (
    "import sys; sys.modules['ray'] = None; "
    "from baselines.{cli} import main; sys.exit(main({argv!r}))"
)
"""A CLI in a Python where ``import ray`` fails, whether or not this venv has Ray."""


def run_without_ray(cli: str, argv: list[str]) -> subprocess.CompletedProcess[str]:
    code = WITHOUT_RAY.format(cli=cli, argv=argv)
    return subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=120
    )


@pytest.mark.parametrize(
    ("cli", "argv"),
    [
        ("train", ["--engine", "rllib", "--timesteps", "150", "--no-progress"]),
        ("reproduce", ["--tier", "smoke", "--engine", "rllib"]),
    ],
)
def test_the_rllib_engine_without_ray_is_one_line_naming_the_extra(
    cli: str, argv: list[str], tmp_path: Path
) -> None:
    out = tmp_path / "run"
    done = run_without_ray(cli, [*argv, "--out", str(out)])
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith(f"baselines.{cli}: error: --engine rllib needs Ray RLlib")
    assert "the extra rllib" in lines[0] and "bash scripts/setup.sh --rllib" in lines[0]
    assert not out.exists()  # nothing was started


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--address", "10.0.0.5:6379"], "options of the RLlib engine; add --engine rllib"),
        (["--num-env-runners", "2"], "options of the RLlib engine; add --engine rllib"),
        (["--engine", "rllib", "--address", "head node"], "is not a Ray cluster address"),
        (["--engine", "rllib", "--address", "10.0.0.5"], "use HOST:PORT of the head node"),
        (["--engine", "rllib", "--num-env-runners", "-1"], "--num-env-runners must be >= 0"),
    ],
)
def test_bad_engine_options_are_refused_before_anything_runs(
    argv: list[str], message: str, tmp_path: Path
) -> None:
    done = run_cli("baselines.train", *argv, "--out", str(tmp_path / "run"), "--no-progress")
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("address", ["auto", "127.0.0.1:6379", "ray://head:10001", "[::1]:6379"])
def test_ray_addresses_of_every_documented_form_pass(address: str) -> None:
    check_engine("rllib", address, 2)


def test_the_engine_is_part_of_a_runs_identity_and_the_ray_options_are_not() -> None:
    sb3 = TrainArgs()
    old_record = to_dict(sb3)
    for key in ("engine", "address", "num_env_runners"):
        del old_record[key]  # a record written before the engine fields existed
    assert from_dict(old_record).identity() == sb3.identity()
    assert TrainArgs(engine="rllib").identity() != sb3.identity()
    cluster = TrainArgs(engine="rllib", address="10.0.0.5:6379", num_env_runners=16)
    assert cluster.identity() == TrainArgs(engine="rllib").identity()
