"""Smoke runs of the benchmark and experiment scripts at tiny budgets: they must keep working
and print what they measure (no timing is asserted)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run_script(path: str, *args: str) -> str:
    """The stdout of ``python ROOT/path args...`` (which must exit 0)."""
    return subprocess.run(
        [sys.executable, str(ROOT / path), *args],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
        cwd=ROOT,
    ).stdout


def table_rows(out: str) -> list[list[str]]:
    """The cells of the Markdown table rows printed in ``out``, header and rule left out."""
    rows = [[c.strip() for c in line.split("|")[1:-1]] for line in out.splitlines()]
    return [r for r in rows if r and not set(r[0]) <= set("-:")][1:]


def test_throughput_benchmark_quick_run_prints_its_table() -> None:
    out = run_script("benchmarks/throughput.py", "--quick")
    assert "| vmpe vector env navigation N=3, num_envs=256, pixels |" in out
    assert "mpe2 simple_spread_v4 N=3: step only (vectors)" in out
    assert "peak resident memory" in out


def test_tracklet_benchmark_prints_its_figures() -> None:
    out = run_script("benchmarks/tracklets.py", "--repeats", "1", "--frames", "20", "--steps", "30")
    assert "us/frame: detect" in out and "total" in out
    assert out.count("steps/s: raw") == 3


def test_wrapped_ab_runs_each_checkout_in_its_own_process() -> None:
    rows = table_rows(
        run_script("benchmarks/wrapped_ab.py", str(ROOT), "--rounds", "1", "--windows", "1")
    )
    assert [r[:2] for r in rows] == [["1", str(ROOT)]]
    wrapped, plain = (float(cell.split("/")[1]) for cell in rows[0][2:])
    assert wrapped > plain > 0  # the wrapper adds work to the same env's step


def test_dropout_tracking_benchmark_measures_what_dropping_costs() -> None:
    rows = table_rows(run_script("benchmarks/dropout_tracking.py", "--episodes", "4"))
    assert [r[0] for r in rows] == ["0%", "10%", "20%", "40%"]
    seen = [float(r[1].rstrip("%")) for r in rows]
    agent_error = [float(r[2].split("/")[0]) for r in rows]
    landmark_error = [float(r[3].split("/")[0]) for r in rows]
    assert seen[0] > 95.0 and 50.0 < seen[3] < 75.0, rows
    assert agent_error[3] > agent_error[0], rows  # stale agent tracks lag behind
    assert abs(landmark_error[3] - landmark_error[0]) < 0.1, rows  # static: kept exactly


def test_a_scripted_pusher_beats_random_on_push() -> None:
    """Push is solvable: the scripted pusher moves the ball and beats random actions, from the
    true positions and from each agent's tracklet observation alike."""
    rows = {
        r[0]: r[1:]
        for r in table_rows(run_script("scripts/push_scripted_policy.py", "--episodes", "20"))
    }
    assert list(rows) == ["scripted", "tracklets", "random"], rows
    random = float(rows["random"][0].split(" ± ")[0])
    for policy in ("scripted", "tracklets"):  # true positions, and read from the tracklets
        score = float(rows[policy][0].split(" ± ")[0])
        start, end = (float(v) for v in rows[policy][1].split(" -> "))
        assert score > random + 5.0, rows
        assert end < start - 0.2, rows  # the ball gets closer to the target


def test_at_six_agents_the_tracklet_pusher_needs_every_object_in_its_graph() -> None:
    """Push N = 6 has 8 objects: an agent's graph of itself and its K = 6 nearest leaves the
    target out once the team gathers at the ball, and the tracklet pusher stalls; at K = 7 it
    pushes (100 episodes: -681.2 and -412.0 against random's -704.8)."""
    scores = {}
    for k in ("6", "7"):
        out = run_script(
            "scripts/push_scripted_policy.py", "--episodes", "10", "--agents", "6", "--k", k
        )
        assert out.splitlines()[0].endswith(f"k {k}"), out
        rows = {r[0]: r[1:] for r in table_rows(out)}
        scores[k] = float(rows["tracklets"][0].split(" ± ")[0])
        random = float(rows["random"][0].split(" ± ")[0])
    assert scores["7"] > scores["6"] + 100.0 and scores["7"] > random + 100.0, (scores, random)


