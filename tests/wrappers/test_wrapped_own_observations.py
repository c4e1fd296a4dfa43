"""Each agent owns its wrapped observation: writing into one never changes another's."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from vmpe_tasks import TASKS, make_task

from wrappers import SegmentationWrapper, SemanticTrackletWrapper


def leaves(obs: Any) -> list[np.ndarray]:
    """The arrays of one agent's observation (a dict of arrays or one array)."""
    return list(obs.values()) if isinstance(obs, dict) else [obs]


def assert_agents_own(observations: dict[str, Any]) -> None:
    before = {a: [x.copy() for x in leaves(o)] for a, o in observations.items() if a != "agent_0"}
    assert len(before) >= 2
    for array in leaves(observations["agent_0"]):
        array[...] = 7
    for agent, arrays in before.items():
        for now, then in zip(leaves(observations[agent]), arrays, strict=True):
            np.testing.assert_array_equal(now, then)


WRAPPERS = {
    "tracklets dict": lambda env: SemanticTrackletWrapper(env),
    "tracklets box": lambda env: SemanticTrackletWrapper(env, obs_format="box"),
    "segmentation ids": lambda env: SegmentationWrapper(env, one_hot=False),
    "segmentation one-hot": lambda env: SegmentationWrapper(env),
    "segmentation absolute": lambda env: SegmentationWrapper(env, ego=False),
    "segmentation colours": lambda env: SegmentationWrapper(env, label_fn=None),
}


@pytest.mark.parametrize("wrapper", WRAPPERS)
@pytest.mark.parametrize("task", TASKS)
def test_wrapped_agents_own_their_observations(task: str, wrapper: str) -> None:
    env = WRAPPERS[wrapper](make_task(task, N=3))
    observations, _ = env.reset(seed=0)
    assert_agents_own(observations)
    for _ in range(2):
        observations, *_ = env.step(dict.fromkeys(env.agents, 1))
        assert_agents_own(observations)
