"""``hri-sim run``: one episode of a scenario in physics, with an optional Rerun recording."""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
from pathlib import Path
from typing import Any

from hri_sim.cli.numbers import MAX_DURATION, number_problem
from hri_sim.errors import ScenarioError
from hri_sim.loop.names import CONTROLLERS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers ``SCENARIO [--seed] [--duration] [--rrd] [--summary] [--controller]``."""
    parser.add_argument("scenario", metavar="SCENARIO",
                        help="scenario file, or the name of a bundled one "
                        "(hri-sim scenarios lists them, e.g. paper_bl30)")
    parser.add_argument("--seed", type=int, default=None,
                        help="episode seed (default: the scenario's [episode] seed)")
    parser.add_argument("--duration", type=float, default=None, metavar="SECONDS",
                        help="simulated seconds (default: the scenario's [episode] duration)")
    parser.add_argument("--rrd", type=Path, default=None, metavar="FILE",
                        help="write a Rerun recording of the episode to FILE")
    parser.add_argument("--camera-hz", type=float, default=0.0, metavar="HZ",
                        help="with --rrd: also record the head camera at HZ images per "
                             "simulated second (default 0: off; ~25 ms per image on CPU)")
    parser.add_argument("--summary", type=Path, default=None, metavar="FILE.json",
                        help="write the episode summary (with the per-step trace) as JSON "
                        "(- : to standard output, the short summary then goes to standard "
                        "error)")
    parser.add_argument("--connect", nargs="?", const="", default=None, metavar="URL",
                        help="stream the recording live to a running Rerun viewer or server "
                        "(`rerun`, or headless `rerun --serve-web`); URL like "
                        "rerun+http://127.0.0.1:9876/proxy, or a port (default: Rerun's 9876)")
    parser.add_argument("--spawn", action="store_true",
                        help="start a native Rerun viewer and stream the recording to it "
                        "(needs a display; headless: `rerun --serve-web` and --connect)")
    parser.add_argument("--controller", choices=CONTROLLERS, default=None,
                        help="synthesized GR(1) strategy or the naive controller "
                             "(default: the scenario's [episode] controller)")


def _fail(message: str) -> int:
    print(f"hri-sim run: error: {message}", file=sys.stderr)
    return 2


def _recorder(path: Path | None, scenario: Any, camera_hz: float, connect: str | None = None,
              spawn: bool = False) -> Any:
    """The Rerun recorder observer, imported lazily (``hri-sim run`` without --rrd, --connect
    or --spawn never loads rerun)."""
    recorder = importlib.import_module("hri_sim.loop.recorder")
    params = scenario.game
    return recorder.Recorder(path, camera_hz=camera_hz, levels=params.levels,
                             bl_min=params.bl_min_exclusive, bl_max=params.bl_max,
                             connect=connect, spawn=spawn)


def _viewer_problem(connect: str | None, spawn: bool) -> str | None:
    """Why streaming to a viewer cannot work (None when it can): nothing listens at the
    --connect address, or --spawn without a display."""
    if spawn and sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return ("--spawn: no display (DISPLAY and WAYLAND_DISPLAY are unset), so a native "
                "viewer cannot open; on a headless machine start `rerun --serve-web` (a web "
                "viewer on http://localhost:9090) and run with --connect, or write --rrd FILE "
                "and open it later with `rerun FILE --web-viewer`")
    if connect is None:
        return None
    import socket
    from urllib.parse import urlsplit

    from hri_sim.loop.recorder import grpc_url

    url = grpc_url(connect or None)
    parts = urlsplit(url)
    try:
        host, port = parts.hostname, parts.port
    except ValueError:
        host = port = None
    if not host or not port:
        return f"--connect {connect}: not a Rerun URL like rerun+http://127.0.0.1:9876/proxy"
    try:
        socket.create_connection((host, port), timeout=2.0).close()
    except OSError as e:
        return (f"--connect {url}: no Rerun viewer or server is listening there "
                f"({e.strerror or e}); start one with `rerun` (native viewer) or "
                f"`rerun --serve-web` (headless: web viewer on http://localhost:9090)")
    return None


def format_summary(s: Any) -> str:
    """The short human summary printed after an episode."""
    g, a = len(s.guarantee_violations), len(s.assumption_violations)
    lines = [
        f"{s.scenario} seed {s.seed} ({s.controller}): {s.sim_seconds:.0f} s simulated in "
        f"{s.wall_seconds:.1f} s wall ({s.sim_seconds / max(s.wall_seconds, 1e-9):.0f}x real "
        f"time), {s.physics_steps} physics steps, {s.spec_steps} spec steps",
        f"  deliveries {s.deliveries}, pickups {s.pickups}, dropoffs {s.dropoffs} "
        f"(tries {s.dropoff_tries}, failed {s.failed_tries}); worker away "
        f"{s.worker_away_seconds:.0f} s",
        f"  backlog {s.backlog_min_percent:.1f} % .. {s.backlog_max_percent:.1f} %",
        f"  limits: joint velocity {s.joint_limit_ratio:.3f}, actuator force "
        f"{s.max_actuator_force_ratio:.3f} of the limit; item teleports {s.teleports}",
        f"  guarantee violations {g}, assumption violations {a}"
        + (f", recovered steps {s.recovered_steps}" if s.recovered_steps else "")
        + (f", fallback steps {s.fallback_steps}" if s.fallback_steps else ""),
    ]
    perception = getattr(s, "perception", None)
    if perception:
        def pct(x: float | None) -> str:
            return "n/a" if x is None else f"{100.0 * x:.0f} %"

        lines.append("  perception (precision/recall): " + ", ".join(
            f"{k} {pct(c['precision'])}/{pct(c['recall'])}" for k, c in perception.items())
            + f"; robot-person contacts {getattr(s, 'robot_person_contacts', 0)}")
    for v in (*s.guarantee_violations[:5], *s.assumption_violations[:5]):
        lines.append(f"    step {v['step']} t={v['time']:.1f}s {v['kind']}: {v['label']}: "
                     f"{v['formula']}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Runs the episode; exit 0 when it ran (whatever the monitors found), 2 on bad input."""
    from hri_sim.loop.scenario import load  # not for --help: scenarios pull in numpy
    from synthesis.strategy import Unrealizable

    try:
        scenario = load(args.scenario)
    except ScenarioError as e:
        return _fail(str(e))
    seed = scenario.episode.seed if args.seed is None else args.seed
    if seed < 0:
        return _fail(f"--seed must be >= 0, got {seed}")
    problem = (number_problem("--duration", args.duration, lo=0.0, hi=MAX_DURATION, lo_open=True)
               or number_problem("--camera-hz", args.camera_hz, lo=0.0, hi=1000.0))
    if problem is not None:
        return _fail(problem)
    controller = args.controller or scenario.episode.controller
    from hri_sim.cli.output import is_stdout, output_problem

    summary_to_stdout = is_stdout(args.summary)
    for option, path in (("--rrd", args.rrd), ("--summary", args.summary)):
        if path is not None and not is_stdout(path):
            problem = output_problem(path, option)
            if problem:
                return _fail(problem)
    if args.rrd is not None and is_stdout(args.rrd):
        return _fail("--rrd -: a recording cannot go to standard output; name a file")
    live = args.connect is not None or args.spawn
    if live:
        problem = _viewer_problem(args.connect, args.spawn)
        if problem:
            return _fail(problem)
    observers = []
    if args.rrd is not None or live:
        try:
            observers.append(_recorder(args.rrd, scenario, args.camera_hz,
                                       connect=args.connect, spawn=args.spawn))
        except ImportError as e:
            return _fail(f"--rrd needs hri_sim.loop.recorder and rerun-sdk ({e})")
        except OSError as e:
            return _fail(f"cannot write {args.rrd}: {e}")
        except ValueError as e:
            return _fail(f"--rrd: {e}")
    # Deliberately lazy: the physics loop loads MuJoCo and dm_control (about a second), which
    # `hri-sim run --help` and a bad scenario or option do not need.
    from hri_sim.loop.episode import run_episode

    try:
        summary = run_episode(scenario, seed=seed, duration=args.duration,
                              controller=controller, observers=observers)
    except Unrealizable:
        lo, hi = scenario.game.initial_backlog or (0, scenario.game.levels)
        return _fail(f"{scenario.source}: no winning strategy for an initial backlog of "
                     f"{scenario.game.format_percent(lo)} .. {scenario.game.format_percent(hi)} "
                     f"({lo}..{hi} units); `hri-sim analyze` lists the realizable ones "
                     "(--controller naive runs anyway)")
    say = _say_err if summary_to_stdout else _print  # stdout carries only the JSON then
    say(format_summary(summary))
    if summary.guarantee_violations or summary.assumption_violations:
        say(f"  replay: {replay_command(args, seed, controller)}")
    if args.rrd is not None:
        say(f"  recording: {args.rrd}")
    for url in getattr(observers[0], "live", ()) if observers else ():
        say(f"  streamed to: {url}")
    if summary_to_stdout:
        _print(json.dumps(summary.to_dict(), indent=1))
    elif args.summary is not None:
        try:
            args.summary.write_text(json.dumps(summary.to_dict(), indent=1) + "\n")
        except OSError as e:
            return _fail(f"cannot write {args.summary}: {e}")
        _print(f"  summary: {args.summary}")
    return 0


def replay_command(args: argparse.Namespace, seed: int, controller: str) -> str:
    """The command that runs this episode again (same scenario, seed, controller, duration)."""
    parts = ["hri-sim", "run", str(args.scenario), "--seed", str(seed)]
    if controller != "synthesized":
        parts += ["--controller", controller]
    if args.duration is not None:
        parts += ["--duration", f"{args.duration:g}"]
    return " ".join(parts)


def _say_err(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def _print(text: str) -> None:
    """Prints to stdout; a closed pipe (``hri-sim run ... | head``) is not an error."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
