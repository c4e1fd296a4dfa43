"""Pixels to semantic tracklets or segmentation, for any visual multi-agent PettingZoo env.

This package never imports ``vmpe``: an env tells the wrappers what they need through plain data
(a palette of role colours, a label-map function, ground truth in ``infos``).

Pipeline (Liu et al., IROS 2021, section IV.A): ``image -> detector -> Detections -> Tracker ->
TrackState -> TrackletGraphs -> per-agent K-nearest graph``. Typical use::

    import vmpe.cooperative_navigation_v1 as nav
    from wrappers import ColorDetector, SegmentationWrapper, SemanticTrackletWrapper

    env = nav.parallel_env(N=6)
    tracklets = SemanticTrackletWrapper(env, ColorDetector(env.unwrapped.palette))
    # The default detector also knows that each agent colour is one object (faster, and
    # robust to occluders): ColorDetector(palette, single=env.possible_agents).
    tracklets = SemanticTrackletWrapper(nav.parallel_env(N=6))
    # Each agent's [self, teammate, *other roles] channels, 0 or 255 (wrappers.segmentation).
    segmentation = SegmentationWrapper(nav.parallel_env(N=6))

For an env without one colour per agent (mpe2, say), give a palette per role and
``ego=ego_by_order(role, env.possible_agents)`` (segmentation: ``ego=False``, absolute classes);
for images from ``env.render()`` pass ``image_source="render"``.

The names below are the public API. The building blocks the wrappers are made of stay importable
from their own modules (``wrappers.tracker.init_tracks``, ``wrappers.graph.TrackletGraphs``,
``wrappers.stream.TrackletStream``, ``wrappers.ego.EgoResolver``, the segmentation channels of
``wrappers.segmentation``, the CNN identity plane of ``wrappers.identity``, ...).
"""

from wrappers.color_detector import ColorDetector, typical_areas
from wrappers.detections import Detections
from wrappers.drawing import draw_tracks, draw_wrapper, record_episode, save_gif, save_png
from wrappers.ego import ego_by_order
from wrappers.mot import MotCounter
from wrappers.segmentation_wrapper import SegmentationWrapper
from wrappers.tracker import Tracker, TrackState
from wrappers.tracklet_wrapper import SemanticTrackletWrapper

__all__ = [
    "ColorDetector",
    "Detections",
    "MotCounter",
    "SegmentationWrapper",
    "SemanticTrackletWrapper",
    "TrackState",
    "Tracker",
    "draw_tracks",
    "draw_wrapper",
    "ego_by_order",
    "record_episode",
    "save_gif",
    "save_png",
    "typical_areas",
]
