"""SemanticTrackletWrapper: API, spaces, ego, dropping, image sources, bad input."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from gymnasium import spaces
from pettingzoo.test import parallel_api_test
from pettingzoo.utils import parallel_to_aec
from vmpe_tasks import TASKS, make_task
from wrappers_testing import PALETTE, DiscEnv, VectorEnv

from wrappers import ColorDetector, Detections, SemanticTrackletWrapper, ego_by_order


def wrap(env, **kwargs) -> SemanticTrackletWrapper:
    return SemanticTrackletWrapper(env, ColorDetector(env.unwrapped.palette), **kwargs)


def quiet_api_test(env) -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        parallel_api_test(env, num_cycles=30)
    assert [str(w.message) for w in caught if not issubclass(w.category, DeprecationWarning)] == []


@pytest.mark.parametrize("obs_format", ["dict", "box"])
@pytest.mark.parametrize("task", TASKS)
def test_parallel_api_on_every_vmpe_task(task: str, obs_format: str) -> None:
    quiet_api_test(wrap(make_task(task, N=6), obs_format=obs_format))


@pytest.mark.parametrize("task", TASKS)
def test_observations_stay_in_their_cached_spaces(task: str) -> None:
    env = wrap(make_task(task, N=3), drop_rate=0.3)
    for agent in env.possible_agents:
        assert env.observation_space(agent) is env.observation_space(agent)
        assert env.action_space(agent) is env.action_space(agent)
    space = env.observation_space("agent_0")
    assert isinstance(space, spaces.Dict)
    assert space["nodes"].shape == (7, env.history * len(env.feature_names()) // env.history)
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(0)
    while env.agents:
        for agent, o in obs.items():
            assert env.observation_space(agent).contains(o), agent
        obs, *_ = env.step({a: int(rng.integers(5)) for a in env.agents})


def test_default_ego_is_the_agents_own_disc_at_its_true_position() -> None:
    env = wrap(make_task("cooperative_navigation_v1", N=6))
    obs, infos = env.reset(seed=1)
    c = len(env.categories)
    for _ in range(5):
        objects = infos["agent_0"]["objects"]
        for i, agent in enumerate(env.possible_agents):
            nodes, mask = obs[agent]["nodes"], obs[agent]["mask"]
            assert mask[0] == 1 and nodes[0, 0] == 1 and nodes[1:, 0].sum() == 0
            xy = (nodes[0, c : c + 2] + 1) / 2 * 83
            row = objects["role"].index(agent)
            # Within the bias of a disc partly covered by a landmark drawn over it.
            assert np.linalg.norm(xy - objects["xy"][row]) < 1.5, (agent, i)
            # Teammates are flagged as such, landmarks by their own column.
            is_mate = nodes[1:, 1] == 1
            is_landmark = nodes[1:, 2] == 1
            assert np.all(is_mate ^ is_landmark | (mask[1:] == 0))
        obs, _, _, _, infos = env.step(dict.fromkeys(env.agents, 0))


def test_reset_restarts_tracks_and_same_seed_same_observations() -> None:
    a = wrap(make_task("prey_predator_v1", N=6), drop_rate=0.4)
    b = wrap(make_task("prey_predator_v1", N=6), drop_rate=0.4)
    for env in (a, b):
        env.reset(seed=5)
        for _ in range(3):
            env.step(dict.fromkeys(env.agents, 1))
    oa, _ = a.reset(seed=11)
    ob, _ = b.reset(seed=11)
    assert a.tracks.frame == 0 and a.tracks.seen.all()
    for _ in range(10):
        for agent in oa:
            assert np.array_equal(oa[agent]["nodes"], ob[agent]["nodes"])
        oa, *_ = a.step(dict.fromkeys(a.agents, 2))
        ob, *_ = b.step(dict.fromkeys(b.agents, 2))


def test_unseen_blank_zeros_every_unseen_real_node_frame() -> None:
    env = wrap(make_task("cooperative_navigation_v1", N=6), drop_rate=0.4, unseen="blank")
    obs, _ = env.reset(seed=3)
    frame = env.graphs.frame_size
    seen_col = len(env.categories) + 6
    blanked = 0
    while env.agents:
        obs, *_ = env.step(dict.fromkeys(env.agents, 1))
        for o in obs.values():
            latest = o["nodes"][:, :frame][o["mask"] > 0]  # real nodes, frame t-0
            unseen = latest[:, seen_col] == 0
            assert not latest[unseen].any()
            assert latest[~unseen, len(env.categories) + 2 : seen_col].any(axis=1).all()
            blanked += int(unseen.sum())
    assert blanked > 50


def test_drop_rate_drops_detections_seeded_by_reset() -> None:
    def unseen_counts(seed: int, rate: float) -> list[int]:
        env = wrap(make_task("cooperative_navigation_v1", N=6), drop_rate=rate)
        env.reset(seed=seed)
        counts = [int((~env.tracks.seen).sum())]
        while env.agents:
            env.step(dict.fromkeys(env.agents, 0))
            counts.append(int((~env.tracks.seen).sum()))
        return counts

    none = unseen_counts(0, 0.0)
    half = unseen_counts(0, 0.5)
    assert half[0] == 0  # the first frame is never dropped
    assert sum(half) > 5 * max(sum(none), 1)
    assert unseen_counts(0, 0.5) == half
    assert unseen_counts(1, 0.5) != half


def test_drops_do_not_follow_the_spawn() -> None:
    # Made from the seed itself, the dropping's generator would replay the env's spawn draws:
    # agent_0 would drop at step 1 exactly when it spawned left of x = 0 (rate 0.5).
    env = SemanticTrackletWrapper(make_task("cooperative_navigation_v1", N=3), drop_rate=0.5)
    agree = 0
    for seed in range(100):
        env.reset(seed=seed)
        spawned_left = env.unwrapped.core.pos[0, 0, 0] < 0.0
        env.step(dict.fromkeys(env.agents, 0))
        seen = env.last_detections
        dropped = "agent_0" not in [seen.role_names[r] for r in seen.roles]
        agree += dropped == spawned_left
    assert 30 <= agree <= 70


@pytest.mark.parametrize("source", ["observation", "render", "state"])
def test_image_sources_give_the_same_tracklets(source: str) -> None:
    env = SemanticTrackletWrapper(
        DiscEnv(render_mode="rgb_array"), ColorDetector(PALETTE), image_source=source, k=4
    )
    _, infos = env.reset(seed=0)
    assert env.tracks.xy[: len(env.tracks)] == pytest.approx(env.last_detections.xy, abs=1e-12)
    truth = infos["agent_0"]["xy"]
    err = np.linalg.norm(env.tracks.xy[:, None] - truth[None], axis=-1).min(axis=1)
    assert err.max() < 0.3
    quiet_api_test(env)


def test_callable_image_source_and_box_format() -> None:
    env = SemanticTrackletWrapper(
        DiscEnv(), ColorDetector(PALETTE), image_source=lambda e, obs: e.render(), obs_format="box"
    )
    obs, _ = env.reset(seed=0)
    space = env.observation_space("agent_1")
    assert isinstance(space, spaces.Box) and obs["agent_1"].shape == space.shape
    assert space.contains(obs["agent_1"]) and obs["agent_1"][:, -1].tolist() == [1] * 5 + [0] * 2


def test_ego_by_mapping_callable_and_order() -> None:
    shared = {"agent": (70, 70, 170), "landmark": (64, 64, 64)}
    env = DiscEnv()
    recolour = {PALETTE[a]: shared["agent"] for a in env.possible_agents}

    def detector_image(e, obs):
        image = e.render().copy()
        for old, new in recolour.items():
            image[(image == old).all(axis=-1)] = new
        return image

    wrapped = SemanticTrackletWrapper(
        env,
        ColorDetector(shared),
        ego=ego_by_order("agent", env.possible_agents),
        image_source=detector_image,
        k=2,
    )
    assert wrapped.categories == ("self", "teammate", "landmark")
    obs, _ = wrapped.reset(seed=0)
    ego = wrapped.ego_tracks.tolist()
    assert sorted(ego) == [0, 1, 2]
    for agent in env.possible_agents:
        assert obs[agent]["nodes"][0, 0] == 1
    mapped = SemanticTrackletWrapper(
        DiscEnv(), ColorDetector(PALETTE), ego={a: "agent_0" for a in env.possible_agents}
    )
    mapped.reset(seed=0)
    assert mapped.ego_tracks.tolist() == [0, 0, 0]

    def fixed(agent: str, tracks) -> int:
        return 4 if agent == "agent_2" else -1

    custom = SemanticTrackletWrapper(DiscEnv(), ColorDetector(PALETTE), ego=fixed, k=2)
    obs, _ = custom.reset(seed=0)
    assert custom.ego_tracks.tolist() == [-1, -1, 4]
    assert obs["agent_0"]["mask"][0] == 0 and obs["agent_2"]["mask"][0] == 1


def test_explicit_forwarding_only() -> None:
    inner = DiscEnv(render_mode="rgb_array")
    env = SemanticTrackletWrapper(inner, ColorDetector(PALETTE))
    assert env.unwrapped is inner and env.possible_agents == inner.possible_agents
    assert env.metadata["name"] == "disc_env_v0_tracklets"
    assert env.render_mode == "rgb_array" and env.state_space is inner.state_space
    env.reset(seed=0)
    assert env.agents == inner.agents
    assert np.array_equal(env.state(), inner.state()) and np.array_equal(
        env.render(), inner.render()
    )
    assert not hasattr(env, "palette")
    assert "__getattr__" not in vars(SemanticTrackletWrapper)
    env.close()


class Returns:
    """A detector that returns a fixed value, for the malformed-output tests."""

    roles = tuple(PALETTE)

    def __init__(self, value: object) -> None:
        self.value = value

    def __call__(self, image: np.ndarray) -> object:
        return self.value


@pytest.mark.parametrize(
    ("value", "error", "match"),
    [
        ([(0, 0)], TypeError, "the detector returned list; allowed: a wrappers.Detections"),
        (
            Detections(np.zeros((1, 2)), np.zeros(1, np.int64), ("x",)),
            ValueError,
            "the detector returned roles \\('x',\\)",
        ),
    ],
)
def test_malformed_detector_output_is_named(value: object, error: type, match: str) -> None:
    env = SemanticTrackletWrapper(DiscEnv(), Returns(value))
    with pytest.raises(error, match=f"SemanticTrackletWrapper: .*{match}"):
        env.reset(seed=0)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"k": 0}, ValueError, "k must be an int >= 1, got 0"),
        ({"history": 0}, ValueError, "history must be an int >= 1"),
        ({"drop_rate": 1.0}, ValueError, "drop_rate must be a float in \\[0, 1\\)"),
        ({"drop_rate": "0.1"}, TypeError, "drop_rate"),
        ({"unseen": "zero"}, ValueError, "unseen must be one of \\('keep', 'blank'\\)"),
        ({"image_source": "camera"}, ValueError, "image_source must be one of"),
        ({"image_source": "render"}, ValueError, "render_mode='rgb_array'"),
        ({"obs_format": "flat"}, ValueError, "obs_format must be one of"),
        ({"ego": 3}, TypeError, "ego must be None, a mapping"),
        ({"ego": {"agent_0": "agent_0"}}, ValueError, "agents without a role"),
        ({"team_roles": ["nobody"]}, ValueError, "team_roles \\['nobody'\\]"),
        ({"roles": "abc"}, TypeError, "roles must be a non-empty sequence"),
        ({"tracker": object()}, TypeError, "tracker must be a wrappers.Tracker"),
    ],
)
def test_bad_arguments_are_named(kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=f"SemanticTrackletWrapper: .*{match}"):
        SemanticTrackletWrapper(DiscEnv(), ColorDetector(PALETTE), **kwargs)


def test_bad_envs_and_detectors_are_named() -> None:
    with pytest.raises(TypeError, match="SemanticTrackletWrapper: observations of 'agent_0' are"):
        SemanticTrackletWrapper(VectorEnv(), ColorDetector(PALETTE))
    with pytest.raises(TypeError, match="SemanticTrackletWrapper: env must be a PettingZoo"):
        SemanticTrackletWrapper(object(), ColorDetector(PALETTE))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"got the AEC env .*aec_to_parallel"):
        SemanticTrackletWrapper(parallel_to_aec(DiscEnv()), ColorDetector(PALETTE))
    env = SemanticTrackletWrapper(DiscEnv(), ColorDetector(PALETTE))
    for space in (env.observation_space, env.action_space):
        with pytest.raises(ValueError, match=r"unknown agent 'agent_9'; agents are \['agent_0'"):
            space("agent_9")
    with pytest.raises(TypeError, match="detector must be a callable"):
        SemanticTrackletWrapper(DiscEnv(), "red")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"has no \.roles; pass roles="):
        SemanticTrackletWrapper(DiscEnv(), lambda image: None)
    with pytest.raises(ValueError, match="ego defaults to the role named like each agent"):
        SemanticTrackletWrapper(DiscEnv(), ColorDetector({"agent": (1, 2, 3)}))
    env = SemanticTrackletWrapper(DiscEnv(), ColorDetector(PALETTE), ego=lambda a, t: "0")
    with pytest.raises(TypeError, match="the ego callable returned '0'"):
        env.reset(seed=0)
    bad_image = SemanticTrackletWrapper(
        DiscEnv(), ColorDetector(PALETTE), image_source=lambda e, o: np.zeros((4, 4))
    )
    with pytest.raises(TypeError, match="allowed: an RGB ndarray of shape \\(H, W, 3\\)"):
        bad_image.reset(seed=0)


def test_spaces_feed_stable_baselines3_extractors() -> None:
    import torch
    from stable_baselines3.common import preprocessing, torch_layers

    for obs_format in ("dict", "box"):
        env = wrap(make_task("cooperative_push_v1", N=3), obs_format=obs_format)
        obs, _ = env.reset(seed=0)
        space = env.observation_space("agent_0")
        if obs_format == "dict":
            extractor = torch_layers.CombinedExtractor(space)
            batch = {k: torch.as_tensor(v[None]) for k, v in obs["agent_0"].items()}
        else:
            extractor = torch_layers.FlattenExtractor(space)
            batch = torch.as_tensor(obs["agent_0"][None])
        features = extractor(preprocessing.preprocess_obs(batch, space))
        assert features.shape == (1, extractor.features_dim)


def test_a_first_frame_without_objects_gives_masked_padding() -> None:
    blank = Returns(Detections.empty(tuple(PALETTE)))
    env = SemanticTrackletWrapper(DiscEnv(), blank, k=3)
    obs, _ = env.reset(seed=0)
    assert len(env.tracks) == 0 and env.ego_tracks.tolist() == [-1, -1, -1]
    for agent in env.possible_agents:
        assert not obs[agent]["mask"].any() and not obs[agent]["nodes"].any()
        assert env.observation_space(agent).contains(obs[agent])
    obs, *_ = env.step(dict.fromkeys(env.agents, 0))
    assert not obs["agent_0"]["mask"].any()
    assert env.observation_spaces["agent_0"] is env.observation_space("agent_0")
    assert env.action_spaces["agent_0"] is env.action_space("agent_0")


def test_default_detector_comes_from_the_palette_with_agents_as_single_objects() -> None:
    env = SemanticTrackletWrapper(make_task("cooperative_navigation_v1", N=3))
    assert isinstance(env.detector, ColorDetector)
    assert env.detector.single == {"agent_0", "agent_1", "agent_2"}
    assert env.roles == tuple(env.unwrapped.palette)
    obs, _ = env.reset(seed=0)
    assert all(obs[a]["nodes"][0, 0] == 1 for a in env.possible_agents)
    with pytest.raises(ValueError, match=r"VectorEnv has no \.palette for the default detector"):
        SemanticTrackletWrapper(VectorEnv())


def test_default_detector_serves_teams_beyond_63_colours() -> None:
    env = SemanticTrackletWrapper(make_task("cooperative_navigation_v1", N=70))
    assert len(env.unwrapped.palette) == 71
    obs, infos = env.reset(seed=0)
    for _ in range(3):
        objects = infos["agent_0"]["objects"]
        for agent in env.possible_agents:
            row = objects["role"].index(agent)
            # A visible agent is found (its colour is its own role), a hidden one may not be.
            if objects["visible"][row]:
                assert env.ego_tracks[env.possible_agents.index(agent)] >= 0, agent
            assert env.observation_space(agent).contains(obs[agent])
        obs, _, _, _, infos = env.step(dict.fromkeys(env.agents, 0))
