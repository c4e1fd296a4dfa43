"""TruncationBootstrap adds SB3's gamma * V(terminal observation) to the truncated slots'
rewards in one forward, and leaves the others alone."""

from __future__ import annotations

import numpy as np
import torch
from baselines_testing import TINY_PPO

from baselines.bootstrap import TruncationBootstrap
from baselines.envs import make_vmpe_vec_env
from baselines.policies import make_model


def test_the_batched_bootstrap_is_sb3s_per_slot_bootstrap() -> None:
    venv = make_vmpe_vec_env("navigation", 2, representation="tracklets", N=3, seed=0)
    model = make_model("gcn", venv, TINY_PPO, seed=0, device="cpu")
    venv.reset()
    actions = np.zeros(venv.num_envs, dtype=np.int64)
    for _ in range(24):
        venv.step(actions)
    _, rewards, dones, infos = venv.step(actions)  # the episodes' last step: all truncated
    assert dones.all() and all(i["TimeLimit.truncated"] for i in infos)
    infos[1]["TimeLimit.truncated"] = False  # one slot ends without truncation
    expected = rewards.astype(np.float64).copy()
    policy = model.policy
    for i, info in enumerate(infos):
        if info["TimeLimit.truncated"]:  # SB3's own loop (on_policy_algorithm.py)
            obs = policy.obs_to_tensor(info["terminal_observation"])[0]
            with torch.no_grad():
                expected[i] += model.gamma * float(policy.predict_values(obs)[0])
    bootstrap = TruncationBootstrap()
    bootstrap.init_callback(model)
    got = rewards.copy()
    bootstrap.update_locals({"dones": dones, "infos": infos, "rewards": got})
    assert bootstrap.on_step()
    assert np.allclose(got, expected, rtol=1e-6, atol=1e-6)
    assert got[1] == rewards[1] and not np.allclose(got, rewards)
    assert not any(info["TimeLimit.truncated"] for info in infos)  # SB3 adds nothing more
