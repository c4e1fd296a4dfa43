"""The suite's own rule: a skip without an allowed reason fails the run (tests/conftest.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest_plugins = ["pytester"]

CONFTEST = (Path(__file__).parent / "conftest.py").read_text()


@pytest.mark.parametrize("workers", [None, "2"])
def test_a_skip_for_a_missing_module_fails_the_run(
    pytester: pytest.Pytester, workers: str | None
) -> None:
    pytester.makeconftest(CONFTEST)
    pytester.makepyfile(
        test_missing="""
        import pytest
        gone = pytest.importorskip("a_module_that_was_renamed")

        def test_uses_it():
            assert gone
        """,
        test_fine="def test_passes():\n    assert 1 + 1 == 2\n",
    )
    args = ["-p", "no:cacheprovider"] + (["-n", workers] if workers else [])
    result = pytester.runpytest_subprocess(*args)
    assert result.ret == pytest.ExitCode.TESTS_FAILED
    result.stdout.fnmatch_lines(["*skips without an allowed reason*", "*a_module_that_was*"])


def test_a_skip_with_an_allowed_reason_passes(pytester: pytest.Pytester) -> None:
    pytester.makeconftest(CONFTEST)
    pytester.makepyfile("import pytest\n\ndef test_gpu():\n    pytest.skip('needs a GPU')\n")
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    assert result.ret == pytest.ExitCode.OK
    result.assert_outcomes(skipped=1)
