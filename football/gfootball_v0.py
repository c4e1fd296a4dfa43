"""GFootball (Google Research Football) as a PettingZoo ParallelEnv with vmpe's task interface.

**gfootball_v0**: N players of the left team, each controlled by one agent, against the
engine's built-in AI, in one of the paper's scenarios (Liu et al., IROS 2021, Table III).

```python
import football

env = football.parallel_env("academy_3_vs_1_with_keeper", N=3)
aec = football.env("academy_3_vs_1_with_keeper", N=3)  # the AEC version (raw_env: unwrapped)
```

| | |
|---|---|
| Agents | `player_0` ... `player_{N-1}`, each on the left player it controls now |
| Actions | `Discrete(19)`: gfootball's default action set (`football.ACTION_NAMES`) |
| Observation | the same image for every agent, `Box(0, 255, (72 * scale, 96 * scale, 3), uint8)` |
| State | the same image (`env.state()`) |
| Episode | terminates at the engine's end; truncates after `max_cycles` steps if given |

Agent `i`'s player is the one the engine gives it now (`infos[agent]["active"]`, an index into
the left team); it changes during play (after a pass, say). The engine's end: a goal, the ball
out of play or lost to the other team, or the scenario's `game_duration` steps.

**Reward**: the engine's scoring reward, +1 for a goal of the left team and -1 against, the
same for every agent. `rewards="scoring,checkpoints"` adds gfootball's checkpoint reward per
agent: +0.1 for each of 10 checkpoints on the way to the right goal (distance 0.99 to 0.2)
reached with the ball at the agent's own player, and on a goal whatever is left of the 1.0.

The image (`image="smm"`) is gfootball's super mini-map (SMM) drawn in colour: its 96 x 72 grid
over the pitch (x in [-1, 1], y in [-1/2.25, 1/2.25]; cell column `int((x + 1) / 2 * 96)`, row
`int((y + 1/2.25) / (2/2.25) * 72)`, clipped to the grid, exactly as
`gfootball.env.observation_preprocessing.generate_smm`), each cell a `scale x scale` block in
the colour of its role:

- `"left"`: a left player no agent controls; `"right"`: a right player; `"ball"`;
- `player_i`: the left player agent `i` controls now (the SMM's "active" plane), in a colour of its
  own, so that each agent finds itself in the image like a vmpe agent (the wrappers' default
  `ego`, the role named like the agent, then follows the controlled player frame by frame).

Drawing order: left, right, controlled players, ball; a later role hides an earlier one in the same
cell, and players of one role in one cell are one blob. With `scale >= 3` the ball is only the
centre of its cell (one pixel for odd scales, 2 x 2 for even), so a player under it stays visible
as a ring around it, with the same centre.

Ground truth for evaluation, `infos[agent]["objects"]`: `id` (left players `0..L-1` in the
engine's order, then right players, then the ball), `role` (the palette role each is drawn as
now), `xy` (pixel centre `(x, y)` of its cell: `(column + 0.5) * scale - 0.5`, the same for rows;
exact on the SMM image), `visible` (its cell shows its colour). Also `active`, `score`,
`game_mode` and `ball_owned_team` of the engine; its raw dicts are `env.unwrapped.raw_observations`.

| argument | default | meaning |
|---|---|---|
| `scenario` | `"academy_3_vs_1_with_keeper"` | one of `football.SCENARIOS` |
| `N` | the scenario's first | controlled players, one of `football.SCENARIOS[scenario]` |
| `image` | `"smm"` | `"smm"` (exact, fast) or `"render"` (see below) |
| `scale` | 3 | pixels per SMM cell (int >= 1) |
| `rewards` | `"scoring"` | `"scoring"` or `"scoring,checkpoints"` |
| `max_cycles` | `None` | steps before a truncation; `None`: the engine's end only |
| `render_resolution` | `(640, 360)` | `(width, height)` of the rendered frame |
| `render_mode` | `None` | `"rgb_array"`: `render()` returns the observation image |

`image="render"`: the engine's rendered frame, slow (issue 17 measured about 4 steps/s at
640 x 360 with Mesa's software GL on 2 cores), and it needs a display (`xvfb-run`). The palette
and `objects` still describe the SMM grid, not that frame: the engine exposes no camera, and its
colours are not exact.

Seeding: `reset(seed=...)` seeds one `np.random.Generator`, which draws the engine's
`game_engine_random_seed` at every reset (the same seed gives the same images).

Version history: v0 (this), gfootball 2.10.2.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import cv2
import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv, ParallelEnv
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from vmpe.parallel_env import CheckedAECWrapper

GFOOTBALL_VERSION = "2.10.2"
"""The gfootball release this adapter is written and tested against."""

SCENARIOS: dict[str, tuple[int, ...]] = {
    "academy_3_vs_1_with_keeper": (3,),
    "academy_run_pass_and_shoot_with_keeper": (2,),
    "academy_pass_and_shoot_with_keeper": (2,),
    "academy_single_goal_versus_lazy": (3,),
    "11_vs_11_stochastic": (3, 5),
}
"""The paper's scenarios and the numbers of controlled players it used with each."""

