"""Bit-level encoding of a Spec's variables and expressions into BDDs, as Slugs does it.

Integers ``v:lo...hi`` are stored as the unsigned number ``v - lo`` in
``n = ceil(log2(hi - lo + 1))`` bits, little-endian, named as Slugs' structured-format compiler
names them (``v@0.lo.hi``, ``v@1``, ``v@2``, ...; a Boolean keeps its own name); the primed copy
of bit ``b`` is ``b'``. The initial BDD order interleaves every bit with its primed copy (inputs
first, then outputs, in declaration order); dynamic reordering may then move every bit freely
(tying each pair together as a CUDD group did the same BDD work on basicEvasion, within 3 %).

Integer terms compile to a :class:`Term`: a little-endian vector of bit BDDs plus an integer
offset, whose value is ``unsigned(bits) + offset``. Addition is a ripple-carry adder that keeps
the final carry (no wrap-around), constants fold into the offset, and a comparison moves the
offset difference to one side as a constant, so every comparison is on true integer values
(for ``x:0...20``: ``x = 21`` is FALSE and ``x < 21`` is TRUE).

When a range size is not a power of two, Slugs adds ``v - lo <= hi - lo`` to the owner's INIT
and the primed copy to the owner's TRANS; :meth:`Encoding.range_constraint` builds exactly that.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from synthesis.bdd import BDDManager, Kit, kit_for, make_manager
from synthesis.coder import Coder, bit_count, bit_names, prime_name, value_bits
from synthesis.record import Record
from synthesis.spec import (
    Add,
    BinOp,
    Bit,
    BoolConst,
    Compare,
    Expr,
    IntConst,
    Not,
    Spec,
    SpecError,
    Valuation,
    Var,
    Variable,
    children,
)

__all__ = ["Encoding", "Term", "bit_count", "bit_names", "prime_name"]

BDD = Any
"""A node of the backend (``dd.cudd.Function`` or ``dd.autoref.Function``)."""


class Term(Record, frozen=True):
    """An integer term: value = unsigned(bits) + offset (bits little-endian BDDs).

    ``top`` bounds unsigned(bits) over every assignment (``2**len(bits) - 1`` for a variable's
    bits; the sum of the operands' bounds for a sum), so a sum needs only
    ``top.bit_length()`` bits: the adder drops carries that are provably 0.
    """

    bits: tuple[BDD, ...]
    offset: int
    top: int = -1

    def __post_init__(self) -> None:
        if self.top < 0:
            object.__setattr__(self, "top", (1 << len(self.bits)) - 1)


class Encoding:
    """Variables of a Spec declared as BDD bits, with expression compilation.

    Attributes:
        spec: The specification (never modified).
        bdd: The BDD manager holding the bits.
        kit: Backend-bound primitives (relational products, swapping).
        bits: Variable name -> its unprimed bit names (little-endian).
        input_bits, output_bits: Unprimed bit names of inputs / outputs, in order.
        input_bits_primed, output_bits_primed: Their primed copies.
    """

    def __init__(self, spec: Spec, *, reorder: bool | str = True,
                 bdd: BDDManager | None = None):
        """Declares the bits of `spec` in `bdd` (a new manager when None)."""
        self.spec = spec
        self.coder = Coder(spec.variables)
        self.bdd = (make_manager(reorder=reorder, variables=2 * len(self.coder.names))
                    if bdd is None else bdd)
        self.kit: Kit = kit_for(self.bdd)
        self.bits: dict[str, tuple[str, ...]] = dict(
            zip((v.name for v in spec.variables), self.coder.bits, strict=True))
        self.input_bits = tuple(b for v in spec.env_vars for b in self.bits[v.name])
        self.output_bits = tuple(b for v in spec.sys_vars for b in self.bits[v.name])
        self.input_bits_primed = tuple(prime_name(b) for b in self.input_bits)
        self.output_bits_primed = tuple(prime_name(b) for b in self.output_bits)
        self.prime_pairs = {b: prime_name(b) for b in (*self.input_bits, *self.output_bits)}
        self._declare()
        self._memo: dict[int, tuple[Expr, BDD | Term]] = {}

    # ------------------------------------------------------------------ declaration

    def _declare(self) -> None:
        existing = set(self.bdd.vars)
        order = [n for b in (*self.input_bits, *self.output_bits) for n in (b, prime_name(b))]
        clash = [n for n in order if n in existing]
        if clash:
            raise SpecError(f"BDD manager already has variable {clash[0]!r}")
        for name in order:
            self.bdd.declare(name)

    @property
    def unprimed_bits(self) -> tuple[str, ...]:
        """All unprimed bits: inputs then outputs."""
        return (*self.input_bits, *self.output_bits)

    @property
    def primed_bits(self) -> tuple[str, ...]:
        """All primed bits: inputs then outputs."""
        return (*self.input_bits_primed, *self.output_bits_primed)

    # ------------------------------------------------------------------ priming

    def prime(self, u: BDD) -> BDD:
        """Renames unprimed bits to primed ones (`u` must not contain primed bits)."""
        return self.kit.swap(u, self.prime_pairs)

    def unprime(self, u: BDD) -> BDD:
        """Renames primed bits to unprimed ones (`u` must not contain unprimed bits)."""
        return self.kit.swap(u, self.prime_pairs)

    # ------------------------------------------------------------------ states

    def encode_state(self, valuation: Valuation, *, primed: bool = False) -> dict[str, bool]:
        """Bit assignment of a (partial) valuation of variables.

        Args:
            valuation: Variable name -> value (ints within the declared range, bools).
            primed: Produce primed bit names.

        Raises:
            SpecError: Unknown variable or a value outside its range / of the wrong type.
        """
        out: dict[str, bool] = {}
        for name, value in valuation.items():
            try:
                var = self.spec.var(name)
            except KeyError:
                raise SpecError(f"unknown variable {name!r}") from None
            tick = "'" if primed else ""
            for bit, one in zip(self.bits[name], value_bits(var, _check_value(var, value)),
                                strict=True):
                out[bit + tick] = bool(one)
        return out

    def decode(self, assignment: Mapping[str, bool]) -> dict[str, int | bool]:
        """Variable values of a bit assignment; primed variables get a trailing ``'``.

        Variables none of whose bits are assigned are left out; missing bits read as 0.
        """
        return {**self.coder.decode_partial(assignment),
                **self.coder.decode_partial(assignment, primed=True, suffix="'",
                                            constants=False)}

    def state_bdd(self, valuation: Valuation, *, primed: bool = False) -> BDD:
        """The cube of a (partial) valuation."""
        return self.bdd.cube(self.encode_state(valuation, primed=primed))

    def count_states(self, u: BDD) -> int:
        """Number of assignments to the unprimed bits satisfying `u` (over unprimed bits)."""
        support = self.bdd.support(u)
        extra = support - set(self.unprimed_bits)
        if extra:
            raise ValueError(f"count_states: BDD depends on non-state bits {sorted(extra)[:3]}")
        return int(round(self.bdd.count(u, nvars=len(self.unprimed_bits))))

    # ------------------------------------------------------------------ range constraints

    def range_constraint(self, var: Variable, *, primed: bool = False) -> BDD | None:
        """``v - lo <= hi - lo`` over `var`'s bits, or None when the range is a power of two."""
        n = bit_count(var)
        if var.is_bool or 2**n == var.size:
            return None
        bits = tuple(self._bit(b, primed) for b in self.bits[var.name])
        return self._less(bits, self._const_vector(var.size), strict=True)

    def legal(self, variables: Iterable[Variable], *, primed: bool = False) -> BDD:
        """Conjunction of the range constraints of `variables`."""
        u = self.bdd.true
        for var in variables:
            c = self.range_constraint(var, primed=primed)
            if c is not None:
                u &= c
        return u

    # ------------------------------------------------------------------ expressions

    def expr_to_bdd(self, expr: Expr) -> BDD:
        """Compiles a Boolean formula.

        Raises:
            SpecError: Undeclared variable, or a Boolean/integer type mismatch.
        """
        r = self._compile(expr)
        if isinstance(r, Term):
            raise SpecError(f"integer {_show(expr)} used as a formula")
        return r

    def term(self, expr: Expr) -> Term:
        """Compiles an integer term."""
        r = self._compile(expr)
        if not isinstance(r, Term):
            raise SpecError(f"Boolean {_show(expr)} used as an integer")
        return r

    def _bit(self, name: str, primed: bool) -> BDD:
        return self.bdd.var(prime_name(name) if primed else name)

    def _compile(self, root: Expr) -> BDD | Term:
        """Post-order compilation with an explicit stack (deep formulas, shared subtrees).

        A sum is compiled as a whole: its operands (through every nested ``+``) are added in a
        balanced tree, so a chain of n terms costs O(n) adder bits, not O(n^2) as a
        left-nested chain of ripple adders would.
        """
        memo = self._memo
        stack: list[tuple[Expr, bool]] = [(root, False)]
        operands: dict[int, list[Expr]] = {}
        while stack:
            e, expanded = stack.pop()
            hit = memo.get(id(e))
            if hit is not None and hit[0] is e:
                continue
            if isinstance(e, Add):
                if expanded:
                    terms = [self._term_of(k) for k in operands.pop(id(e))]
                    memo[id(e)] = (e, self._sum(terms))
                    continue
                leaves = _sum_operands(e)
                operands[id(e)] = leaves
                stack.append((e, True))
                stack.extend((k, False) for k in leaves)
                continue
            kids = children(e)
            if expanded or not kids:
                memo[id(e)] = (e, self._compile_node(e))
                continue
            stack.append((e, True))
            stack.extend((k, False) for k in kids)
        return memo[id(root)][1]

    def _done(self, e: Expr) -> BDD | Term:
        return self._memo[id(e)][1]

    def _formula_of(self, e: Expr) -> BDD:
        r = self._done(e)
        if isinstance(r, Term):
            raise SpecError(f"integer {_show(e)} used as a formula")
        return r

    def _term_of(self, e: Expr) -> Term:
        r = self._done(e)
        if not isinstance(r, Term):
            raise SpecError(f"Boolean {_show(e)} used as an integer")
        return r

    def _compile_node(self, e: Expr) -> BDD | Term:
        """One node, its children already compiled."""
        if isinstance(e, BoolConst):
            return self.bdd.true if e.value else self.bdd.false
        if isinstance(e, IntConst):
            return Term((), int(e.value))
        if isinstance(e, Var):
            return self._var(e)
        if isinstance(e, Bit):
            return self._bit_ref(e)
        if isinstance(e, Not):
            return ~self._formula_of(e.arg)
        if isinstance(e, BinOp):
            return self._binop(e.op, self._formula_of(e.left), self._formula_of(e.right))
        if isinstance(e, Add):
            return self._add(self._term_of(e.left), self._term_of(e.right))
        if isinstance(e, Compare):
            return self._compare(e.op, self._term_of(e.left), self._term_of(e.right))
        raise SpecError(f"unknown expression node {type(e).__name__}")

    def _var(self, e: Var) -> BDD | Term:
        try:
            var = self.spec.var(e.name)
        except KeyError:
            raise SpecError(f"undeclared variable {e.name!r}") from None
        bits = tuple(self._bit(b, e.primed) for b in self.bits[e.name])
        if var.is_bool:
            return bits[0]
        return Term(bits, var.lo)

    def _bit_ref(self, e: Bit) -> BDD:
        try:
            var = self.spec.var(e.name)
        except KeyError:
            raise SpecError(f"undeclared variable {e.name!r}") from None
        names = self.bits[e.name]
        if var.is_bool or (var.lo, var.hi) != (e.lo, e.hi) or not 0 <= e.index < len(names):
            raise SpecError(f"{e.bit_name} is not a bit of {var.declaration()}")
        return self._bit(names[e.index], e.primed)

    def _binop(self, op: str, a: BDD, b: BDD) -> BDD:
        if op == "&":
            return a & b
        if op == "|":
            return a | b
        if op == "->":
            return ~a | b
        if op == "<->":
            return a.equiv(b)
        if op == "^":
            return ~a.equiv(b)
        raise SpecError(f"unknown operator {op!r}")

    # ------------------------------------------------------------------ arithmetic

    def _add(self, a: Term, b: Term) -> Term:
        top = a.top + b.top
        return Term(self._adder(a.bits, b.bits, top.bit_length()), a.offset + b.offset, top)

    def _sum(self, terms: Sequence[Term]) -> Term:
        """The sum of `terms`, added pairwise in a balanced tree (exact, no wrap-around)."""
        level = list(terms)
        while len(level) > 1:
            nxt = [self._add(level[k], level[k + 1]) for k in range(0, len(level) - 1, 2)]
            if len(level) % 2:
                nxt.append(level[-1])
            level = nxt
        return level[0]

    def _adder(self, a: Sequence[BDD], b: Sequence[BDD], width: int | None = None
               ) -> tuple[BDD, ...]:
        """Ripple-carry sum of two unsigned little-endian vectors, carry kept (no wrap).

        With `width`, only that many low bits are built: the caller knows the sum fits.
        """
        if not a:
            return tuple(b)
        if not b:
            return tuple(a)
        f = self.bdd.false
        n = max(len(a), len(b))
        size = n + 1 if width is None else max(width, 0)
        carry = f
        out = []
        for i in range(min(n, size)):
            x = a[i] if i < len(a) else f
            y = b[i] if i < len(b) else f
            half = ~x.equiv(y)
            out.append(~half.equiv(carry))
            carry = (x & y) | (carry & half)
        if size > n:
            out.append(carry)
        return tuple(out)

    def _const_vector(self, value: int) -> tuple[BDD, ...]:
        return tuple(self.bdd.true if bit else self.bdd.false
                     for bit in _const_bits(value, value.bit_length()))

    def _compare(self, op: str, a: Term, b: Term) -> BDD:
        """`a op b` on true integer values."""
        d = b.offset - a.offset  # a op b  <=>  ua op ub + d
        ua, ub = a.bits, b.bits
        if d > 0:
            ub = self._adder(ub, self._const_vector(d))
        elif d < 0:
            ua = self._adder(ua, self._const_vector(-d))
        if op == "=":
            return self._equal(ua, ub)
        if op == "!=":
            return ~self._equal(ua, ub)
        if op == "<":
            return self._less(ua, ub, strict=True)
        if op == "<=":
            return self._less(ua, ub, strict=False)
        if op == ">":
            return self._less(ub, ua, strict=True)
        if op == ">=":
            return self._less(ub, ua, strict=False)
        raise SpecError(f"unknown comparison {op!r}")

    def _equal(self, a: Sequence[BDD], b: Sequence[BDD]) -> BDD:
        f = self.bdd.false
        u = self.bdd.true
        for i in range(max(len(a), len(b))):
            x = a[i] if i < len(a) else f
            y = b[i] if i < len(b) else f
            u &= x.equiv(y)
        return u

    def _less(self, a: Sequence[BDD], b: Sequence[BDD], *, strict: bool) -> BDD:
        """unsigned(a) < unsigned(b) (or <= when not strict), built from the LSB up."""
        f = self.bdd.false
        lt = f if strict else self.bdd.true
        for i in range(max(len(a), len(b))):
            x = a[i] if i < len(a) else f
            y = b[i] if i < len(b) else f
            lt = (~x & y) | (x.equiv(y) & lt)
        return lt



def _const_bits(value: int, width: int) -> tuple[bool, ...]:
    """Little-endian bits of a non-negative constant, at least `width` long."""
    n = max(width, value.bit_length())
    return tuple(bool((value >> i) & 1) for i in range(n))


def _check_value(var: Variable, value: int | bool) -> int | bool:
    if var.is_bool:
        if not isinstance(value, bool | int) or value not in (0, 1):
            raise SpecError(f"variable {var.name}: {value!r} is not a Boolean value")
        return value
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(f"variable {var.name}: {value!r} is not an integer")
    if not var.lo <= value <= var.hi:
        raise SpecError(f"variable {var.name}: {value} outside {var.lo}...{var.hi}")
    return value


def _show(e: Expr) -> str:
    """Short description of a node for error messages."""
    if isinstance(e, Var):
        return f"variable {e.name}{chr(39) if e.primed else ''}"
    if isinstance(e, BoolConst):
        return "TRUE" if e.value else "FALSE"
    if isinstance(e, IntConst):
        return f"constant {e.value}"
    return {Not: "negation", BinOp: "Boolean formula", Compare: "comparison",
            Add: "sum"}.get(type(e), "expression")


def _sum_operands(e: Add) -> list[Expr]:
    """The non-sum operands of a sum, through every nested ``+``, left to right (iterative)."""
    out: list[Expr] = []
    stack: list[Expr] = [e]
    while stack:
        n = stack.pop()
        if isinstance(n, Add):
            stack.extend((n.right, n.left))
        else:
            out.append(n)
    return out
