"""The shared top-down image: size, colours, disc sizes, the fixed camera, labels, modes."""

from __future__ import annotations

import numpy as np
import pygame
import pytest
from vmpe_testing import (
    ROLES,
    TASKS,
    colour_mask,
    make,
    noop,
    place,
    seeded_actions,
    spread_positions,
)

from vmpe.palette import BACKGROUND
from vmpe.render import Camera

TASK_N = [pytest.param(t, n, id=f"{t}-N{n}") for t in TASKS for n in (3, 6)]


@pytest.mark.parametrize(("task", "n"), TASK_N)
def test_default_image(task: str, n: int) -> None:
    env = make(task, N=n)
    obs, _ = env.reset(seed=0)
    for agent in env.agents:
        assert obs[agent].shape == (84, 84, 3)
        assert obs[agent].dtype == np.uint8


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("size", [(64, 96), (96, 64), 32, (32, 40), 128])
def test_image_size(task: str, size: int | tuple[int, int]) -> None:
    shape = (size, size) if isinstance(size, int) else size
    env = make(task, image_size=size)
    assert env.observation_space("agent_0").shape == (*shape, 3)
    obs, infos = env.reset(seed=0)
    assert obs["agent_0"].shape == (*shape, 3)
    obs, *_ = env.step(noop(env))
    assert obs["agent_0"].shape == (*shape, 3)
    labels, _ = env.render_labels()
    assert labels.shape == shape
    # The square view fills the shorter side; every spawned entity is still on screen.
    assert infos["agent_0"]["objects"]["visible"].all()


@pytest.mark.parametrize("size", [31, 0, -84, (31, 84), (84, 31), (16, 16), (84,), "84", 84.0])
def test_bad_image_size(size: object) -> None:
    with pytest.raises(ValueError, match=">= 32"):
        make("cooperative_navigation_v1", image_size=size)


@pytest.mark.parametrize(("task", "n"), TASK_N)
def test_every_agent_sees_the_same_image(task: str, n: int) -> None:
    env = make(task, N=n)
    obs, _ = env.reset(seed=5)
    rng = np.random.default_rng(0)
    for _ in range(5):
        first = obs["agent_0"]
        for agent in env.agents:
            assert np.array_equal(obs[agent], first)
        obs, *_ = env.step(seeded_actions(env, rng))


@pytest.mark.parametrize(("task", "n"), TASK_N)
def test_pixels_are_background_or_palette(task: str, n: int) -> None:
    env = make(task, N=n)
    obs, _ = env.reset(seed=2)
    allowed = {BACKGROUND, *env.unwrapped.palette.values()}
    rng = np.random.default_rng(0)
    for _ in range(8):
        colours = {tuple(int(v) for v in c) for c in obs["agent_0"].reshape(-1, 3)}
        assert colours <= allowed
        assert BACKGROUND in colours
        obs, *_ = env.step(seeded_actions(env, rng))


@pytest.mark.parametrize(
    ("task", "n"),
    [(t, n) for t in TASKS for n in (1, 3, 6, 9) if t != "prey_predator_v1" or n % 3 == 0],
)
def test_palette(task: str, n: int) -> None:
    env = make(task, N=n)
    palette = env.unwrapped.palette
    assert list(palette) == [*env.possible_agents, *ROLES[task]]
    colours = list(palette.values())
    assert len(set(colours)) == len(colours), "every agent and role has its own colour"
    assert BACKGROUND not in colours
    assert env.unwrapped.background == BACKGROUND
    for colour in colours:
        assert len(colour) == 3 and all(0 <= int(c) <= 255 for c in colour)


