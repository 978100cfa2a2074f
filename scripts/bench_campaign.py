"""Benchmark campaigns: abstract episodes per second, and the physics speed-up from 1 to 2 workers.

Usage::

    python scripts/bench_campaign.py [--scenario scenarios/randomized.toml] [--episodes 4000]
        [--steps 200] [--physics-episodes 4] [--physics-duration 600] [--json FILE]

Abstract: a fresh process per measurement (``hri-sim``-like cold start: build the game,
synthesize, then play), for the synthesized and the naive controller, with 1 and 2 workers;
the rate counts the whole campaign wall time. Physics: the same campaign with 1 and 2
workers (skipped while ``hri_sim.loop.episode.run_episode`` does not exist). Warm: in this
process, one cached game per controller, 200 warm-up episodes, then the best of 3 batches of
300 episodes (the figure a test used to time: about 1000/s for the synthesized controller
on one quiet core); the naive controller's rate in the same run is the baseline.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_CHILD = """
import json, sys, time
from hri_sim.loop.campaign import run_campaign
args = json.loads(sys.argv[1])
t0 = time.perf_counter()
s, _ = run_campaign(args["scenario"], args["episodes"], seed=args["seed"], workers=args["workers"],
                    abstract=args["abstract"], controller=args["controller"],
                    duration=args["duration"])
d = s.to_dict()
d["process_seconds"] = time.perf_counter() - t0
print(json.dumps({k: d[k] for k in ("episodes", "wall_seconds", "episodes_per_second",
                                    "guarantee_violations", "assumption_violations",
                                    "spec_steps", "process_seconds")}))
"""


def _measure(**kw: object) -> dict:
    """Runs one campaign in a fresh interpreter and returns its timing record."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(kw)], check=True,
                         capture_output=True, text=True, cwd=ROOT, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _warm_rates(steps: int, batch: int = 300, rounds: int = 3) -> dict[str, float]:
    """In-process episodes per second of the synthesized and the naive controller, warm caches."""
    sys.path.insert(0, str(ROOT))
    from hri_sim.game.abstract import AbstractGame, run_abstract_episode, synthesized_controller
    from hri_sim.game.generate import generate
    from hri_sim.game.naive import NaiveController
    from hri_sim.game.params import WorkCellParams

    spec = generate(WorkCellParams(initial_backlog=(9, 26)))
    games = {"synthesized": AbstractGame(spec, synthesized_controller(spec)[0], response_bound=38),
             "naive": AbstractGame(spec, NaiveController.for_spec(spec))}
    for game in games.values():
        for s in range(200):
            run_abstract_episode(game, seed=s, steps=steps)
    best = dict.fromkeys(games, float("inf"))
    for r in range(rounds):  # rotated: neither controller always runs first
        for name in (list(games) if r % 2 == 0 else list(games)[::-1]):
            t0 = time.perf_counter()
            for s in range(batch):
                run_abstract_episode(games[name], seed=10_000 + s, steps=steps)
            best[name] = min(best[name], time.perf_counter() - t0)
    return {name: batch / t for name, t in best.items()}


def _physics_available() -> bool:
    sys.path.insert(0, str(ROOT))
    from hri_sim.testing import physics_available

    return physics_available()


def main() -> int:
    """Runs the benchmarks and prints a table (and JSON with --json)."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="scenarios/randomized.toml")
    p.add_argument("--episodes", type=int, default=4000)
    p.add_argument("--steps", type=int, default=200, help="abstract spec steps per episode")
    p.add_argument("--physics-episodes", type=int, default=4)
    p.add_argument("--physics-duration", type=float, default=600.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", type=Path, default=None)
    a = p.parse_args()
    t_d = 10.0
    rows: list[dict] = []
    warm = _warm_rates(a.steps)
    print(f"warm, in process ({a.steps} steps): synthesized {warm['synthesized']:.0f} episodes/s, "
          f"naive {warm['naive']:.0f} episodes/s, ratio {warm['synthesized'] / warm['naive']:.2f}")
    for controller in ("synthesized", "naive"):
        for workers in (1, 2):
            r = _measure(scenario=a.scenario, episodes=a.episodes, seed=a.seed, workers=workers,
                         abstract=True, controller=controller, duration=a.steps * t_d)
            rows.append({"mode": "abstract", "controller": controller, "workers": workers, **r})
    if _physics_available():
        for workers in (1, 2):
            r = _measure(scenario=a.scenario, episodes=a.physics_episodes, seed=a.seed,
                         workers=workers, abstract=False, controller="synthesized",
                         duration=a.physics_duration)
            rows.append({"mode": "physics", "controller": "synthesized", "workers": workers, **r})
    print(f"{'mode':9} {'controller':12} {'workers':>7} {'episodes':>8} {'wall s':>8} "
          f"{'episodes/s':>11} {'with setup s':>12} {'guar.viol':>9}")
    for r in rows:
        print(f"{r['mode']:9} {r['controller']:12} {r['workers']:>7} {r['episodes']:>8} "
              f"{r['wall_seconds']:>8.2f} {r['episodes_per_second']:>11.1f} "
              f"{r['process_seconds']:>12.2f} {r['guarantee_violations']:>9}")
    print("(wall s: the campaign itself; with setup s: plus loading the scenario and "
          "synthesizing the strategy)")
    phys = [r for r in rows if r["mode"] == "physics"]
    result: dict = {"rows": rows, "abstract_steps": a.steps, "warm_episodes_per_second": warm}
    if len(phys) == 2:
        result["physics_speedup_1_to_2"] = phys[0]["wall_seconds"] / phys[1]["wall_seconds"]
        print(f"physics speed-up 1 -> 2 workers: {result['physics_speedup_1_to_2']:.2f}x")
    else:
        print("physics: skipped (hri_sim.loop.episode.run_episode not available)")
    if a.json is not None:
        a.json.write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
