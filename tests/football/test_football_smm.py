"""The SMM image and its ground truth are exactly gfootball's super mini-map; seeds reach it."""

from __future__ import annotations

import numpy as np
import pytest
from football_testing import frames, make
from gfootball.env.observation_preprocessing import generate_smm

from wrappers import ColorDetector

LEFT, RIGHT, BALL, ACTIVE = range(4)


def cells_of(plane: np.ndarray) -> set[tuple[int, int]]:
    rows, cols = np.nonzero(plane)
    return set(zip(cols.tolist(), rows.tolist(), strict=True))


@pytest.mark.parametrize("scale", [1, 3, 4])
@pytest.mark.parametrize(
    ("scenario", "n"), [("academy_3_vs_1_with_keeper", 3), ("11_vs_11_stochastic", 5)]
)
def test_objects_are_the_smm_cells_and_the_image_shows_them(
    scenario: str, n: int, scale: int
) -> None:
    env = make(scenario, n, scale=scale, max_cycles=80)
    checked = 0
    for obs, infos in frames(env, seed=scale, steps=80):
        smm = generate_smm(env.unwrapped.raw_observations)  # (N, 72, 96, 4)
        image = obs["player_0"]
        objects = infos["player_0"]["objects"]
        roles = np.array(objects["role"])
        cells = np.round((objects["xy"] + 0.5) / scale - 0.5).astype(int)
        assert np.allclose((cells + 0.5) * scale - 0.5, objects["xy"])
        team = np.isin(roles, ["left", *env.possible_agents])
        assert {tuple(c) for c in cells[team]} == cells_of(smm[0, ..., LEFT])
        assert {tuple(c) for c in cells[roles == "right"]} == cells_of(smm[0, ..., RIGHT])
        assert {tuple(c) for c in cells[roles == "ball"]} == cells_of(smm[0, ..., BALL])
        for i, agent in enumerate(env.possible_agents):
            assert {tuple(c) for c in cells[roles == agent]} == cells_of(smm[i, ..., ACTIVE])
            assert infos[agent]["objects"]["role"] == objects["role"]
        palette = env.unwrapped.palette
        for (x, y), role, shown in zip(objects["xy"], roles, objects["visible"], strict=True):
            # the pixel at the centre (the ball's own pixel) shows the object if it is visible
            centre = image[int(np.floor(y)), int(np.floor(x))]
            if role == "ball" or (shown and scale < 3):
                assert tuple(centre) == palette[role] or not shown
            elif shown:  # a ring around the ball, or the whole cell
                corner = image[int(y - (scale - 1) / 2), int(x - (scale - 1) / 2)]
                assert tuple(corner) == palette[role]
        checked += 1
    assert checked > 10


def test_the_colour_detector_finds_the_visible_objects_at_their_centres() -> None:
    env = make(scale=3, max_cycles=200)
    detector = ColorDetector(env.unwrapped.palette, connectivity=4)
    found = total = 0
    for obs, infos in frames(env, seed=5, steps=200):
        objects = infos["player_0"]["objects"]
        det = detector(obs["player_0"])
        names = np.array(det.role_names)[det.roles]
        for xy, role, shown in zip(objects["xy"], objects["role"], objects["visible"], strict=True):
            if not shown:
                continue
            total += 1
            hits = det.xy[names == role]
            found += bool(len(hits)) and bool(np.min(np.abs(hits - xy).sum(axis=1)) < 1e-9)
    # Same-role objects in touching cells merge into one blob (then no centre is exact).
    assert found / total > 0.95, (found, total)


def test_same_seed_same_images_other_seed_other_images() -> None:
    def run(seed: int) -> list[np.ndarray]:
        env = make(max_cycles=60)
        return [obs["player_0"] for obs, _ in frames(env, seed=seed, steps=60, action_seed=7)]

    first, again, other = run(11), run(11), run(12)
    assert len(first) == len(again) and all(
        np.array_equal(a, b) for a, b in zip(first, again, strict=True)
    )
    assert len(first) != len(other) or not all(
        np.array_equal(a, b) for a, b in zip(first, other, strict=True)
    )


def test_one_env_replays_a_seed_after_other_episodes() -> None:
    env = make(max_cycles=40)
    first = [obs["player_0"] for obs, _ in frames(env, seed=21, steps=40, action_seed=1)]
    list(frames(env, seed=22, steps=40, action_seed=2))
    again = [obs["player_0"] for obs, _ in frames(env, seed=21, steps=40, action_seed=1)]
    assert len(first) == len(again) and all(
        np.array_equal(a, b) for a, b in zip(first, again, strict=True)
    )
    assert env.unwrapped.engine_seed is not None
