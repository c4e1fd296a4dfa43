"""The split update (``baselines.ppo.SplitUpdatePPO``): SB3's PPO update term for term, in two
halves per minibatch on two threads; it repeats bit for bit, and checkpoints keep their mode."""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import numpy as np
import pytest
import torch
from baselines_testing import TINY_PPO, tiny_args
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import CallbackList
from stable_baselines3.common.utils import configure_logger
from stable_baselines3.common.vec_env import VecEnv

import vmpe
from baselines.checkpoints import load_model
from baselines.config import PPOConfig
from baselines.policies import make_model
from baselines.ppo import SplitUpdatePPO
from baselines.representations import PixelsVecEnv, StateVecEnv, TrackletVecEnv
from baselines.train import run

# 2 epochs x 2 minibatches of 75; no gradient clipping, which would hide a wrongly scaled gradient
PPO_2x2 = dataclasses.replace(TINY_PPO, n_epochs=2, max_grad_norm=1e9)


def _venv(arch: str) -> VecEnv:
    if arch == "state":
        return StateVecEnv(vmpe.vector_env("cooperative_navigation_v1", 2, N=3, obs_type="state"))
    return TrackletVecEnv(vmpe.vector_env("cooperative_navigation_v1", 2, N=3))


def _model(arch: str, ppo: PPOConfig = PPO_2x2) -> SplitUpdatePPO:
    return make_model("mlp" if arch == "state" else arch, _venv(arch), ppo, 0, device="cpu")


def _updated(
    arch: str, parts: int, ppo: PPOConfig = PPO_2x2
) -> tuple[SplitUpdatePPO, dict[str, float], list[list[torch.Tensor]]]:
    """A fresh model (seed 0) after one rollout and one update with ``parts`` halves, its
    logs, and the gradients that each optimiser step was given."""
    torch.set_num_threads(1)
    model = _model(arch, ppo)
    model.update_parts = parts
    model._setup_learn(150, None)
    logger = configure_logger(0, None, "", False)
    model.set_logger(logger)
    callback = model._init_callback(CallbackList([]))
    model.collect_rollouts(model.env, callback, model.rollout_buffer, model.n_steps)
    grads: list[list[torch.Tensor]] = []
    step = model.policy.optimizer.step

    def recording_step() -> None:
        grads.append([p.grad.clone() for p in model.policy.parameters() if p.grad is not None])
        step()

    model.policy.optimizer.step = recording_step
    model.train()
    return model, dict(logger.name_to_value), grads


def _parameters(model: PPO) -> list[torch.Tensor]:
    return [p.detach().clone() for p in model.policy.parameters()]


def _largest_gap(a: list[torch.Tensor], b: list[torch.Tensor]) -> float:
    return max((x - y).abs().max().item() for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("arch", ["gcn", "mlp", "typed_gcn", "state"])
def test_the_split_update_is_sb3s_update(arch: str) -> None:
    whole, whole_logs, whole_grads = _updated(arch, 1)
    split, split_logs, split_grads = _updated(arch, 2)
    assert len(whole_grads) == len(split_grads) == 4  # 2 epochs x 2 minibatches
    for mine, theirs in zip(whole_grads, split_grads, strict=True):
        assert len(mine) == len(theirs) == len(list(whole.policy.parameters()))
        for a, b in zip(mine, theirs, strict=True):
            # equal to float rounding, relative to the gradient's own scale
            assert (a - b).abs().max() <= 1e-4 * a.abs().max() + 1e-8
    moved = _largest_gap(_parameters(whole), _parameters(_model(arch)))
    assert moved > 1e-4  # the update changed the parameters ...
    assert _largest_gap(_parameters(whole), _parameters(split)) < 1e-5  # ... alike
    assert set(whole_logs) == set(split_logs)
    for key, value in whole_logs.items():
        assert np.isclose(split_logs[key], value, rtol=1e-4, atol=1e-6), key


def test_odd_minibatches_and_a_minibatch_of_one() -> None:
    """A second update in minibatches of 149 of the 150 agent-steps: its last minibatch has
    one, which SB3 does not normalise, and a minibatch of 149 splits 74 + 75."""
    odd = dataclasses.replace(PPO_2x2, minibatches=1, n_epochs=1)
    for arch in ("gcn", "state"):
        models = []
        for parts in (1, 2):  # each model's rollouts and shuffles, in turn, from seed 0
            model, _, _ = _updated(arch, parts, odd)
            model.batch_size = 149
            callback = model._init_callback(CallbackList([]))
            model.collect_rollouts(model.env, callback, model.rollout_buffer, model.n_steps)
            model.train()
            models.append(model)
        whole, split = models
        assert _largest_gap(_parameters(whole), _parameters(split)) < 1e-5
        assert all(torch.isfinite(p).all() for p in split.policy.parameters())


def test_the_split_update_repeats_bit_for_bit() -> None:
    first, logs, _ = _updated("gcn", 2)
    again, logs_again, _ = _updated("gcn", 2)
    assert _largest_gap(_parameters(first), _parameters(again)) == 0
    assert logs == logs_again


@pytest.mark.parametrize("arch", ["gcn", "mlp"])
def test_a_run_computes_the_same_on_one_core_as_on_two(tmp_path: Path, arch: str) -> None:
    """One update core runs the GCN's halves one after the other, two run them at once, and
    the MLP updates on one thread either way: the same run, bit for bit (the CNN's threads
    follow the cores, so not the CNN's)."""
    evaluations = {}
    for threads in (1, 2):
        args = tiny_args(tmp_path / str(threads), repr="tracklets", arch=arch, threads=threads)
        run(args)
        with open(Path(args.out) / "evaluations.csv") as f:
            rows = list(csv.DictReader(f))
        evaluations[threads] = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]
    assert len(evaluations[1]) == 2
    assert evaluations[1] == evaluations[2]


def test_make_model_splits_the_gcn_networks_only() -> None:
    assert _model("gcn").update_parts == _model("typed_gcn").update_parts == 2
    assert _model("mlp").update_parts == _model("state").update_parts == 1
    pixels = PixelsVecEnv(vmpe.vector_env("cooperative_navigation_v1", 2, N=3))
    assert make_model("cnn", pixels, TINY_PPO, 0, device="cpu").update_parts == 1


def test_checkpoints_keep_their_update(tmp_path: Path) -> None:
    model, _, _ = _updated("gcn", 2)
    model.save(tmp_path / "split.zip")
    assert load_model(tmp_path / "split.zip", device="cpu").update_parts == 2
    plain = PPO("MlpPolicy", _venv("state"), n_steps=25, batch_size=75, device="cpu")
    plain.save(tmp_path / "plain.zip")  # as every checkpoint before the split update
    loaded = load_model(tmp_path / "plain.zip", device="cpu")
    assert isinstance(loaded, SplitUpdatePPO) and loaded.update_parts == 1
