"""The baselines' networks as plain torch modules, shared by every training engine.

Torch and gymnasium only (no stable-baselines3, no Ray): the SB3 features extractors
(``baselines.extractors``) and the RLlib modules (``baselines.rllib_modules``) wrap these same
modules, so both engines train the same network on the same observations.

- :class:`TrackletGCN`: the paper's graph network over an agent's K + 1 tracklet nodes.
- :class:`TypedTrackletGCN`: that network with one ``W_other`` per node role (not the paper's).
- :class:`TrackletMLP`: the same observation flattened into an MLP.
- :class:`VectorMLP`: that MLP on a flat vector (the State+MLP reference).
- :class:`ImageCNN`: one small CNN for channel-first images (pixels and segmentation maps).

Each has ``features_dim``, the size of its output. Tracklet observations are
``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``, the agent's own node first, as
``wrappers.SemanticTrackletWrapper(obs_format="dict")`` makes them.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Sequence

import torch
from gymnasium import spaces
from torch import nn

from wrappers.graph import GEOMETRY


def tracklet_shape(who: str, observation_space: spaces.Space) -> tuple[int, int]:
    """``(K + 1, D)`` of a tracklet ``Dict`` space, or a ``TypeError`` naming what is allowed."""
    ok = (
        isinstance(observation_space, spaces.Dict)
        and set(observation_space.spaces) == {"nodes", "mask"}
        and len(observation_space["nodes"].shape) == 2
        and observation_space["mask"].shape == observation_space["nodes"].shape[:1]
    )
    if not ok:
        raise TypeError(
            f"{who}: observation space must be Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,))) "
            f"(wrappers.SemanticTrackletWrapper with obs_format='dict'), got {observation_space}"
        )
    rows, size = observation_space["nodes"].shape
    return int(rows), int(size)


def layer_sizes(who: str, hidden: Sequence[int]) -> tuple[int, ...]:
    """``hidden`` as a tuple of positive ints, or a ``ValueError`` naming ``who``."""
    sizes = tuple(int(h) for h in hidden)
    if not sizes or min(sizes) < 1:
        raise ValueError(f"{who}: hidden must be positive layer sizes, got {hidden!r}")
    return sizes


class GCNLayer(nn.Module):
    """One graph convolution of the paper: ``relu((A P W_other + P W_self) / (K + 1))``.

    ``A`` is the adjacency of the complete graph over the real nodes (no self loops: a node's
    own term is ``P W_self``); padding nodes have no edges, so they never reach a real node.
    The divisor is the constant number of node slots ``K + 1``, as in the paper.

    On a real node ``i``, ``(A P)_i = S - P_i`` with ``S`` the sum of the real nodes, so the
    layer computes ``relu((P (W_self - W_other) + S W_other) / (K + 1))``: the same function as
    the adjacency product in one node-wise matrix product instead of two (1.9x faster forward
    and backward, docs/benchmarks.md). Padding nodes' outputs are not used: they are
    left out of the next layer's ``S`` and of the pooling.

    Args:
        in_features: node feature size of the input.
        out_features: node feature size of the output.
    """

    def __init__(self, in_features: int, out_features: int) -> None:
        super().__init__()
        self.w_other = nn.Linear(in_features, out_features, bias=False)
        self.w_self = nn.Linear(in_features, out_features, bias=True)

    def forward(self, nodes: torch.Tensor, real: torch.Tensor) -> torch.Tensor:
        """``nodes`` ``(B, K + 1, F_in)`` and ``real`` ``(B, K + 1, 1)`` (1 on the real nodes, 0
        on padding) to new nodes ``(B, K + 1, F_out)``."""
        total = (nodes * real).sum(dim=1)
        own = nn.functional.linear(
            nodes, self.w_self.weight - self.w_other.weight, self.w_self.bias
        )
        return torch.relu((own + self.w_other(total)[:, None]) / nodes.shape[1])


class TrackletGCN(nn.Module):
    """The paper's GCN: ``L`` graph convolutions, then a max-pool over the real nodes.

    Every layer treats all nodes alike, so the output is invariant to any permutation of the
    nodes (in particular of the non-self nodes); the agent finds itself through the "self" role
    of its node. Padding nodes (``mask < 0.5``) are cut out of the graph and of the pooling.
    An observation with no real node at all gives zero features.

    Args:
        observation_space: ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``.
        hidden: output size of each graph layer; the last one is ``features_dim``.
        who: the name in error messages (the wrapping class's).
        layer: makes a graph layer from its input and output sizes (the paper's
            :class:`GCNLayer`).
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        hidden: Sequence[int] = (128, 128),
        who: str = "TrackletGCN",
        layer: Callable[[int, int], nn.Module] = GCNLayer,
    ) -> None:
        _, size = tracklet_shape(who, observation_space)
        hidden = layer_sizes(who, hidden)
        super().__init__()
        self.features_dim = hidden[-1]
        self.layers = nn.ModuleList(layer(a, b) for a, b in itertools.pairwise((size, *hidden)))

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        real = observations["mask"][..., None] > 0.5
        weight = real.to(observations["nodes"].dtype)
        nodes = self.convolve(observations["nodes"] * weight, weight)
        pooled = nodes.masked_fill(~real, float("-inf")).amax(dim=1)
        return torch.where(real.any(dim=1), pooled, torch.zeros_like(pooled))

    def convolve(self, nodes: torch.Tensor, real: torch.Tensor) -> torch.Tensor:
        """The graph layers on ``nodes`` ``(B, K + 1, D)`` (zeros on padding), ``real``
        ``(B, K + 1, 1)`` (1 on the real nodes)."""
        for layer in self.layers:
            nodes = layer(nodes, real)
        return nodes