ACTION_NAMES: tuple[str, ...] = (
    "idle",
    "left",
    "top_left",
    "top",
    "top_right",
    "right",
    "bottom_right",
    "bottom",
    "bottom_left",
    "long_pass",
    "high_pass",
    "short_pass",
    "shot",
    "sprint",
    "release_direction",
    "release_sprint",
    "sliding",
    "dribble",
    "release_dribble",
)
"""gfootball's default action set, in its order (checked against the engine in the tests)."""

SMM_WIDTH, SMM_HEIGHT = 96, 72
X_MIN, X_MAX = -1.0, 1.0
Y_MIN, Y_MAX = -1.0 / 2.25, 1.0 / 2.25

BACKGROUND: tuple[int, int, int] = (255, 255, 255)
"""Empty pitch: white, the default background of ``wrappers.ColorDetector`` (as in vmpe)."""
TEAM_COLOURS: dict[str, tuple[int, int, int]] = {
    "left": (255, 225, 25),
    "right": (0, 130, 200),
    "ball": (0, 0, 0),
}
AGENT_COLOURS: tuple[tuple[int, int, int], ...] = (
    (230, 25, 75),
    (60, 180, 75),
    (240, 50, 230),
    (70, 240, 240),
    (245, 130, 48),
)
"""The controlled players' colours, one per agent (at most 5 agents)."""

IMAGES = ("smm", "render")
REWARDS = ("scoring", "scoring,checkpoints")
NUM_CHECKPOINTS, CHECKPOINT_REWARD = 10, 0.1


def smm_cells(points: np.ndarray) -> np.ndarray:
    """``(..., 2)`` pitch ``(x, y)`` to ``(..., 2)`` int64 SMM ``(column, row)``, clipped to the
    grid: ``generate_smm``'s arithmetic, in the points' own dtype (float32 from the engine)."""
    points = np.asarray(points)
    col = ((points[..., 0] - X_MIN) / (X_MAX - X_MIN) * SMM_WIDTH).astype(np.int64)
    row = ((points[..., 1] - Y_MIN) / (Y_MAX - Y_MIN) * SMM_HEIGHT).astype(np.int64)
    return np.stack(
        (np.clip(col, 0, SMM_WIDTH - 1), np.clip(row, 0, SMM_HEIGHT - 1)), axis=-1
    ).astype(np.int64)


def cell_centres(cells: np.ndarray, scale: int) -> np.ndarray:
    """Pixel centre ``(x, y)`` of each ``(column, row)`` cell at ``scale`` pixels per cell."""
    return (np.asarray(cells, np.float64) + 0.5) * scale - 0.5


