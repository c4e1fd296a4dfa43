"""Features extractors (SB3's ``BaseFeaturesExtractor`` contract) for the four baselines.

Each wraps one network of ``baselines.networks`` (plain torch, shared with the RLlib engine) as
its ``core``, so SB3 and RLlib train the same network:

- :class:`GCNExtractor`: the paper's graph network over an agent's K + 1 tracklet nodes
  (Tracklets+GCN), ``networks.TrackletGCN``.
- :class:`TypedGCNExtractor`: that graph network with one ``W_other`` per node role
  (Tracklets+TypedGCN, not the paper's), ``networks.TypedTrackletGCN``.
- :class:`TrackletMLPExtractor`: the same observation flattened into an MLP (Tracklets+MLP),
  ``networks.TrackletMLP``.
- :class:`SmallCNN`: one CNN for images, used unchanged for pixels (None+CNN) and for
  segmentation maps (Segmentation+CNN); only its number of input channels differs.
  ``networks.ImageCNN``.
- :class:`VectorMLPExtractor`: the MLP of :class:`TrackletMLPExtractor` on a flat vector (the
  State+MLP reference on ground-truth state vectors), ``networks.VectorMLP``.

Tracklet observations are ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``, the agent's own
node first, as ``wrappers.SemanticTrackletWrapper(obs_format="dict")`` makes them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import torch
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from baselines.networks import (
    GCNLayer,
    ImageCNN,
    TrackletGCN,
    TrackletMLP,
    TypedTrackletGCN,
    VectorMLP,
)

__all__ = [
    "GCNExtractor",
    "GCNLayer",
    "SmallCNN",
    "TrackletMLPExtractor",
    "TypedGCNExtractor",
    "VectorMLPExtractor",
]


class _CoreExtractor(BaseFeaturesExtractor):
    """An SB3 extractor whose work is one torch network, ``core``.

    Models saved before the networks moved to ``baselines.networks`` held the network's
    parameters directly on the extractor (``features_extractor.layers...``); their state dicts
    still load, renamed under ``core.``.
    """

    def __init__(self, observation_space: spaces.Space, core: nn.Module) -> None:
        super().__init__(observation_space, features_dim=core.features_dim)
        self.core = core
        self._register_load_state_dict_pre_hook(_under_core)

    def forward(self, observations: Any) -> torch.Tensor:
        return self.core(observations)


def _under_core(state_dict: dict[str, Any], prefix: str, *_: Any) -> None:
    """Rename a pre-``core`` state dict's keys of this extractor (see :class:`_CoreExtractor`)."""
    for key in [k for k in state_dict if k.startswith(prefix)]:
        if not key.startswith(prefix + "core."):
            state_dict[prefix + "core." + key[len(prefix) :]] = state_dict.pop(key)


class GCNExtractor(_CoreExtractor):
    """The paper's GCN (``baselines.networks.TrackletGCN``) as an SB3 extractor.

    Policy and value share this extractor (SB3's default ``share_features_extractor=True``);
    their heads are separate MLPs (``net_arch=dict(pi=[...], vf=[...])``). The output is
    invariant to any permutation of the nodes; padding nodes (``mask == 0``) are cut out of the
    graph and of the pooling; an observation with no real node gives zero features.

    Args:
        observation_space: ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``.
        hidden: output size of each graph layer; the last one is ``features_dim``.
    """

    def __init__(self, observation_space: spaces.Dict, hidden: Sequence[int] = (128, 128)) -> None:
        super().__init__(observation_space, TrackletGCN(observation_space, hidden, "GCNExtractor"))


class TypedGCNExtractor(_CoreExtractor):
    """The GCN with one ``W_other`` per node role (``baselines.networks.TypedTrackletGCN``) as
    an SB3 extractor, shared by policy and value like :class:`GCNExtractor`.

    Args:
        observation_space: ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``.
        hidden: output size of each graph layer; the last one is ``features_dim``.
        history: frames per node (where the roles are in a node's features).
    """

    def __init__(
        self,
        observation_space: spaces.Dict,
        hidden: Sequence[int] = (128, 128),
        history: int = 4,
    ) -> None:
        core = TypedTrackletGCN(observation_space, hidden, history, "TypedGCNExtractor")
        super().__init__(observation_space, core)


class TrackletMLPExtractor(_CoreExtractor):
    """Tracklet nodes flattened (padding zeroed), with the mask appended, into an MLP
    (``baselines.networks.TrackletMLP``): the paper's Tracklets+MLP, not permutation invariant.

    Args:
        observation_space: ``Dict(nodes=Box((K + 1, D)), mask=Box((K + 1,)))``.
        hidden: hidden layer sizes; the last one is ``features_dim``.
    """

    def __init__(self, observation_space: spaces.Dict, hidden: Sequence[int] = (128, 128)) -> None:
        core = TrackletMLP(observation_space, hidden, "TrackletMLPExtractor")
        super().__init__(observation_space, core)


class VectorMLPExtractor(_CoreExtractor):
    """A flat vector into the same MLP as :class:`TrackletMLPExtractor` (State+MLP;
    ``baselines.networks.VectorMLP``).

    Args:
        observation_space: ``Box((D,))``.
        hidden: hidden layer sizes; the last one is ``features_dim``.
    """

    def __init__(self, observation_space: spaces.Box, hidden: Sequence[int] = (128, 128)) -> None:
        core = VectorMLP(observation_space, hidden, "VectorMLPExtractor")
        super().__init__(observation_space, core)


class SmallCNN(_CoreExtractor):
    """The small CNN of ``baselines.networks.ImageCNN`` as an SB3 extractor.

    Inputs are channel-first images that SB3 has scaled to ``[0, 1]`` (uint8 ``Box(0, 255)``
    spaces, ``normalize_images=True``).

    Args:
        observation_space: ``Box((C, H, W))`` channel-first images, H and W >= 16.
        features_dim: size of the output features.
    """

    def __init__(self, observation_space: spaces.Box, features_dim: int = 128) -> None:
        super().__init__(observation_space, ImageCNN(observation_space, features_dim, "SmallCNN"))