class TypedGCNLayer(nn.Module):
    """A graph convolution with one ``W_other`` per sender role (a typed, or relational, GCN):
    ``relu((P_i W_self + sum_{j != i} P_j W_other[role(j)]) / (K + 1))``.

    The paper's layer (:class:`GCNLayer`) sends every other node through one matrix, so the
    sum over many teammates shares its channels with the ball's and the target's nodes; here
    each role has its own. With one role it is the paper's layer. A node without a role (no
    category set in its latest frame: a blanked frame, ``unseen="blank"``) sends nothing and
    keeps its own term. Not the paper's Eq. 1: an option beside it (``--arch typed_gcn``).

    Computed as ``relu((P_i (W_self - W_other[role(i)]) + sum_r S_r W_other[r]) / (K + 1))``
    with ``S_r`` the sum of role ``r``'s nodes: one product per node (with its role's matrix)
    and one per role and graph, instead of one per node and role (training 1.4x to 1.7x faster
    end to end, navigation N = 3; docs/benchmarks.md).

    Args:
        in_features: node feature size of the input.
        out_features: node feature size of the output.
        roles: number of roles (the width of the role one-hot).
    """

    def __init__(self, in_features: int, out_features: int, roles: int) -> None:
        super().__init__()
        # One Linear per role, as the paper's layer has one for W_other: the policies'
        # initialisation (SB3's and the RLlib module's orthogonal one) treats them alike.
        self.w_other = nn.ModuleList(
            nn.Linear(in_features, out_features, bias=False) for _ in range(roles)
        )
        self.w_self = nn.Linear(in_features, out_features, bias=True)

    def forward(
        self, nodes: torch.Tensor, sender: torch.Tensor, groups: Sequence[torch.Tensor]
    ) -> torch.Tensor:
        """``nodes`` ``(B, n, F)``, ``sender`` ``(B, n, R)`` (each real node's role one-hot,
        zeros on padding), ``groups`` (per role, then for the nodes without one, their indices
        in ``nodes`` flattened to ``(B * n, F)``) to new nodes ``(B, n, F_out)``; padding
        nodes' outputs are not used (no role sends them, the pooling leaves them out)."""
        batch, n, size = nodes.shape
        w_other = torch.stack([m.weight.T for m in self.w_other])  # (R, F, F_out)
        sums = torch.einsum("bnr,bnf->brf", sender, nodes)
        total = sums.flatten(1) @ w_other.flatten(0, 1)
        w_self = self.w_self.weight.T
        flat = nodes.reshape(batch * n, size)
        own = flat.new_zeros(batch * n, w_self.shape[1])
        for rows, w in zip(groups, (*(w_self - w_other), w_self), strict=True):
            own = own.index_add(0, rows, flat[rows] @ w)
        own = own.view(batch, n, -1) + self.w_self.bias
        return torch.relu((own + total[:, None]) / n)


