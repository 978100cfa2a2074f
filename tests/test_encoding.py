"""Bit encoding: Slugs' names and order, range constraints, exact comparisons and `+`."""

from __future__ import annotations

import itertools
import time

import pytest

from synthesis.encoding import Encoding, bit_count, bit_names
from synthesis.game import compile_spec
from synthesis.spec import (
    Add,
    BinOp,
    Clause,
    Compare,
    IntConst,
    Not,
    Spec,
    SpecError,
    Var,
    Variable,
)

OPS = {
    "=": lambda a, b: a == b,
    "!=": lambda a, b: a != b,
    "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
}


def test_bit_names_follow_slugs() -> None:
    assert bit_names(Variable.integer("x", 0, 20)) == (
        "x@0.0.20", "x@1", "x@2", "x@3", "x@4")
    assert bit_names(Variable.integer("BL", 0, 30))[0] == "BL@0.0.30"
    assert bit_names(Variable.integer("y", 3, 6)) == ("y@0.3.6", "y@1")
    assert bit_names(Variable.boolean("door")) == ("door",)
    assert bit_count(Variable.integer("k", 5, 5)) == 0
    assert bit_count(Variable.integer("k", 0, 1)) == 1
    assert bit_count(Variable.integer("k", 0, 2)) == 2
    assert bit_count(Variable.integer("k", 0, 16)) == 5


def _spec() -> Spec:
    return Spec(env_vars=(Variable.integer("x", 0, 20), Variable.boolean("b")),
                sys_vars=(Variable.integer("y", 3, 9),))


def test_order_interleaves_primed_copies() -> None:
    enc = Encoding(_spec(), reorder=False)
    assert enc.input_bits == ("x@0.0.20", "x@1", "x@2", "x@3", "x@4", "b")
    assert enc.output_bits_primed == ("y@0.3.9'", "y@1'", "y@2'")
    for b in enc.unprimed_bits:
        assert enc.bdd.level_of_var(b + "'") == enc.bdd.level_of_var(b) + 1


def test_range_constraints_go_to_the_owner() -> None:
    game = compile_spec(_spec())
    bdd = game.bdd
    # x:0...20 (21 values) and y:3...9 (7 values) are not powers of two
    x_ok = game.expr_to_bdd(Compare("<=", Var("x"), IntConst(20)))
    y_ok = game.expr_to_bdd(Compare("<=", Var("y"), IntConst(9)))
    assert game.env_init == x_ok
    assert game.sys_init == y_ok
    assert game.env_trans == game.prime(x_ok)
    assert game.sys_trans == game.prime(y_ok)
    assert game.count_states(game.legal) == 21 * 2 * 7
    pow2 = compile_spec(Spec(env_vars=(Variable.integer("x", 4, 11),)))
    assert pow2.env_init == pow2.bdd.true and pow2.env_trans == pow2.bdd.true
    assert bdd.false != bdd.true


def _valuations(spec: Spec):
    names = [v.name for v in spec.variables]
    for values in itertools.product(*(v.values() for v in spec.variables)):
        yield dict(zip(names, values, strict=True))


def _truth(enc: Encoding, u, val, nxt=None) -> bool:
    bits = enc.encode_state(val)
    if nxt is not None:
        bits.update(enc.encode_state(nxt, primed=True))
    r = enc.bdd.let(bits, u)
    assert r in (enc.bdd.true, enc.bdd.false)
    return r == enc.bdd.true


CONSTANTS = (*range(-3, 33), 63, 64, 100, 1000)