@pytest.mark.parametrize(
    ("task", "n", "size"),
    [(t, n, 84) for t in TASKS for n in (3, 6)] + [(t, 3, 32) for t in TASKS],
)
def test_every_disc_is_at_least_two_pixels_in_radius(task: str, n: int, size: int) -> None:
    env = make(task, N=n, image_size=size)
    env.reset(seed=0)
    place(env, spread_positions(env))
    obs, _, _, _, infos = env.step(noop(env))
    image = obs["agent_0"]
    objects = infos["agent_0"]["objects"]
    palette = env.unwrapped.palette
    for role, xy in zip(objects["role"], objects["xy"], strict=True):
        x, y = np.rint(xy).astype(int)
        window = image[max(y - 8, 0) : y + 9, max(x - 8, 0) : x + 9]
        count = colour_mask(window, palette[role]).sum()
        # a disc of radius r covers about pi r^2 pixels; r >= 2 means at least ~12.6.
        assert count >= np.pi * 2**2, (role, count)


@pytest.mark.parametrize(("task", "n"), TASK_N)
def test_disc_centres_match_the_camera(task: str, n: int) -> None:
    """Each disc's pixel centroid is its ``camera.world_to_pixel(pos)`` (to 0.5 px)."""
    env = make(task, N=n)
    env.reset(seed=0)
    place(env, spread_positions(env))
    obs, _, _, _, infos = env.step(noop(env))
    core = env.unwrapped.core
    camera = env.unwrapped.camera
    objects = infos["agent_0"]["objects"]
    np.testing.assert_array_equal(objects["xy"], camera.world_to_pixel(core.pos[0]))
    for i, role in enumerate(objects["role"]):
        x, y = np.rint(objects["xy"][i]).astype(int)
        ys, xs = np.nonzero(colour_mask(obs["agent_0"], env.unwrapped.palette[role]))
        near = (np.abs(xs - x) <= 10) & (np.abs(ys - y) <= 10)
        centroid = np.array([xs[near].mean(), ys[near].mean()])
        np.testing.assert_allclose(centroid, objects["xy"][i], atol=0.5)


def test_camera_orientation() -> None:
    """World +x is image right, world +y is image up; the origin is the image centre."""
    camera = Camera(half_extent=2.0, height=84, width=84)
    np.testing.assert_allclose(camera.world_to_pixel([0.0, 0.0]), [41.5, 41.5])
    np.testing.assert_allclose(camera.world_to_pixel([2.0, 2.0]), [83.5, -0.5])
    np.testing.assert_allclose(camera.world_to_pixel([-2.0, -2.0]), [-0.5, 83.5])
    assert camera.scale == 21.0


@pytest.mark.parametrize(("task", "n"), TASK_N)
def test_camera_is_fixed(task: str, n: int) -> None:
    env = make(task, N=n, max_cycles=30)
    env.reset(seed=0)
    camera = env.unwrapped.camera
    core = env.unwrapped.core
    rng = np.random.default_rng(0)
    for seed in (0, 1):
        _, infos = env.reset(seed=seed)
        while True:
            assert env.unwrapped.camera == camera
            xy = infos["agent_0"]["objects"]["xy"]
            np.testing.assert_array_equal(xy, camera.world_to_pixel(core.pos[0]))
            if not env.agents:
                break
            *_, infos = env.step(seeded_actions(env, rng))
    # Driving everyone far away does not move the camera either (no auto-zoom).
    env.reset(seed=0)
    place(env, core.pos[0] * 10)
    env.step(noop(env))
    assert env.unwrapped.camera == camera


@pytest.mark.parametrize(("task", "n"), TASK_N)
def test_camera_covers_the_spawn_area(task: str, n: int) -> None:
    env = make(task, N=n)
    for seed in range(20):
        _, infos = env.reset(seed=seed)
        assert infos["agent_0"]["objects"]["visible"].all()
    scenario = env.unwrapped.core.scenario
    spawn = getattr(scenario, "world_radius", 1.0)
    corners = np.array([[spawn, spawn], [-spawn, -spawn]])
    px = env.unwrapped.camera.world_to_pixel(corners)
    assert (px >= 0).all() and (px <= 83).all()


