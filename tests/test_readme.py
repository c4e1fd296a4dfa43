"""The README's Python examples run as written (training budgets cut: see below)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.DOTALL)
# An example that trains runs here at a tiny budget: this checks the code, not the learning.
BUDGET = re.compile(r"total_timesteps=[0-9_]+")
TEST_BUDGET = "total_timesteps=500"


def test_readme_has_python_examples() -> None:
    assert len(BLOCKS) >= 2


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_example_runs(index: int) -> None:
    code = BUDGET.sub(TEST_BUDGET, BLOCKS[index])
    exec(compile(code, f"README.md python block {index}", "exec"), {})