def test_the_scripted_pusher_reads_past_blanked_frames() -> None:
    """With detections dropped and blanked (Table II's ``--unseen blank``), the tracklet pusher
    reads each object from the newest frame that shows it and still pushes the ball; reading
    the latest frame alone, it barely does (10 episodes: about -290 and -354 against -373)."""
    args = ("--episodes", "10", "--drop-rate", "0.4", "--unseen", "blank")
    gains = []
    for extra in ((), ("--latest-frame-only",)):
        out = run_script("scripts/push_scripted_policy.py", *args, *extra)
        assert "drop rate 0.4, unseen blank" in out.splitlines()[0], out
        rows = {r[0]: r[1:] for r in table_rows(out)}
        random = float(rows["random"][0].split(" ± ")[0])
        score = float(rows["tracklets"][0].split(" ± ")[0])
        start, end = (float(v) for v in rows["tracklets"][1].split(" -> "))
        gains.append((score - random, start - end))
    (history_gain, history_moved), (latest_gain, latest_moved) = gains
    assert history_gain > 40.0 and history_moved > 0.4, gains
    assert latest_gain < history_gain - 20.0 and latest_moved < history_moved, gains


def test_entity_speed_benchmark_prints_every_task() -> None:
    rows = table_rows(run_script("benchmarks/entity_speed.py", "--episodes", "2"))
    assert [r[0] for r in rows] == [
        "cooperative_navigation_v1",
        "prey_predator_v1",
        "cooperative_push_v1",
    ]
    speeds = [float(cell.removesuffix(" px")) for r in rows for cell in r[1:]]
    assert all(0.0 < v < 16.0 for v in speeds), rows  # under the tracker's default gate


def test_training_benchmark_prints_its_table() -> None:
    rows = table_rows(
        run_script(
            "benchmarks/training.py",
            "--repeats",
            "1",
            "--agent-steps",
            "600",
            "--reprs",
            "state+mlp",
            "--no-peers",
        )
    )
    assert [r[0] for r in rows] == ["State+MLP N=3"]
    assert float(rows[0][1].replace(",", "")) > 0 and float(rows[0][2]) > 0  # rate, RSS


def test_training_benchmark_with_jobs_sums_the_runs_trained_at_once() -> None:
    """``--jobs 2`` measures what ``reproduce --jobs 2`` runs: two runs at once."""
    out = run_script(
        "benchmarks/training.py",
        *("--repeats", "1", "--agent-steps", "600", "--reprs", "state+mlp"),
        *("--no-peers", "--jobs", "2"),
    )
    rows = table_rows(out)
    assert [r[0] for r in rows] == ["State+MLP N=3 jobs=2"] and "2 runs at once, summed" in out
    assert float(rows[0][1].replace(",", "")) > 0 and float(rows[0][2]) > 0  # rate, RSS


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["--reprs", "pixels"], ["invalid choice: 'pixels'", "'pixels+cnn'"]),
        (["--jobs", "0"], ["--jobs must be >= 1, got 0"]),
    ],
)
def test_training_benchmark_says_what_is_allowed_on_a_bad_option(
    argv: list[str], says: list[str]
) -> None:
    bad = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks/training.py"), *argv],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    assert bad.returncode == 2
    assert all(text in bad.stderr for text in says), bad.stderr


def test_gcn_update_benchmark_prints_both_comparisons() -> None:
    out = run_script("benchmarks/gcn_update.py", "--batch", "32", "--repeats", "1")
    assert "baselines TrackletGCN:" in out and "multi-tensor:" in out
    assert out.count("x)") == 2  # the two ratios


