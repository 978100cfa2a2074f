"""Perception benchmark: the closed loop with head-camera perception as a ratio to bare
``mj_step`` throughput (same run), and what one detector frame costs to render and label.

Usage::

    python scripts/bench_perception.py [--scenario scenarios/paper_bl40_break.toml]
        [--duration S] [--seed 0] [--bare-seconds 60] [--frames 200] [--json]

Target (issue 13): the closed loop with camera-based perception on at least 0.5 of bare
``mj_step`` throughput. The loop renders a segmentation + depth frame for every worker check
(``[timing] head_check_period``, 5 s) and for every spec-step boundary at which the laser cannot
see a corridor cell; the frame cost is measured separately at several sizes (the default is
``[perception] camera_width`` x ``camera_height``, 96 x 72), with the robot at station 0 facing
the counter and a person in cell 1. Bare stepping is measured before and after the episode; the
better of the two is used.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

from bench_loop import measure_loop  # noqa: E402

SIZES = ((64, 48), (96, 72), (160, 120), (320, 240))


def frame_ms(scenario: object, width: int, height: int, frames: int) -> float:
    """Milliseconds per detector frame (render, read back, label, back-project) at a size."""
    import dataclasses

    import numpy as np

    from hri_sim.cell.perception import PerceptionParams, Sensors, WorkerZone
    from hri_sim.cell.propositions import CellBoxes
    from hri_sim.cell.world import World

    layout = scenario.cell  # type: ignore[attr-defined]
    world = World(layout)
    world.robot.set_base_pose(*world.station_xy(0), math.pi)
    world.robot.set_joint_positions({"head_pan_joint": -math.pi + 1e-3})
    people = world.people()
    if people:
        world.set_person_pose(people[0], *world.station_xy(1), 0.0)
    world.forward()
    boxes = CellBoxes.from_stations([world.station_xy(j) for j in range(layout.positions + 1)],
                                    half_width=layout.corridor_half_width)
    params = dataclasses.replace(PerceptionParams(), camera_width=width, camera_height=height)
    sensors = Sensors(world, params, np.random.default_rng(0), boxes=boxes,
                      worker_zone=WorkerZone(layout.worker_xy),
                      figures=(*people, layout.worker))
    sensors.camera_cells()  # warm-up (GL context, buffers)
    t0 = time.perf_counter()
    for _ in range(frames):
        sensors.camera_cells()
    ms = 1e3 * (time.perf_counter() - t0) / frames
    sensors.close()
    world.close()
    return ms


def main(argv: list[str] | None = None) -> int:
    """Runs the benchmark and prints the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper_bl40_break.toml"))
    parser.add_argument("--duration", type=float, default=None, help="simulated seconds")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--bare-seconds", type=float, default=60.0)
    parser.add_argument("--frames", type=int, default=200, help="frames per size")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)

    run = measure_loop("bench_perception", args.scenario, seed=args.seed,
                       duration=args.duration, bare_seconds=args.bare_seconds)
    if run is None:
        return 2
    scenario, summary, clock = run.scenario, run.summary, run.clock
    costs = {f"{w}x{h}": round(frame_ms(scenario, w, h, args.frames), 3) for w, h in SIZES}
    default = f"{scenario.perception.camera_width}x{scenario.perception.camera_height}"
    per_frame = costs.get(default) or frame_ms(scenario, scenario.perception.camera_width,
                                               scenario.perception.camera_height, args.frames)
    result = {
        "scenario": summary.scenario,
        "sim_seconds": round(summary.sim_seconds, 3),
        "wall_seconds": round(clock.wall, 3),
        "physics_steps": summary.physics_steps,
        "camera_frames": summary.camera_frames,
        "frames_per_sim_second": round(summary.camera_frames / summary.sim_seconds, 3),
        **run.ratios(),
        "frame_ms_by_size": costs,
        "frame_ms_default": round(per_frame, 3),
        "rendering_share_of_loop_wall": round(
            summary.camera_frames * per_frame / 1e3 / clock.wall, 4),
        "perception": summary.perception,
        "robot_person_contacts": summary.robot_person_contacts,
    }
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key:30s} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
