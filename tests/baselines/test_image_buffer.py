"""``ChannelsLastRolloutBuffer``: SB3's rollout buffer's samples, laid out channels-last."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
import torch
from baselines_testing import TINY_PPO, tiny_args
from gymnasium import spaces
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.type_aliases import RolloutBufferSamples

import baselines.policies
import vmpe
from baselines.checkpoints import load_model
from baselines.image_buffer import ChannelsLastRolloutBuffer
from baselines.policies import make_model
from baselines.representations import PixelsVecEnv, SegmentationVecEnv, TrackletVecEnv
from baselines.train import run

IMAGES = spaces.Box(0, 255, (3, 8, 10), np.uint8)  # C, H, W all different: a swapped axis shows


def _filled(cls: type[RolloutBuffer], rng: np.random.Generator) -> RolloutBuffer:
    buffer = cls(5, IMAGES, spaces.Discrete(4), device="cpu", n_envs=2)
    for _ in range(5):
        buffer.add(
            rng.integers(0, 256, (2, *IMAGES.shape), dtype=np.uint8),
            rng.integers(0, 4, (2,)),
            rng.standard_normal(2).astype(np.float32),
            np.zeros(2, np.float32),
            torch.tensor(rng.standard_normal(2), dtype=torch.float32),
            torch.tensor(rng.standard_normal(2), dtype=torch.float32),
        )
    buffer.compute_returns_and_advantage(torch.zeros(2), np.zeros(2))
    return buffer


def _epochs(buffer: RolloutBuffer, seed: int) -> list[RolloutBufferSamples]:
    np.random.seed(seed)  # noqa: NPY002 (SB3 draws each epoch's minibatches from numpy's global generator)
    return [batch for _ in range(2) for batch in buffer.get(4)]


def test_samples_are_sb3s_in_the_channels_last_layout() -> None:
    for seed in (0, 1):  # the second rollout after a reset, as in training
        theirs = _epochs(_filled(RolloutBuffer, np.random.default_rng(seed)), seed)
        ours = _epochs(_filled(ChannelsLastRolloutBuffer, np.random.default_rng(seed)), seed)
        assert len(ours) == len(theirs) == 6  # 2 epochs of 10 samples in minibatches of 4
        for mine, sb3 in zip(ours, theirs, strict=True):
            assert mine.observations.shape == sb3.observations.shape
            assert torch.equal(mine.observations, sb3.observations)
            assert mine.observations.is_contiguous(memory_format=torch.channels_last)
            for field in ("actions", "old_values", "old_log_prob", "advantages", "returns"):
                assert torch.equal(getattr(mine, field), getattr(sb3, field))


def test_reset_takes_new_images() -> None:
    buffer = _filled(ChannelsLastRolloutBuffer, np.random.default_rng(0))
    list(buffer.get(4))
    buffer.reset()
    images = np.full((2, *IMAGES.shape), 7, np.uint8)
    for _ in range(5):
        buffer.add(images, np.zeros(2), np.zeros(2), np.zeros(2), torch.zeros(2), torch.zeros(2))
    buffer.compute_returns_and_advantage(torch.zeros(2), np.zeros(2))
    assert all((batch.observations == 7).all() for batch in buffer.get(4))


def test_other_observations_are_refused() -> None:
    with pytest.raises(ValueError, match=r"channel-first images \(C, H, W\), got shape \(6,\)"):
        ChannelsLastRolloutBuffer(5, spaces.Box(0, 1, (6,)), spaces.Discrete(4), n_envs=2)


def test_make_model_uses_it_for_images_only() -> None:
    env = vmpe.vector_env("cooperative_navigation_v1", 2, N=3)
    for venv in (PixelsVecEnv(env), SegmentationVecEnv(env)):
        model = make_model("cnn", venv, TINY_PPO, 0, device="cpu")
        assert type(model.rollout_buffer) is ChannelsLastRolloutBuffer
    model = make_model("gcn", TrackletVecEnv(env), TINY_PPO, 0, device="cpu")
    assert not isinstance(model.rollout_buffer, ChannelsLastRolloutBuffer)


def test_a_cnn_run_is_the_same_as_with_sb3s_buffer(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def trained(out: Path) -> tuple[list[dict[str, str]], dict[str, torch.Tensor]]:
        run(tiny_args(out, repr="pixels", arch="cnn"))
        with open(out / "evaluations.csv") as f:
            rows = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(f)]
        return rows, load_model(out / "model.zip", device="cpu").policy.state_dict()

    ours, our_weights = trained(tmp_path / "ours")
    monkeypatch.setattr(baselines.policies, "ChannelsLastRolloutBuffer", RolloutBuffer)
    theirs, their_weights = trained(tmp_path / "sb3")
    assert len(ours) == 2
    assert ours == theirs
    assert our_weights.keys() == their_weights.keys()
    assert all(torch.equal(our_weights[k], their_weights[k]) for k in our_weights)
