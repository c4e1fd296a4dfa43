"""``baselines.report``'s table cells, Table III layout and GFootball checks, on made-up records."""

from __future__ import annotations

from typing import Any

from baselines.paper import TABLE3, TABLE3_COLUMNS
from baselines.report import football_claims, table3


def record(baseline: str, seed: int, best: float, last_ten: float) -> dict[str, Any]:
    return {
        "baseline": baseline,
        "task": "football_3v1",
        "agents": 3,
        "seed": seed,
        "drop_rate": 0.0,
        "final_metric": best,
        "final_metric_last_ten": last_ten,
        "final_metric_deterministic": best - 0.1,
    }


RECORDS = [
    *(record("Tracklets+GCN", s, b, b - 0.2) for s, b in enumerate((0.8, 0.9, 1.0))),
    *(record("None+CNN", s, b, b - 0.05) for s, b in enumerate((0.1, 0.2, 0.3))),
]
RANDOM = {("football_3v1", 3): (0.05, 0.01), ("football_pass_shoot", 2): (0.0, 0.0)}


def test_table3_puts_ours_beside_the_papers_six_columns() -> None:
    lines = table3(RECORDS, RANDOM).splitlines()
    assert len(TABLE3_COLUMNS) == 6 and "3 vs 1 with keeper N=3: ours / paper" in lines[0]
    cnn, gcn, random = lines[2:]  # the paper's row order
    assert gcn.startswith("| Tracklets | GCN |") and "**0.90 ± 0.08** / 0.98 ± 0.07" in gcn
    assert cnn.startswith("| None | CNN |") and "**0.20 ± 0.08** / 0.05 ± 0.07" in cnn
    assert "— / 0.94 ± 0.02" in gcn  # pass and shoot: not run, the paper's number shown
    assert random.startswith("| Random policy | — |") and "0.05 ± 0.01 / —" in random
    assert "**0.70 ± 0.08**" in table3(RECORDS, metric="final_metric_last_ten")
    assert set(TABLE3) == {"None+CNN", "Tracklets+GCN"}


def test_football_claims_compare_gcn_cnn_and_random_with_the_numbers() -> None:
    claims = football_claims(RECORDS, RANDOM)
    assert claims[0].startswith(
        "- 3 vs 1 with keeper N=3: GCN beats None+CNN by more than the seed spread (best "
        "evaluation): holds (GCN 0.90 ± 0.08, CNN 0.20 ± 0.08)"
    )
    assert "Tracklets+GCN beats the random policy by more than the seed spread" in claims[1]
    assert claims[1].endswith(": yes (0.70 ± 0.08 vs 0.05 ± 0.01)")
    assert claims[2].endswith(": yes (0.15 ± 0.08 vs 0.05 ± 0.01)")
    weak = [r | {"final_metric_last_ten": 0.06} for r in RECORDS if r["baseline"] == "None+CNN"]
    assert football_claims(weak, RANDOM)[0].endswith(": no (0.06 ± 0.00 vs 0.05 ± 0.01)")


def test_a_check_on_one_seed_says_that_no_spread_backs_it() -> None:
    one_seed = [r for r in RECORDS if r["seed"] == 0]
    claims = football_claims(one_seed, RANDOM)
    assert claims[0].endswith("(GCN 0.80 ± 0.00, CNN 0.10 ± 0.00; 1 seed only: no spread yet)")
    assert all(c.endswith("; 1 seed only: no spread yet)") for c in claims), claims
    assert not any("seed only" in c for c in football_claims(RECORDS, RANDOM))


def test_a_cell_of_one_seed_shows_its_value_without_a_spread() -> None:
    one_seed = [r for r in RECORDS if r["seed"] == 0]
    gcn = table3(one_seed).splitlines()[3]
    assert "**0.80 (1 seed)** / 0.98 ± 0.07" in gcn and "± 0.00" not in gcn.split(" / ")[0]
    assert "**0.90 ± 0.08**" in table3(RECORDS)