@pytest.mark.parametrize("op", sorted(OPS))
def test_comparisons_are_exact_on_every_value(op: str) -> None:
    spec = _spec()
    enc = Encoding(spec, reorder=False)
    cmp = OPS[op]
    vals = list(_valuations(spec))
    for c in CONSTANTS:
        cases = [
            (Compare(op, Var("x"), IntConst(c)), lambda v, c=c: cmp(v["x"], c)),
            (Compare(op, IntConst(c), Var("y")), lambda v, c=c: cmp(c, v["y"])),
            (Compare(op, Add(Var("x"), Var("y")), IntConst(c)),
             lambda v, c=c: cmp(v["x"] + v["y"], c)),
            (Compare(op, Var("x"), Add(Var("y"), IntConst(c))),
             lambda v, c=c: cmp(v["x"], v["y"] + c)),
            (Compare(op, Add(IntConst(c), Var("y")), Add(Var("x"), IntConst(2))),
             lambda v, c=c: cmp(c + v["y"], v["x"] + 2)),
        ]
        for expr, want in cases:
            u = enc.expr_to_bdd(expr)
            for v in vals[::3] if c > 40 else vals:
                assert _truth(enc, u, v) == want(v), (op, c, v)


def test_addition_with_primes_does_not_wrap() -> None:
    spec = Spec(env_vars=(Variable.integer("x", 0, 7),), sys_vars=(Variable.integer("z", 2, 4),))
    enc = Encoding(spec, reorder=False)
    vals = list(_valuations(spec))
    for c in range(0, 12):
        for op, cmp in OPS.items():
            expr = Compare(op, Var("x", True), Add(Add(Var("x"), Var("z", True)), IntConst(c)))
            u = enc.expr_to_bdd(expr)
            for cur in vals:
                for nxt in vals:
                    assert _truth(enc, u, cur, nxt) == cmp(nxt["x"], cur["x"] + nxt["z"] + c)


def test_out_of_range_constants_compare_as_numbers() -> None:
    game = compile_spec(Spec(env_vars=(Variable.integer("x", 0, 20),)))
    legal = game.legal
    eq21 = game.expr_to_bdd(Compare("=", Var("x"), IntConst(21)))
    lt21 = game.expr_to_bdd(Compare("<", Var("x"), IntConst(21)))
    succ = game.expr_to_bdd(Compare("=", Add(Var("x"), IntConst(1)), IntConst(21)))
    assert eq21 & legal == game.bdd.false
    assert lt21 & legal == legal
    assert game.count_states(succ & legal) == 1  # x = 20: 20 + 1 = 21, no wrap-around


def test_encode_decode_round_trip() -> None:
    spec = _spec()
    enc = Encoding(spec, reorder=False)
    for v in _valuations(spec):
        bits = enc.encode_state(v)
        bits.update(enc.encode_state(v, primed=True))
        out = enc.decode(bits)
        assert {k: out[k] for k in v} == v
        assert {k: out[k + "'"] for k in v} == v
    with pytest.raises(SpecError):
        enc.encode_state({"x": 21})
    with pytest.raises(SpecError):
        enc.encode_state({"nope": 1})


def test_shared_subformulas_compile_once() -> None:
    spec = Spec(env_vars=(Variable.boolean("a"), Variable.boolean("b")))
    e = BinOp("^", Var("a"), Var("b"))
    for _ in range(300):  # a DAG of depth 300; as a tree it would have 2**300 leaves
        e = BinOp("<->", e, Not(e))
    enc = Encoding(spec, reorder=False)
    start = time.perf_counter()
    u = enc.expr_to_bdd(e)
    assert time.perf_counter() - start < 2.0
    assert u == enc.bdd.false  # (f <-> !f) is FALSE


@pytest.mark.parametrize(
    ("section", "expr", "needle"),
    [
        ("env_init", Var("y"), "output 'y' not allowed in ENV_INIT"),
        ("env_init", Var("b", True), "primed"),
        ("sys_init", Var("b", True), "primed"),
        ("env_safety", Compare("=", Var("y", True), IntConst(3)), "primed output y'"),
        ("sys_safety", Var("q"), "undeclared variable 'q'"),
        ("sys_safety", Compare("<", Var("b"), IntConst(1)), "Boolean variable b used as an"),
        ("env_prog", Var("x"), "integer variable x used as a formula"),
    ],
)
def test_bad_sections_are_rejected_with_line(section: str, expr, needle: str) -> None:
    spec = _spec().replace(**{section: (Clause(expr, line=12),), "source": "spec.txt"})
    with pytest.raises(SpecError) as info:
        compile_spec(spec)
    assert str(info.value).startswith("spec.txt:12:")
    assert needle in str(info.value)
