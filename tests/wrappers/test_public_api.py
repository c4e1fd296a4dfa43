"""``wrappers``' public API: the names a user needs, each documented; plumbing in its module."""

from __future__ import annotations

import wrappers

PUBLIC = {
    "ColorDetector",
    "Detections",
    "typical_areas",
    "Tracker",
    "TrackState",
    "SemanticTrackletWrapper",
    "SegmentationWrapper",
    "ego_by_order",
    "draw_tracks",
    "draw_wrapper",
    "record_episode",
    "save_gif",
    "save_png",
    "MotCounter",
}


def test_all_holds_only_the_user_facing_names_each_documented() -> None:
    assert set(wrappers.__all__) == PUBLIC
    assert len(wrappers.__all__) == len(PUBLIC)
    for name in wrappers.__all__:
        assert (getattr(wrappers, name).__doc__ or "").strip(), name


def test_building_blocks_are_importable_from_their_modules() -> None:
    from wrappers.ego import EgoByOrder, EgoResolver
    from wrappers.graph import TrackletGraphs
    from wrappers.stream import TrackletStream
    from wrappers.tracker import DEFAULT_ROLE_COST, init_tracks, role_cost_matrix, update_tracks

    for obj in (EgoByOrder, EgoResolver, TrackletGraphs, TrackletStream, init_tracks):
        assert callable(obj)
        assert not hasattr(wrappers, obj.__name__)  # plumbing, not the public API
    assert callable(role_cost_matrix) and callable(update_tracks)
    assert DEFAULT_ROLE_COST > 0 and not hasattr(wrappers, "DEFAULT_ROLE_COST")
