"""The GFootball adapter is a PettingZoo ParallelEnv with vmpe's task interface."""

from __future__ import annotations

import pickle
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from football_testing import make
from gfootball.env import config as gf_config
from gfootball.env import football_action_set
from gfootball.env import wrappers as gf_wrappers
from pettingzoo import AECEnv
from pettingzoo.test import api_test, parallel_api_test
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

import football


@pytest.mark.parametrize(
    ("scenario", "n"), [(s, n) for s, ns in football.SCENARIOS.items() for n in ns]
)
def test_parallel_api(scenario: str, n: int) -> None:
    env = make(scenario, n, max_cycles=60)
    parallel_api_test(env, num_cycles=60)
    assert env.possible_agents == [f"player_{i}" for i in range(n)]
    env.close()


def test_aec_constructors_follow_pettingzoos_layout() -> None:
    raw = football.raw_env("academy_3_vs_1_with_keeper", N=3, max_cycles=40)
    assert isinstance(raw, AECEnv) and not isinstance(raw, OrderEnforcingWrapper)
    assert isinstance(raw.unwrapped, football.FootballParallelEnv)
    wrapped = football.env("academy_3_vs_1_with_keeper", N=3, max_cycles=40)
    assert isinstance(wrapped, OrderEnforcingWrapper)
    api_test(wrapped, num_cycles=40)
    wrapped.close()


@pytest.mark.parametrize("bad", [19, -1, 2.5, "a", None, True, np.array([1, 2])])
def test_a_bad_action_names_the_allowed_ones_and_leaves_the_env_usable(bad: object) -> None:
    env = make(max_cycles=5)
    env.reset(seed=0)
    actions = dict.fromkeys(env.agents, 0)
    actions["player_1"] = bad
    with pytest.raises(ValueError, match=r"'player_1' must be an integer in 0\.\.18"):
        env.step(actions)
    _, _, _, _, infos = env.step({a: np.int64(1) for a in env.agents})  # the same episode goes on
    assert set(infos) == set(env.possible_agents)
    aec = football.env(max_cycles=5)
    aec.reset(seed=0)
    with pytest.raises(ValueError, match="must be an integer"):
        aec.step(bad)
    aec.step(0)  # the same agent retries
    assert aec.agent_selection == "player_1"
    env.close()
    aec.close()


def test_spaces_are_built_once_and_shared() -> None:
    env = make()
    a, b = env.possible_agents[:2]
    assert env.observation_space(a) is env.observation_space(a)
    assert env.observation_space(a) is env.observation_space(b)
    assert env.observation_space(a).shape == (72 * 3, 96 * 3, 3)
    assert env.action_space(a).n == len(football.ACTION_NAMES) == 19


def test_action_names_are_the_engines() -> None:
    actions = football_action_set.get_action_set(gf_config.Config({}))
    assert tuple(a._name for a in actions) == football.ACTION_NAMES


@pytest.mark.parametrize(
    ("scenario", "n"),
    [
        ("academy_3_vs_1_with_keeper", 5),
        ("academy_pass_and_shoot_with_keeper", 3),
        ("11_vs_11_stochastic", 4),
    ],
)
def test_a_bad_team_size_names_the_allowed_ones(scenario: str, n: int) -> None:
    allowed = football.SCENARIOS[scenario]
    with pytest.raises(
        ValueError, match=rf"N={n} is not allowed.*allowed: N in {re.escape(str(allowed))}"
    ):
        make(scenario, n)


def test_bad_arguments_are_refused_with_what_is_allowed() -> None:
    with pytest.raises(ValueError, match="unknown scenario 'academy_nothing'; allowed"):
        make("academy_nothing")
    with pytest.raises(ValueError, match="image must be one of"):
        make(image="pixels")
    with pytest.raises(ValueError, match="scale must be an int >= 1"):
        make(scale=0)
    with pytest.raises(ValueError, match="rewards must be one of"):
        make(rewards="shaped")


def test_one_shared_image_palette_and_background() -> None:
    env = make()
    obs, infos = env.reset(seed=0)
    images = list(obs.values())
    assert all(np.array_equal(images[0], im) for im in images)
    assert (
        images[0].dtype == np.uint8 and images[0].shape == env.observation_space("player_0").shape
    )
    palette = env.unwrapped.palette
    assert set(palette) == {"left", "right", "ball", *env.possible_agents}
    colours = [*palette.values(), env.unwrapped.background]
    assert len(set(colours)) == len(colours)
    assert np.array_equal(env.state(), images[0])
    for agent in env.possible_agents:
        assert infos[agent]["active"] >= 0
        assert infos[agent]["objects"]["role"][infos[agent]["active"]] == agent


