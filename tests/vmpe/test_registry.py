"""Registry entries: ``pettingzoo.make`` and ``gymnasium.make``, with and without a prior import."""

from __future__ import annotations

import importlib
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import gymnasium
import numpy as np
import pettingzoo
import pytest
from pettingzoo import AECEnv, ParallelEnv
from pettingzoo.test import api_test, parallel_api_test
from vmpe_testing import GYM_IDS, MODULES

import vmpe


def test_ids() -> None:
    assert vmpe.ENV_IDS == GYM_IDS
    for env_id in GYM_IDS:
        assert env_id in gymnasium.registry
        assert env_id in pettingzoo.parallel_registry
        assert env_id in pettingzoo.aec_registry


def test_register_all_is_idempotent() -> None:
    registries = (gymnasium.registry, pettingzoo.parallel_registry, pettingzoo.aec_registry)
    before = [{env_id: r[env_id] for env_id in GYM_IDS} for r in registries]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # re-registering would warn "Overriding environment"
        vmpe.register_all()
        vmpe.register_all()
    for registry, specs in zip(registries, before, strict=True):
        assert all(registry[env_id] is spec for env_id, spec in specs.items())
    assert {k for k in gymnasium.registry if k.startswith("vmpe/")} == set(vmpe.ENV_IDS)


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_pettingzoo_make_parallel(env_id: str) -> None:
    env = pettingzoo.make("parallel", env_id, N=6)
    assert isinstance(env, ParallelEnv)
    assert isinstance(env.unwrapped, MODULES[GYM_IDS[env_id]].parallel_env)
    assert env.possible_agents == [f"agent_{i}" for i in range(6)]
    parallel_api_test(env, num_cycles=30)


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_pettingzoo_make_aec(env_id: str) -> None:
    env = pettingzoo.make("aec", env_id, N=6, continuous_actions=True)
    assert isinstance(env, AECEnv)
    assert env.possible_agents == [f"agent_{i}" for i in range(6)]
    api_test(env, num_cycles=30)


def test_pettingzoo_make_prey_predator_six() -> None:
    env = pettingzoo.make("parallel", "vmpe/PreyPredator-v1", N=6)
    env.reset(seed=0)
    roles = env.unwrapped.core.spec.roles
    assert (roles.count("prey"), roles.count("obstacle")) == (2, 3)
    aec = pettingzoo.make("aec", "vmpe/PreyPredator-v1", N=6)
    aec.reset(seed=0)
    assert aec.num_agents == 6


@pytest.mark.parametrize("env_id", GYM_IDS)
@pytest.mark.parametrize("n", [3, 6])
def test_gymnasium_make(env_id: str, n: int) -> None:
    env = gymnasium.make(env_id, N=n)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (84, 84, 3)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert obs.shape == (84, 84, 3) and "objects" in info
    assert env.unwrapped.par_env.possible_agents == [f"agent_{i}" for i in range(n)]
    assert np.isfinite(reward) and not terminated and not truncated
    assert env.unwrapped.par_env.metadata["name"] == GYM_IDS[env_id]  # the id's own task


def test_gymnasium_make_without_prior_import(tmp_path: Path) -> None:
    """``gymnasium.make("vmpe:<id>")`` imports vmpe itself, in a fresh interpreter."""
    script = textwrap.dedent(
        """
        import sys
        import gymnasium
        assert "vmpe" not in sys.modules
        for env_id in ("vmpe/CooperativeNavigation-v1", "vmpe/PreyPredator-v1",
                       "vmpe/CooperativePush-v1"):
            env = gymnasium.make("vmpe:" + env_id)
            obs, _ = env.reset(seed=0)
            assert obs.shape == (84, 84, 3), obs.shape
            env.step(env.action_space.sample())
        assert "vmpe" in sys.modules
        print("OK")
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith("OK")


@pytest.mark.parametrize("task", MODULES)
def test_task_modules(task: str) -> None:
    mod = getattr(vmpe, task)
    assert mod is importlib.import_module(f"vmpe.{task}")  # the submodule itself
    for name in ("parallel_env", "env", "raw_env"):
        assert callable(getattr(mod, name))
    assert mod.__doc__ and f"from vmpe import {task}" in mod.__doc__  # the card
