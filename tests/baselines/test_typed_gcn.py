"""The GCN with one ``W_other`` per node role (``--arch typed_gcn``): its formula, its
invariances, where it finds the roles, and a training run through the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from gymnasium import spaces

import vmpe
from baselines.config import PPOConfig
from baselines.extractors import GCNExtractor, TypedGCNExtractor
from baselines.networks import TypedTrackletGCN, features_network
from baselines.policies import make_model
from baselines.representations import TrackletVecEnv
from baselines.train import main
from wrappers.graph import GEOMETRY

ROLES, HISTORY, ROWS, BATCH = 4, 3, 8, 6
SIZE = HISTORY * (ROLES + len(GEOMETRY))


def space(size: int = SIZE) -> spaces.Dict:
    return spaces.Dict(
        {
            "nodes": spaces.Box(-1.0, 1.0, (ROWS, size), np.float32),
            "mask": spaces.Box(0.0, 1.0, (ROWS,), np.float32),
        }
    )


def observations(seed: int) -> dict[str, torch.Tensor]:
    """Nodes whose latest frame starts with a role one-hot; two padding rows, one observation
    with three real nodes, and one real node with no role (a blanked latest frame)."""
    gen = torch.Generator().manual_seed(seed)
    nodes = torch.randn(BATCH, ROWS, SIZE, generator=gen, dtype=torch.float64)
    roles = torch.randint(0, ROLES, (BATCH, ROWS), generator=gen)
    nodes[..., :ROLES] = torch.nn.functional.one_hot(roles, ROLES).double()
    nodes[2, 4, :ROLES] = 0.0
    mask = torch.ones(BATCH, ROWS, dtype=torch.float64)
    mask[:, 6:] = 0.0
    mask[1, 3:] = 0.0
    return {"nodes": nodes, "mask": mask}


def typed_formula(net: TypedTrackletGCN, obs: dict[str, torch.Tensor]) -> torch.Tensor:
    """Written out node by node: ``h_i = relu((P_i W_self + sum_{j != i real} P_j
    W_other[role(j)]) / (K + 1))``, a roleless node sending nothing; then the max over real
    nodes."""
    mask, nodes = obs["mask"], obs["nodes"] * obs["mask"][..., None]
    role = nodes[..., :ROLES]
    for layer in net.layers:
        out = torch.zeros(*nodes.shape[:2], layer.w_self.out_features, dtype=nodes.dtype)
        for b in range(nodes.shape[0]):
            for i in range(ROWS):
                h = layer.w_self(nodes[b, i])
                for j in range(ROWS):
                    if j != i and mask[b, j] > 0:
                        for r in range(ROLES):
                            h = h + role[b, j, r] * layer.w_other[r](nodes[b, j])
                out[b, i] = torch.relu(h / ROWS)
        nodes = out
    return nodes.masked_fill(mask[..., None] == 0, float("-inf")).amax(dim=1)


def test_the_typed_layer_is_its_formula() -> None:
    torch.manual_seed(0)
    net = TypedTrackletGCN(space(), (16, 12), HISTORY).double()
    assert net.roles == ROLES and net.features_dim == 12
    for seed in range(3):
        obs = observations(seed)
        assert torch.allclose(net(obs), typed_formula(net, obs), rtol=1e-12, atol=1e-12)


def test_with_one_w_other_for_every_role_it_is_the_papers_gcn() -> None:
    torch.manual_seed(0)
    typed = TypedGCNExtractor(space(), (16, 12), HISTORY).double()
    paper = GCNExtractor(space(), (16, 12)).double()
    with torch.no_grad():
        for t, p in zip(typed.core.layers, paper.core.layers, strict=True):
            for w in t.w_other:
                w.load_state_dict(p.w_other.state_dict())
            t.w_self.load_state_dict(p.w_self.state_dict())
    obs = observations(1)
    obs["nodes"][2, 4, 0] = 1.0  # every real node has a role, as every node sends in the paper's
    assert torch.allclose(typed(obs), paper(obs), rtol=1e-12, atol=1e-12)


def test_invariant_to_the_order_of_the_other_nodes_and_to_padding() -> None:
    torch.manual_seed(0)
    net = TypedTrackletGCN(space(), (16, 12), HISTORY).double()
    gen = torch.Generator().manual_seed(7)
    obs = observations(2)
    base = net(obs)
    perm = torch.cat(
        [torch.zeros(1, dtype=torch.long), 1 + torch.randperm(ROWS - 1, generator=gen)]
    )
    permuted = {"nodes": obs["nodes"][:, perm], "mask": obs["mask"][:, perm]}
    assert torch.allclose(net(permuted), base, rtol=1e-12, atol=1e-12)
    noisy = obs["nodes"].clone()
    pad = obs["mask"] == 0
    noisy[pad] = 1e3 * torch.randn(int(pad.sum()), SIZE, generator=gen, dtype=torch.float64)
    assert torch.equal(net({"nodes": noisy, "mask": obs["mask"]}), base)
    empty = {"nodes": obs["nodes"], "mask": torch.zeros_like(obs["mask"])}
    assert torch.equal(net(empty), torch.zeros_like(base))


def test_a_roles_matrix_sees_only_that_roles_nodes() -> None:
    torch.manual_seed(0)
    net = TypedTrackletGCN(space(), (16,), HISTORY).double()
    obs = observations(3)
    roles = obs["nodes"][..., :ROLES].argmax(dim=-1)
    obs["nodes"][..., :ROLES][roles == ROLES - 1] = torch.eye(ROLES, dtype=torch.float64)[0]
    net(obs).sum().backward()
    grads = [w.weight.grad for w in net.layers[0].w_other]
    assert torch.equal(grads[-1], torch.zeros_like(grads[-1]))
    assert all(g.abs().sum() > 0 for g in grads[:-1])


def test_a_node_size_that_is_not_the_history_is_refused() -> None:
    with pytest.raises(ValueError, match="TypedGCNExtractor: node size 39 is not history=4"):
        TypedGCNExtractor(space(), (16,), history=4)
    with pytest.raises(ValueError, match="not history=3"):
        features_network("typed_gcn", space(size=3 * len(GEOMETRY)), 16, 1, HISTORY)
    assert features_network("typed_gcn", space(), 16, 2, HISTORY).roles == ROLES


def test_trains_from_the_cli_and_records_its_row(tmp_path: Path) -> None:
    out = tmp_path / "run"
    args = ["--task", "push", "--agents", "3", "--repr", "tracklets", "--arch", "typed_gcn"]
    args += ["--timesteps", "300", "--evaluations", "1", "--eval-episodes", "1", "--seed", "0"]
    args += ["--out", str(out), "--no-progress", "--env-workers", "1"]
    args += ["--ppo", "num_arenas=4", "--ppo", "history=2"]
    assert main(args) == 0
    record = json.loads((out / "results.json").read_text())
    assert record["baseline"] == "Tracklets+TypedGCN" and record["status"] == "done"
    assert np.isfinite(record["final_metric"])


def test_the_policy_initialises_every_w_other_as_the_papers_gcn_its_one() -> None:
    """SB3's orthogonal initialisation (gain sqrt(2)) reaches each role's matrix, as it reaches
    the paper's W_other: the two rows differ in the layer, not in the initial scale."""
    venv = TrackletVecEnv(vmpe.vector_env("cooperative_navigation_v1", 4, N=3))
    ppo = PPOConfig(num_arenas=4)
    paper = make_model("gcn", venv, ppo, seed=0, device="cpu").policy.features_extractor
    typed = make_model("typed_gcn", venv, ppo, seed=0, device="cpu").policy.features_extractor
    for t, p in zip(typed.core.layers, paper.core.layers, strict=True):
        gram = p.w_other.weight.T @ p.w_other.weight
        for w in t.w_other:
            assert torch.allclose(w.weight.T @ w.weight, gram, atol=1e-5)  # both 2 x orthogonal
