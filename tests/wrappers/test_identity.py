"""The identity plane: the agent's own body, from its own colour or its tracked position."""

from __future__ import annotations

import numpy as np
from wrappers_testing import PALETTE, draw_scene

from wrappers.identity import identity_plane

AGENT, OTHER = PALETTE["agent_0"], PALETTE["agent_1"]


def test_an_own_colour_gives_exactly_its_pixels_whatever_covers_them() -> None:
    # agent_0's disc cut in two by a larger disc of agent_1 drawn over it.
    centres = np.array([[30.0, 30.0], [30.0, 30.0], [60.0, 60.0]])
    image = draw_scene(centres, [3.0, 6.0, 3.0], [OTHER, AGENT, PALETTE["landmark"]])
    image[28:33, 29:32] = OTHER
    plane = identity_plane(image, AGENT)
    assert plane.dtype == np.uint8 and plane.shape == (84, 84)
    assert np.array_equal(plane, 255 * np.all(image == AGENT, axis=-1))
    assert np.count_nonzero(plane) > 0


def test_a_shared_colour_gives_the_blob_nearest_the_tracked_position() -> None:
    centres = np.array([[20.0, 20.0], [60.0, 40.0], [40.0, 70.0]])
    image = draw_scene(centres, [4.0, 4.0, 4.0], [AGENT] * 3)
    rows, cols = np.mgrid[0:84, 0:84]
    for k, (x, y) in enumerate(centres):
        plane = identity_plane(image, AGENT, (x + 1.5, y - 2.0))  # a track a little off
        disc = (cols - x) ** 2 + (rows - y) ** 2 <= 16.0
        assert np.array_equal(plane == 255, disc), k
        assert set(np.unique(plane).tolist()) == {0, 255}


def test_an_agent_out_of_view_has_an_empty_plane() -> None:
    image = draw_scene(np.array([[20.0, 20.0]]), [4.0], [OTHER])
    assert not identity_plane(image, AGENT).any()
    assert not identity_plane(image, AGENT, (20.0, 20.0)).any()


def test_tolerance_takes_near_colours_as_the_detector_does() -> None:
    image = draw_scene(np.array([[20.0, 20.0]]), [4.0], [AGENT])
    image[20, 20] = np.add(AGENT, 3)
    assert identity_plane(image, AGENT)[20, 20] == 0
    assert identity_plane(image, AGENT, tolerance=3)[20, 20] == 255
