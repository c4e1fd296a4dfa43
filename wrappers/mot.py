"""CLEAR-MOT counting of tracks against ground truth (Bernardin and Stiefelhagen, 2008).

Per frame, ground-truth objects and hypotheses (here: the tracks seen in that frame) are matched
within ``max_distance`` pixels. An object's last correspondence (from any earlier frame) is kept
when both are present and still within the threshold; the rest are matched by minimum total distance
(Hungarian). A ground-truth object matched to a different hypothesis than at its previous match
is an identity switch; unmatched ground truth is a miss, an unmatched hypothesis a false
positive. This is the definition ``motmetrics`` implements (its ``num_switches``), which the
tests check against; ``matches`` here counts every correspondence, switches included (motmetrics'
``num_matches`` + ``num_switches``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment


@dataclass
class MotCounter:
    """Accumulates CLEAR-MOT counts over frames of one or many sequences.

    Args:
        max_distance: the largest distance (pixels) at which a hypothesis can match an object.
    """

    max_distance: float = 3.0
    frames: int = 0
    objects: int = 0
    matches: int = 0
    misses: int = 0
    false_positives: int = 0
    switches: int = 0
    total_distance: float = 0.0
    _last: dict[int, int] = field(default_factory=dict, repr=False)

    def new_sequence(self) -> None:
        """Forget identities: the next frame starts an unrelated sequence."""
        self._last.clear()

    def update(
        self, gt_ids: np.ndarray, gt_xy: np.ndarray, hyp_ids: np.ndarray, hyp_xy: np.ndarray
    ) -> None:
        """Count one frame: the visible ground truth and the hypotheses, with their positions."""
        gt_ids = np.asarray(gt_ids, dtype=np.int64).reshape(-1)
        hyp_ids = np.asarray(hyp_ids, dtype=np.int64).reshape(-1)
        gt_xy = np.asarray(gt_xy, dtype=np.float64).reshape(-1, 2)
        hyp_xy = np.asarray(hyp_xy, dtype=np.float64).reshape(-1, 2)
        self.frames += 1
        self.objects += gt_ids.size
        dist = np.linalg.norm(gt_xy[:, None, :] - hyp_xy[None, :, :], axis=-1)
        close = dist <= self.max_distance
        hyp_col = {h: j for j, h in enumerate(hyp_ids.tolist())}
        pairs: list[tuple[int, int]] = []
        taken: set[int] = set()
        for i, g in enumerate(gt_ids.tolist()):
            j = hyp_col.get(self._last.get(g, -1))
            if j is not None and j not in taken and close[i, j]:
                pairs.append((i, j))
                taken.add(j)
        free_rows = np.setdiff1d(np.arange(gt_ids.size), [p[0] for p in pairs])
        free_cols = np.setdiff1d(np.arange(hyp_ids.size), [p[1] for p in pairs])
        if free_rows.size and free_cols.size:
            sub = dist[np.ix_(free_rows, free_cols)]
            # Pairs beyond the threshold cost more than any set of admissible ones.
            big = 1.0 + self.max_distance * (min(sub.shape) + 1)
            rows, cols = linear_sum_assignment(np.where(sub <= self.max_distance, sub, big))
            for r, c in zip(rows.tolist(), cols.tolist(), strict=True):
                if sub[r, c] <= self.max_distance:
                    pairs.append((int(free_rows[r]), int(free_cols[c])))
        for i, j in pairs:
            g, h = int(gt_ids[i]), int(hyp_ids[j])
            if g in self._last and self._last[g] != h:
                self.switches += 1
            self._last[g] = h
            self.total_distance += float(dist[i, j])
        self.matches += len(pairs)
        self.misses += gt_ids.size - len(pairs)
        self.false_positives += hyp_ids.size - len(pairs)

    @property
    def mean_error(self) -> float:
        """Mean distance (pixels) of matched pairs (MOTP as a distance)."""
        return self.total_distance / self.matches if self.matches else float("nan")

    @property
    def mota(self) -> float:
        """1 - (misses + false positives + switches) / objects."""
        if not self.objects:
            return float("nan")
        return 1.0 - (self.misses + self.false_positives + self.switches) / self.objects

    @property
    def switches_per_1000(self) -> float:
        """Identity switches per 1,000 ground-truth object-frames."""
        return 1000.0 * self.switches / self.objects if self.objects else float("nan")

    def summary(self) -> dict[str, float]:
        """All counts and rates as a flat dict."""
        return {
            "frames": self.frames,
            "objects": self.objects,
            "matches": self.matches,
            "misses": self.misses,
            "false_positives": self.false_positives,
            "switches": self.switches,
            "mean_error_px": self.mean_error,
            "switches_per_1000": self.switches_per_1000,
            "mota": self.mota,
        }
