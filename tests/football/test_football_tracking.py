"""The wrappers on GFootball, unchanged: the ego follows the controlled player, and the tracker
keeps player identities (CLEAR-MOT switch rate against the adapter's ground truth)."""

from __future__ import annotations

import numpy as np
import pytest
from football_testing import frames, make

import football
from wrappers import ColorDetector, MotCounter, SemanticTrackletWrapper, Tracker

EPISODES = 10


def team_tracker(env) -> Tracker:
    roles = ColorDetector(env.unwrapped.palette).roles
    return Tracker(football.team_role_distance(roles, env.possible_agents))


@pytest.mark.parametrize("tracker_kind", ["team_role_distance", "default"])
def test_each_agents_own_node_is_the_player_it_controls_now(tracker_kind: str) -> None:
    env = make(max_cycles=150)
    tracker = team_tracker(env) if tracker_kind == "team_role_distance" else None
    wrapped = SemanticTrackletWrapper(env, tracker=tracker)
    rng = np.random.default_rng(0)
    on_own = agent_frames = switches = 0
    for episode in range(3):
        obs, infos = wrapped.reset(seed=episode)
        last_active = None
        while True:
            objects = infos["player_0"]["objects"]
            state = wrapped.tracks
            active = [infos[a]["active"] for a in env.possible_agents]
            switches += last_active is not None and active != last_active
            last_active = active
            for i, agent in enumerate(env.possible_agents):
                track = wrapped.ego_tracks[i]
                assert obs[agent]["mask"][0] == 1.0  # an own node, seen or kept
                if not objects["visible"][active[i]]:
                    continue  # hidden by another controlled player in its cell
                agent_frames += 1
                # the agent's own track is where the ground truth has its controlled player
                on_own += bool(
                    track >= 0
                    and state.seen[track]
                    and np.allclose(state.xy[track], objects["xy"][active[i]])
                )
            if not wrapped.agents:
                break
            obs, _, _, _, infos = wrapped.step(
                {a: int(rng.integers(len(football.ACTION_NAMES))) for a in wrapped.agents}
            )
    print(
        f"{tracker_kind}: own node on the controlled player in {on_own}/{agent_frames} "
        f"agent-frames, {switches} frames where a controlled player changed"
    )
    assert switches > 0  # the controlled players did change
    if tracker_kind == "team_role_distance":
        # measured: 800/803; the 3 misses are one frame where the engine moved every player
        # for a set piece (jumps of ~60 px, past the tracker's 16 px gate), caught up next frame
        assert on_own / agent_frames > 0.99, (on_own, agent_frames)
    else:  # its track jumps with the colour, but misses a frame where the jump passes the gate
        assert on_own / agent_frames > 0.85, (on_own, agent_frames)


def mot_over_episodes(tracker: Tracker, episodes: int, n_steps: int = 400) -> MotCounter:
    env = make()
    detector = ColorDetector(env.unwrapped.palette, connectivity=4)
    mot = MotCounter(max_distance=3.0)
    for episode in range(episodes):
        tracker.reset()
        mot.new_sequence()
        for obs, infos in frames(env, seed=100 + episode, steps=n_steps, action_seed=episode):
            objects = infos["player_0"]["objects"]
            tracks = tracker.update(detector(obs["player_0"]))
            shown = objects["visible"]
            mot.update(
                objects["id"][shown],
                objects["xy"][shown],
                np.flatnonzero(tracks.seen),
                tracks.xy[tracks.seen],
            )
    return mot


@pytest.mark.parametrize("tracker_kind", ["team_role_distance", "default"])
def test_the_tracker_keeps_player_identities(tracker_kind: str) -> None:
    env = make()
    tracker = team_tracker(env) if tracker_kind == "team_role_distance" else Tracker()
    mot = mot_over_episodes(tracker, EPISODES)
    rate = 1000 * mot.switches / mot.objects
    recall = mot.matches / mot.objects
    print(
        f"{tracker_kind}: {mot.frames} frames, {mot.objects} object-frames, recall {recall:.4f}, "
        f"{mot.switches} switches ({rate:.2f} per 1000 object-frames)"
    )
    if tracker_kind == "team_role_distance":  # measured: recall 0.996, 0.9 switches per 1000
        assert recall > 0.99 and rate < 2.0
    else:  # the agents' tracks jump with their colours: teammates swap, far jumps are missed
        assert recall > 0.9