@pytest.mark.parametrize("task", TASKS)
def test_entity_outside_view_is_not_drawn(task: str) -> None:
    env = make(task)
    env.reset(seed=0)
    core = env.unwrapped.core
    pos = spread_positions(env)
    pos[0] = [100.0, 100.0]  # agent_0 far outside the view
    last = core.spec.num_entities - 1
    pos[last] = [-3.0 * core.camera.half_extent, 0.0]  # and the last non-agent entity
    place(env, pos)
    obs, _, _, _, infos = env.step(noop(env))
    objects = infos["agent_0"]["objects"]
    palette = env.unwrapped.palette
    assert not colour_mask(obs["agent_0"], palette["agent_0"]).any()
    expected = np.ones(core.spec.num_entities, bool)
    expected[[0, last]] = False
    np.testing.assert_array_equal(objects["visible"], expected)
    role = core.spec.roles[last]
    # Every pixel of the role's colour belongs to a disc of another, visible, entity of it.
    ys, xs = np.nonzero(colour_mask(obs["agent_0"], palette[role]))
    others = [e for e, r in enumerate(core.spec.roles) if r == role and e != last]
    inside = np.zeros(xs.size, bool)
    for e in others:
        cx, cy = objects["xy"][e]
        inside |= (xs - cx) ** 2 + (ys - cy) ** 2 <= (core.radius_px[e] + 1.0) ** 2  # cv2 edges
    assert inside.all()


@pytest.mark.parametrize(
    ("task", "big", "small"),
    [
        ("cooperative_navigation_v1", 0, 3),  # landmark (0.05) on agent_0 (0.15)
        ("prey_predator_v1", 4, 3),  # prey (0.05) on an obstacle (0.2)
        ("prey_predator_v1", 4, 0),  # predator (0.075) on an obstacle
        ("cooperative_push_v1", 3, 4),  # target (0.05) on the ball (0.1)
        ("cooperative_push_v1", 3, 0),  # agent (0.06) on the ball
    ],
)
@pytest.mark.parametrize("image_size", [84, 256])
def test_smaller_discs_drawn_on_top(task: str, big: int, small: int, image_size: int) -> None:
    env = make(task, image_size=image_size)
    env.reset(seed=0)
    core = env.unwrapped.core
    assert core.spec.radius[small] < core.spec.radius[big]
    pos = spread_positions(env)
    pos[small] = pos[big]
    place(env, pos)
    obs, _, _, _, infos = env.step(noop(env))
    image = obs["agent_0"]
    objects = infos["agent_0"]["objects"]
    palette = env.unwrapped.palette
    small_colour = palette[core.spec.roles[small]]
    big_colour = palette[core.spec.roles[big]]
    x, y = np.rint(objects["xy"][small]).astype(int)
    assert tuple(image[y, x]) == small_colour
    if core.radius_px[small] < core.radius_px[big]:
        assert colour_mask(image, big_colour).any()  # the big disc still shows around it


@pytest.mark.parametrize(("task", "n"), TASK_N)
@pytest.mark.parametrize("size", [84, 32])
def test_drawn_sizes_keep_the_physical_order(task: str, n: int, size: int) -> None:
    """A physically bigger entity is drawn bigger, so nothing on top of it can hide it."""
    core = make(task, N=n, image_size=size).unwrapped.core
    radius, drawn = core.spec.radius, core.radius_px
    for i in range(len(radius)):
        for j in range(len(radius)):
            if radius[i] < radius[j]:
                assert drawn[i] < drawn[j]
            elif radius[i] == radius[j]:
                assert drawn[i] == drawn[j]


@pytest.mark.parametrize("n", [3, 6])
def test_agent_on_its_landmark_stays_visible(n: int) -> None:
    env = make("cooperative_navigation_v1", N=n)
    env.reset(seed=0)
    pos = spread_positions(env)
    pos[n] = pos[0]  # the goal state: agent_0 exactly on landmark 0
    place(env, pos)
    obs, *_ = env.step(noop(env))
    assert colour_mask(obs["agent_0"], env.unwrapped.palette["agent_0"]).sum() >= 8
    assert colour_mask(obs["agent_0"], env.unwrapped.palette["landmark"]).sum() > 0


