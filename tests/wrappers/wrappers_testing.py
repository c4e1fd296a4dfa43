"""Helpers shared by the wrappers tests (imported as ``wrappers_testing``: no ``__init__.py``).

Synthetic frames follow the vmpe rendering rules: filled discs without anti-aliasing, pixel
``(row i, col j)`` inked iff its centre ``(x=j, y=i)`` lies within the radius of the disc's
centre, larger discs drawn first so smaller ones stay on top.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

WHITE = (255, 255, 255)
PALETTE: dict[str, tuple[int, int, int]] = {
    "agent_0": (61, 133, 242),
    "agent_1": (242, 61, 133),
    "agent_2": (133, 242, 61),
    "landmark": (64, 64, 64),
}


def draw_scene(
    centres: np.ndarray,
    radii: Sequence[float],
    colours: Sequence[tuple[int, int, int]],
    size: tuple[int, int] = (84, 84),
    background: tuple[int, int, int] = WHITE,
) -> np.ndarray:
    """An ``(H, W, 3)`` uint8 frame of discs (x = column, y = row)."""
    image = np.empty((*size, 3), dtype=np.uint8)
    image[...] = background
    rows, cols = np.mgrid[0 : size[0], 0 : size[1]]
    for e in np.argsort(-np.asarray(radii, dtype=float), kind="stable"):
        x, y = centres[e]
        image[(cols - x) ** 2 + (rows - y) ** 2 <= radii[e] ** 2] = colours[e]
    return image


class DiscEnv(ParallelEnv):
    """A tiny third-party-style visual env: 3 coloured agents and 2 landmarks on white.

    Every agent's observation is the same image; action 0..4 moves it by 1.5 px (none, left,
    right, up, down). ``infos[agent]["xy"]`` holds the true pixel centres, in palette order.
    """

    metadata: ClassVar[dict[str, Any]] = {
        "name": "disc_env_v0",
        "render_modes": ["rgb_array"],
        "render_fps": 10,
    }
    MOVES = np.array([[0, 0], [-1.5, 0], [1.5, 0], [0, -1.5], [0, 1.5]])

    def __init__(self, max_cycles: int = 20, render_mode: str | None = None) -> None:
        self.possible_agents = ["agent_0", "agent_1", "agent_2"]
        self.agents: list[str] = []
        self.render_mode = render_mode
        self.max_cycles = max_cycles
        self._obs_space = spaces.Box(0, 255, (84, 84, 3), np.uint8)
        self._act_space = {a: spaces.Discrete(5) for a in self.possible_agents}
        self.palette = dict(PALETTE)
        self.state_space = self._obs_space
        self._rng = np.random.default_rng()
        self.xy = np.zeros((5, 2))

    def observation_space(self, agent: str) -> spaces.Space:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Space:
        return self._act_space[agent]

    def _image(self) -> np.ndarray:
        colours = [PALETTE[r] for r in ("agent_0", "agent_1", "agent_2")] + [
            PALETTE["landmark"]
        ] * 2
        return draw_scene(self.xy, [3.5, 3.5, 3.5, 2.5, 2.5], colours)

    def render(self) -> np.ndarray:
        return self._image()

    def state(self) -> np.ndarray:
        return self._image()

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self.agents = list(self.possible_agents)
        grid = np.array([[15.0, 15.0], [42.0, 20.0], [68.0, 15.0], [25.0, 62.0], [60.0, 62.0]])
        self.xy = grid + self._rng.uniform(-3, 3, grid.shape)
        self.t = 0
        return self._obs(), self._infos()

    def _obs(self) -> dict[str, np.ndarray]:
        image = self._image()
        return dict.fromkeys(self.agents, image)

    def _infos(self) -> dict[str, dict[str, Any]]:
        return {a: {"xy": self.xy.copy()} for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[dict, ...]:
        for i, agent in enumerate(self.possible_agents):
            if agent in actions:
                self.xy[i] = np.clip(self.xy[i] + self.MOVES[int(actions[agent])], 4, 79)
        self.t += 1
        done = self.t >= self.max_cycles
        obs, infos = self._obs(), self._infos()
        rewards = dict.fromkeys(self.agents, 0.0)
        terms = dict.fromkeys(self.agents, False)
        truncs = dict.fromkeys(self.agents, done)
        if done:
            self.agents = []
        return obs, rewards, terms, truncs, infos


class VectorEnv(ParallelEnv):
    """An env whose observations are vectors, not images (for the bad-input tests)."""

    metadata: ClassVar[dict[str, Any]] = {"name": "vector_env_v0"}

    def __init__(self) -> None:
        self.possible_agents = ["agent_0"]
        self.agents: list[str] = []
        self._space = spaces.Box(-1.0, 1.0, (4,), np.float32)
        self._act = spaces.Discrete(2)

    def observation_space(self, agent: str) -> spaces.Space:
        return self._space

    def action_space(self, agent: str) -> spaces.Space:
        return self._act

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        self.agents = list(self.possible_agents)
        return {"agent_0": np.zeros(4, np.float32)}, {"agent_0": {}}

    def step(self, actions: dict[str, Any]) -> tuple[dict, ...]:
        self.agents = []
        return {}, {}, {}, {}, {}