def draw_smm(
    cells: np.ndarray, classes: np.ndarray, colours: np.ndarray, scale: int, ball_class: int
) -> tuple[np.ndarray, np.ndarray]:
    """The SMM image and which objects show their colour.

    Args:
        cells: ``(E, 2)`` ``(column, row)`` of every object, in drawing order (later on top).
        classes: ``(E,)`` index of each object's colour in ``colours`` (0 is the background).
        colours: ``(C, 3)`` uint8 RGB per class.
        scale: pixels per cell.
        ball_class: the class drawn as the centre of its cell when ``scale >= 3``.

    Returns:
        ``(72 * scale, 96 * scale, 3)`` uint8 image and ``(E,)`` bool visibility.
    """
    grid = np.zeros((SMM_HEIGHT, SMM_WIDTH), np.int64)
    small_ball = scale >= 3
    body = classes != ball_class if small_ball else np.ones(classes.shape, bool)
    grid[cells[body, 1], cells[body, 0]] = classes[body]  # numpy: the last write wins
    visible = grid[cells[:, 1], cells[:, 0]] == classes
    # Colour the 72 x 96 cells, then enlarge them: 1.4 -> 0.3 ms a frame (indexing every pixel).
    cells_rgb = colours[grid]
    image = cv2.resize(
        cells_rgb, (SMM_WIDTH * scale, SMM_HEIGHT * scale), interpolation=cv2.INTER_NEAREST_EXACT
    )
    if small_ball:
        lo, hi = (scale - 1) // 2, scale // 2 + 1
        for col, row in cells[~body]:
            image[row * scale + lo : row * scale + hi, col * scale + lo : col * scale + hi] = (
                colours[ball_class]
            )
        visible[~body] = True
    return image, visible


class CheckpointReward:
    """gfootball's ``CheckpointRewardWrapper`` for each agent: +0.1 per tenth of the way from
    distance 0.99 to 0.2 of the right goal collected with the ball at the agent's own player,
    and on a goal whatever is left of the 1.0; collected checkpoints stay for the episode."""

    def __init__(self, n: int) -> None:
        self.collected = np.zeros(n, np.int64)

    def reset(self) -> None:
        self.collected[:] = 0

    def __call__(self, reward: np.ndarray, raw: list[dict[str, Any]]) -> np.ndarray:
        out = np.array(reward, np.float64)
        for i, o in enumerate(raw):
            if reward[i] == 1:
                out[i] += CHECKPOINT_REWARD * (NUM_CHECKPOINTS - self.collected[i])
                self.collected[i] = NUM_CHECKPOINTS
                continue
            if o.get("ball_owned_team") != 0 or o.get("ball_owned_player") != o["active"]:
                continue
            d = ((o["ball"][0] - 1) ** 2 + o["ball"][1] ** 2) ** 0.5
            while self.collected[i] < NUM_CHECKPOINTS:
                threshold = 0.99 - 0.8 / (NUM_CHECKPOINTS - 1) * self.collected[i]
                if d > threshold:
                    break
                out[i] += CHECKPOINT_REWARD
                self.collected[i] += 1
        return out


def team_role_distance(
    roles: Sequence[str], agents: Sequence[str], change_cost: float = 1.0
) -> np.ndarray:
    """A ``wrappers.Tracker`` role distance for the adapter's palette roles: ``change_cost``
    (default 1, the paper's zero-one role loss in squared pixels) between ``"left"`` and each
    agent's role, infinite between any other two roles (two agents' roles included: when one
    controlled player hides another in a cell, the hidden one's track is missed, not taken).

    A controlled player's colour moves to another player when the engine switches the agent's
    player. The default ``Tracker()`` never changes a track's role, so the agent's track jumps
    to the new player (and a teammate's track to the old one): its identity follows the agent.
    With this distance a track keeps following its player by position and takes the new role
    instead: identities follow the players, and the agent's own track (by role) is still the
    player it controls now. Use ``wrappers.Tracker(team_role_distance(detector.roles, agents))``.
    """
    matrix = np.full((len(roles), len(roles)), np.inf)
    np.fill_diagonal(matrix, 0.0)
    own = [i for i, role in enumerate(roles) if role in agents]
    if "left" in roles:
        left = list(roles).index("left")
        matrix[left, own] = matrix[own, left] = float(change_cost)
    return matrix


