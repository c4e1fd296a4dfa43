"""The paper's VMPE numbers (Liu et al., IROS 2021): Table I (final metrics) and Table II (dropout).

Mean and ± over the paper's runs, in its convention (the shared team reward summed over steps and
agents). The paper trained with MADDPG for 60,000 episodes; these baselines use PPO.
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

TASK_TITLES = {
    "navigation": "Visual Cooperative Navigation",
    "prey_predator": "Visual Prey and Predator",
    "push": "Visual Cooperative Push",
}