def test_random_levels_print_every_column_beside_the_paper() -> None:
    rows = table_rows(run_script("scripts/random_levels.py", "--episodes", "4"))
    assert [r[0] for r in rows] == [
        "Cooperative Navigation N=3",
        "Cooperative Navigation N=6",
        "Prey and Predator N=3",
        "Prey and Predator N=6",
        "Cooperative Push N=3",
        "Cooperative Push N=6",
    ]
    assert rows[4][2] == "-349.5 / -352.9 / -345.4 / -217.6"
    assert all(float(r[1].split(" ± ")[0]) < 0 for r in rows if "Prey" not in r[0])


def test_random_levels_at_another_episode_length() -> None:
    """``--max-cycles 100``: the same episodes, run on past the task's own end, so push (whose
    every step costs) loses more; the header says the length."""
    short = table_rows(run_script("scripts/random_levels.py", "--episodes", "4"))
    out = run_script("scripts/random_levels.py", "--episodes", "4", "--max-cycles", "100")
    assert "random policy (vmpe, 100-step episodes)" in out.splitlines()[0]
    long = table_rows(out)
    for row in (4, 5):  # push N = 3 and N = 6: 50-step episodes by default
        assert float(long[row][1].split(" ± ")[0]) < float(short[row][1].split(" ± ")[0])


def test_training_ab_benchmark_prints_every_run() -> None:
    out = run_script(
        "benchmarks/training_ab.py",
        str(ROOT),
        str(ROOT),
        "--rounds",
        "1",
        "--agent-steps",
        "600",
        "--pair",
        "state+mlp",
    )
    rows = table_rows(out)
    assert [r[0] for r in rows] == ["1", "median"]
    rate, cpu = rows[0][1].split(" / ")
    assert float(rate.replace(",", "")) > 0 and float(cpu) > 0
    assert rows[1][2].endswith("x)")  # the second checkout against the first


def test_update_cost_benchmark_prints_a_row_per_chosen_baseline() -> None:
    out = run_script(
        "benchmarks/update_cost.py", "--repeats", "1", "--baselines", "State+MLP", "Tracklets+GCN"
    )
    rows = table_rows(out)
    assert [r[0] for r in rows] == ["Tracklets+GCN", "State+MLP"], out
    for _, threads, seconds, per_1000, rate, hours, gflop, product_rate, floor in rows:
        assert threads == "1"  # baselines.train's default for the MLP and GCN
        per_step = float(seconds) / 2400  # 32 arenas x 3 agents x 25 steps
        assert float(per_1000.replace(",", "")) == pytest.approx(per_step * 1e6, rel=0.05)
        assert float(rate.replace(",", "")) == pytest.approx(1 / per_step, rel=0.05)
        assert float(hours) == pytest.approx(per_step * 18e6 / 3600, rel=0.05, abs=0.06)
        assert float(gflop) > 0.1
        floor_ms = float(floor.replace(",", ""))
        assert floor_ms == pytest.approx(float(gflop) / float(product_rate) * 1e3, rel=0.05, abs=1)
        # The products cannot beat a plain product's rate, so their time is under the update's.
        assert floor_ms < float(per_1000.replace(",", ""))


def test_push_imitation_prints_each_network_beside_the_pusher_and_random() -> None:
    out = run_script(
        "scripts/push_imitation.py", "--episodes", "4", "--epochs", "1", "--test-episodes", "2"
    )
    rows = {r[0]: r[1:] for r in table_rows(out)}
    assert list(rows) == [
        "scripted pusher",
        "Tracklets+GCN imitation",
        "Tracklets+MLP imitation",
        "State+MLP imitation",
        "random",
    ], out
    for name in ("Tracklets+GCN imitation", "Tracklets+MLP imitation", "State+MLP imitation"):
        assert all(0.0 <= float(v) <= 1.0 for v in rows[name][:2]), out


def test_push_imitation_builds_its_tracklet_graphs_with_the_k_given() -> None:
    out = run_script(
        "scripts/push_imitation.py",
        *("--agents", "6", "--k", "7", "--episodes", "2", "--epochs", "1", "--test-episodes", "1"),
    )
    assert "cooperative_push_v1 N=6, k=7:" in out, out
    assert len(table_rows(out)) == 5, out
