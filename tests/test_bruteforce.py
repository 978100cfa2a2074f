"""Symbolic solver vs the brute-force explicit solver on random small specs (hypothesis)."""

from __future__ import annotations

from explicit_gr1 import solve_explicit
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from synthesis.fixpoint import realizable, solve
from synthesis.game import compile_spec
from synthesis.spec import (
    Add,
    BinOp,
    BoolConst,
    Clause,
    Compare,
    IntConst,
    Not,
    Spec,
    Var,
    Variable,
)

RANGES = [(0, 1), (0, 2), (1, 3), (0, 3), (2, 4)]
"""Tiny integer ranges; several are not powers of two, so range constraints matter."""

MAX_STATES = 36


@st.composite
def variables(draw) -> tuple[tuple[Variable, ...], tuple[Variable, ...]]:
    """2-4 variables (Boolean or tiny integers), at least one input and one output."""
    n = draw(st.integers(2, 4))
    out: list[Variable] = []
    size = 1
    for k in range(n):
        if draw(st.booleans()) or size * 3 > MAX_STATES:
            var = Variable.boolean(f"b{k}")
        else:
            lo, hi = draw(st.sampled_from(RANGES))
            var = Variable.integer(f"n{k}", lo, hi)
        if size * var.size > MAX_STATES:
            var = Variable.boolean(f"b{k}")
        size *= var.size
        out.append(var)
    cut = draw(st.integers(1, n - 1))
    return tuple(out[:cut]), tuple(out[cut:])


def _atom(draw, allowed: list[tuple[Variable, bool]]):
    bools = [(v, p) for v, p in allowed if v.is_bool]
    ints = [(v, p) for v, p in allowed if not v.is_bool]
    kinds = ["const"] + (["bool"] * 3 if bools else []) + (["cmp"] * 3 if ints else [])
    kind = draw(st.sampled_from(kinds))
    if kind == "const":
        return BoolConst(draw(st.booleans()))
    if kind == "bool":
        v, p = draw(st.sampled_from(bools))
        return Var(v.name, p)
    op = draw(st.sampled_from(["=", "!=", "<", "<=", ">", ">="]))
    v, p = draw(st.sampled_from(ints))
    left = Var(v.name, p)
    if draw(st.booleans()):
        left = Add(left, IntConst(draw(st.integers(0, 2))))
    if draw(st.booleans()):
        w, q = draw(st.sampled_from(ints))
        right = Var(w.name, q)
    else:
        right = IntConst(draw(st.integers(0, 6)))
    return Compare(op, left, right)


def _formula(draw, allowed, depth: int):
    if depth == 0 or draw(st.integers(0, 2)) == 0:
        return _atom(draw, allowed)
    if draw(st.integers(0, 4)) == 0:
        return Not(_formula(draw, allowed, depth - 1))
    op = draw(st.sampled_from(["&", "|", "->", "<->", "^"]))
    return BinOp(op, _formula(draw, allowed, depth - 1), _formula(draw, allowed, depth - 1))


@st.composite
def specs(draw) -> Spec:
    """A random GR(1) spec obeying Slugs' per-section variable rules."""
    env, sys = draw(variables())
    unprimed_in = [(v, False) for v in env]
    unprimed = unprimed_in + [(v, False) for v in sys]
    everything = unprimed + [(v, True) for v in (*env, *sys)]
    env_trans_vars = unprimed + [(v, True) for v in env]

    def clauses(allowed, lo, hi, depth=2):
        k = draw(st.integers(lo, hi))
        return tuple(Clause(_formula(draw, allowed, depth)) for _ in range(k))

    return Spec(
        env_vars=env,
        sys_vars=sys,
        env_init=clauses(unprimed_in, 0, 1, 1),
        sys_init=clauses(unprimed, 0, 1, 1),
        env_safety=clauses(env_trans_vars, 0, 2),
        sys_safety=clauses(everything, 0, 2),
        env_prog=clauses(everything, 0, 2, 1),
        sys_prog=clauses(everything, 0, 2, 1),
    )


def _symbolic_region(game, winning, states, names):
    out = set()
    for s in states:
        assignment = game.encode_state(dict(zip(names, s, strict=True)))
        if game.bdd.let(assignment, winning) == game.bdd.true:
            out.add(s)
    return frozenset(out)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(specs())
def test_symbolic_agrees_with_explicit(spec: Spec) -> None:
    expected = solve_explicit(spec)
    game = compile_spec(spec)
    solution = solve(game)
    names = tuple(v.name for v in spec.variables)
    assert _symbolic_region(game, solution.winning, expected.states, names) == expected.winning
    assert realizable(solution) == expected.realizable_default
    assert realizable(solution, robotics=True) == expected.realizable_robotics


def _corridor_like() -> Spec:
    """Hand-made game with a known answer, to check the explicit solver itself."""
    pos = Variable.integer("pos", 0, 2)
    door = Variable.boolean("door")
    return Spec(
        env_vars=(door,),
        sys_vars=(pos,),
        sys_init=(Clause(Compare("=", Var("pos"), IntConst(0))),),
        # the robot moves at most one cell and cannot move while the door is closed
        sys_safety=(
            Clause(Compare("<=", Var("pos", True), Add(Var("pos"), IntConst(1)))),
            Clause(Compare("<=", Var("pos"), Add(Var("pos", True), IntConst(1)))),
            Clause(BinOp("->", Not(Var("door", True)), Compare("=", Var("pos", True),
                                                               Var("pos")))),
        ),
        sys_prog=(Clause(Compare("=", Var("pos"), IntConst(2))),
                  Clause(Compare("=", Var("pos"), IntConst(0)))),
    )


def test_explicit_solver_known_answers() -> None:
    spec = _corridor_like()
    assert not solve_explicit(spec).realizable_default  # the door may stay closed
    fair = spec.replace(env_prog=(Clause(Var("door")),))
    result = solve_explicit(fair)
    assert result.realizable_default and result.realizable_robotics
    assert len(result.winning) == 6  # every state of (door, pos in 0..2)
    strict = fair.replace(sys_init=(Clause(Compare("=", Var("pos"), IntConst(3))),))
    assert not solve_explicit(strict).realizable_default  # pos = 3 is out of range
    assert solve_explicit(strict).realizable_robotics  # vacuous: no initial state
