"""ColorDetector on synthetic frames drawn by the vmpe rules."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from vmpe_tasks import TASKS, make_task
from wrappers_testing import PALETTE, draw_scene

from wrappers import ColorDetector, Detections, typical_areas
from wrappers.color_detector import connected_components

AGENT, LANDMARK = PALETTE["agent_0"], PALETTE["landmark"]


def nearest_error(detections: Detections, centres: np.ndarray) -> np.ndarray:
    dist = np.linalg.norm(detections.xy[:, None] - centres[None], axis=-1)
    return dist.min(axis=0)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_separate_discs_give_one_detection_each_at_their_centre(seed: int) -> None:
    rng = np.random.default_rng(seed)
    # Sub-pixel centres on a jittered grid, so discs never touch.
    grid = np.array([[x, y] for x in (12, 30, 48, 66) for y in (12, 40, 68)], dtype=float)
    centres = grid + rng.uniform(-3, 3, grid.shape)
    radii = rng.uniform(2.0, 5.0, len(grid))
    names = list(PALETTE)
    roles = rng.integers(0, len(names), len(grid))
    image = draw_scene(centres, radii, [PALETTE[names[r]] for r in roles])
    detections = ColorDetector(PALETTE)(image)
    assert len(detections) == len(grid)
    dist = np.linalg.norm(detections.xy[:, None] - centres[None], axis=-1)
    match = dist.argmin(axis=1)
    assert sorted(match.tolist()) == list(range(len(grid)))
    # A small disc's lattice points are an uneven sample of it: up to ~0.4 px off centre.
    assert dist.min(axis=1).max() < 0.5
    assert [names[r] for r in roles[match]] == list(detections.labels)


def test_touching_discs_of_different_roles_stay_apart() -> None:
    centres = np.array([[40.0, 40.0], [45.5, 40.0]])
    image = draw_scene(centres, [3.5, 2.5], [AGENT, LANDMARK])
    d = ColorDetector(PALETTE)(image)
    assert sorted(d.labels) == ["agent_0", "landmark"]


def test_two_landmarks_joined_only_through_an_agent_are_two_detections() -> None:
    # Both landmarks touch the agent's disc but not each other.
    centres = np.array([[40.0, 40.0], [35.0, 40.0], [45.0, 40.0]])
    image = draw_scene(centres, [3.5, 2.5, 2.5], [AGENT, LANDMARK, LANDMARK])
    for detector in (ColorDetector(PALETTE), ColorDetector(PALETTE, single=["agent_0"])):
        d = detector(image)
        assert sorted(d.labels) == ["agent_0", "landmark", "landmark"]
        lm = d.xy[np.array(d.labels) == "landmark"]
        assert np.sort(lm[:, 0]).tolist() == pytest.approx([35.0, 45.0], abs=0.6)


def test_overlapping_discs_of_one_role_are_one_honest_detection() -> None:
    centres = np.array([[30.0, 30.0], [33.0, 30.0]])
    image = draw_scene(centres, [2.5, 2.5], [LANDMARK, LANDMARK])
    d = ColorDetector(PALETTE)(image)
    assert d.labels == ("landmark",)
    assert d.xy[0] == pytest.approx([31.5, 30.0], abs=0.2)


def test_split_separates_two_overlapping_discs_of_a_split_role() -> None:
    centres = np.array([[30.0, 30.0], [34.0, 31.0]])
    image = draw_scene(centres, [2.5, 2.5], [LANDMARK, LANDMARK])
    one = np.count_nonzero(draw_scene(centres[:1], [2.5], [LANDMARK])[..., 0] == LANDMARK[0])
    detector = ColorDetector(PALETTE, split_area={"landmark": one})
    d = detector(image)
    assert d.labels == ("landmark", "landmark")
    assert nearest_error(d, centres).max() < 0.5
    # Three discs in a row: three detections (k-means).
    row = np.array([[20.0, 60.0], [24.5, 60.0], [29.0, 60.0]])
    d = detector(draw_scene(row, [2.5] * 3, [LANDMARK] * 3))
    assert len(d) == 3 and nearest_error(d, row).max() < 1.0
    # Nearly concentric discs make a round blob: it stays one detection, as does a lone disc.
    image = draw_scene(np.array([[30.0, 30.0], [30.8, 30.0]]), [2.5, 2.5], [LANDMARK] * 2)
    assert len(detector(image)) == 1
    assert len(detector(draw_scene(centres[:1] + 0.37, [2.5], [LANDMARK]))) == 1


def test_single_role_cut_in_two_by_occluders_is_one_detection() -> None:
    # Two landmarks drawn over the agent's middle cut it into a left and a right part.
    centres = np.array([[40.0, 40.0], [40.0, 37.0], [40.0, 42.0]])
    image = draw_scene(centres, [4.0, 2.6, 2.6], [AGENT, LANDMARK, LANDMARK])
    assert ColorDetector(PALETTE)(image).labels.count("agent_0") == 2
    d = ColorDetector(PALETTE, single=["agent_0"])(image)
    assert d.labels.count("agent_0") == 1
    assert d.xy[d.labels.index("agent_0")] == pytest.approx([40.0, 40.0], abs=0.3)


def test_tolerance_reads_anti_aliased_discs() -> None:
    # Draw at 4x and shrink with area averaging: edges become blends with the background.
    centres = np.array([[20.3, 30.6], [60.2, 50.1]])
    big = draw_scene(centres * 4 + 1.5, [14.0, 10.0], [AGENT, LANDMARK], size=(336, 336))
    image = cv2.resize(big, (84, 84), interpolation=cv2.INTER_AREA)
    for tolerance in (0, 20):
        d = ColorDetector(PALETTE, tolerance=tolerance)(image)
        assert sorted(d.labels) == ["agent_0", "landmark"]
        assert nearest_error(d, centres).max() < 0.3


def test_min_area_drops_specks() -> None:
    image = draw_scene(np.array([[20.0, 20.0]]), [3.0], [AGENT])
    image[70, 70] = LANDMARK
    assert sorted(ColorDetector(PALETTE)(image).labels) == ["agent_0", "landmark"]
    assert ColorDetector(PALETTE, min_area=3)(image).labels == ("agent_0",)


def test_empty_frame_and_no_background_mode() -> None:
    blank = np.full((84, 84, 3), 255, np.uint8)
    assert len(ColorDetector(PALETTE)(blank)) == 0
    image = draw_scene(np.array([[20.0, 20.0], [50.0, 60.0]]), [3.0, 2.5], [AGENT, LANDMARK])
    a = ColorDetector(PALETTE)(image)
    b = ColorDetector(PALETTE, background=None)(image)
    assert a.labels == b.labels and np.allclose(a.xy, b.xy)


def test_classify_gives_palette_class_ids() -> None:
    image = draw_scene(np.array([[20.0, 20.0]]), [3.0], [PALETTE["agent_2"]])
    labels = ColorDetector(PALETTE).classify(image)
    assert labels.shape == (84, 84) and labels.dtype == np.uint8
    assert set(np.unique(labels).tolist()) == {0, 3}
    assert labels[20, 20] == 3 and labels[0, 0] == 0


@pytest.mark.parametrize(
    ("palette", "kwargs", "error", "match"),
    [
        ([("a", (1, 2, 3))], {}, TypeError, "ColorDetector: palette must be a mapping"),
        ({}, {}, ValueError, "palette is empty"),
        ({"a": (300, 0, 0)}, {}, ValueError, "colour of 'a' is \\(300, 0, 0\\).*0..255"),
        ({"a": (1, 2)}, {}, ValueError, "colour of 'a'"),
        ({"a": "red"}, {}, ValueError, "colour of 'a'"),
        ({1: (0, 0, 0)}, {}, TypeError, "keys must be non-empty str"),
        ({"a": (10, 10, 10), "b": (14, 10, 10)}, {"tolerance": 2}, ValueError, "ambiguous"),
        ({"a": (250, 250, 250)}, {"tolerance": 5}, ValueError, "'background'"),
        ({"a": (0, 0, 0)}, {"tolerance": 200}, ValueError, "tolerance must be an int in 0..127"),
        ({"a": (0, 0, 0)}, {"tolerance": 1.5}, TypeError, "tolerance"),
        ({"a": (0, 0, 0)}, {"min_area": 0}, ValueError, "min_area"),
        ({"a": (0, 0, 0)}, {"connectivity": 6}, ValueError, "connectivity must be 4 or 8"),
        ({"a": (0, 0, 0)}, {"single": ["b"]}, ValueError, "single names roles \\['b'\\]"),
        ({"a": (0, 0, 0)}, {"single": "a"}, TypeError, "single must be a collection"),
        ({"a": (0, 0, 0)}, {"split_area": {"b": 20}}, ValueError, "split_area names role 'b'"),
        ({"a": (0, 0, 0)}, {"split_area": {"a": 0.5}}, ValueError, ">= 1 pixel"),
        ({"a": (0, 0, 0)}, {"split_area": {"a": "big"}}, TypeError, "number of pixels"),
    ],
)
def test_bad_construction_is_named(palette: object, kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        ColorDetector(palette, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "image",
    [np.zeros((84, 84), np.uint8), np.zeros((84, 84, 4), np.uint8), np.zeros((8, 8, 3)), [1]],
)
def test_bad_images_are_named(image: object) -> None:
    with pytest.raises(TypeError, match="ColorDetector: image must"):
        ColorDetector(PALETTE)(image)  # type: ignore[arg-type]


def test_blob_areas_and_typical_areas() -> None:
    rng = np.random.default_rng(3)
    frames = []
    for _ in range(5):
        centres = np.array([[15.0, 15.0], [45.0, 15.0], [15.0, 60.0], [60.0, 60.0]])
        centres += rng.uniform(-0.5, 0.5, centres.shape)
        frames.append(draw_scene(centres, [4.0, 2.5, 2.5, 2.5], [AGENT, *[LANDMARK] * 3]))
    detector = ColorDetector(PALETTE, single=["agent_0"])
    areas = detector.blob_areas(frames[0])
    assert len(areas["landmark"]) == 3 and len(areas["agent_0"]) == 1 and areas["agent_1"] == []
    assert 40 <= areas["agent_0"][0] <= 60 and all(15 <= a <= 25 for a in areas["landmark"])
    typical = typical_areas(detector, frames)
    assert set(typical) == {"landmark"}  # single roles and unseen roles are left out
    assert 15 <= typical["landmark"] <= 25


def test_palettes_of_many_roles_with_a_tolerance() -> None:
    palette = {f"r{i}": (20 * i, 255 - 20 * i, (37 * i) % 200) for i in range(12)}
    centres = np.array([[10.0 + 20 * (i % 4), 12.0 + 25 * (i // 4)] for i in range(12)])
    image = draw_scene(centres, [3.0] * 12, list(palette.values()))
    d = ColorDetector(palette)(image)
    assert sorted(d.labels) == sorted(palette)
    assert nearest_error(d, centres).max() < 0.3
    many = {f"r{i}": (4 * i, 0, 0) for i in range(64)}  # boxes 4 apart: tolerance 1 is fine
    image = draw_scene(np.array([[20.0, 20.0]]), [3.0], [(4 * 40 + 1, 0, 0)])
    assert ColorDetector(many, tolerance=1)(image).labels == ("r40",)


@pytest.mark.parametrize("n_roles", [64, 300])
def test_palettes_of_hundreds_of_roles(n_roles: int) -> None:
    rng = np.random.default_rng(n_roles)
    codes = rng.choice(255**3, size=n_roles, replace=False)
    palette = {
        f"r{i}": (int(c // 255**2), int(c // 255 % 255), int(c % 255)) for i, c in enumerate(codes)
    }
    shown = rng.choice(n_roles, size=40, replace=False)
    centres = np.array([[8.0 + 14 * (i % 8), 8.0 + 14 * (i // 8)] for i in range(40)])
    colours = [palette[f"r{j}"] for j in shown]
    image = draw_scene(centres, [3.0] * 40, colours, size=(120, 120))
    detector = ColorDetector(palette)
    d = detector(image)
    assert sorted(d.labels) == sorted(f"r{j}" for j in shown)
    assert nearest_error(d, centres).max() < 0.3
    labels = detector.classify(image)
    assert labels.dtype == (np.uint8 if n_roles < 256 else np.uint16)
    assert set(np.unique(labels).tolist()) == {0, *(int(j) + 1 for j in shown)}


@pytest.mark.parametrize("threads", [1, 2, 4])
def test_connected_components_matches_opencv_and_restores_the_thread_count(threads: int) -> None:
    before = cv2.getNumThreads()
    try:
        cv2.setNumThreads(threads)
        expected_threads = cv2.getNumThreads()
        rng = np.random.default_rng(threads)
        small = (rng.random((84, 84)) < 0.3).astype(np.uint8)
        large = (rng.random((300, 300)) < 0.3).astype(np.uint8)  # above SINGLE_THREAD_PIXELS
        for image in (small, large):
            n, labels = connected_components(image, 8)
            n_cv, labels_cv = cv2.connectedComponents(image, connectivity=8)
            assert n == n_cv
            np.testing.assert_array_equal(labels, labels_cv)
            assert cv2.getNumThreads() == expected_threads
        with pytest.raises(cv2.error):
            connected_components(np.zeros((8, 8), np.float64), 8)  # OpenCV refuses it
        assert cv2.getNumThreads() == expected_threads
    finally:
        cv2.setNumThreads(before)


def obvious_detections(detector: ColorDetector, image: np.ndarray) -> list[tuple]:
    """What ``detector`` finds, computed the obvious way: ``(role index, x, y)``, sorted.

    Per role, the pixels within ``tolerance`` of its colour; a ``single`` role is one detection
    at their mean, any other role one per connected blob at its centroid; blobs under
    ``min_area`` are left out.
    """
    out = []
    for k, (role, colour) in enumerate(detector.palette.items()):
        low = np.clip(np.subtract(colour, detector.tolerance), 0, 255).astype(np.uint8)
        high = np.clip(np.add(colour, detector.tolerance), 0, 255).astype(np.uint8)
        mask = cv2.inRange(image, low, high)
        if role in detector.single:
            m = cv2.moments(mask, binaryImage=True)
            if m["m00"] >= detector.min_area:
                out.append((k, m["m10"] / m["m00"], m["m01"] / m["m00"]))
            continue
        n, _, stats, centroids = cv2.connectedComponentsWithStats(
            mask, connectivity=detector.connectivity
        )
        for j in range(1, n):
            if stats[j, cv2.CC_STAT_AREA] >= detector.min_area:
                out.append((k, float(centroids[j, 0]), float(centroids[j, 1])))
    return sorted(out)


def obvious_classes(detector: ColorDetector, image: np.ndarray) -> np.ndarray:
    """Per-pixel class ids, the obvious way: one colour test per role."""
    labels = np.zeros(image.shape[:2], detector.class_dtype)
    for k, colour in enumerate(detector.palette.values(), start=1):
        low = np.clip(np.subtract(colour, detector.tolerance), 0, 255).astype(np.uint8)
        high = np.clip(np.add(colour, detector.tolerance), 0, 255).astype(np.uint8)
        labels[cv2.inRange(image, low, high) > 0] = k
    return labels


@pytest.mark.parametrize("n", [3, 6])
@pytest.mark.parametrize("task", TASKS)
def test_detections_equal_the_obvious_per_role_ones(task: str, n: int) -> None:
    # Bit-identical positions and roles (the order is the detector's own) on random episodes.
    env = make_task(task, N=n)
    palette, agents = env.unwrapped.palette, env.possible_agents
    detectors = [
        ColorDetector(palette, background=env.unwrapped.background, single=agents),
        ColorDetector(palette),
        ColorDetector(palette, background=None, connectivity=4, min_area=3),
        ColorDetector(palette, tolerance=2, single=agents[:1]),
    ]
    rng = np.random.default_rng(n)
    obs, _ = env.reset(seed=n)
    for _ in range(150):
        if not env.agents:
            obs, _ = env.reset()
        image = obs[agents[0]]
        for detector in detectors:
            found = detector(image)
            xy = found.xy.tolist()
            assert sorted((int(r), *p) for r, p in zip(found.roles, xy, strict=True)) == (
                obvious_detections(detector, image)
            )
            assert np.array_equal(detector.classify(image), obvious_classes(detector, image))
        obs, *_ = env.step({a: int(rng.integers(5)) for a in env.agents})


def test_a_pickled_detector_is_small_and_detects_the_same() -> None:
    import copy
    import pickle

    rng = np.random.default_rng(3)
    centres = rng.uniform(10, 74, (6, 2))
    names = list(PALETTE)
    image = draw_scene(centres, np.full(6, 4.0), [PALETTE[names[i % len(names)]] for i in range(6)])
    detector = ColorDetector(PALETTE, tolerance=3, single=("agent_0",))
    blob = pickle.dumps(detector)
    assert len(blob) < 100_000  # the 16 MiB colour table is rebuilt, not shipped
    for other in (pickle.loads(blob), copy.deepcopy(detector)):
        got, want = other(image), detector(image)
        assert len(want) >= 4
        assert np.array_equal(got.xy, want.xy) and np.array_equal(got.roles, want.roles)
        assert np.array_equal(other.classify(image), detector.classify(image))
