"""``wrappers`` is for any visual env: it never imports an env (``vmpe``, the GFootball adapter
``football``, gfootball itself)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "wrappers"
ENVS = ("vmpe", "football", "gfootball", "gfootball_engine")


def test_no_module_of_wrappers_imports_an_env() -> None:
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            offenders += [f"{path.name}: {n}" for n in names if n.split(".")[0] in ENVS]
    assert offenders == []
    assert len(list(PACKAGE.glob("*.py"))) > 5


def test_importing_wrappers_loads_no_env_module() -> None:
    code = (
        "import sys, wrappers, wrappers.drawing, wrappers.mot;"
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {ENVS!r}))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=PACKAGE.parent
    ).stdout.strip()
    assert out == "[]"