class TypedTrackletGCN(TrackletGCN):
    """:class:`TrackletGCN` with :class:`TypedGCNLayer`: the same masking and max-pool.

    A node's role is the category one-hot of its latest frame (the first columns of its
    features: ``self``, ``teammate``, then each non-team role, as
    ``wrappers.SemanticTrackletWrapper`` lays them out), so the network needs ``history``,
    the frames per node, to find it.

    Args:
        observation_space: ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``.
        hidden: output size of each graph layer; the last one is ``features_dim``.
        history: frames per node (``D = history x (roles + len(GEOMETRY))``).
        who: the name in error messages (the wrapping class's).
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        hidden: Sequence[int] = (128, 128),
        history: int = 4,
        who: str = "TypedTrackletGCN",
    ) -> None:
        _, size = tracklet_shape(who, observation_space)
        frame = size // history if history > 0 and size % history == 0 else 0
        if frame <= len(GEOMETRY):
            raise ValueError(
                f"{who}: node size {size} is not history={history} frames of roles plus "
                f"{len(GEOMETRY)} geometry columns; pass the wrapper's history"
            )
        roles = frame - len(GEOMETRY)
        super().__init__(
            observation_space, hidden, who, functools.partial(TypedGCNLayer, roles=roles)
        )
        self.roles = roles

    def convolve(self, nodes: torch.Tensor, real: torch.Tensor) -> torch.Tensor:
        sender = nodes[..., : self.roles]
        has_role = sender.amax(dim=-1) > 0.5
        role = torch.where(has_role, sender.argmax(dim=-1), self.roles)
        role = torch.where(real[..., 0] > 0.5, role, -1).flatten()
        groups = [(role == r).nonzero().squeeze(1) for r in range(self.roles + 1)]
        for layer in self.layers:
            nodes = layer(nodes, sender, groups)
        return nodes


def relu_mlp(width: int, hidden: tuple[int, ...]) -> nn.Sequential:
    """``Linear -> ReLU`` per size of ``hidden``, from ``width`` inputs."""
    layers: list[nn.Module] = []
    for h in hidden:
        layers += [nn.Linear(width, h), nn.ReLU()]
        width = h
    return nn.Sequential(*layers)


class TrackletMLP(nn.Module):
    """Tracklet nodes flattened (padding zeroed), with the mask appended, into an MLP.

    The node order (own node first, then neighbours nearest first) becomes positions in the
    input vector, so this network is not permutation invariant: the paper's Tracklets+MLP.

    Args:
        observation_space: ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``.
        hidden: hidden layer sizes; the last one is ``features_dim``.
        who: the name in error messages (the wrapping class's).
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        hidden: Sequence[int] = (128, 128),
        who: str = "TrackletMLP",
    ) -> None:
        rows, size = tracklet_shape(who, observation_space)
        hidden = layer_sizes(who, hidden)
        super().__init__()
        self.features_dim = hidden[-1]
        self.mlp = relu_mlp(rows * size + rows, hidden)

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        mask = observations["mask"]
        nodes = (observations["nodes"] * mask[..., None]).flatten(1)
        return self.mlp(torch.cat((nodes, mask), dim=1))


