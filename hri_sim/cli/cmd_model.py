"""``hri-sim model``: build the MuJoCo cell, write its MJCF, check that it steps cleanly."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from hri_sim.errors import HriSimError, ScenarioError

if TYPE_CHECKING:  # pragma: no cover
    from hri_sim.cell.layout import CellLayout
    from hri_sim.cell.world import World

CHECK_SECONDS = 60.0
"""Simulated time (s) that ``--check`` holds the home pose for."""
_SPEED_STEPS = 5000  # bare steps timed when --check is not given


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the subcommand's options."""
    parser.add_argument("--scenario", metavar="FILE", type=Path,
                        help="scenario TOML (or bundled scenario name, see `hri-sim scenarios`) "
                             "whose [cell] table gives the layout (default: the paper's N = 3 "
                             "cell)")
    parser.add_argument("--xml", metavar="OUT.xml", type=Path,
                        help="write the composed, self-contained MJCF here "
                             "(open with: python -m mujoco.viewer --mjcf OUT.xml)")
    parser.add_argument("--check", action="store_true",
                        help=f"step {CHECK_SECONDS:g} s holding the home pose; exit 1 on any "
                             f"MuJoCo warning or NaN")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


class _UserError(HriSimError):
    """A bad input file; the message names the file and the cause."""


def _layout_from(path: Path | None) -> CellLayout:
    """Returns the scenario's layout (the paper's N = 3 cell without a scenario)."""
    from hri_sim.cell.layout import CellLayout  # not for --help: layouts pull in numpy
    from hri_sim.loop import scenario

    if path is None:
        return CellLayout.paper()
    from hri_sim.resources import resolve_scenario

    path = resolve_scenario(path)
    if not path.is_file():
        raise _UserError(f"{path}: no such file")
    try:
        return scenario.load(path).cell
    except (ScenarioError, OSError) as e:
        raise _UserError(str(e)) from None


def describe(world: World) -> dict[str, Any]:
    """Returns the model's joints, sensors (with MuJoCo type names), cameras and size."""
    return world.describe()


def hold_home(world: World, seconds: float) -> tuple[int, float, float]:
    """Steps `seconds` of simulated time from reset (home pose).

    Returns:
        (steps, wall seconds, CPU seconds of this process). On a shared machine the CPU time
        is the fairer measure of the model's own speed.
    """
    world.reset()
    steps = round(seconds / world.timestep)
    wall, cpu = time.perf_counter(), time.process_time()
    world.step(steps)
    return steps, time.perf_counter() - wall, time.process_time() - cpu


def run(args: argparse.Namespace) -> int:
    """Builds the cell and acts on the options; returns the exit code."""
    try:
        layout = _layout_from(args.scenario)
    except _UserError as e:
        print(f"hri-sim model: {e}", file=sys.stderr)
        return 2
    # Deliberately lazy: MuJoCo and dm_control (about a second) are not needed for --help or
    # for reporting a bad scenario file.
    from hri_sim.cell.world import World

    world = World(layout)
    info = describe(world)
    if args.xml is not None:
        try:
            args.xml.write_text(world.to_xml(), encoding="utf-8")
        except OSError as e:
            print(f"hri-sim model: {args.xml}: cannot write: {e}", file=sys.stderr)
            return 2
        info["xml"] = str(args.xml)
    seconds = CHECK_SECONDS if args.check else _SPEED_STEPS * world.timestep
    steps, wall, cpu = hold_home(world, seconds)
    warnings, nan = world.warnings(), world.has_nan()
    info.update(warnings=warnings, nan=nan, sim_seconds=steps * world.timestep,
                steps_per_second=steps / wall if wall > 0 else None,
                cpu_steps_per_second=steps / cpu if cpu > 0 else None,
                positions=layout.positions)
    ok = warnings == 0 and not nan
    if args.json:
        print(json.dumps(info))
    else:
        _print_summary(info, checked=args.check, ok=ok)
    world.close()
    return 1 if args.check and not ok else 0


def _print_summary(info: dict[str, Any], *, checked: bool, ok: bool) -> None:
    print(f"cell N={info['positions']}: nq={info['nq']} nv={info['nv']} nu={info['nu']} "
          f"nbody={info['nbody']} ngeom={info['ngeom']} timestep={info['timestep']:g} s")
    sensors = ", ".join(f"{s['name']} ({s['type']})" for s in info["sensors"])
    print(f"sensors: {sensors}")
    print("cameras: " + ", ".join(info["cameras"]))
    print(f"bare mj_step: {info['steps_per_second'] or 0:,.0f} steps/s wall "
          f"({info['cpu_steps_per_second'] or 0:,.0f} per CPU second) over "
          f"{info['sim_seconds']:g} simulated s")
    if "xml" in info:
        print(f"wrote {info['xml']}")
    if checked:
        verdict = "OK" if ok else "FAILED"
        print(f"check: {verdict} ({info['warnings']} MuJoCo warnings, NaN: {info['nan']})")
