"""Replaced task versions fail loudly with the version to use (PettingZoo's and Gymnasium's
conventions), and the Poisson-disc spawn of navigation v1 holds its promises."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from pettingzoo.utils.deprecated_module import DeprecatedEnv

import vmpe
from vmpe.scenario import poisson_disc

OLD_IDS = ["vmpe/CooperativeNavigation-v0", "vmpe/PreyPredator-v0", "vmpe/CooperativePush-v0"]


@pytest.mark.parametrize("old", sorted(vmpe.DEPRECATED))
def test_old_task_versions_raise_deprecated_env(old: str) -> None:
    module = getattr(vmpe, old)
    new = vmpe.DEPRECATED[old]
    assert new in vmpe.TASKS
    for make in (module.parallel_env, module.env, module.raw_env):
        with pytest.raises(DeprecatedEnv, match=f"use vmpe.{new} instead"):
            make(N=3)


def test_from_import_of_an_old_version_works_until_it_is_used() -> None:
    from vmpe import cooperative_push_v0  # noqa: F401  (PettingZoo's behaviour)

    with pytest.raises(AttributeError, match="no attribute 'cooperative_push_v9'"):
        vmpe.cooperative_push_v9  # noqa: B018


@pytest.mark.parametrize("old", OLD_IDS)
def test_old_gymnasium_ids_name_the_new_version(old: str) -> None:
    new = old.replace("-v0", "-v1")
    assert new in gymnasium.registry and old not in gymnasium.registry
    with pytest.raises(gymnasium.error.DeprecatedEnv, match=new):
        gymnasium.make(old)


@pytest.mark.parametrize("seed", range(20))
def test_poisson_disc_points_are_apart_inside_and_fill_the_box(seed: int) -> None:
    rng = np.random.default_rng(seed)
    points = poisson_disc(rng, 6.0, 4.0, 0.675)
    assert points.ndim == 2 and points.shape[1] == 2
    assert (points >= 0).all() and (points[:, 0] < 6).all() and (points[:, 1] < 4).all()
    if len(points) > 1:
        gaps = np.linalg.norm(points[:, None] - points[None], axis=-1) + 1e9 * np.eye(len(points))
        assert gaps.min() > 0.675


def test_poisson_disc_usually_fills_the_box_and_is_seeded() -> None:
    counts = [len(poisson_disc(np.random.default_rng(s), 6.0, 6.0, 0.675)) for s in range(100)]
    # A maximal packing of 0.675-discs in 6 x 6 holds about 40 points; with 5 candidates a point
    # the first few can all fail, which is why PIC redraws until it has N.
    assert np.median(counts) > 30
    a = poisson_disc(np.random.default_rng(7), 6.0, 6.0, 0.675)
    b = poisson_disc(np.random.default_rng(7), 6.0, 6.0, 0.675)
    np.testing.assert_array_equal(a, b)
