"""Well-formedness checks of a GR(1) spec: warnings that do not change the verdict.

Notation as in :mod:`synthesis.game`: ``theta_e``/``theta_s`` (ENV_INIT/SYS_INIT), ``rho_e``/
``rho_s`` (ENV_TRANS/SYS_TRANS), assumptions ``A_i`` (ENV_LIVENESS) and goals ``G_j``
(SYS_LIVENESS), all with the range constraints of non-power-of-two integers, liveness lines
being transition predicates (as in Slugs). A *play* is an infinite sequence of states (full
valuations within the declared ranges) s_0 s_1 ...; a transition predicate *holds infinitely
often* on it when it holds on infinitely many steps (s_t, s_t+1).

1. **Unsatisfiable assumptions** (``vacuous``). No play satisfies ``theta_e`` at s_0, ``rho_e``
   on every step and every ``A_i`` infinitely often, where the outputs are chosen freely: any
   values in their ranges, ignoring SYS_INIT and SYS_TRANS (the system cooperates without
   constraints, existentially). This is emptiness of a generalized Büchi automaton (one
   player, all choices existential), decided by the Emerson-Lei fixpoint

       Fair = nu Z. AND_i mu Y. EX((A_i & Z') | Y'),   EX(T) = exists x', y'. step & T

   with ``step = rho_e & (outputs' in range)``; vacuous iff ``theta_e & Fair`` is empty. Then
   the environment can never keep its assumptions and every SYS_LIVENESS line is vacuous.
2. **Unsatisfiable guarantees** (``guarantees_unsatisfiable``). Even with a cooperative
   environment (one that keeps ``rho_e`` and otherwise moves to help) no play satisfies
   ``theta_e & theta_s`` at s_0, ``rho_e & rho_s`` on every step and every ``G_j`` infinitely
   often: the same fixpoint with ``step = rho_e & rho_s`` and the goals as fairness. Such a
   spec is realizable only if the environment can be forced to break its assumptions.
   **Jointly unsatisfiable** (``jointly_unsatisfiable``): the same with both the ``A_i`` and
   the ``G_j`` as fairness, reported when neither side alone is unsatisfiable: no play keeps
   every assumption and every guarantee.
3. **Well-separation** (Maoz and Ringert, "On well-separation of GR(1) specifications",
   FSE 2016). The game of the assumptions alone: the environment moves first (Mealy), must keep
   ``rho_e`` and meet every ``A_i`` infinitely often; the system answers with any outputs that
   SYS_TRANS allows (an answer breaking ``rho_s`` is not a way to beat the assumptions) and
   tries to make the environment fail. The environment's winning region is

       W = nu Z. AND_i mu Y. epre((A_i & Z') | Y')
       epre(T) = exists x'. rho_e & forall y'. (rho_s -> T)

   The spec is *not well-separated* when some initial state (``theta_e & theta_s``) lies
   outside W: from there the system can force the environment to violate its assumptions (e.g.
   into a state where ENV_TRANS leaves it no legal move), so a strategy may "win" by doing so
   instead of meeting its goals. A vacuous spec is never well-separated; only the vacuity
   warning is given then.

Each warning also names a minimal set of lines responsible (delta debugging, as in
:mod:`synthesis.core`, with the check itself as oracle): for 1 the environment's lines that are
already unsatisfiable together; for 2 the system's lines (every environment line kept); for 3
the environment's lines (every system line kept) with which the system can already force a
violation (fewer environment lines only make the environment freer, so each one is needed).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from synthesis.core import ENV_SECTIONS, SYS_SECTIONS, CoreLine, LineOracle, ddmin
from synthesis.encoding import BDD
from synthesis.game import Game
from synthesis.spec import SLUGS_HEADER, Spec
from synthesis.vacuity import buchi_fixpoint, fair_states, vacuity_warning
from synthesis.vacuity import env_satisfiable as _env_satisfiable

__all__ = [
    "CheckReport",
    "SpecWarning",
    "check_spec",
    "env_winning_region",
    "fair_states",
    "vacuity_warning",
]


@dataclass(frozen=True)
class SpecWarning:
    """One well-formedness warning.

    Attributes:
        kind: ``vacuous``, ``guarantees_unsatisfiable``, ``jointly_unsatisfiable`` or
            ``not_well_separated``.
        message: One human-readable sentence.
        lines: Spec lines responsible (a minimal set), where computed.
        example: For ``not_well_separated``: an initial state from which the system can force
            the environment to break its assumptions.
    """

    kind: str
    message: str
    lines: tuple[CoreLine, ...] = ()
    example: dict[str, int | bool] | None = None

    def to_json(self) -> dict[str, Any]:
        """``{"kind", "message", "lines", "example"}``."""
        return {"kind": self.kind, "message": self.message,
                "lines": [c.to_json() for c in self.lines], "example": self.example}


@dataclass(frozen=True)
class CheckReport:
    """All checks of one spec.

    Attributes:
        vacuous: No play satisfies the assumptions (check 1).
        guarantees_satisfiable: Some play meets the guarantees with a cooperative environment.
        jointly_satisfiable: Some play keeps both the assumptions and the guarantees.
        well_separated: The system cannot force the environment to break its assumptions.
        warnings: The warnings, in the order above.
        seconds: Wall time.
    """

    vacuous: bool
    guarantees_satisfiable: bool
    jointly_satisfiable: bool
    well_separated: bool
    warnings: tuple[SpecWarning, ...]
    seconds: float

    def to_json(self, source: str | None = None) -> dict[str, Any]:
        """The object printed by ``gr1-synth check --json``."""
        out: dict[str, Any] = {} if source is None else {"file": source}
        out.update({"vacuous": self.vacuous,
                    "guarantees_satisfiable": self.guarantees_satisfiable,
                    "jointly_satisfiable": self.jointly_satisfiable,
                    "well_separated": self.well_separated,
                    "warnings": [w.to_json() for w in self.warnings],
                    "seconds": round(self.seconds, 6)})
        return out


# --------------------------------------------------------------------------- fixpoints


def env_winning_region(game: Game) -> BDD:
    """W of check 3: where the environment can keep its assumptions against every system move."""
    kit = game.encoding.kit

    def epre(target: BDD) -> BDD:
        forced = kit.or_forall(~game.sys_trans, target, game.output_bits_primed)
        return kit.and_exists(game.env_trans, forced, game.input_bits_primed)

    return buchi_fixpoint(game, epre, game.env_prog)


# --------------------------------------------------------------------------- the checks


def _sys_satisfiable(game: Game, with_assumptions: bool) -> bool:
    fairness = (*game.env_prog, *game.sys_prog) if with_assumptions else game.sys_prog
    fair = fair_states(game, game.env_trans & game.sys_trans, fairness)
    return (game.env_init & game.sys_init & fair) != game.bdd.false


def _blame(oracle: LineOracle, sections: Sequence[str], holds: Any) -> tuple[CoreLine, ...]:
    """A minimal set of lines of `sections` for which `holds(game)` is still False."""
    candidates = oracle.indices(sections)  # type: ignore[arg-type]
    fixed = frozenset(range(len(oracle.lines))) - frozenset(candidates)
    cache: dict[frozenset[int], bool] = {}

    def fails(subset: frozenset[int]) -> bool:
        if subset not in cache:
            cache[subset] = not holds(oracle.subgame(fixed | subset))
        return cache[subset]

    found = ddmin(candidates, fails)
    return tuple(sorted((CoreLine(SLUGS_HEADER[oracle.lines[k][0]], oracle.lines[k][1])
                         for k in found), key=lambda c: (c.clause.line, c.section)))


def check_spec(spec: Spec, *, blame: bool = True) -> CheckReport:
    """Runs the three checks of the module docstring.

    Args:
        spec: The specification.
        blame: Also name a minimal set of responsible lines for checks 1 and 2.

    Raises:
        SpecError: The spec is ill-formed.
    """
    start = time.perf_counter()
    oracle = LineOracle(spec)
    game = oracle.game
    warnings: list[SpecWarning] = []
    vacuous = not _env_satisfiable(game)
    if vacuous:
        lines = _blame(oracle, ENV_SECTIONS, _env_satisfiable) if blame else ()
        warnings.append(SpecWarning(
            "vacuous", "the assumptions are unsatisfiable: no infinite play satisfies "
            "ENV_INIT, ENV_TRANS and every ENV_LIVENESS line, so the spec is vacuously "
            "realizable" + _listing(lines), lines))
    guarantees = _sys_satisfiable(game, with_assumptions=False)
    if not guarantees:
        lines = (_blame(oracle, SYS_SECTIONS, lambda g: _sys_satisfiable(g, False))
                 if blame else ())
        warnings.append(SpecWarning(
            "guarantees_unsatisfiable", "the guarantees are unsatisfiable even with a "
            "cooperative environment: no play keeping ENV_TRANS satisfies SYS_INIT, SYS_TRANS "
            "and every SYS_LIVENESS line" + _listing(lines), lines))
    joint = _sys_satisfiable(game, with_assumptions=True) if guarantees and not vacuous else \
        False
    if guarantees and not vacuous and not joint:
        warnings.append(SpecWarning(
            "jointly_unsatisfiable", "no play keeps every assumption and every guarantee "
            "together (each side alone is satisfiable)"))
    bad = _forcible(game)
    separated = bad == game.bdd.false
    if not separated and not vacuous:  # vacuity implies it; one warning says it all
        bits = dict(next(iter(game.bdd.pick_iter(bad, care_vars=set(game.state_bits)))))
        example = game.decode(bits)
        shown = ", ".join(f"{k}={int(v)}" for k, v in example.items())
        lines = (_blame(oracle, ENV_SECTIONS, lambda g: _forcible(g) == g.bdd.false)
                 if blame else ())
        warnings.append(SpecWarning(
            "not_well_separated", "not well-separated: from the initial state "
            f"({shown}) the system can force the environment to violate its assumptions "
            "(ENV_TRANS or an ENV_LIVENESS line)" + _listing(lines, "already with only"),
            lines, example))
    return CheckReport(vacuous, guarantees, joint, separated, tuple(warnings),
                       time.perf_counter() - start)


def _forcible(game: Game) -> BDD:
    """Initial states from which the system can force the environment to break its assumptions."""
    return game.env_init & game.sys_init & game.legal & ~env_winning_region(game)


def _listing(lines: Sequence[CoreLine], how: str = "") -> str:
    if not lines:
        return ""
    head = f"; {how} these lines of the environment" if how else \
        "; a minimal set of lines responsible"
    return f"{head}: " + "; ".join(c.describe() for c in lines)