class VectorMLP(nn.Module):
    """A flat vector into the same MLP as :class:`TrackletMLP` (State+MLP).

    Args:
        observation_space: ``Box((D,))``.
        hidden: hidden layer sizes; the last one is ``features_dim``.
        who: the name in error messages (the wrapping class's).
    """

    def __init__(
        self,
        observation_space: spaces.Box,
        hidden: Sequence[int] = (128, 128),
        who: str = "VectorMLP",
    ) -> None:
        if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 1:
            raise TypeError(
                f"{who}: observation space must be a flat Box((D,)), got {observation_space}"
            )
        hidden = layer_sizes(who, hidden)
        super().__init__()
        self.features_dim = hidden[-1]
        self.mlp = relu_mlp(int(observation_space.shape[0]), hidden)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        return self.mlp(observations)


class ImageCNN(nn.Module):
    """A CNN small enough for CPU training: two convolutions and one linear layer.

    ``Conv(16, 4x4, stride 4) -> ReLU -> Conv(32, 3x3, stride 2) -> ReLU -> Linear(features_dim)
    -> ReLU``. The first layer cuts 84 x 84 into 21 x 21 patches of 4 x 4 pixels, so every
    entity (radius >= 2.5 px) covers at least one patch. Inputs are channel-first images
    scaled to ``[0, 1]`` (the engine's glue divides uint8 images by 255).

    Args:
        observation_space: ``Box((C, H, W))`` channel-first images, H and W >= 16.
        features_dim: size of the output features.
        who: the name in error messages (the wrapping class's).
    """

    def __init__(
        self, observation_space: spaces.Box, features_dim: int = 128, who: str = "ImageCNN"
    ) -> None:
        if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 3:
            raise TypeError(
                f"{who}: observation space must be a Box of channel-first images (C, H, W), "
                f"got {observation_space}"
            )
        channels, height, width = observation_space.shape
        if channels > min(height, width) or min(height, width) < 16:
            raise TypeError(
                f"{who}: observation shape {observation_space.shape} is not channel-first "
                f"(C, H, W) with H, W >= 16; transpose the images (C first)"
            )
        super().__init__()
        self.features_dim = int(features_dim)
        self.cnn = nn.Sequential(
            nn.Conv2d(channels, 16, kernel_size=4, stride=4),
            nn.ReLU(),
            nn.Conv2d(16, 32, kernel_size=3, stride=2),
            nn.ReLU(),
            nn.Flatten(),
        )
        with torch.no_grad():
            flat = self.cnn(torch.zeros(1, channels, height, width)).shape[1]
        self.linear = nn.Sequential(nn.Linear(flat, int(features_dim)), nn.ReLU())

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        # Channels-last input takes the convolutions' faster CPU kernels: the same outputs,
        # about 1.2x faster updates (docs/benchmarks.md, "Training throughput").
        images = observations.contiguous(memory_format=torch.channels_last)
        return self.linear(self.cnn(images))


def features_network(
    arch: str, observation_space: spaces.Space, width: int, layers: int, history: int = 4
) -> nn.Module:
    """The shared network of an architecture (``cnn``, ``mlp``, ``gcn``, ``typed_gcn``) on a
    space.

    ``mlp`` on a flat ``Box`` is :class:`VectorMLP` (state vectors), on a tracklet ``Dict``
    :class:`TrackletMLP`. ``width`` is the features size; ``layers`` the number of graph or MLP
    layers; ``history`` the frames per tracklet node (``PPOConfig.features_dim``,
    ``PPOConfig.gcn_layers`` and ``PPOConfig.history``).
    """
    hidden = [width] * layers
    if arch == "cnn":
        return ImageCNN(observation_space, features_dim=width)
    if arch == "gcn":
        return TrackletGCN(observation_space, hidden)
    if arch == "typed_gcn":
        return TypedTrackletGCN(observation_space, hidden, history)
    if arch == "mlp" and isinstance(observation_space, spaces.Box):
        return VectorMLP(observation_space, hidden)
    if arch == "mlp":
        return TrackletMLP(observation_space, hidden)
    raise ValueError(f"unknown architecture {arch!r}; allowed: cnn, mlp, gcn, typed_gcn")
