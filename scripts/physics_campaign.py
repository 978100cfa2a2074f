"""Physics campaign of the cell's item flow and robot limits (issue 12), one JSON line per episode.

Runs N randomized physics episodes (faults as in the scenario, off by default) with
``hri_sim.loop.episode.run_episode`` and reports, per episode and in total: teleports (item
pose writes after reset; must be 0), ``joint_limit_ratio`` and ``max_actuator_force_ratio``
(must be <= 1), drop-off tries and failures (P(not S) per first try and per retry), how often
the spec's "at most two tries" assumption held, guarantee violations split by whether an
assumption had broken before, and every broken assumption with its seed and replay command.

    nice -n 10 python scripts/physics_campaign.py scenarios/randomized.toml --episodes 24 \\
        --duration 600 --workers 2 --out campaign.jsonl

``--failure-prob P --disturbances mislocalize,clutter,slip`` override the scenario's
``[dropoff]`` knobs (what a disturbed try meets; the outcome stays physics'), and the totals
give P(not S) per disturbance kind.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any


def _one(args: tuple[str, int, float, float | None, tuple[str, ...] | None]
         ) -> dict[str, Any]:
    import dataclasses

    from hri_sim.loop.episode import run_episode
    from hri_sim.loop.scenario import load

    path, seed, duration, failure_prob, disturbances = args
    scenario = load(path)
    dropoff = scenario.dropoff
    if failure_prob is not None:
        dropoff = dataclasses.replace(dropoff, failure_prob=failure_prob)
    if disturbances:
        dropoff = dataclasses.replace(dropoff, disturbances=disturbances)
    scenario = dataclasses.replace(scenario, dropoff=dropoff)
    t0 = time.perf_counter()
    s = run_episode(scenario, seed=seed, duration=duration)
    first = [r for r in s.trace if r["inputs"]["tries"] == 1]
    second = [r for r in s.trace if r["inputs"]["tries"] == 2]
    first_fail = sum(1 for r in first if not r["inputs"]["S"])
    second_fail = sum(1 for r in second if not r["inputs"]["S"])
    by_kind: dict[str, list[int]] = {}  # kind -> [disturbed tries, of them failed]
    for d in s.dropoff_disturbances:
        judged = next((r for r in s.trace if r["time"] > d["time"] and r["inputs"]["tries"]),
                      None)
        if judged is not None:
            n = by_kind.setdefault(d["kind"], [0, 0])
            n[0] += 1
            n[1] += 0 if judged["inputs"]["S"] else 1
    g_before = [v for v in s.guarantee_violations if not v.get("after_assumption_violation")]
    return {
        "seed": seed, "wall_seconds": round(time.perf_counter() - t0, 1),
        "sim_seconds": s.sim_seconds, "teleports": s.teleports, "items": s.items,
        "joint_limit_ratio": s.joint_limit_ratio,
        "max_actuator_force_ratio": s.max_actuator_force_ratio,
        "deliveries": s.deliveries, "pickups": s.pickups, "dropoffs": s.dropoffs,
        "first_tries": len(first), "first_failed": first_fail,
        "second_tries": len(second), "second_failed": second_fail,
        "disturbed_tries_by_kind": by_kind,
        "item_drops": list(s.item_drops),
        "guarantee_violations": len(s.guarantee_violations),
        "guarantee_violations_before_any_assumption_broke": len(g_before),
        "assumption_violations": [
            {"time": v["time"], "step": v["step"], "label": v["label"]}
            for v in s.assumption_violations],
        "replay": f"python -m hri_sim run {path} --seed {seed} --duration {duration:g}",
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--episodes", type=int, default=24)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--failure-prob", type=float, default=None,
                    help="override [dropoff] failure_prob (each first try disturbed with it)")
    ap.add_argument("--disturbances", default=None,
                    help="override [dropoff] disturbances, e.g. mislocalize,clutter,slip")
    a = ap.parse_args(argv)
    kinds = tuple(a.disturbances.split(",")) if a.disturbances else None
    from hri_sim.loop.campaign import derive_seeds

    seeds = derive_seeds(a.seed, a.episodes)
    tasks = [(a.scenario, int(s), a.duration, a.failure_prob, kinds) for s in seeds]
    out = a.out.open("w", encoding="utf-8") if a.out else None
    rows = []
    with ProcessPoolExecutor(max_workers=max(1, a.workers)) as pool:
        for row in pool.map(_one, tasks):
            rows.append(row)
            line = json.dumps(row)
            print(line, flush=True)
            if out:
                out.write(line + "\n")
                out.flush()
    tries1 = sum(r["first_tries"] for r in rows)
    fail1 = sum(r["first_failed"] for r in rows)
    tries2 = sum(r["second_tries"] for r in rows)
    fail2 = sum(r["second_failed"] for r in rows)
    total = {
        "episodes": len(rows),
        "teleports": sum(r["teleports"] for r in rows),
        "max_joint_limit_ratio": max(r["joint_limit_ratio"] for r in rows),
        "max_actuator_force_ratio": max(r["max_actuator_force_ratio"] for r in rows),
        "first_tries": tries1, "P(not S | first try)": fail1 / tries1 if tries1 else None,
        "retries": tries2, "P(not S | retry)": fail2 / tries2 if tries2 else None,
        "at_most_two_tries_held": (fail1 - fail2) / fail1 if fail1 else None,
        "guarantee_violations": sum(r["guarantee_violations"] for r in rows),
        "guarantee_violations_before_any_assumption_broke": sum(
            r["guarantee_violations_before_any_assumption_broke"] for r in rows),
        "episodes_with_broken_assumptions": [
            {"seed": r["seed"], "replay": r["replay"], "assumptions": r["assumption_violations"]}
            for r in rows if r["assumption_violations"]],
        "items_on_floor": sum(1 for r in rows for p in r["items"].values() if p == "floor"),
        "item_drops": sum(len(r["item_drops"]) for r in rows),
        "episodes_where_at_most_two_tries_held": sum(
            1 for r in rows if r["second_failed"] == 0) / len(rows) if rows else None,
    }
    kinds_total: dict[str, list[int]] = {}
    for r in rows:
        for k, (n, f) in r["disturbed_tries_by_kind"].items():
            t = kinds_total.setdefault(k, [0, 0])
            t[0] += n
            t[1] += f
    total["P(not S | disturbed try, by disturbance)"] = {
        k: {"tries": n, "failed": f, "P(not S)": f / n if n else None}
        for k, (n, f) in sorted(kinds_total.items())}
    print(json.dumps({"total": total}, indent=1), flush=True)
    if out:
        out.write(json.dumps({"total": total}) + "\n")
        out.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
