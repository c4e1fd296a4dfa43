"""A study lives in its records: a fresh directory holding only each run's results.json and
evaluations.csv (and the random policy's record) resumes without training and rebuilds the
report byte for byte; so do the studies committed under docs/results."""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import pytest
from baselines_testing import REPO

from baselines.reproduce import reproduce
from baselines.tiers import TIERS

RECORD_FILES = ("results.json", "evaluations.csv")
REPORT_FILES = ("results.md", "summary.json", "curves.png")


def copy_records(src: Path, dst: Path) -> None:
    """Only what a study commits: each run's record and the random policy's."""
    for path in src.rglob("*"):
        if path.name in RECORD_FILES or path.name == "random_policy.json":
            target = dst / path.relative_to(src)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, target)


def test_records_alone_resume_a_study_and_rebuild_its_report(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    tier = TIERS["smoke"]
    first, fresh = tmp_path / "machine_a", tmp_path / "machine_b"
    first.mkdir()
    monkeypatch.chdir(first)
    reproduce(tier, Path("study"), jobs=1, log=io.StringIO())
    copy_records(first / "study", fresh / "study")
    assert not list((fresh / "study").rglob("model.zip")), "no checkpoints travel"
    monkeypatch.chdir(fresh)
    log = io.StringIO()
    reproduce(tier, Path("study"), jobs=1, log=log, report_only=True)
    assert "8 finished, 0 to train" in log.getvalue()
    for name in REPORT_FILES:
        before = (first / "study" / name).read_bytes()
        assert (fresh / "study" / name).read_bytes() == before, name
    log = io.StringIO()
    reproduce(tier, Path("study"), jobs=1, log=log)  # resuming trains nothing either
    assert "8 finished, 0 to train" in log.getvalue()


def test_a_missing_record_is_trained_on_resume(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    tier = TIERS["smoke"]
    monkeypatch.chdir(tmp_path)
    reproduce(tier, Path("study"), jobs=1, log=io.StringIO(), only=("State+MLP",))
    (record,) = Path("study").rglob("results.json")
    assert "state_mlp" in str(record)
    log = io.StringIO()
    reproduce(tier, Path("study"), jobs=1, log=log, report_only=True)
    assert "8 runs, 1 finished, 0 to train" in log.getvalue()
    text = Path("study/results.md").read_text()
    assert "runs finished: 1 of 8" in text


COMMITTED = sorted(p.parent for p in (REPO / "docs" / "results").glob("*/random_policy.json"))


@pytest.mark.parametrize("study", COMMITTED, ids=[p.name for p in COMMITTED])
def test_committed_studies_rebuild_from_their_records(
    study: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    name = study.name
    copy_records(study, tmp_path / "docs" / "results" / name)
    monkeypatch.chdir(tmp_path)
    reproduce(TIERS[name], Path("docs/results") / name, jobs=1, log=io.StringIO(), report_only=True)
    for file in ("results.md", "summary.json"):
        rebuilt = (tmp_path / "docs" / "results" / name / file).read_bytes()
        assert rebuilt == (study / file).read_bytes(), f"{name}/{file}"


def test_the_paper_study_is_committed() -> None:
    assert REPO / "docs" / "results" / "paper" in COMMITTED


def table_block(markdown: str, heading: str) -> str:
    """The Markdown table right under ``heading`` in ``markdown``."""
    after = markdown.split(heading, 1)[1]
    lines = [line for line in after.strip().splitlines()]
    table = []
    for line in lines:
        if not line.startswith("|"):
            break
        table.append(line)
    return "\n".join(table)


def test_the_readme_shows_the_paper_studys_table_as_rebuilt() -> None:
    results = (REPO / "docs" / "results" / "paper" / "results.md").read_text()
    table = table_block(results, "## Table I layout: final metric, ours / paper")
    assert table.count("\n") >= 6
    assert table in (REPO / "README.md").read_text(), (
        "README's Results table differs from docs/results/paper/results.md: copy it over"
    )


@pytest.mark.parametrize(
    "heading",
    [
        "## Table II layout: Tracklets+GCN vs detection drop rate, ours / paper",
        "## Table II layout, unseen frames blank: Tracklets+GCN vs drop rate, ours / paper",
    ],
)
def test_the_readme_shows_the_paper_studys_table_ii_as_rebuilt(heading: str) -> None:
    results = (REPO / "docs" / "results" / "paper" / "results.md").read_text()
    table = table_block(results, heading)
    assert table.count("\n") == 4, f"no three-row table under {heading!r} in results.md"
    assert table in (REPO / "README.md").read_text(), (
        f"README's copy of results.md's {heading!r} table differs: copy it over"
    )


def test_the_readme_shows_the_football_studys_table_as_rebuilt() -> None:
    results = (REPO / "docs" / "results" / "football" / "results.md").read_text()
    heading = "## Table III layout: the best evaluation's score difference, ours / paper"
    table = table_block(results, heading)
    assert table.count("\n") >= 3
    assert table in (REPO / "README.md").read_text(), (
        "README's GFootball table differs from docs/results/football/results.md: copy it over"
    )
