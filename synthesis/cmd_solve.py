"""``gr1-synth solve``: decide realizability of Slugs specs (structured or ``.slugsin``).

Usage: ``python -m synthesis solve [--robotics] [--json] [--reorder POLICY] SPEC [SPEC ...]``.

Each spec is parsed, encoded and solved in a fresh BDD manager. Without ``--json`` one readable
line per spec; with ``--json`` one JSON object per line (``file``, ``realizable``, ``seconds`` =
wall time from reading the file to the verdict, and BDD statistics). An input error prints
``PATH:LINE[:COL]: message`` (``PATH: message`` for a spec error no line applies to) on stderr
(and, with ``--json``, ``{"file", "error"}`` on stdout) and the next spec is processed. Exit
code: 0 all realizable, 3 some unrealizable, 2 any input error.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from synthesis.record import Record, as_dict

__all__ = ["SolveReport", "add_arguments", "run", "solve_file"]

EXIT_OK = 0
EXIT_INPUT_ERROR = 2
EXIT_UNREALIZABLE = 3


class SolveReport(Record, frozen=True):
    """Verdict and statistics for one spec.

    Attributes:
        file: The path as given.
        realizable: The verdict under the chosen semantics.
        semantics: ``"default"`` or ``"robotics"``.
        seconds: Wall time parse + encode + solve + verdict.
        bits: Unprimed state bits; input_bits/output_bits their split.
        nodes_winning, nodes_env_trans, nodes_sys_trans: BDD node counts of Z, rho_e, rho_s.
        winning_states: States (within the declared ranges) in Z; legal_states: all of them.
        iterations: Passes of the outer nu Z loop; y_iterations: total mu Y iterations.
        backend: BDD backend (``cudd`` or ``autoref``).
    """

    file: str
    realizable: bool
    semantics: str
    seconds: float
    bits: int
    input_bits: int
    output_bits: int
    nodes_winning: int
    nodes_env_trans: int
    nodes_sys_trans: int
    winning_states: int
    legal_states: int
    iterations: int
    y_iterations: int
    backend: str


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the options of ``solve``."""
    parser.add_argument("specs", nargs="+", metavar="SPEC",
                        help="specification files (structured Slugs or .slugsin)")
    parser.add_argument("--robotics", action="store_true",
                        help="Slugs' --sysInitRoboticsSemantics: every initial state must win")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object per spec and line")
    parser.add_argument("--reorder", choices=("adaptive", "always", "compile", "never"),
                        default="adaptive",
                        help="BDD variable reordering: adaptive (default: sift the compiled "
                             "game, re-enable dynamic sifting only when the fixpoint outgrows "
                             "it), always, compile (sift while compiling only) or never")


def solve_file(path: str, *, robotics: bool = False, reorder: bool | str = True) -> SolveReport:
    """Parses, encodes and solves one spec file (`reorder`: see :func:`game.compile_spec`).

    Raises:
        synthesis.parser.SpecSyntaxError, synthesis.spec.SpecError, OSError: Bad input.
    """
    from synthesis.fixpoint import realizable, solve
    from synthesis.game import compile_spec
    from synthesis.parser import parse_file

    start = time.perf_counter()
    spec = parse_file(path)
    game = compile_spec(spec, reorder=reorder)
    solution = solve(game)
    verdict = realizable(solution, robotics=robotics)
    seconds = time.perf_counter() - start
    stats = game.stats()
    return SolveReport(
        file=path,
        realizable=verdict,
        semantics="robotics" if robotics else "default",
        seconds=round(seconds, 6),
        bits=stats.bits,
        input_bits=stats.input_bits,
        output_bits=stats.output_bits,
        nodes_winning=int(solution.winning.dag_size),
        nodes_env_trans=stats.nodes_env_trans,
        nodes_sys_trans=stats.nodes_sys_trans,
        winning_states=game.count_states(solution.winning & game.legal),
        legal_states=stats.legal_states,
        iterations=solution.iterations,
        y_iterations=solution.y_iterations,
        backend=stats.backend,
    )


def format_error(path: str, error: BaseException) -> str:
    """``PATH:LINE[:COL]: message`` for an input error; ``PATH: message`` when no line applies
    to a spec error (:func:`synthesis.errors.at_file`); line 0 for an unreadable file."""
    from synthesis.errors import at_file

    if isinstance(error, OSError):
        reason = error.strerror or str(error)
        return f"{path}:0: cannot read file: {reason}"
    if isinstance(error, UnicodeDecodeError):
        return f"{path}:0: not a text file ({error.reason} at byte {error.start})"
    if isinstance(error, RecursionError):
        return f"{path}:0: formula nested too deeply"
    if isinstance(error, MemoryError):
        return f"{path}: out of memory while solving"
    return at_file(path, error)


def _input_errors() -> tuple[type[BaseException], ...]:
    from synthesis.parser import SpecSyntaxError
    from synthesis.spec import SpecError

    return (SpecSyntaxError, SpecError, OSError, UnicodeDecodeError, RecursionError, MemoryError)


def _warm_up() -> None:
    """Imports the solver and the BDD backend before any timing starts (start-up cost)."""
    from synthesis import fixpoint, game, parser  # noqa: F401
    from synthesis.bdd import BACKENDS, import_backend

    for name in BACKENDS:  # the module only: creating a throwaway manager costs a CUDD init
        try:
            import_backend(name)
            return
        except ImportError:
            continue


def _describe(report: SolveReport) -> str:
    verdict = "realizable" if report.realizable else "UNREALIZABLE"
    return (f"{report.file}: {verdict} ({report.semantics} semantics) in {report.seconds:.3f} s; "
            f"{report.winning_states}/{report.legal_states} states winning, "
            f"Z {report.nodes_winning} nodes, rho_e {report.nodes_env_trans}, "
            f"rho_s {report.nodes_sys_trans}, {report.bits} bits")


def _emit(obj: dict[str, Any]) -> None:
    import json  # only with --json: start-up stays lean

    print(json.dumps(obj), flush=True)


def _warn_vacuous(path: str) -> None:
    """One line on stderr when no play satisfies the assumptions (``gr1-synth check``)."""
    from synthesis.vacuity import vacuity_warning  # not wellformed: its other checks are heavier

    warning = vacuity_warning(path)
    if warning is not None:
        print(warning, file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    """Solves every spec given; returns the exit code."""
    errors = _input_errors()
    _warm_up()
    any_error = False
    any_unrealizable = False
    for path in args.specs:
        try:
            report = solve_file(path, robotics=args.robotics, reorder=args.reorder)
        except errors as e:
            any_error = True
            message = format_error(path, e)
            print(message, file=sys.stderr, flush=True)
            if args.json:
                _emit({"file": path, "error": message})
            continue
        any_unrealizable |= not report.realizable
        if args.json:
            _emit(as_dict(report))
        else:
            print(_describe(report), flush=True)
        _warn_vacuous(path)
    if any_error:
        return EXIT_INPUT_ERROR
    return EXIT_UNREALIZABLE if any_unrealizable else EXIT_OK
