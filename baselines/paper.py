"""The paper's numbers (Liu et al., IROS 2021): Table I (VMPE final metrics), Table II (VMPE
dropout) and Table III (GFootball score differences).

Mean and ± over the paper's runs, in its convention (VMPE: the shared team reward summed over
steps and agents; GFootball: the score difference). The paper trained VMPE with MADDPG for 60,000
episodes and GFootball with PPO; these baselines use PPO.
"""

from __future__ import annotations

TABLE1: dict[str, dict[tuple[str, int], tuple[float, float]]] = {
    "None+CNN": {
        ("navigation", 3): (-654.7, 21.8),
        ("navigation", 6): (-4780.4, 272.1),
        ("prey_predator", 3): (-27.3, 0.4),
        ("prey_predator", 6): (-107.2, 1.2),
        ("push", 3): (-349.5, 1.1),
        ("push", 6): (-1384.1, 32.2),
    },
    "Segmentation+CNN": {
        ("navigation", 3): (-653.1, 4.6),
        ("navigation", 6): (-4518.0, 226.1),
        ("prey_predator", 3): (-26.3, 0.4),
        ("prey_predator", 6): (-96.6, 2.4),
        ("push", 3): (-352.9, 0.9),
        ("push", 6): (-1494.3, 62.1),
    },
    "Tracklets+MLP": {
        ("navigation", 3): (-392.0, 3.1),
        ("navigation", 6): (-4040.0, 12.4),
        ("prey_predator", 3): (-1.3, 1.4),
        ("prey_predator", 6): (46.8, 3.4),
        ("push", 3): (-345.4, 1.4),
        ("push", 6): (-1360.9, 29.5),
    },
    "Tracklets+GCN": {
        ("navigation", 3): (-381.1, 11.2),
        ("navigation", 6): (-3642.7, 46.8),
        ("prey_predator", 3): (3.6, 2.1),
        ("prey_predator", 6): (279.4, 24.3),
        ("push", 3): (-217.6, 19.5),
        ("push", 6): (-1098.9, 70.2),
    },
}
"""Table I: baseline -> (task, N) -> (mean, ±)."""

TABLE1_COLUMNS: tuple[tuple[str, int], ...] = (
    ("navigation", 3),
    ("navigation", 6),
    ("prey_predator", 3),
    ("prey_predator", 6),
    ("push", 3),
    ("push", 6),
)

TABLE2: dict[tuple[str, int], dict[float, tuple[float, float]]] = {
    ("navigation", 3): {
        0.0: (-381.1, 11),
        0.1: (-382.2, 9),
        0.2: (-391.2, 4),
        0.4: (-409.1, 1),
    },
    ("prey_predator", 6): {0.0: (279.4, 24), 0.1: (273.5, 4), 0.2: (253.6, 10), 0.4: (252.2, 2)},
    ("push", 3): {0.0: (-217.6, 19), 0.1: (-225.3, 10), 0.2: (-233.4, 27), 0.4: (-250.3, 6)},
}
"""Table II (Tracklets+GCN): (task, N) -> drop rate -> (mean, ±)."""

TABLE3: dict[str, dict[tuple[str, int], tuple[float, float]]] = {
    "None+CNN": {
        ("football_11v11", 3): (-1.50, 0.7),
        ("football_11v11", 5): (-0.75, 0.5),
        ("football_lazy", 3): (0.10, 0.1),
        ("football_3v1", 3): (0.05, 0.07),
        ("football_run_pass_shoot", 2): (0.03, 0.06),
        ("football_pass_shoot", 2): (0.08, 0.05),
    },
    "Tracklets+GCN": {
        ("football_11v11", 3): (0.54, 1.3),
        ("football_11v11", 5): (1.67, 1.8),
        ("football_lazy", 3): (0.75, 0.3),
        ("football_3v1", 3): (0.98, 0.07),
        ("football_run_pass_shoot", 2): (0.70, 0.11),
        ("football_pass_shoot", 2): (0.94, 0.02),
    },
}
"""Table III (GFootball, the best policy's average score difference): baseline -> (task, N) ->
(mean, ±), keyed by ``baselines.config.FOOTBALL_TASKS``' names."""

TABLE3_COLUMNS: tuple[tuple[str, int], ...] = tuple(TABLE3["Tracklets+GCN"])

TASK_TITLES = {
    "navigation": "Visual Cooperative Navigation",
    "prey_predator": "Visual Prey and Predator",
    "push": "Visual Cooperative Push",
    "football_11v11": "11 vs 11",
    "football_lazy": "Single goal vs lazy",
    "football_3v1": "3 vs 1 with keeper",
    "football_run_pass_shoot": "Run, pass and shoot with keeper",
    "football_pass_shoot": "Pass and shoot with keeper",
}
