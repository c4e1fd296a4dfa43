"""The GCN's share of a PPO update: forward + backward of one minibatch, and Adam's step.

    python benchmarks/gcn_update.py [--batch 600] [--repeats 7] [--threads 1]

Times, on one minibatch of navigation N = 3 tracklet observations (``K + 1 = 7`` nodes of 48
features, 2 padding nodes), medians of ``--repeats`` rounds of 20 calls:

- forward + backward of ``baselines.networks.TrackletGCN`` against the paper's formula written
  with the dense adjacency (``relu((A P W_other + P W_self) / (K + 1))`` per layer: two
  node-wise products and a batched ``A @``), the same weights;
- Adam's step over a Tracklets+GCN policy's parameters, torch's per-parameter loop (its CPU
  default) against the multi-tensor step the baselines use.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np
import torch
from gymnasium import spaces

from baselines.networks import TrackletGCN


def dense_gcn(gcn: TrackletGCN, nodes: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """The paper's GCN with the dense adjacency of the complete graph over the real nodes."""
    eye = torch.eye(mask.shape[1], dtype=mask.dtype)
    adjacency = mask[:, :, None] * mask[:, None, :] * (1.0 - eye)
    x = nodes * mask[..., None]
    for layer in gcn.layers:
        x = torch.relu((adjacency @ layer.w_other(x) + layer.w_self(x)) / mask.shape[1])
    return x.masked_fill(mask[..., None] == 0, float("-inf")).amax(dim=1)


def median_ms(fn: Callable[[], object], repeats: int, calls: int = 20) -> float:
    fn()
    rounds = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        rounds.append((time.perf_counter() - start) / calls * 1e3)
    return statistics.median(rounds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--batch", type=int, default=600, help="minibatch (the baselines': 600)")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    rows, size = 7, 48
    space = spaces.Dict(
        {
            "nodes": spaces.Box(-1.0, 1.0, (rows, size), np.float32),
            "mask": spaces.Box(0.0, 1.0, (rows,), np.float32),
        }
    )
    torch.manual_seed(0)
    gcn = TrackletGCN(space, (128, 128))
    nodes = torch.randn(args.batch, rows, size)
    mask = torch.ones(args.batch, rows)
    mask[:, 5:] = 0.0
    obs = {"nodes": nodes, "mask": mask}
    assert torch.allclose(gcn(obs), dense_gcn(gcn, nodes, mask), atol=1e-5)

    def ours() -> None:
        gcn(obs).sum().backward()

    def dense() -> None:
        dense_gcn(gcn, nodes, mask).sum().backward()

    timings = {"dense": [], "ours": []}
    for _ in range(3):  # alternated, so both share the machine's phases
        timings["dense"].append(median_ms(dense, args.repeats))
        timings["ours"].append(median_ms(ours, args.repeats))
    d, o = (statistics.median(timings[k]) for k in ("dense", "ours"))
    shape = f"{args.batch} x {rows} x {size}"
    print(f"# GCN forward + backward, minibatch {shape}, {args.threads} thread(s)")
    print(f"dense adjacency formula: {d:.2f} ms")
    print(f"baselines TrackletGCN:   {o:.2f} ms ({d / o:.2f}x)")

    import vmpe
    from baselines.config import PPOConfig
    from baselines.policies import make_model
    from baselines.representations import TrackletVecEnv

    venv = TrackletVecEnv(vmpe.vector_env("cooperative_navigation_v1", 2, N=3))
    params = list(
        make_model(
            "gcn", venv, PPOConfig(num_arenas=2, minibatches=2), 0, device="cpu"
        ).policy.parameters()
    )
    for p in params:
        p.grad = torch.randn_like(p)
    steps = {}
    for foreach in (False, True):
        optimizer = torch.optim.Adam(params, lr=1e-3, eps=1e-5, foreach=foreach)
        steps[foreach] = median_ms(optimizer.step, args.repeats)
    print(f"# Adam step over the Tracklets+GCN policy's {len(params)} parameter tensors")
    print(f"per-parameter loop: {steps[False]:.3f} ms")
    print(f"multi-tensor:       {steps[True]:.3f} ms ({steps[False] / steps[True]:.2f}x)")


if __name__ == "__main__":
    main()
