"""GFootball adapter: steps/s of the engine and of the adapter, and ColorDetector on its image.

    .venv-football/bin/python benchmarks/gfootball_adapter.py [--steps 2000]

Random actions. Per scenario and team size: unrendered engine steps/s
(``gfootball.env.football_env.FootballEnv``, no image), the adapter's steps/s at the default
``scale=3`` (engine + SMM image + ground truth), and over the adapter's frames the recall of
``ColorDetector(palette, connectivity=4)`` (tolerance 0): a visible object counts as found when a
detection of its role lies exactly at its pixel centre; its milliseconds per frame; the largest
per-step move of any object's pixel centre and its 99.9th percentile over object-steps (for
the tracker's distance gate), in live play: an episode's last frame is left out, where the
engine has already moved the players for the set piece that ends the episode.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import football
from wrappers import ColorDetector

CASES = (
    ("academy_3_vs_1_with_keeper", 3),
    ("academy_pass_and_shoot_with_keeper", 2),
    ("11_vs_11_stochastic", 5),
)


def engine_steps_per_s(scenario: str, n: int, steps: int) -> float:
    from gfootball.env import config, football_env

    env = football_env.FootballEnv(
        config.Config({"level": scenario, "players": [f"agent:left_players={n}"]})
    )
    rng = np.random.default_rng(0)
    env.reset()
    start = time.perf_counter()
    for _ in range(steps):
        _, _, done, _ = env.step(rng.integers(19, size=n).tolist())
        if done:
            env.reset()
    return steps / (time.perf_counter() - start)


def adapter_and_detector(scenario: str, n: int, steps: int) -> dict[str, float]:
    env = football.parallel_env(scenario, n)
    detector = ColorDetector(env.unwrapped.palette, connectivity=4)
    rng = np.random.default_rng(0)
    found = {"left": [0, 0], "right": [0, 0], "ball": [0, 0]}
    detect_s = step_s = 0.0
    moves: list[np.ndarray] = []
    episode = 0
    obs, infos = env.reset(seed=episode)
    before = infos["player_0"]["objects"]["xy"]
    for _ in range(steps):
        image, objects = obs["player_0"], infos["player_0"]["objects"]
        start = time.perf_counter()
        det = detector(image)
        detect_s += time.perf_counter() - start
        names = np.array(det.role_names)[det.roles]
        for xy, role, shown in zip(objects["xy"], objects["role"], objects["visible"], strict=True):
            if not shown:
                continue
            kind = "left" if role.startswith("player_") else role
            hits = det.xy[names == role]
            found[kind][1] += 1
            found[kind][0] += bool(len(hits)) and bool(np.abs(hits - xy).sum(axis=1).min() == 0)
        if env.agents:  # not an episode's last frame (the engine's set-piece repositioning)
            moves.append(np.linalg.norm(objects["xy"] - before, axis=1))
        start = time.perf_counter()
        before = objects["xy"]
        if not env.agents:
            episode += 1
            obs, infos = env.reset(seed=episode)
            before = infos["player_0"]["objects"]["xy"]
        else:
            obs, _, _, _, infos = env.step({a: int(rng.integers(19)) for a in env.agents})
        step_s += time.perf_counter() - start
    out = {f"recall_{k}": v[0] / max(v[1], 1) for k, v in found.items()}
    out |= {f"n_{k}": v[1] for k, v in found.items()}
    out |= {
        "steps_per_s": steps / step_s,
        "detect_ms": 1000 * detect_s / steps,
        "fastest_px": float(np.concatenate(moves).max()),
        "p999_px": float(np.quantile(np.concatenate(moves), 0.999)),
    }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args()
    for scenario, n in CASES:
        engine = engine_steps_per_s(scenario, n, args.steps)
        row = adapter_and_detector(scenario, n, args.steps)
        print(
            f"{scenario} N={n}: engine {engine:.0f} steps/s, adapter {row['steps_per_s']:.0f} "
            f"steps/s; ColorDetector {row['detect_ms']:.2f} ms/frame, recall left "
            f"{row['recall_left']:.4f} ({row['n_left']}), right {row['recall_right']:.4f} "
            f"({row['n_right']}), ball {row['recall_ball']:.4f} ({row['n_ball']}); fastest move "
            f"{row['fastest_px']:.1f} px/step (99.9th percentile {row['p999_px']:.1f})",
            flush=True,
        )


if __name__ == "__main__":
    main()
