"""``hri-sim campaign``: many seeded episodes in parallel, with a table of monitor findings."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from hri_sim.cli.numbers import MAX_DURATION, number_problem
from hri_sim.loop.names import CONTROLLERS

if TYPE_CHECKING:  # pragma: no cover
    from hri_sim.loop.campaign import EpisodeResult


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the campaign options (the exact contract plus replay helpers)."""
    parser.add_argument("scenario", metavar="SCENARIO",
                        help="scenario .toml or bundled scenario name (hri-sim scenarios); "
                        "with --abstract also a .structuredslugs/.slugsin")
    parser.add_argument("--episodes", type=int, default=100, metavar="N",
                        help="number of episodes (default 100)")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="campaign seed; episode seeds come from SeedSequence(S) (default 0)")
    parser.add_argument("--workers", type=int, default=None, metavar="W",
                        help="worker processes (default: the CPU count)")
    parser.add_argument("--abstract", action="store_true",
                        help="play the spec-level game (thousands of episodes per second)")
    parser.add_argument("--controller", choices=CONTROLLERS, default="synthesized",
                        help="controller under test (default synthesized)")
    parser.add_argument("--duration", type=float, default=None, metavar="SECONDS",
                        help="simulated seconds per episode (default: the scenario's)")
    parser.add_argument("--summary", type=Path, default=None, metavar="FILE.json",
                        help="write the summary as JSON (- : to standard output, the table "
                        "then goes to standard error)")
    parser.add_argument("--fail-on-violation", action="store_true",
                        help="exit 1 when any guarantee violation was found (default: exit 0 "
                        "whenever the campaign ran)")
    parser.add_argument("--faults", choices=("scenario", "on", "off"), default="scenario",
                        help="abstract mode: fault injection (default: the scenario's [faults])")
    parser.add_argument("--episode-seed", type=int, action="append", default=None,
                        metavar="SEED", help="run exactly this episode seed (repeatable); "
                        "used by the replay commands the report prints")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--engine", choices=("local", "ray"), default="local",
                        help="where episodes run: local processes (default) or Ray "
                        "(pip install 'hri-cell[ray]'); the summary is the same")
    parser.add_argument("--address", default=None, metavar="ADDR",
                        help="--engine ray: the Ray cluster to join, e.g. HOST:6379 "
                        "(default: $RAY_ADDRESS, else a local Ray instance)")
    parser.add_argument("--chunk", type=int, default=None, metavar="N",
                        help="episodes per task sent to a worker (default: about 8 tasks per "
                        "worker in abstract mode, 1 in physics)")


def _print_episode(result: EpisodeResult, out: TextIO) -> None:
    """Details of one replayed episode: every violation record kept."""
    print(f"episode seed {result.seed}: {result.steps} steps, end: {result.end}, "
          f"{result.guarantee_violations} guarantee / "
          f"{result.assumption_violations} assumption violations", file=out)
    for r in result.records:
        vals = ", ".join(f"{k}={v}" for k, v in r.get("values", {}).items())
        tag = " (after an assumption violation)" if r.get("after_assumption_violation") else ""
        print(f"  step {r['step']} t={r['time']:g}s {r['kind']} {r['label']}: "
              f"{r['formula']}  with {vals}{tag}", file=out)


def run(args: argparse.Namespace) -> int:
    """Runs the campaign; exit 0 when it ran (whatever the monitors found, unless
    ``--fail-on-violation``: then 1 on any guarantee violation), 2 on bad input,
    1 when some episodes raised (each reported with its seed and replay command; the others
    ran), 130 on Ctrl-C (after printing the summary of the episodes that finished)."""
    from hri_sim.cli.output import is_stdout, output_problem
    from hri_sim.loop.campaign import (  # not for --help: campaigns pull in numpy
        CampaignError,
        CampaignInterrupted,
        format_table,
        run_campaign,
    )

    if args.episodes < 0:
        print(f"hri-sim campaign: --episodes must be >= 0, got {args.episodes}", file=sys.stderr)
        return 2
    problem = (number_problem("--duration", args.duration, lo=0.0, hi=MAX_DURATION, lo_open=True)
               or number_problem("--seed", args.seed, lo=0)
               or next((p for s in args.episode_seed or ()
                        if (p := number_problem("--episode-seed", s, lo=0))), None))
    if problem is not None:
        print(f"hri-sim campaign: {problem}", file=sys.stderr)
        return 2
    if args.workers is not None and args.workers < 1:
        print(f"hri-sim campaign: --workers must be >= 1, got {args.workers}", file=sys.stderr)
        return 2
    if args.chunk is not None and args.chunk < 1:
        print(f"hri-sim campaign: --chunk must be >= 1, got {args.chunk}", file=sys.stderr)
        return 2
    if args.address is not None and args.engine != "ray":
        print("hri-sim campaign: --address needs --engine ray", file=sys.stderr)
        return 2
    to_stdout = is_stdout(args.summary)
    if args.summary is not None and not to_stdout:
        problem = output_problem(args.summary, "--summary")
        if problem:
            print(f"hri-sim campaign: {problem}", file=sys.stderr)
            return 2
    faults = {"scenario": None, "on": True, "off": False}[args.faults]
    code = 0
    try:
        summary, results = run_campaign(
            args.scenario, args.episodes, seed=args.seed, workers=args.workers,
            abstract=args.abstract, controller=args.controller, duration=args.duration,
            faults=faults, progress=not args.no_progress and sys.stderr.isatty(),
            seeds=args.episode_seed, engine=args.engine, address=args.address,
            chunk_size=args.chunk)
    except CampaignError as e:
        print(f"hri-sim campaign: {e}", file=sys.stderr)
        return 2
    except CampaignInterrupted as e:
        summary, results, code = e.summary, e.results, 130
    report = sys.stderr if to_stdout else sys.stdout  # stdout carries only the JSON then
    print(format_table(summary), file=report)
    if args.episode_seed:
        for r in results:
            _print_episode(r, report)
    for err in summary.errors:
        print(f"hri-sim campaign: episode seed {err['seed']} raised {err['error']}\n"
              f"  replay: {err['replay']}\n{err['detail'].rstrip()}", file=sys.stderr)
    if to_stdout:
        print(json.dumps(summary.to_dict(), indent=2), flush=True)
    elif args.summary is not None:
        try:
            args.summary.write_text(json.dumps(summary.to_dict(), indent=2) + "\n",
                                    encoding="utf-8")
        except OSError as e:
            print(f"hri-sim campaign: cannot write {args.summary}: {e.strerror or e}",
                  file=sys.stderr)
            return 2
    if code:
        return code
    if args.fail_on_violation and summary.guarantee_violations:
        print(f"hri-sim campaign: {summary.guarantee_violations} guarantee violation(s) in "
              f"{summary.episodes_with_guarantee_violation} episode(s) (--fail-on-violation)",
              file=sys.stderr)
        return 1
    return 1 if summary.errors else 0