def test_episodes_end_with_the_engine_and_truncate_at_max_cycles() -> None:
    env = make(max_cycles=5)
    env.reset(seed=1)
    steps = 0
    while env.agents:
        _, _, terms, truncs, _ = env.step(dict.fromkeys(env.agents, 0))  # idle
        steps += 1
    assert steps == 5 and all(truncs.values()) and not any(terms.values())
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({})
    env = make()
    env.reset(seed=1)
    steps = 0
    while env.agents:
        _, _, terms, truncs, _ = env.step(dict.fromkeys(env.agents, 12))  # shot
        steps += 1
    assert all(terms.values()) and not any(truncs.values())
    assert steps < 400  # the scenario's game_duration


def test_checkpoint_rewards_add_to_the_scoring_reward() -> None:
    totals = {}
    for rewards in football.gfootball_v0.REWARDS:
        env = make(rewards=rewards)
        env.reset(seed=3)
        total = 0.0
        while env.agents:
            # run right with the ball (the 3 vs 1 starts with the ball at a left player)
            _, r, _, _, _ = env.step(dict.fromkeys(env.agents, 5))
            total += r["player_0"]
        totals[rewards] = total
    assert totals["scoring,checkpoints"] > totals["scoring"]


def test_a_pickled_env_is_a_new_env_with_the_same_arguments() -> None:
    env = make("academy_pass_and_shoot_with_keeper", scale=2, max_cycles=7)
    first, _ = env.reset(seed=4)
    copy = pickle.loads(pickle.dumps(env))
    assert (copy.scenario, copy.N, copy.scale, copy.max_cycles) == (env.scenario, 2, 2, 7)
    assert copy.agents == []
    again, _ = copy.reset(seed=4)
    assert np.array_equal(first["player_0"], again["player_0"])


def test_the_docs_python_examples_run() -> None:
    root = Path(__file__).resolve().parents[2]
    blocks = re.findall(r"```python\n(.*?)```", (root / "docs" / "football.md").read_text(), re.S)
    card = football.gfootball_v0.__doc__ or ""
    blocks += re.findall(r"```python\n(.*?)```", card, re.S)
    assert len(blocks) >= 2
    for index, code in enumerate(blocks):
        namespace: dict = {}
        exec(compile(code, f"football example {index}", "exec"), namespace)
        namespace["env"].reset(seed=0)


def test_the_checkpoint_reward_is_gfootballs() -> None:
    """Against gfootball's own ``CheckpointRewardWrapper.reward``, called on a stand-in of the
    wrapper (its gym wrappers cannot reset under gym 0.26): two envs with one seed and one
    action sequence, one scoring, one with checkpoints."""
    scoring, shaped = make(rewards="scoring"), make(rewards="scoring,checkpoints")
    stand_in = SimpleNamespace(
        _collected_checkpoints={},
        _num_checkpoints=10,
        _checkpoint_reward=0.1,
        env=SimpleNamespace(
            unwrapped=SimpleNamespace(observation=lambda: scoring.raw_observations)
        ),
    )
    rng = np.random.default_rng(0)
    compared = nonzero = 0
    for episode in range(6):
        scoring.reset(seed=episode)
        shaped.reset(seed=episode)
        stand_in._collected_checkpoints = {}
        while scoring.agents:
            # mostly run right or shoot, so that checkpoints and goals happen
            actions = {
                a: int(rng.choice([5, 5, 5, 12, int(rng.integers(19))])) for a in scoring.agents
            }
            _, plain, *_ = scoring.step(actions)
            _, dense, *_ = shaped.step(actions)
            base = np.array([plain[a] for a in scoring.possible_agents])
            expected = gf_wrappers.CheckpointRewardWrapper.reward(stand_in, base.copy())
            got = np.array([dense[a] for a in shaped.possible_agents])
            assert np.allclose(got, expected), (episode, got, expected)
            compared += 1
            nonzero += bool(np.any(got != base))
        assert not shaped.agents
    assert nonzero > 0, compared
