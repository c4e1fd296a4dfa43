"""Which tracked object is each agent: by role name, by order, or by any callable."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from wrappers.tracker import TrackState

EgoFn = Callable[[str, TrackState], int]
"""``(agent, tracks) -> track index`` of the agent's own object, or -1 when unknown."""


class EgoByOrder:
    """Agent ``i`` is the ``i``-th born track of ``role``, in track order.

    For envs that draw every agent in one colour (then identity is not observable from pixels):
    the assignment is arbitrary but stable within an episode, since tracks keep their order.
    """

    def __init__(self, role: str, agents: Sequence[str]) -> None:
        self.role = role
        self.agents = tuple(agents)
        self._rank = {a: i for i, a in enumerate(self.agents)}

    def __call__(self, agent: str, state: TrackState) -> int:
        """The track index of ``agent`` in ``state``, -1 if there are too few such tracks."""
        code = state.role_names.index(self.role)
        tracks = np.flatnonzero((state.role == code) & state.born)
        rank = self._rank[agent]
        return int(tracks[rank]) if rank < tracks.size else -1


def ego_by_order(role: str, agents: Sequence[str]) -> EgoByOrder:
    """An ``ego`` for :class:`SemanticTrackletWrapper` where all agents share ``role``."""
    return EgoByOrder(role, agents)


class EgoResolver:
    """Vectorised ego lookup for a fixed agent list (role-based), or per agent (callable)."""

    def __init__(
        self,
        who: str,
        ego: Mapping[str, str] | EgoFn | None,
        agents: Sequence[str],
        roles: Sequence[str],
    ) -> None:
        self.agents = tuple(agents)
        self.fn: EgoFn | None = None
        self.role_of: dict[str, str] = {}
        if ego is None:
            missing = [a for a in self.agents if a not in roles]
            if missing:
                raise ValueError(
                    f"{who}: ego defaults to the role named like each agent, but roles "
                    f"{missing!r} are not among the detector's roles {tuple(roles)!r}; pass "
                    f"ego={{agent: role}}, ego=wrappers.ego_by_order(role, agents) or a "
                    f"callable (agent, tracks) -> track index"
                )
            self.role_of = {a: a for a in self.agents}
        elif isinstance(ego, Mapping):
            bad = {a: r for a, r in ego.items() if r not in roles}
            missing = [a for a in self.agents if a not in ego]
            if bad or missing:
                raise ValueError(
                    f"{who}: ego must map every agent {self.agents!r} to one of the roles "
                    f"{tuple(roles)!r}; unknown roles {bad!r}, agents without a role {missing!r}"
                )
            self.role_of = {a: ego[a] for a in self.agents}
        elif callable(ego):
            self.fn = ego
        else:
            raise TypeError(
                f"{who}: ego must be None, a mapping agent -> role or a callable "
                f"(agent, tracks) -> track index, got {type(ego).__name__}"
            )
        if self.fn is None:
            self._codes = np.array([list(roles).index(self.role_of[a]) for a in self.agents])
        self.who = who

    @property
    def roles(self) -> set[str]:
        """Roles named as some agent's own (for the default team roles)."""
        extra = getattr(self.fn, "role", None)
        return set(self.role_of.values()) | ({extra} if isinstance(extra, str) else set())

    def resolve(self, state: TrackState) -> np.ndarray:
        """``(A,)`` int64 track index of each agent, -1 where unknown."""
        if self.fn is None:  # the first born track of each agent's role
            hit = (state.role[None, :] == self._codes[:, None]) & state.born[None, :]
            first = np.argmax(hit, axis=1) if len(state) else np.zeros(len(self.agents), int)
            return np.where(hit.any(axis=1), first, -1).astype(np.int64)
        out = np.empty(len(self.agents), dtype=np.int64)
        for i, agent in enumerate(self.agents):
            value = self.fn(agent, state)
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
                raise TypeError(
                    f"{self.who}: the ego callable returned {value!r} for {agent!r}; allowed: "
                    f"an int track index in -1..{len(state) - 1}"
                )
            if not -1 <= value < len(state):
                raise ValueError(
                    f"{self.who}: the ego callable returned {value} for {agent!r}; allowed: "
                    f"-1..{len(state) - 1}"
                )
            out[i] = value
        return out
