"""Tracking accuracy against vmpe's ground truth: 100 random-action episodes per task, N = 6.

Detections come from ``ColorDetector`` on the observed image, configured from plain data the env
gives: its palette, its agents (one object per agent colour: ``single``), and, for the other
roles, the median blob area in the images of a few other episodes (``split_area`` from
``typical_areas``): pixels only, as for an env without ground truth. Tracks are
matched to the visible ground-truth objects per frame by CLEAR-MOT (``wrappers.MotCounter``,
3 px threshold); the position error is over matched seen tracks, the switch rate per 1,000
ground-truth object-frames.
"""

from __future__ import annotations

import numpy as np
import pytest
from vmpe_tasks import TASKS, make_task

from wrappers import ColorDetector, MotCounter, Tracker, typical_areas

EPISODES = 100


def reset_frames(env, n: int = 20) -> list:
    """Observed images of ``n`` fresh episodes (seeds apart from the evaluated ones)."""
    return [next(iter(env.reset(seed=1000 + s)[0].values())) for s in range(n)]


def evaluate(task: str, episodes: int) -> MotCounter:
    env = make_task(task, N=6)
    plain = ColorDetector(env.unwrapped.palette, single=env.possible_agents)
    areas = typical_areas(plain, reset_frames(env))
    detector = ColorDetector(env.unwrapped.palette, single=env.possible_agents, split_area=areas)
    tracker = Tracker()
    mot = MotCounter(max_distance=3.0)
    rng = np.random.default_rng(TASKS.index(task))
    for episode in range(episodes):
        obs, infos = env.reset(seed=episode)
        tracker.reset()
        mot.new_sequence()
        while True:
            agent = next(iter(obs))
            objects = infos[agent]["objects"]
            tracks = tracker.update(detector(obs[agent]))
            shown = objects["visible"]
            mot.update(
                objects["id"][shown],
                objects["xy"][shown],
                np.flatnonzero(tracks.seen),
                tracks.xy[tracks.seen],
            )
            if not env.agents:
                break
            obs, _, _, _, infos = env.step({a: int(rng.integers(5)) for a in env.agents})
            if not obs:
                break
    return mot


@pytest.mark.parametrize("task", TASKS)
def test_tracks_match_ground_truth(task: str) -> None:
    mot = evaluate(task, EPISODES)
    summary = {k: round(v, 4) if isinstance(v, float) else v for k, v in mot.summary().items()}
    print(f"{task} N=6, {EPISODES} episodes: {summary}")
    assert mot.frames >= EPISODES * 25
    assert mot.mean_error < 0.5, summary
    assert mot.switches_per_1000 < 1.0, summary
    assert mot.matches > 0.95 * mot.objects, summary
