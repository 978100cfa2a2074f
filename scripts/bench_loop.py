"""Closed-loop benchmark: a scenario's wall time without recording, and the loop's physics
throughput as a ratio to bare ``mj_step`` on the same model, measured in the same run.

Usage::

    python scripts/bench_loop.py [--scenario scenarios/paper_bl40_break.toml] [--duration S]
        [--seed 0] [--physics-dt DT] [--bare-seconds 60] [--json]

Targets (issue 6): 30 simulated minutes in at most 30 s of wall time (60x real time), and the
closed loop at least 0.8 of bare ``mj_step`` throughput. The bare figure steps the freshly
reset cell (robot at home) in batches of the control tick's substeps, once before and once
after the episode; the better of the two is used. Both are also given per second of this
process's CPU time, which other processes on a shared machine disturb less than wall time.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


class _Clock:
    """Observer timing the loop alone (from ``on_start`` to ``on_end``), wall and CPU."""

    def on_start(self, world: object) -> None:
        self.wall0, self.cpu0 = time.perf_counter(), time.process_time()

    def on_end(self, summary: object) -> None:
        self.wall = time.perf_counter() - self.wall0
        self.cpu = time.process_time() - self.cpu0


def bare_steps_per_second(scenario: object, seconds: float) -> tuple[float, float]:
    """Bare ``mujoco.mj_step`` (with ``nstep``) throughput of the scenario's cell.

    Returns:
        Steps per second of wall time and of this process's CPU time.
    """
    from hri_sim.cell.world import World

    timing = scenario.timing  # type: ignore[attr-defined]
    world = World(scenario.cell, timestep=timing.physics_dt)  # type: ignore[attr-defined]
    n = timing.substeps
    batches = max(1, round(seconds / timing.control_dt))
    world.step(n)  # warm-up
    import mujoco

    model, data = world.model, world.data
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(batches):  # bare mj_step: not even the robot's command layer
        mujoco.mj_step(model, data, nstep=n)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    world.close()
    return batches * n / wall, batches * n / max(cpu, 1e-9)


@dataclasses.dataclass
class LoopRun:
    """One measured closed-loop episode with bare ``mj_step`` before and after it."""

    scenario: object
    summary: object
    clock: _Clock
    bare_before: tuple[float, float]
    bare_after: tuple[float, float]

    @property
    def bare(self) -> float:
        """Bare steps per wall second (the better of before and after)."""
        return max(self.bare_before[0], self.bare_after[0])

    @property
    def bare_cpu(self) -> float:
        """Bare steps per CPU second (the better of before and after)."""
        return max(self.bare_before[1], self.bare_after[1])

    @property
    def loop(self) -> float:
        """The loop's physics steps per wall second."""
        return self.summary.physics_steps / self.clock.wall  # type: ignore[attr-defined]

    @property
    def loop_cpu(self) -> float:
        """The loop's physics steps per CPU second."""
        return self.summary.physics_steps / self.clock.cpu  # type: ignore[attr-defined]

    def ratios(self) -> dict[str, object]:
        """The figures both loop benchmarks print."""
        return {
            "loop_steps_per_second": round(self.loop),
            "bare_steps_per_second": round(self.bare),
            "bare_before_after": [round(self.bare_before[0]), round(self.bare_after[0])],
            "ratio_to_bare": round(self.loop / self.bare, 3),
            "ratio_to_bare_cpu": round(self.loop_cpu / self.bare_cpu, 3),
        }


def measure_loop(prog: str, path: str, *, seed: int, duration: float | None,
                 bare_seconds: float, physics_dt: float | None = None) -> LoopRun | None:
    """Loads a scenario, runs it once (bare stepping before and after); None on a bad file."""
    from hri_sim.loop.episode import run_episode
    from hri_sim.loop.scenario import ScenarioError, load

    try:
        scenario = load(path)
    except ScenarioError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return None
    if physics_dt is not None:
        timing = dataclasses.replace(scenario.timing, physics_dt=physics_dt)
        scenario = dataclasses.replace(scenario, timing=timing)
    run_episode(scenario, seed=seed, duration=1.0)  # solve the game once (cached)
    before = bare_steps_per_second(scenario, bare_seconds)
    clock = _Clock()
    summary = run_episode(scenario, seed=seed, duration=duration, observers=[clock])
    after = bare_steps_per_second(scenario, bare_seconds)
    return LoopRun(scenario, summary, clock, before, after)


def main(argv: list[str] | None = None) -> int:
    """Runs the benchmark and prints the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper_bl40_break.toml"))
    parser.add_argument("--duration", type=float, default=None, help="simulated seconds")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--physics-dt", type=float, default=None,
                        help="override the scenario's [timing] physics_dt")
    parser.add_argument("--bare-seconds", type=float, default=60.0,
                        help="simulated seconds of each bare measurement")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)

    run = measure_loop("bench_loop", args.scenario, seed=args.seed, duration=args.duration,
                       bare_seconds=args.bare_seconds, physics_dt=args.physics_dt)
    if run is None:
        return 2
    scenario, summary, clock = run.scenario, run.summary, run.clock
    result = {
        "scenario": summary.scenario,
        "physics_dt": scenario.timing.physics_dt,
        "control_dt": scenario.timing.control_dt,
        "sim_seconds": round(summary.sim_seconds, 3),
        "wall_seconds": round(summary.wall_seconds, 3),
        "real_time_factor": round(summary.sim_seconds / summary.wall_seconds, 1),
        "physics_steps": summary.physics_steps,
        "spec_steps": summary.spec_steps,
        **run.ratios(),
        "loop_cpu_seconds": round(clock.cpu, 3),
        "loop_steps_per_cpu_second": round(run.loop_cpu),
        "bare_steps_per_cpu_second": round(run.bare_cpu),
        "deliveries": summary.deliveries,
        "guarantee_violations": len(summary.guarantee_violations),
        "assumption_violations": len(summary.assumption_violations),
    }
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key:24s} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
