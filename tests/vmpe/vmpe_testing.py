"""Helpers shared by the vmpe tests (imported as ``vmpe_testing``: no ``__init__.py`` here)."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np

from vmpe import cooperative_navigation_v1, cooperative_push_v1, prey_predator_v1
from vmpe.parallel_env import VmpeParallelEnv

MODULES: dict[str, ModuleType] = {
    "cooperative_navigation_v1": cooperative_navigation_v1,
    "prey_predator_v1": prey_predator_v1,
    "cooperative_push_v1": cooperative_push_v1,
}
TASKS = tuple(MODULES)
# The non-agent roles of each task, and the team sizes every task accepts.
ROLES = {
    "cooperative_navigation_v1": ("landmark",),
    "prey_predator_v1": ("prey", "obstacle"),
    "cooperative_push_v1": ("ball", "target"),
}
GYM_IDS = {
    "vmpe/CooperativeNavigation-v1": "cooperative_navigation_v1",
    "vmpe/PreyPredator-v1": "prey_predator_v1",
    "vmpe/CooperativePush-v1": "cooperative_push_v1",
}
Step = tuple[dict[str, Any], dict[str, float], dict[str, bool], dict[str, bool], dict[str, Any]]


def make(task: str, **kwargs: Any) -> VmpeParallelEnv:
    """The raw parallel env of ``task``."""
    return MODULES[task].parallel_env(**kwargs)


def noop(env: VmpeParallelEnv) -> dict[str, Any]:
    """The no-op action of every live agent (action 0, or a zero vector when continuous)."""
    if env.continuous_actions:
        return {a: np.zeros(5, np.float32) for a in env.agents}
    return dict.fromkeys(env.agents, 0)


def seeded_actions(env: VmpeParallelEnv, rng: np.random.Generator) -> dict[str, Any]:
    """Valid actions of every live agent drawn from ``rng`` (not from the action spaces)."""
    if env.continuous_actions:
        return {a: rng.uniform(0.0, 1.0, 5).astype(np.float32) for a in env.agents}
    return {a: int(rng.integers(0, 5)) for a in env.agents}


def place(env: VmpeParallelEnv, pos: np.ndarray, vel: np.ndarray | None = None) -> None:
    """Overwrite the world state of a reset env: positions ``(E, 2)``, velocities (default 0)."""
    core = env.unwrapped.core
    assert core.pos.shape[1:] == np.shape(pos)
    core.pos[0] = pos
    core.vel[0] = 0.0 if vel is None else vel


def assert_objects_equal(a: dict[str, Any], b: dict[str, Any]) -> None:
    """Two ``infos[agent]["objects"]`` dicts hold exactly the same values."""
    assert a.keys() == b.keys()
    for key in a:
        assert np.array_equal(np.asarray(a[key]), np.asarray(b[key])), key


def assert_infos_equal(a: dict[str, Any], b: dict[str, Any]) -> None:
    """Per-agent info dicts are equal (numpy arrays compared exactly)."""
    assert a.keys() == b.keys()
    for agent in a:
        assert a[agent].keys() == b[agent].keys()
        assert_objects_equal(a[agent]["objects"], b[agent]["objects"])


def assert_steps_equal(a: Step, b: Step) -> None:
    """Two ``step`` results are bit-identical: observations, rewards, flags and infos."""
    obs_a, rew_a, term_a, trunc_a, info_a = a
    obs_b, rew_b, term_b, trunc_b, info_b = b
    assert obs_a.keys() == obs_b.keys()
    for agent in obs_a:
        assert np.array_equal(obs_a[agent], obs_b[agent])
    assert rew_a == rew_b
    assert term_a == term_b
    assert trunc_a == trunc_b
    assert_infos_equal(info_a, info_b)


def assert_state_equal(env_a: VmpeParallelEnv, env_b: VmpeParallelEnv) -> None:
    """The cores of two envs hold the same positions, velocities, step counts and RNG state."""
    core_a, core_b = env_a.unwrapped.core, env_b.unwrapped.core
    assert np.array_equal(core_a.pos, core_b.pos)
    assert np.array_equal(core_a.vel, core_b.vel)
    assert np.array_equal(core_a.steps, core_b.steps)
    for rng_a, rng_b in zip(core_a.rngs, core_b.rngs, strict=True):
        assert rng_a.bit_generator.state == rng_b.bit_generator.state
    assert env_a.agents == env_b.agents


def colour_mask(image: np.ndarray, colour: tuple[int, int, int]) -> np.ndarray:
    """Boolean ``(H, W)`` mask of the pixels of exactly ``colour``."""
    return np.all(image == np.asarray(colour, np.uint8), axis=-1)


def spread_positions(env: VmpeParallelEnv, margin: float = 0.75) -> np.ndarray:
    """Entity positions on a grid inside the view, far enough apart that no discs overlap."""
    core = env.unwrapped.core
    e = core.spec.num_entities
    cols = int(np.ceil(np.sqrt(e)))
    rows = int(np.ceil(e / cols))
    h = core.camera.half_extent * margin
    xs = np.linspace(-h, h, cols)
    ys = np.linspace(-h, h, rows) if rows > 1 else np.zeros(1)
    grid = np.array([(x, y) for y in ys for x in xs])[:e]
    # Sanity: the grid spacing exceeds the two largest drawn radii, in pixels.
    px = core.camera.world_to_pixel(grid)
    gap = np.linalg.norm(px[:, None] - px[None], axis=-1) + np.eye(e) * 1e9
    assert gap.min() > 2 * core.radius_px.max() + 2, "test grid too dense for this task"
    return grid