@pytest.mark.parametrize(("task", "n"), TASK_N)
def test_render_labels_match_the_image(task: str, n: int) -> None:
    env = make(task, N=n, render_mode="rgb_array")
    obs, _ = env.reset(seed=7)
    rng = np.random.default_rng(0)
    palette = env.unwrapped.palette
    lut = np.array([BACKGROUND, *palette.values()], np.uint8)
    for _ in range(4):
        labels, names = env.unwrapped.render_labels()
        assert names == ("background", *palette)
        assert labels.shape == (84, 84) and labels.dtype == np.uint8
        assert np.array_equal(lut[labels], obs["agent_0"])
        assert np.array_equal(lut[labels], env.render())
        assert set(np.unique(labels)) <= set(range(len(names)))
        obs, *_ = env.step(seeded_actions(env, rng))


@pytest.mark.parametrize("task", TASKS)
def test_render_rgb_array_equals_the_observation(task: str) -> None:
    env = make(task, render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(5):
        frame = env.render()
        assert np.array_equal(frame, obs["agent_0"])
        assert np.array_equal(env.state(), obs["agent_0"])
        frame[...] = 0  # a copy: scribbling on it leaves the observation alone
        assert obs["agent_0"].any()
        obs, *_ = env.step(seeded_actions(env, rng))


@pytest.mark.parametrize("task", TASKS)
def test_kept_frames_are_not_overwritten(task: str) -> None:
    env = make(task)
    obs, _ = env.reset(seed=0)
    first = obs["agent_0"]
    kept = first.copy()
    rng = np.random.default_rng(0)
    for _ in range(5):
        env.step(seeded_actions(env, rng))
    assert np.array_equal(first, kept)


def test_render_mode_none_returns_none() -> None:
    env = make("cooperative_navigation_v1")
    env.reset(seed=0)
    assert env.render() is None


@pytest.mark.parametrize("task", TASKS)
def test_human_mode_headless(task: str) -> None:
    env = make(task, render_mode="human", max_cycles=3)
    env.reset(seed=0)
    surface = pygame.display.get_surface()
    assert surface is not None and surface.get_size() == (512, 512)
    while env.agents:
        env.step(noop(env))
        assert env.render() is None
    env.close()
    env.close()  # closing twice is fine
    assert pygame.display.get_surface() is None
    # a closed env can reopen its window
    env.reset(seed=0)
    assert pygame.display.get_surface() is not None
    env.close()


def test_human_mode_rectangular_window() -> None:
    env = make("cooperative_push_v1", render_mode="human", image_size=(64, 96))
    env.reset(seed=0)
    assert pygame.display.get_surface().get_size() == (512, 341)
    env.close()


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("offset_px", [0.3, 2.0, 4.0, 10.0])
def test_visible_flag_near_the_edge(task: str, offset_px: float) -> None:
    """Centre inside the image, just by the left edge: visible and drawn."""
    env = make(task)
    env.reset(seed=0)
    camera = env.unwrapped.camera
    pos = spread_positions(env)
    pos[0] = [-camera.half_extent + offset_px / camera.scale, 0.0]  # offset_px from the edge
    place(env, pos)
    obs, _, _, _, infos = env.step(noop(env))
    assert infos["agent_0"]["objects"]["visible"][0]
    assert colour_mask(obs["agent_0"], env.unwrapped.palette["agent_0"]).any()


@pytest.mark.parametrize("task", TASKS)
def test_visible_flag_agrees_with_the_image_past_the_edge(task: str) -> None:
    env = make(task)
    env.reset(seed=0)
    camera = env.unwrapped.camera
    pos = spread_positions(env)
    pos[0] = [-camera.half_extent - 1.0 / camera.scale, 0.0]  # centre at x = -1.5 px
    place(env, pos)
    obs, _, _, _, infos = env.step(noop(env))
    drawn = colour_mask(obs["agent_0"], env.unwrapped.palette["agent_0"]).any()
    assert bool(infos["agent_0"]["objects"]["visible"][0]) == drawn
