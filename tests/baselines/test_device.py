"""--device and --threads: auto resolves to the CPU here, checkpoints load across the flag,
and the update threads apply to updates only."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch
from baselines_testing import tiny_args

from baselines.checkpoints import load_model
from baselines.config import available_cores, check_args
from baselines.evaluate import evaluate
from baselines.policies import resolve_device
from baselines.train import UpdateThreads, main, run, update_cores, update_threads


def test_auto_resolves_to_the_cpu_where_torch_sees_no_gpu() -> None:
    assert not torch.cuda.is_available()  # this project's test machines have no GPU
    assert resolve_device("auto") == "cpu"
    assert resolve_device("cpu") == "cpu"
    with pytest.raises(ValueError, match="torch sees no GPU"):
        resolve_device("cuda")
    with pytest.raises(ValueError, match="device must be one of"):
        resolve_device("tpu")


def test_a_checkpoint_saved_with_one_flag_loads_with_the_other(tmp_path: Path) -> None:
    out = tmp_path / "run"
    run(tiny_args(out, device="cpu"))
    for device in ("auto", "cpu"):
        model = load_model(out / "model.zip", device=device)
        assert model.device.type == "cpu"
    assert evaluate(out, episodes=2, device="auto")["episodes"] == 2
    resumed = run(tiny_args(out, timesteps=600, device="auto"), resume=True)
    assert resumed["agent_steps"] == 600


def test_bad_device_and_threads_are_refused_with_what_is_allowed(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="--device must be one of"):
        check_args(tiny_args(tmp_path, device="gpu"))
    with pytest.raises(ValueError, match="--threads must be >= 0"):
        check_args(tiny_args(tmp_path, threads=-1))
    assert main(["--device", "cuda", "--timesteps", "100", "--out", str(tmp_path / "x")]) == 2


def test_updates_use_the_update_threads_and_rollouts_one() -> None:
    seen = []
    threads = UpdateThreads(2)
    before = torch.get_num_threads()
    try:
        threads._on_rollout_end()
        seen.append(torch.get_num_threads())
        threads._on_rollout_start()
        seen.append(torch.get_num_threads())
    finally:
        torch.set_num_threads(before)
    assert seen == [2, 1]


@pytest.mark.parametrize("arch", ["cnn", "mlp", "gcn"])
def test_an_update_has_every_core_the_cnn_all_of_them_and_the_others_one_thread(
    tmp_path: Path, arch: str
) -> None:
    repr_ = "pixels" if arch == "cnn" else "tracklets"
    default = tiny_args(tmp_path, repr=repr_, arch=arch)
    assert default.threads == 0
    assert update_cores(default) == available_cores()
    assert update_threads(default) == (available_cores() if arch == "cnn" else 1)
    four = dataclasses.replace(default, threads=4)
    assert update_cores(four) == 4 and update_threads(four) == (4 if arch == "cnn" else 1)
