"""MotCounter: hand-made cases, and agreement with motmetrics (a test dependency)."""

from __future__ import annotations

import numpy as np
import pytest

from wrappers import MotCounter


def test_a_swap_counts_one_switch_per_object_and_misses_and_false_positives() -> None:
    mot = MotCounter(max_distance=2.0)
    gt = np.array([[0.0, 0.0], [10.0, 0.0]])
    mot.update([0, 1], gt, [7, 8], gt + 0.5)
    assert (mot.matches, mot.switches) == (2, 0)
    mot.update([0, 1], gt, [8, 7], gt)  # ids swapped
    assert mot.switches == 2
    mot.update([0, 1], gt, [8], gt[:1] + 5.0)  # too far: a miss of each and a false positive
    assert (mot.misses, mot.false_positives) == (2, 1)
    assert mot.objects == 6 and mot.frames == 3
    assert mot.mean_error == pytest.approx((2 * np.sqrt(0.5)) / 4)
    assert mot.switches_per_1000 == pytest.approx(1000 * 2 / 6)
    assert mot.mota == pytest.approx(1 - 5 / 6)


def test_an_old_correspondence_is_kept_over_a_closer_newcomer() -> None:
    mot = MotCounter(max_distance=3.0)
    mot.update([0], [[0.0, 0.0]], [5], [[0.0, 0.0]])
    # Hypothesis 6 is closer, but 5 is still within the threshold: no switch.
    mot.update([0], [[0.0, 0.0]], [5, 6], [[2.0, 0.0], [0.1, 0.0]])
    assert (mot.switches, mot.false_positives) == (0, 1)
    mot.new_sequence()
    mot.update([0], [[0.0, 0.0]], [6], [[0.0, 0.0]])
    assert mot.switches == 0


def test_agrees_with_motmetrics_on_random_sequences() -> None:
    import motmetrics as mm

    rng = np.random.default_rng(0)
    for _ in range(10):
        acc = mm.MOTAccumulator(auto_id=True)
        ours = MotCounter(max_distance=3.0)
        n = 6
        pos = rng.uniform(0, 30, (n, 2))
        hyp_of = np.arange(n) + 100
        for _ in range(40):
            pos += rng.normal(0, 1, (n, 2))
            if rng.random() < 0.2:
                i, j = rng.choice(n, 2, replace=False)
                hyp_of[[i, j]] = hyp_of[[j, i]]
            shown = rng.random(n) > 0.1
            found = rng.random(n) > 0.1
            hyp_xy = pos[found] + rng.normal(0, 0.8, (found.sum(), 2))
            gt_ids, gt_xy, hyp_ids = np.flatnonzero(shown), pos[shown], hyp_of[found]
            dist = np.linalg.norm(gt_xy[:, None] - hyp_xy[None], axis=-1)
            acc.update(gt_ids.tolist(), hyp_ids.tolist(), np.where(dist <= 3.0, dist, np.nan))
            ours.update(gt_ids, gt_xy, hyp_ids, hyp_xy)
        names = ["num_switches", "num_misses", "num_false_positives", "num_matches", "num_objects"]
        theirs = mm.metrics.create().compute(acc, metrics=names)
        got = [ours.switches, ours.misses, ours.false_positives, ours.matches - ours.switches]
        assert [*got, ours.objects] == [int(theirs[k].iloc[0]) for k in names]
