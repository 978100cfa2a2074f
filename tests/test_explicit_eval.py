"""Shared explicit evaluation: compiled checks agree with spec.evaluate; enumeration is exact."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from synthesis import explicit_eval
from synthesis.explicit_eval import (
    Enumerator,
    compile_clauses,
    compile_expr,
    compile_failure_mask,
    compile_mask,
    conjoin,
    evaluate_iterative,
    format_compact,
    legal_assignments,
    variable_order,
)
from synthesis.parser import parse_formula
from synthesis.spec import (
    Add,
    BinOp,
    BoolConst,
    Compare,
    Expr,
    IntConst,
    Not,
    Spec,
    Var,
    Variable,
    evaluate,
    variables_of,
)

BOOLS = ("a", "b")
INTS = {"x": (0, 5), "y": (-3, 3)}
VARS = (Variable.boolean("a"), Variable.boolean("b"), Variable.integer("x", 0, 5),
        Variable.integer("y", -3, 3))
SPEC = Spec(env_vars=VARS[:2], sys_vars=VARS[2:])
SETTINGS = settings(max_examples=250, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


# --------------------------------------------------------------------------- strategies


def _terms(constants: st.SearchStrategy[int]) -> st.SearchStrategy[Expr]:
    leaf = st.one_of(constants.map(IntConst),
                     st.builds(Var, st.sampled_from(sorted(INTS)), st.booleans()))
    return st.recursive(leaf, lambda t: st.builds(Add, t, t), max_leaves=4)


def _formulas(constants: st.SearchStrategy[int]) -> st.SearchStrategy[Expr]:
    terms = _terms(constants)
    leaf = st.one_of(
        st.builds(BoolConst, st.booleans()),
        st.builds(Var, st.sampled_from(BOOLS), st.booleans()),
        st.builds(Compare, st.sampled_from(["=", "!=", "<", "<=", ">", ">="]), terms, terms),
    )
    ops = st.sampled_from(["&", "|", "->", "<->", "^"])
    return st.recursive(
        leaf, lambda f: st.one_of(st.builds(Not, f), st.builds(BinOp, ops, f, f)),
        max_leaves=12)


# out-of-range and negative constants on purpose (x is 0..5, y is -3..3)
FORMULAS = _formulas(st.integers(-20, 20))


def _valuations() -> st.SearchStrategy[dict[str, int | bool]]:
    fields: dict[str, st.SearchStrategy[int | bool]] = {n: st.booleans() for n in BOOLS}
    fields.update({n: st.integers(lo, hi) for n, (lo, hi) in INTS.items()})
    return st.fixed_dictionaries(fields)


VALS = _valuations()


def _product(variables: Sequence[Variable]) -> list[dict[str, int | bool]]:
    names = [v.name for v in variables]
    return [dict(zip(names, vs, strict=True))
            for vs in itertools.product(*(v.values() for v in variables))]


# --------------------------------------------------------------------------- compiled formulas


@SETTINGS
@given(FORMULAS, VALS, VALS)
def test_compiled_formula_agrees_with_evaluate(e: Expr, cur: dict, nxt: dict) -> None:
    want = bool(evaluate(e, cur, nxt))
    assert bool(compile_expr(e)(cur, nxt)) == want
    assert bool(evaluate_iterative(e, cur, nxt)) == want


@SETTINGS
@given(_terms(st.integers(-1000, 1000)), VALS, VALS)
def test_compiled_integer_terms_are_exact(t: Expr, cur: dict, nxt: dict) -> None:
    want = evaluate(t, cur, nxt)
    assert compile_expr(t)(cur, nxt) == want
    assert evaluate_iterative(t, cur, nxt) == want


@SETTINGS
@given(st.lists(FORMULAS, max_size=6), VALS, VALS)
def test_clause_checks_and_masks_agree_with_evaluate(exprs: list[Expr], cur: dict,
                                                     nxt: dict) -> None:
    truth = [bool(evaluate(e, cur, nxt)) for e in exprs]
    first = next((i for i, t in enumerate(truth) if not t), -1)
    holds = sum(1 << i for i, t in enumerate(truth) if t)
    assert compile_clauses(exprs)(cur, nxt) == first
    assert compile_mask(exprs)(cur, nxt) == holds
    assert compile_failure_mask(exprs)(cur, nxt) == ((1 << len(exprs)) - 1) & ~holds


@SETTINGS
@given(FORMULAS, st.integers(1, 60), VALS, VALS)
def test_shared_dags_compile_linearly(e: Expr, depth: int, cur: dict, nxt: dict) -> None:
    dag = e
    for k in range(depth):  # every level used twice: a tree of 2**depth copies of e
        dag = BinOp(("&", "|", "^", "<->", "->")[k % 5], dag, Not(dag) if k % 2 else dag)
    f = compile_expr(dag)
    assert f.__code__.co_filename == "<spec>"  # compiled, not the fallback
    assert bool(f(cur, nxt)) == bool(evaluate(dag, cur, nxt))
    assert bool(evaluate_iterative(dag, cur, nxt)) == bool(evaluate(dag, cur, nxt))


def _deep(n: int) -> tuple[Expr, Expr, Expr, Expr]:
    """A Not chain, a left `&`/`|` chain, a right `->` chain and a deep sum, each of depth n."""
    nots: Expr = Var("a")
    for _ in range(n):
        nots = Not(nots)
    left: Expr = BoolConst(True)
    for k in range(n):
        left = BinOp("&" if k % 3 else "|", left, Compare("!=", Var("x", True), IntConst(k + 6)))
    right: Expr = Var("b")
    for k in range(n):
        right = BinOp("->", Compare("<", Var("y"), IntConst(-4 - k)), right)
    total: Expr = Var("x")
    for _ in range(n):
        total = Add(total, IntConst(1))
    return nots, left, right, Compare("=", total, Add(Var("y", True), IntConst(n)))


@pytest.mark.parametrize("n", [300, 900])
def test_deep_formulas_agree_with_evaluate(n: int) -> None:
    cases = _deep(n)
    fns = [compile_expr(e) for e in cases]
    assert all(f.__code__.co_filename == "<spec>" for f in fns)
    for a, b, x, y in itertools.product([False, True], [False, True], [0, 3], [-3, 3]):
        cur, nxt = {"a": a, "b": b, "x": x, "y": y}, {"a": b, "b": a, "x": 5 - x, "y": x - 3}
        for e, f in zip(cases, fns, strict=True):
            assert bool(f(cur, nxt)) == bool(evaluate(e, cur, nxt))


def test_very_deep_formulas_beyond_recursion() -> None:
    n = 5000  # spec.evaluate would exceed Python's recursion limit
    nots, left, right, total = _deep(n)
    clauses = compile_clauses([nots, left, right, total])
    for a, x in itertools.product([False, True], [0, 5]):
        cur, nxt = {"a": a, "b": False, "x": x, "y": 0}, {"x": x, "y": x}
        want = [a, True, True, True]  # n even; x' never >= 6; y < -4 - k never holds
        assert [bool(compile_expr(e)(cur, nxt)) for e in (nots, left, right, total)] == want
        assert [bool(evaluate_iterative(e, cur, nxt)) for e in (nots, left, right, total)] \
            == want
        assert clauses(cur, nxt) == (0 if not a else -1)


def test_fallback_when_python_cannot_compile(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(explicit_eval, "_MAX_DEPTH", 10**9)  # no hoisting: too nested for Python
    nots = _deep(5000)[0]
    f = compile_expr(nots)
    assert f.__code__.co_filename != "<spec>"
    assert f({"a": True}, None) is True
    check = compile_clauses([BoolConst(True), nots])
    assert check({"a": False}, None) == 1 and check({"a": True}, None) == -1


def test_primed_reference_without_next_state_is_a_key_error() -> None:
    with pytest.raises(KeyError, match="no next state"):
        evaluate_iterative(Var("a", True), {"a": True})


def test_conjoin() -> None:
    assert conjoin([]) == BoolConst(True)
    e = conjoin([Var("a"), Var("b"), Var("a", True)])
    assert e == BinOp("&", BinOp("&", Var("a"), Var("b")), Var("a", True))


# --------------------------------------------------------------------------- formatting


@SETTINGS
@given(_formulas(st.integers(0, 20)), VALS, VALS)
def test_format_formula_reads_back_with_the_same_meaning(e: Expr, cur: dict, nxt: dict) -> None:
    text = format_compact(e)
    back = parse_formula(text, SPEC)
    assert bool(evaluate(back, cur, nxt)) == bool(evaluate(e, cur, nxt)), text


def test_format_formula_uses_few_parentheses() -> None:
    e = BinOp("->", BinOp("|", Var("a"), Var("b")), BinOp("&", Var("c", True), Not(Var("d"))))
    assert format_compact(e) == "a | b -> c' & !d"
    assert format_compact(BinOp("^", BinOp("|", Var("a"), Var("b")), Var("c"))) == "a | b ^ c"
    assert format_compact(BinOp("|", BinOp("^", Var("a"), Var("b")), Var("c"))) == "(a ^ b) | c"
    assert format_compact(Not(Compare("=", Add(Var("x"), IntConst(1)), IntConst(-2)))) \
        == "!(x + 1 = -2)"
    assert len(format_compact(_deep(5000)[0])) == 5001


# --------------------------------------------------------------------------- enumeration


def _holds(exprs: Sequence[Expr], cur: Mapping, nxt: Mapping) -> bool:
    return all(evaluate(e, cur, nxt) for e in exprs)


@SETTINGS
@given(st.lists(FORMULAS, max_size=5), VALS, st.booleans(),
       st.sets(st.sampled_from([v.name for v in VARS]), min_size=1))
def test_enumerator_agrees_with_brute_force(exprs: list[Expr], ctx: dict, primed: bool,
                                            chosen: set[str]) -> None:
    pool = [v for v in VARS if v.name in chosen]
    enum = Enumerator(pool, exprs, primed=primed)
    if primed:  # primed references to the other variables read `fixed`
        fixed = {n: ctx[n] for n in ctx if n not in chosen}
        want = [x for x in _product(pool) if _holds(exprs, ctx, {**fixed, **x})]
    else:
        fixed = ctx
        want = [x for x in _product(pool) if _holds(exprs, {**ctx, **x}, ctx)]
    got = list(enum.run(ctx, fixed))
    assert got == want  # the same valuations, in lexicographic order
    assert list(enum.rows(ctx, fixed)) == [tuple(x.values()) for x in want]
    assert sorted(enum.order) == sorted(v.name for v in pool)
    reads = {n for e in exprs for n, p in variables_of(e) if not (p == primed and n in chosen)}
    assert enum.context == frozenset(reads)


def test_enumerator_on_clauses_with_a_fixed_context() -> None:
    x, y = Var("x", True), Var("y", True)
    exprs = [Compare("<=", Add(x, y), IntConst(2)), BinOp("->", Var("a", True), Compare(
        "=", x, Var("x"))), Compare(">", y, IntConst(9))]  # the last never holds: y <= 3
    assert list(legal_assignments(VARS[2:], exprs[:1], {"x": 1}, primed=True)) == [
        {"x": x_, "y": y_} for x_ in range(6) for y_ in range(-3, 4) if x_ + y_ <= 2]
    enum = Enumerator(VARS[2:], exprs, primed=True)
    assert list(enum.run({"x": 1}, {"a": False})) == []
    enum = Enumerator(VARS[2:], exprs[:2], primed=True)
    got = list(enum.run({"x": 1}, {"a": True}))
    assert got == [{"x": 1, "y": y_} for y_ in range(-3, 2)]


def test_variable_order_completes_clauses_early() -> None:
    v = {x.name: x for x in VARS}
    order = variable_order(VARS, [{"x", "y"}, {"a"}, {"y"}])
    assert [x.name for x in order] == ["y", "a", "x", "b"]  # y: completes one, read by two
    assert variable_order(VARS, []) == list(VARS)
    assert variable_order([v["x"]], [set()]) == [v["x"]]


def test_enumerator_without_variables() -> None:
    enum = Enumerator([], [Var("a")], primed=False)
    assert list(enum.run({"a": True})) == [{}]
    assert list(enum.run({"a": False})) == []
