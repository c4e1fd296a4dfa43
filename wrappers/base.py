"""Explicit pass-through of the PettingZoo ``ParallelEnv`` API for observation wrappers."""

from __future__ import annotations

from typing import Any

import gymnasium
from pettingzoo import AECEnv, ParallelEnv


class ObservationWrapperBase(ParallelEnv):
    """Forwards agents, spaces, rendering and state of a wrapped ParallelEnv, explicitly.

    There is no ``__getattr__``: what is not defined here is not forwarded; reach the inner env
    through ``env`` or ``unwrapped``. Subclasses fill ``_observation_spaces`` and implement
    ``reset`` and ``step``.
    """

    def __init__(self, env: ParallelEnv) -> None:
        who = type(self).__name__
        missing = [
            name
            for name in ("possible_agents", "reset", "step", "observation_space", "action_space")
            if not hasattr(env, name)
        ]
        if missing:
            raise TypeError(
                f"{who}: env must be a PettingZoo ParallelEnv; {type(env).__name__} lacks {missing}"
            )
        if isinstance(env, AECEnv) or hasattr(env, "agent_selection"):
            raise TypeError(
                f"{who}: env must be a PettingZoo ParallelEnv, got the AEC env "
                f"{type(env).__name__}; use the task's parallel_env(...), or "
                f"pettingzoo.utils.aec_to_parallel(env)"
            )
        self.env = env
        self.possible_agents = list(env.possible_agents)
        self.metadata = dict(getattr(env, "metadata", {}))
        self._action_spaces = {a: env.action_space(a) for a in self.possible_agents}
        self._observation_spaces: dict[str, gymnasium.spaces.Space] = {}

    @property
    def agents(self) -> list[str]:
        """The live agents of the wrapped env."""
        return self.env.agents

    @property
    def unwrapped(self) -> ParallelEnv:
        """The innermost env."""
        return self.env.unwrapped

    @property
    def render_mode(self) -> str | None:
        """The wrapped env's render mode."""
        return getattr(self.env, "render_mode", None)

    @property
    def state_space(self) -> gymnasium.spaces.Space:
        """The wrapped env's state space (``AttributeError`` where it has none)."""
        return self.env.state_space

    @property
    def observation_spaces(self) -> dict[str, gymnasium.spaces.Space]:
        """Every agent's observation space (a copy of the mapping; the spaces are shared)."""
        return dict(self._observation_spaces)

    @property
    def action_spaces(self) -> dict[str, gymnasium.spaces.Space]:
        """Every agent's action space (a copy of the mapping; the spaces are shared)."""
        return dict(self._action_spaces)

    def observation_space(self, agent: str) -> gymnasium.spaces.Space:
        """This wrapper's observation space of ``agent`` (built once, the same object)."""
        return self._observation_spaces[self._known(agent)]

    def action_space(self, agent: str) -> gymnasium.spaces.Space:
        """The wrapped env's action space of ``agent`` (the same object every call)."""
        return self._action_spaces[self._known(agent)]

    def _known(self, agent: str) -> str:
        """``agent``, or a ``ValueError`` naming the agents if it is not one of them."""
        if agent not in self._action_spaces:
            raise ValueError(
                f"{type(self).__name__}: unknown agent {agent!r}; agents are {self.possible_agents}"
            )
        return agent

    def render(self) -> Any:
        """Render the wrapped env."""
        return self.env.render()

    def state(self) -> Any:
        """The wrapped env's global state."""
        return self.env.state()

    def close(self) -> None:
        """Close the wrapped env."""
        self.env.close()

    def __str__(self) -> str:
        return f"{type(self).__name__}<{self.env}>"
