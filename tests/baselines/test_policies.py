"""The PPO model of a baseline: its optimizer is SB3's Adam, stepped by torch's multi-tensor
kernel, which gives the per-parameter loop's updates bit for bit."""

from __future__ import annotations

import copy

import pytest
import torch
from baselines_testing import TINY_PPO

import vmpe
from baselines.policies import make_model
from baselines.representations import StateVecEnv, TrackletVecEnv


@pytest.mark.parametrize("arch", ["gcn", "mlp"])
def test_the_optimizer_is_sb3s_adam_with_the_multi_tensor_step(arch: str) -> None:
    venv = TrackletVecEnv(vmpe.vector_env("cooperative_navigation_v1", 2, N=3))
    model = make_model(arch, venv, TINY_PPO, seed=0, device="cpu")
    optimizer = model.policy.optimizer
    assert type(optimizer) is torch.optim.Adam
    assert optimizer.defaults["eps"] == 1e-5  # SB3's, for PPO
    assert optimizer.defaults["foreach"] is True


def test_the_multi_tensor_step_equals_the_loop_bit_for_bit() -> None:
    venv = StateVecEnv(vmpe.vector_env("cooperative_navigation_v1", 2, N=3, obs_type="state"))
    policy = make_model("mlp", venv, TINY_PPO, seed=0, device="cpu").policy
    nets = {"loop": policy, "foreach": copy.deepcopy(policy)}
    optimizers = {
        name: torch.optim.Adam(net.parameters(), lr=1e-3, eps=1e-5, foreach=name == "foreach")
        for name, net in nets.items()
    }
    obs = torch.randn(
        64, venv.observation_space.shape[0], generator=torch.Generator().manual_seed(0)
    )
    for _ in range(5):
        for name, net in nets.items():
            optimizers[name].zero_grad()
            values, log_prob, entropy = net.evaluate_actions(obs, torch.zeros(64, dtype=torch.long))
            (values.pow(2).mean() - log_prob.mean() - entropy.mean()).backward()
            torch.nn.utils.clip_grad_norm_(net.parameters(), 0.5)
            optimizers[name].step()
    pairs = zip(nets["loop"].parameters(), nets["foreach"].parameters(), strict=True)
    assert all(torch.equal(a, b) for a, b in pairs)
