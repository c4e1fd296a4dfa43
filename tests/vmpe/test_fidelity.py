"""The README's "Fidelity to PIC" section and the env cards state numbers; the code must give
them."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from vmpe import cooperative_navigation_v1, cooperative_push_v1, prey_predator_v1

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
FIDELITY = README.split("## Fidelity to PIC", 1)[1].split("\n## ", 1)[0]


def random_levels(*args: str) -> str:
    """The stdout of ``scripts/random_levels.py args...`` (which must exit 0)."""
    script = ROOT / "scripts" / "random_levels.py"
    return subprocess.run(
        [sys.executable, str(script), *args],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    ).stdout


def test_episode_lengths_are_the_papers() -> None:
    assert "Episodes are 25 steps, push 50" in FIDELITY
    for module, steps in (
        (cooperative_navigation_v1, 25),
        (prey_predator_v1, 25),
        (cooperative_push_v1, 50),
    ):
        assert module.parallel_env.scenario_cls.episode_steps == steps
        assert module.parallel_env().max_cycles == steps
        assert f"(default {steps}" in module.__doc__


def test_the_poisson_disc_radius_is_pics() -> None:
    assert cooperative_navigation_v1.LANDMARK_SPACING == pytest.approx(4.5 * 0.15)
    assert "4.5 x 0.15 = 0.675" in cooperative_navigation_v1.__doc__
    assert cooperative_navigation_v1.NavigationScenario(6).per_agent_form
    assert not any(cooperative_navigation_v1.NavigationScenario(n).per_agent_form for n in (3, 5))


def test_obstacle_spawn_is_pics() -> None:
    assert prey_predator_v1.PreyPredatorScenario(3).obstacle_extent == 0.9
    assert prey_predator_v1.PreyPredatorScenario(6).obstacle_extent == pytest.approx(1.4)
    assert "`U[-0.9, 0.9]^2` (N=3), `U[-(R - 0.1), R - 0.1]^2`" in prey_predator_v1.__doc__


def test_entity_constants_are_pics() -> None:
    nav, push3, push6 = (
        cooperative_navigation_v1.NavigationScenario(3),
        cooperative_push_v1.PushScenario(3),
        cooperative_push_v1.PushScenario(6),
    )
    assert nav.world_radius == 3 and cooperative_navigation_v1.NavigationScenario(6).world_radius
    np.testing.assert_array_equal(nav.spec.radius[:3], 0.15)
    assert push3.spec.radius[0] == 0.06 and push6.spec.radius[0] == 0.04
    assert push3.spec.mass[push3.ball] == 2.0 and push6.spec.mass[push6.ball] == 4.0
    tag3, tag6 = prey_predator_v1.PreyPredatorScenario(3), prey_predator_v1.PreyPredatorScenario(6)
    assert (tag3.num_prey, tag3.num_obstacles, tag6.num_prey, tag6.num_obstacles) == (1, 2, 2, 3)
    assert tag3.world_radius == 1.0 and tag6.world_radius == 1.5


def test_the_random_levels_in_the_readme_are_what_the_code_gives() -> None:
    stated = re.findall(r"^\| (\w[\w ]*? N=\d) \| (-?[\d.]+ ± [\d.]+) \|", FIDELITY, re.M)
    assert len(stated) == 6
    out = random_levels("--episodes", "100")
    measured = re.findall(r"^\| [\w ]+? N=\d \| (-?[\d.]+ ± [\d.]+) \|", out, re.M)
    assert [value for _, value in stated] == measured


def test_the_100_step_push_random_level_in_the_readme_is_what_the_code_gives() -> None:
    stated = re.search(r"random play at that length scores (-[\d,.]+ ± [\d.]+)", FIDELITY)
    assert stated is not None
    out = random_levels("--episodes", "100", "--max-cycles", "100")
    measured = re.search(r"^\| Cooperative Push N=6 \| (-?[\d.]+ ± [\d.]+) \|", out, re.M)
    assert measured is not None
    assert stated.group(1).replace(",", "") == measured.group(1)
