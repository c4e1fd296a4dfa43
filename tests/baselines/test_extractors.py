"""Extractor shapes, the GCN's permutation invariance, and masking of padding nodes."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import torch
from gymnasium import spaces

from baselines.extractors import (
    GCNExtractor,
    SmallCNN,
    TrackletMLPExtractor,
    VectorMLPExtractor,
)

ROWS, SIZE, BATCH = 7, 40, 5


def tracklet_space(rows: int = ROWS, size: int = SIZE) -> spaces.Dict:
    return spaces.Dict(
        {
            "nodes": spaces.Box(-1.0, 1.0, (rows, size), np.float32),
            "mask": spaces.Box(0.0, 1.0, (rows,), np.float32),
        }
    )


def random_obs(gen: torch.Generator, dtype: torch.dtype = torch.float64) -> dict:
    nodes = torch.randn(BATCH, ROWS, SIZE, generator=gen, dtype=dtype)
    mask = torch.ones(BATCH, ROWS, dtype=dtype)
    mask[:, 5:] = 0.0  # two padding rows
    mask[1, 3:] = 0.0  # one observation with four
    return {"nodes": nodes, "mask": mask}


@pytest.mark.parametrize("cls", [GCNExtractor, TrackletMLPExtractor])
def test_tracklet_extractor_shapes(cls: type) -> None:
    ext = cls(tracklet_space(), hidden=(32, 16))
    out = ext(random_obs(torch.Generator().manual_seed(0), torch.float32))
    assert ext.features_dim == 16
    assert out.shape == (BATCH, 16)


def test_vector_mlp_is_the_tracklet_mlp_on_a_flat_vector() -> None:
    ext = VectorMLPExtractor(spaces.Box(-np.inf, np.inf, (18,), np.float32), hidden=(32, 16))
    assert ext(torch.rand(5, 18)).shape == (5, 16) and ext.features_dim == 16
    tracklet = TrackletMLPExtractor(tracklet_space(), hidden=(32, 16))
    assert [type(m) for m in ext.core.mlp] == [type(m) for m in tracklet.core.mlp]
    with pytest.raises(TypeError, match="flat Box"):
        VectorMLPExtractor(tracklet_space())


def test_cnn_shapes() -> None:
    for channels in (3, 4, 6):
        ext = SmallCNN(spaces.Box(0, 255, (channels, 84, 84), np.uint8), features_dim=64)
        assert ext(torch.rand(2, channels, 84, 84)).shape == (2, 64)


def test_cnn_rejects_channel_last() -> None:
    with pytest.raises(TypeError, match="channel-first"):
        SmallCNN(spaces.Box(0, 255, (84, 84, 3), np.uint8))


def test_tracklet_extractor_rejects_box() -> None:
    with pytest.raises(TypeError, match="Dict"):
        GCNExtractor(spaces.Box(0, 1, (7, 40), np.float32))


def paper_gcn(ext: GCNExtractor, obs: dict) -> torch.Tensor:
    """The paper's GCN written out with the dense adjacency of the complete graph over the real
    nodes: ``relu((A P W_other + P W_self) / (K + 1))`` per layer, then a max over real nodes."""
    mask = obs["mask"]
    eye = torch.eye(mask.shape[1], dtype=mask.dtype)
    adjacency = mask[:, :, None] * mask[:, None, :] * (1.0 - eye)
    nodes = obs["nodes"] * mask[..., None]
    for layer in ext.core.layers:
        messages = adjacency @ (nodes @ layer.w_other.weight.T)
        own = nodes @ layer.w_self.weight.T + layer.w_self.bias
        nodes = torch.relu((messages + own) / mask.shape[1])
    return nodes.masked_fill(mask[..., None] == 0, float("-inf")).amax(dim=1)


def test_gcn_is_the_paper_formula_with_a_dense_adjacency() -> None:
    torch.manual_seed(0)
    ext = GCNExtractor(tracklet_space(), hidden=(64, 64, 32)).double()
    gen = torch.Generator().manual_seed(5)
    for _ in range(10):
        obs = random_obs(gen)
        assert torch.allclose(ext(obs), paper_gcn(ext, obs), rtol=1e-12, atol=1e-12)


def test_gcn_permutation_invariant_over_non_self_nodes() -> None:
    torch.manual_seed(0)
    ext = GCNExtractor(tracklet_space(), hidden=(64, 64, 32)).double()
    gen = torch.Generator().manual_seed(1)
    for _ in range(20):
        obs = random_obs(gen)
        base = ext(obs)
        perm = torch.cat(
            [torch.zeros(1, dtype=torch.long), 1 + torch.randperm(ROWS - 1, generator=gen)]
        )
        permuted = {"nodes": obs["nodes"][:, perm], "mask": obs["mask"][:, perm]}
        assert torch.allclose(ext(permuted), base, rtol=1e-12, atol=1e-12)


def test_mlp_is_not_permutation_invariant() -> None:
    torch.manual_seed(0)
    ext = TrackletMLPExtractor(tracklet_space()).double()
    obs = random_obs(torch.Generator().manual_seed(2))
    perm = torch.tensor([0, 2, 1, 3, 4, 5, 6])
    permuted = {"nodes": obs["nodes"][:, perm], "mask": obs["mask"][:, perm]}
    assert not torch.allclose(ext(permuted), ext(obs))


@pytest.mark.parametrize("cls", [GCNExtractor, TrackletMLPExtractor])
def test_padding_nodes_do_not_change_the_output(cls: type) -> None:
    torch.manual_seed(0)
    ext = cls(tracklet_space()).double()
    gen = torch.Generator().manual_seed(3)
    obs = random_obs(gen)
    base = ext(obs)
    noisy = obs["nodes"].clone()
    pad = obs["mask"] == 0
    noisy[pad] = 1e3 * torch.randn(int(pad.sum()), SIZE, generator=gen, dtype=torch.float64)
    out = ext({"nodes": noisy, "mask": obs["mask"]})
    assert torch.equal(out, base)


def test_gcn_depends_on_the_real_nodes() -> None:
    torch.manual_seed(0)
    ext = GCNExtractor(tracklet_space()).double()
    obs = random_obs(torch.Generator().manual_seed(4))
    changed = obs["nodes"].clone()
    changed[:, 1] += 1.0
    assert not torch.allclose(ext({"nodes": changed, "mask": obs["mask"]}), ext(obs))


def test_gcn_with_no_real_node_gives_zeros() -> None:
    ext = GCNExtractor(tracklet_space())
    obs = {"nodes": torch.randn(2, ROWS, SIZE), "mask": torch.zeros(2, ROWS)}
    assert torch.equal(ext(obs), torch.zeros(2, ext.features_dim))


def test_the_networks_are_plain_torch() -> None:
    code = (
        "import sys, baselines.networks; "
        "assert 'stable_baselines3' not in sys.modules and 'ray' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_a_state_dict_saved_before_the_core_moved_still_loads() -> None:
    torch.manual_seed(0)
    saved = GCNExtractor(tracklet_space()).state_dict()
    old = {key.removeprefix("core."): value for key, value in saved.items()}
    assert "layers.0.w_self.weight" in old
    torch.manual_seed(1)
    ext = GCNExtractor(tracklet_space())
    ext.load_state_dict(old)
    assert all(torch.equal(ext.state_dict()[k], v) for k, v in saved.items())
