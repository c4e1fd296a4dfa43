"""``ChannelsLastRolloutBuffer``: SB3's rollout buffer with its images laid out channels-last.

The CNN runs its convolutions on channels-last input (``baselines.networks.ImageCNN``), so
with SB3's ``RolloutBuffer`` every minibatch of every epoch is copied from channel-first float
images into that layout. This buffer transposes the uint8 images once per rollout, in the
copy SB3's ``get`` makes anyway, and hands out the minibatch images as channel-first tensors
``(B, C, H, W)`` whose memory is channels-last: the same values, so the same training run bit
for bit, without the per-minibatch copy.
"""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

import numpy as np
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.type_aliases import RolloutBufferSamples
from stable_baselines3.common.vec_env import VecNormalize


class ChannelsLastRolloutBuffer(RolloutBuffer):
    """SB3's ``RolloutBuffer`` for channel-first image observations ``(C, H, W)``.

    ``add`` stores the images as SB3 does; the first ``get`` of a rollout lays them out
    ``(H, W, C)`` while it flattens the buffer, and each sample's ``observations`` is a
    ``(B, C, H, W)`` view of that memory (``torch.channels_last``).
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if len(self.obs_shape) != 3:
            raise ValueError(
                f"{type(self).__name__}: observations must be channel-first images (C, H, W), "
                f"got shape {self.obs_shape}"
            )

    def get(self, batch_size: int | None = None) -> Generator[RolloutBufferSamples, None, None]:
        if not self.generator_ready:
            # (steps, envs, C, H, W) as (steps, envs, H, W, C): SB3's swap_and_flatten then
            # copies it into that layout, the one copy it makes in any case.
            self.observations = self.observations.transpose(0, 1, 3, 4, 2)
        yield from super().get(batch_size)

    def _get_samples(
        self, batch_inds: np.ndarray, env: VecNormalize | None = None
    ) -> RolloutBufferSamples:
        samples = super()._get_samples(batch_inds, env)
        return samples._replace(observations=samples.observations.permute(0, 3, 1, 2))