class FootballParallelEnv(ParallelEnv):
    """GFootball as a PettingZoo ``ParallelEnv``; the module docstring is its card."""

    metadata: ClassVar[dict[str, Any]] = {
        "name": "gfootball_v0",
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        scenario: str = "academy_3_vs_1_with_keeper",
        N: int | None = None,
        *,
        image: str = "smm",
        scale: int = 3,
        rewards: str = "scoring",
        max_cycles: int | None = None,
        render_resolution: tuple[int, int] = (640, 360),
        render_mode: str | None = None,
    ) -> None:
        who = self.metadata["name"]
        if scenario not in SCENARIOS:
            raise ValueError(f"{who}: unknown scenario {scenario!r}; allowed: {tuple(SCENARIOS)}")
        allowed = SCENARIOS[scenario]
        N = allowed[0] if N is None else N
        if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N not in allowed:
            raise ValueError(
                f"{who}: N={N!r} is not allowed for {scenario!r}; allowed: N in {allowed} "
                f"(the paper's team sizes for this scenario)"
            )
        if image not in IMAGES:
            raise ValueError(f"{who}: image must be one of {IMAGES}, got {image!r}")
        if isinstance(scale, bool) or not isinstance(scale, (int, np.integer)) or scale < 1:
            raise ValueError(f"{who}: scale must be an int >= 1, got {scale!r}")
        if rewards not in REWARDS:
            raise ValueError(f"{who}: rewards must be one of {REWARDS}, got {rewards!r}")
        if max_cycles is not None and (
            isinstance(max_cycles, bool) or not isinstance(max_cycles, (int, np.integer))
        ):
            raise ValueError(f"{who}: max_cycles must be None or an int >= 1, got {max_cycles!r}")
        if max_cycles is not None and max_cycles < 1:
            raise ValueError(f"{who}: max_cycles must be None or an int >= 1, got {max_cycles!r}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(
                f"{who}: render_mode must be None or one of {self.metadata['render_modes']}, "
                f"got {render_mode!r}"
            )
        from gfootball.env import config as gf_config
        from gfootball.env import football_env

        self._arguments: dict[str, Any] = {
            "scenario": scenario,
            "N": int(N),
            "image": image,
            "scale": int(scale),
            "rewards": rewards,
            "max_cycles": max_cycles,
            "render_resolution": tuple(render_resolution),
            "render_mode": render_mode,
        }

        self.scenario = scenario
        self.N = int(N)
        self.image = image
        self.scale = int(scale)
        self.rewards = rewards
        self.max_cycles = None if max_cycles is None else int(max_cycles)
        self.render_mode = render_mode
        width, height = (int(v) for v in render_resolution)
        self._config = gf_config.Config(
            {
                "level": scenario,
                "players": [f"agent:left_players={self.N}"],
                "render_resolution_x": width,
                "render_resolution_y": height,
            }
        )
        self._env = football_env.FootballEnv(self._config)
        if image == "render":
            self._env.render(mode="rgb_array")  # before the first reset: turns rendering on
        self.possible_agents = [f"player_{i}" for i in range(self.N)]
        self.agents: list[str] = []
        self._palette = {**TEAM_COLOURS}
        for agent, colour in zip(self.possible_agents, AGENT_COLOURS, strict=False):
            self._palette[agent] = colour
        names = ["background", *self._palette]
        self._class_of = {name: i for i, name in enumerate(names)}
        self._colours = np.array([BACKGROUND, *self._palette.values()], np.uint8)
        if image == "smm":
            shape = (SMM_HEIGHT * self.scale, SMM_WIDTH * self.scale, 3)
        else:
            shape = (height, width, 3)
        obs_space = spaces.Box(0, 255, shape, np.uint8)
        act_space = spaces.Discrete(len(ACTION_NAMES))
        self.observation_spaces = dict.fromkeys(self.possible_agents, obs_space)
        self.state_space = obs_space
        self.action_spaces = dict.fromkeys(self.possible_agents, act_space)
        self._rng: np.random.Generator | None = None
        self._checkpoints = CheckpointReward(self.N) if "checkpoints" in rewards else None
        self._steps = 0
        self._image: np.ndarray | None = None
        self.raw_observations: list[dict[str, Any]] = []
        """The engine's raw observation dicts of the latest frame, one per agent."""
        self.engine_seed: int | None = None
        """The ``game_engine_random_seed`` of the current episode."""

    # --------------------------------------------------------------------- public attributes
    @property
    def palette(self) -> dict[str, tuple[int, int, int]]:
        """Each agent's name (its controlled player) and each other role's name -> RGB colour."""
        return dict(self._palette)

    @property
    def background(self) -> tuple[int, int, int]:
        """The RGB colour of empty pitch."""
        return BACKGROUND

    @property
    def image_shape(self) -> tuple[int, int]:
        """``(height, width)`` of the observation image."""
        return self.observation_spaces[self.possible_agents[0]].shape[:2]

    def observation_space(self, agent: str) -> spaces.Space:
        return self.observation_spaces[self._known(agent)]

    def action_space(self, agent: str) -> spaces.Space:
        return self.action_spaces[self._known(agent)]

    def _known(self, agent: str) -> str:
        if agent not in self.observation_spaces:
            raise ValueError(
                f"{self.metadata['name']}: unknown agent {agent!r}; agents are "
                f"{self.possible_agents}"
            )
        return agent

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickling gives a new env made with the same arguments, not yet reset (the engine's
        state cannot be pickled); SuperSuit's vector envs copy an env this way."""
        return (_rebuild, (self._arguments,))

    # ----------------------------------------------------------------------------- API
    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start an episode; ``seed`` re-creates the generator that draws the engine's seed."""
        if seed is not None or self._rng is None:
            self._rng = np.random.default_rng(seed)
        self.engine_seed = int(self._rng.integers(0, 2**31 - 1))
        self._config["game_engine_random_seed"] = self.engine_seed
        self._config["reverse_team_processing"] = bool(self.engine_seed % 2)  # gfootball's rule
        raw = self._env.reset()
        if self._checkpoints is not None:
            self._checkpoints.reset()
        self._steps = 0
        self.agents = list(self.possible_agents)
        obs, infos = self._observe(raw)
        return obs, infos

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, Any], ...]:
        """One engine step with every live agent's action."""
        if not self.agents:
            raise RuntimeError(
                f"{self.metadata['name']}: step() after the episode ended; call reset() first"
            )
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(
                f"{self.metadata['name']}: step() needs an action for every live agent; "
                f"missing {missing}"
            )
        chosen = self.check_actions([actions[a] for a in self.agents], self.agents)
        raw, reward, done, _info = self._env.step(chosen)
        reward = np.asarray(reward, np.float64).reshape(-1)
        if self._checkpoints is not None:
            reward = self._checkpoints(reward, raw)
        self._steps += 1
        truncated = self.max_cycles is not None and self._steps >= self.max_cycles and not done
        obs, infos = self._observe(raw)
        agents = self.agents
        rewards = {a: float(reward[i]) for i, a in enumerate(self.possible_agents)}
        terminations = dict.fromkeys(agents, bool(done))
        truncations = dict.fromkeys(agents, bool(truncated))
        if done or truncated:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    def check_actions(self, values: Sequence[Any], agents: Sequence[str]) -> list[int]:
        """The actions ``values`` of ``agents`` as ints, or a ``ValueError`` naming the first bad
        one: each must be an integer (``int``, numpy integer or a 0-d integer array) in
        ``0..18``, an index into :data:`ACTION_NAMES`. Nothing is sent to the engine first."""
        chosen = []
        for agent, value in zip(agents, values, strict=True):
            arr = np.asarray(value)
            if arr.ndim != 0 or arr.dtype.kind not in "iu" or not 0 <= arr < len(ACTION_NAMES):
                raise ValueError(
                    f"{self.metadata['name']}.step: the action of {agent!r} must be an integer "
                    f"in 0..{len(ACTION_NAMES) - 1} (football.ACTION_NAMES), got {value!r}"
                )
            chosen.append(int(arr))
        return chosen

    def render(self) -> np.ndarray | None:
        """The latest observation image (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        return None if self._image is None else self._image.copy()

    def state(self) -> np.ndarray:
        """The shared image of the latest frame."""
        if self._image is None:
            raise RuntimeError(f"{self.metadata['name']}: state() before reset()")
        return self._image.copy()

    def close(self) -> None:
        self._env.close()

    # ------------------------------------------------------------------------- frames
    def _observe(
        self, raw: list[dict[str, Any]]
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        self.raw_observations = raw
        first = raw[0]
        left, right = np.asarray(first["left_team"]), np.asarray(first["right_team"])
        n_left, n_right = len(left), len(right)
        points = np.concatenate((left, right, np.asarray(first["ball"])[None, :2]))
        cells = smm_cells(points)
        roles = ["left"] * n_left + ["right"] * n_right + ["ball"]
        active = [int(o["active"]) for o in raw]
        for agent, index in zip(self.possible_agents, active, strict=True):
            if index >= 0:
                roles[index] = agent
        # Drawing order: left, right, controlled players, ball (later on top).
        order = np.array(
            [i for i in range(n_left) if roles[i] == "left"]
            + list(range(n_left, n_left + n_right))
            + [i for i in active if i >= 0]
            + [n_left + n_right]
        )
        classes = np.array([self._class_of[r] for r in roles])
        image, visible_ordered = draw_smm(
            cells[order], classes[order], self._colours, self.scale, self._class_of["ball"]
        )
        visible = np.zeros(len(roles), bool)
        visible[order] = visible_ordered
        if self.image == "render":
            image = np.ascontiguousarray(self._env.render(mode="rgb_array"))
        self._image = image
        self._objects = {
            "id": np.arange(len(roles)),
            "role": tuple(roles),
            "xy": cell_centres(cells, self.scale),
            "visible": visible,
        }
        shared = {
            "score": tuple(int(s) for s in first["score"]),
            "game_mode": int(first["game_mode"]),
            "ball_owned_team": int(first["ball_owned_team"]),
        }
        infos = {}
        obs = {}
        for i, agent in enumerate(self.agents):
            obs[agent] = image
            infos[agent] = {
                "objects": {
                    k: v.copy() if isinstance(v, np.ndarray) else v
                    for k, v in self._objects.items()
                },
                "active": active[i],
                **shared,
            }
        return obs, infos


def _rebuild(arguments: dict[str, Any]) -> FootballParallelEnv:
    return FootballParallelEnv(**arguments)


def parallel_env(
    scenario: str = "academy_3_vs_1_with_keeper", N: int | None = None, **kwargs: Any
) -> FootballParallelEnv:
    """A :class:`FootballParallelEnv` (arguments: see the module's card)."""
    return FootballParallelEnv(scenario, N, **kwargs)


def raw_env(
    scenario: str = "academy_3_vs_1_with_keeper", N: int | None = None, **kwargs: Any
) -> AECEnv:
    """The adapter as a PettingZoo AEC env without wrappers: the parallel env through
    ``parallel_to_aec``'s wrapper, each action checked at its agent's ``step``."""
    return CheckedAECWrapper(parallel_env(scenario, N, **kwargs))


def env(
    scenario: str = "academy_3_vs_1_with_keeper", N: int | None = None, **kwargs: Any
) -> AECEnv:
    """The adapter as a PettingZoo AEC env: :func:`raw_env` in ``OrderEnforcingWrapper``."""
    return OrderEnforcingWrapper(raw_env(scenario, N, **kwargs))
