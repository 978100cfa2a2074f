"""Brute-force explicit-state GR(1) solver for tests (no BDDs; uses spec.evaluate only).

States are all valuations within the declared ranges. The environment's moves from a state
are the next inputs allowed by ENV_TRANS; the system's answers are the next outputs allowed by
SYS_TRANS (Mealy: the system sees the next inputs). The winning region is the transition-based
fixpoint of Slugs, evaluated literally with Python sets:

    nu Z. AND_j mu Y. OR_i nu X. cox((G_j & Z') | Y' | (!A_i & X'))

where cox(T)(s) holds iff every legal environment move has a system answer s' with T(s, s').
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

from synthesis.spec import BoolConst, Clause, Spec, Variable, conjunction, evaluate

State = tuple  # values of spec.variables, in order


@dataclass(frozen=True)
class ExplicitResult:
    """Winning region and verdicts of the explicit solver."""

    winning: frozenset
    realizable_default: bool
    realizable_robotics: bool
    states: tuple


def _values(var: Variable) -> tuple:
    return tuple(var.values())


class ExplicitGame:
    """The game graph of a spec, enumerated."""

    def __init__(self, spec: Spec):
        self.spec = spec
        self.names = tuple(v.name for v in spec.variables)
        self.n_in = len(spec.env_vars)
        self.inputs = list(itertools.product(*(_values(v) for v in spec.env_vars)))
        self.outputs = list(itertools.product(*(_values(v) for v in spec.sys_vars)))
        self.states = tuple(x + y for x in self.inputs for y in self.outputs)
        self.env_init = conjunction(spec.env_init)
        self.sys_init = conjunction(spec.sys_init)
        rho_e = conjunction(spec.env_safety)
        rho_s = conjunction(spec.sys_safety)
        self.assumptions = [c.expr for c in spec.env_prog] or [BoolConst(True)]
        self.goals = [c.expr for c in spec.sys_prog] or [BoolConst(True)]
        # moves[s] = list of (x', [s' ...]) with the system's answers to each env move x'
        self.moves: dict[State, list[list[State]]] = {}
        for s in self.states:
            cur = self._val(s)
            per_env = []
            for x in self.inputs:
                probe = dict(zip(self.names, x + self.outputs[0], strict=True))
                if not evaluate(rho_e, cur, probe):
                    continue
                answers = []
                for y in self.outputs:
                    t = x + y
                    if evaluate(rho_s, cur, self._val(t)):
                        answers.append(t)
                per_env.append(answers)
            self.moves[s] = per_env

    def _val(self, s: State) -> dict:
        return dict(zip(self.names, s, strict=True))

    def holds(self, expr, s: State, t: State) -> bool:
        """A transition predicate on (s, t)."""
        return bool(evaluate(expr, self._val(s), self._val(t)))

    def cox(self, target: Callable[[State, State], bool]) -> frozenset:
        """States where every env move has a system answer t with target(s, t)."""
        out = set()
        for s in self.states:
            if all(any(target(s, t) for t in answers) for answers in self.moves[s]):
                out.add(s)
        return frozenset(out)


def solve_explicit(spec: Spec) -> ExplicitResult:
    """Solves `spec` by explicit enumeration (tiny specs only)."""
    g = ExplicitGame(spec)
    everything = frozenset(g.states)
    goal_tab = [{(s, t): g.holds(e, s, t) for s in g.states for t in g.states} for e in g.goals]
    ass_tab = [{(s, t): g.holds(e, s, t) for s in g.states for t in g.states}
               for e in g.assumptions]
    z: frozenset = everything
    while True:
        z_new = everything
        for gj in goal_tab:
            y: frozenset = frozenset()
            while True:
                y_new: frozenset = frozenset()
                for ai in ass_tab:
                    x: frozenset = everything
                    while True:
                        def target(s, t, gj=gj, ai=ai, x=x, y=y, z=z):
                            return (gj[s, t] and t in z) or t in y or (not ai[s, t] and t in x)
                        x_new = g.cox(target)
                        if x_new == x:
                            break
                        x = x_new
                    y_new = y_new | x
                if y_new == y:
                    break
                y = y_new
            z_new = z_new & y
        if z_new == z:
            break
        z = z_new
    return ExplicitResult(z, _default(g, z), _robotics(g, z), g.states)


def _default(g: ExplicitGame, z: frozenset) -> bool:
    for x in g.inputs:
        probe = g._val(x + g.outputs[0])
        if not evaluate(g.env_init, probe):
            continue
        if not any(x + y in z and evaluate(g.sys_init, g._val(x + y)) for y in g.outputs):
            return False
    return True


def _robotics(g: ExplicitGame, z: frozenset) -> bool:
    for s in g.states:
        v = g._val(s)
        if evaluate(g.env_init, v) and evaluate(g.sys_init, v) and s not in z:
            return False
    return True


def clause(expr) -> Clause:
    """A generated clause (no line)."""
    return Clause(expr)
