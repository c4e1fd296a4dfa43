"""Each task's card (its module docstring) is what ``help()`` shows, and it matches the code."""

from __future__ import annotations

import ast
import inspect
import pydoc
import re
from pathlib import Path

import pytest
from vmpe_testing import MODULES

from vmpe.parallel_env import SHARED_CARD, VmpeParallelEnv

ROW = re.compile(r"^\| `(\w+)` \| ([^|]+) \|", re.MULTILINE)


@pytest.mark.parametrize("task", MODULES)
def test_help_of_raw_env_parallel_env_and_env_shows_the_card(task: str) -> None:
    mod = MODULES[task]
    title = mod.__doc__.splitlines()[0]
    assert title.startswith("Visual ")
    for obj in (mod.raw_env, mod.parallel_env, mod.env):
        assert title in obj.__doc__, obj
        assert title in pydoc.render_doc(obj, renderer=pydoc.plaintext), obj
        assert SHARED_CARD in obj.__doc__, obj


@pytest.mark.parametrize("task", MODULES)
def test_the_cards_arguments_are_the_constructors_with_their_defaults(task: str) -> None:
    parallel_env = MODULES[task].parallel_env
    documented = {
        name: ast.literal_eval(d.strip().strip("`"))
        for name, d in ROW.findall(parallel_env.__doc__)
    }
    defaults = {
        name: p.default
        for cls_init in (VmpeParallelEnv.__init__, parallel_env.scenario_cls.__init__)
        for name, p in inspect.signature(cls_init).parameters.items()
        if p.default is not inspect.Parameter.empty
    }
    assert documented == defaults


def test_the_shared_text_is_written_once() -> None:
    for mod in MODULES.values():
        source = Path(mod.__file__).read_text()
        assert "Drawn radii" not in source
        assert "Ground truth for evaluation" not in source
        assert "| `max_cycles` |" not in source
        assert mod.__doc__.count("Drawn radii") == 1
