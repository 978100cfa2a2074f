"""Explicit evaluation of spec formulas: compiled Python checks and legal-assignment search.

The one place where the spec AST (:mod:`synthesis.spec`) is turned into fast Python functions
over valuations (``Mapping[str, int | bool]``): ``c`` holds the current-state values read by
unprimed references, ``n`` the next-state values read by primed ones. The verifier
(:mod:`synthesis.check`), the strategy's input checks, the runtime monitors and the abstract
game all use it; it shares nothing with the BDD solver.

Compilation (:func:`compile_expr`, :func:`compile_clauses`, :func:`compile_mask`,
:func:`compile_failure_mask`) emits Python source from the AST without recursion: chains of one
associative connective (``&``, ``|``) print flat and short-circuit, sub-DAGs reached more than
once (``.slugsin`` memory buffers) are computed once into locals, and subterms nested deeper
than a few dozen levels are hoisted into locals too, so arbitrarily deep formulas compile. Should
``compile()`` still fail, the function falls back to :func:`evaluate_iterative`, an explicit-stack
evaluator. Integer arithmetic is exact, as in :func:`synthesis.spec.evaluate`.

:class:`Enumerator` lists the values of some variables that satisfy a set of clauses by
backtracking, checking each clause as soon as every variable it reads is set.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from operator import itemgetter
from typing import Any

from synthesis.spec import (
    Add,
    BinOp,
    BoolConst,
    Clause,
    Compare,
    Expr,
    IntConst,
    Not,
    Spec,
    Var,
    Variable,
    variables_of,
)

__all__ = [
    "CheckFn",
    "ClauseCheck",
    "Enumerator",
    "MaskFn",
    "Value",
    "compile_clauses",
    "compile_expr",
    "compile_failure_mask",
    "compile_mask",
    "conjoin",
    "evaluate_iterative",
    "format_compact",
    "legal_assignments",
    "range_clause",
    "variable_order",
    "with_ranges",
]

Value = int | bool
Env = Mapping[str, Value] | None
CheckFn = Callable[[Mapping[str, Value], Env], Any]
"""A compiled formula: ``f(cur, nxt)`` gives its value (nxt may be None when unused)."""
ClauseCheck = Callable[[Mapping[str, Value], Env], int]
"""A compiled conjunction: ``f(cur, nxt)`` gives the index of the first failing clause, or -1."""
MaskFn = Callable[[Mapping[str, Value], Env], int]
"""Compiled formulas: ``f(cur, nxt)`` gives a bit mask over them (bit i for formula i)."""

_MAX_DEPTH = 40
"""Nesting depth after which a subterm is hoisted into a local (Python's parser stops at 200)."""
_CHAIN_OPS = {"&": "and", "|": "or"}
_CMP_PY = {"=": "==", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}


def _kids(n: Expr) -> tuple[Expr, ...]:
    if isinstance(n, Not):
        return (n.arg,)
    if isinstance(n, BinOp | Compare | Add):
        return (n.left, n.right)
    return ()


# --------------------------------------------------------------------------- source emitter


class _Emitter:
    """Turns expression DAGs into Python source lines of one function body.

    Temporaries persist across the expressions of one function, so a subterm shared between
    clauses is computed once (before the first clause that uses it).
    """

    def __init__(self) -> None:
        self.lines: list[str] = []
        self._names: dict[int, str] = {}
        self._alive: list[Expr] = []  # keeps hoisted nodes alive so their ids stay unique

    def _temp(self, n: Expr, code: str) -> str:
        name = f"t{len(self._names)}"
        self.lines.append(f"    {name} = {code}")
        self._names[id(n)] = name
        self._alive.append(n)
        return name

    def expr(self, root: Expr) -> str:
        """Python source of `root`, after appending the temporaries it needs to :attr:`lines`."""
        refs = _parent_counts(root)

        def units(n: Expr) -> tuple[Expr, ...]:
            """The subterms rendered directly inside `n` (operands of a flattened chain)."""
            if isinstance(n, BinOp) and n.op in _CHAIN_OPS:
                return tuple(_chain(n, refs, self._names))
            return _kids(n)

        code: dict[int, tuple[str, int]] = {}
        pending: dict[int, tuple[Expr, ...]] = {}
        work: list[Expr] = [root]
        while work:
            n = work[-1]
            k = id(n)
            if k in code:
                work.pop()
                continue
            if k in self._names:
                code[k] = (self._names[k], 0)
                work.pop()
                continue
            parts = pending.get(k)
            if parts is None:
                pending[k] = parts = units(n)
                work.extend(p for p in parts if id(p) not in code)
                continue
            work.pop()
            src, depth = _render(n, [code[id(p)] for p in parts])
            if depth > _MAX_DEPTH or (refs[k] > 1 and depth > 0):
                src, depth = self._temp(n, src), 0
            code[k] = (src, depth)
        return code[id(root)][0]


def _parent_counts(root: Expr) -> dict[int, int]:
    """How many parent edges reach each node of the DAG (the root counts one)."""
    refs: dict[int, int] = {}
    stack = [root]
    while stack:
        n = stack.pop()
        refs[id(n)] = refs.get(id(n), 0) + 1
        if refs[id(n)] == 1:
            stack.extend(_kids(n))
    return refs


def _chain(n: BinOp, refs: Mapping[int, int], hoisted: Mapping[int, str]) -> list[Expr]:
    """Operands of the chain of `n`'s connective through unshared, unhoisted nodes, in order."""
    out: list[Expr] = []
    stack: list[Expr] = [n.right, n.left]
    while stack:
        m = stack.pop()
        if (isinstance(m, BinOp) and m.op == n.op and refs.get(id(m), 0) == 1
                and id(m) not in hoisted):
            stack.extend((m.right, m.left))
        else:
            out.append(m)
    return out


def _render(n: Expr, parts: list[tuple[str, int]]) -> tuple[str, int]:
    """Source of one node from its rendered units, with its nesting depth."""
    if isinstance(n, BoolConst):
        return ("True" if n.value else "False"), 0
    if isinstance(n, IntConst):
        return f"({n.value})" if n.value < 0 else str(n.value), 0
    if isinstance(n, Var):
        return f"{'n' if n.primed else 'c'}[{n.name!r}]", 0
    depth = max(d for _, d in parts) + 1
    src = [s for s, _ in parts]
    if isinstance(n, Not):
        return f"(not {src[0]})", depth
    if isinstance(n, Add):
        return f"({src[0]} + {src[1]})", depth
    if isinstance(n, Compare):
        return f"({src[0]} {_CMP_PY[n.op]} {src[1]})", depth
    if n.op in _CHAIN_OPS:  # type: ignore[union-attr]
        return "(" + f" {_CHAIN_OPS[n.op]} ".join(src) + ")", depth  # type: ignore[union-attr]
    a, b = src
    if n.op == "->":  # type: ignore[union-attr]
        return f"((not {a}) or {b})", depth
    if n.op == "<->":  # type: ignore[union-attr]
        return f"(bool({a}) == bool({b}))", depth
    return f"(bool({a}) != bool({b}))", depth


def _build(exprs: Sequence[Expr], head: list[str], each: Callable[[int, str], str], tail: str,
           filename: str, fallback: Callable[[Mapping[str, Value], Env], Any]
           ) -> Callable[[Mapping[str, Value], Env], Any]:
    """Compiles ``def _f(c, n)``: `head`, then per formula its temporaries and `each(i, src)`."""
    try:
        em = _Emitter()
        body = list(head)
        for i, e in enumerate(exprs):
            em.lines = []
            src = em.expr(e)
            body.extend(em.lines)
            body.append(each(i, src))
        body.append(tail)
        scope: dict[str, Any] = {}
        source = "def _f(c, n):\n" + "\n".join(body) + "\n"
        exec(compile(source, filename, "exec"), scope)  # noqa: S102 - generated from our AST
        return scope["_f"]
    except (RecursionError, MemoryError, SyntaxError):
        return fallback


def compile_expr(e: Expr, *, filename: str = "<spec>") -> CheckFn:
    """Compiles one formula (or integer term) to a function of two valuations.

    Args:
        e: The expression.
        filename: Name shown in the generated code object (tracebacks, profiles).

    Returns:
        ``f(cur, nxt)`` giving the value of `e` (truthy/falsy for formulas, int for terms).
    """
    return _build([e], [], lambda _, src: f"    return {src}", "", filename,
                  lambda c, n: evaluate_iterative(e, c, n))


def compile_clauses(exprs: Sequence[Expr], *, filename: str = "<spec>") -> ClauseCheck:
    """Compiles a conjunction to one function giving the first failing conjunct.

    Args:
        exprs: The conjuncts, in order.
        filename: Name shown in the generated code object.

    Returns:
        ``f(cur, nxt)`` giving the index of the first conjunct that is false, or -1 when all
        hold. ``nxt`` may be None when no conjunct reads primed variables.
    """
    items = list(exprs)

    def slow(c: Mapping[str, Value], n: Env) -> int:
        return next((i for i, e in enumerate(items) if not evaluate_iterative(e, c, n)), -1)

    return _build(items, [], lambda i, src: f"    if not {src}: return {i}", "    return -1",
                  filename, slow)


def _mask_fn(exprs: Sequence[Expr], failing: bool, filename: str) -> MaskFn:
    items = list(exprs)
    test = "not " if failing else ""

    def slow(c: Mapping[str, Value], n: Env) -> int:
        return sum(1 << i for i, e in enumerate(items)
                   if bool(evaluate_iterative(e, c, n)) != failing)

    return _build(items, ["    m = 0"], lambda i, src: f"    if {test}{src}: m |= {1 << i}",
                  "    return m", filename, slow)


def compile_mask(exprs: Sequence[Expr], *, filename: str = "<spec>") -> MaskFn:
    """Compiles formulas to one function giving the bit mask of those that *hold*.

    Args:
        exprs: The formulas (bit i for ``exprs[i]``).
        filename: Name shown in the generated code object.
    """
    return _mask_fn(exprs, False, filename)


def compile_failure_mask(exprs: Sequence[Expr], *, filename: str = "<spec>") -> MaskFn:
    """Compiles clauses to one function giving the bit mask of those that *fail*.

    Args:
        exprs: The clauses (bit i for ``exprs[i]``).
        filename: Name shown in the generated code object.
    """
    return _mask_fn(exprs, True, filename)


# --------------------------------------------------------------------------- reference path


def evaluate_iterative(e: Expr, cur: Mapping[str, Value], nxt: Env = None) -> bool | int:
    """Evaluates `e` with an explicit stack: any depth, shared sub-DAGs evaluated once.

    Same values as :func:`synthesis.spec.evaluate` (which recurses), without short-circuits.

    Raises:
        KeyError: A referenced variable has no value (or `nxt` is None for a primed one).
    """
    memo: dict[int, bool | int] = {}
    stack: list[tuple[Expr, bool]] = [(e, False)]
    while stack:
        n, ready = stack.pop()
        k = id(n)
        if k in memo:
            continue
        if isinstance(n, BoolConst | IntConst):
            memo[k] = n.value
        elif isinstance(n, Var):
            src = nxt if n.primed else cur
            if src is None:
                raise KeyError(f"{n.name}' (no next state given)")
            memo[k] = src[n.name]
        elif not ready:
            stack.append((n, True))
            stack.extend((m, False) for m in _kids(n) if id(m) not in memo)
        elif isinstance(n, Not):
            memo[k] = not memo[id(n.arg)]
        else:
            memo[k] = _apply(n, memo[id(n.left)], memo[id(n.right)])  # type: ignore[union-attr]
    return memo[id(e)]


def _apply(n: Expr, a: bool | int, b: bool | int) -> bool | int:
    if isinstance(n, Add):
        return int(a) + int(b)
    if isinstance(n, Compare):
        x, y = int(a), int(b)
        return {"=": x == y, "!=": x != y, "<": x < y, "<=": x <= y, ">": x > y,
                ">=": x >= y}[n.op]
    p, q = bool(a), bool(b)
    return {"&": p and q, "|": p or q, "->": (not p) or q, "<->": p == q,
            "^": p != q}[n.op]  # type: ignore[union-attr]


def conjoin(exprs: Sequence[Expr]) -> Expr:
    """The left-nested conjunction of `exprs` (TRUE when empty)."""
    if not exprs:
        return BoolConst(True)
    out = exprs[0]
    for e in exprs[1:]:
        out = BinOp("&", out, e)
    return out


# --------------------------------------------------------------------------- formatting

_PREC = {"<->": 1, "->": 2, "^": 3, "|": 4, "&": 5}
"""Binding strength of the connectives, as in the structured-format parser."""
_CMP_PREC, _ADD_PREC, _NOT_PREC, _ATOM_PREC = 6, 7, 9, 10


def format_compact(e: Expr) -> str:
    """Structured-Slugs text of a formula with as few parentheses as precedence allows.

    For messages (a clause without source text). Binary connectives group from the left, so
    a right operand of the same precedence is parenthesized. Iterative: any depth. Unlike the
    file writer :func:`synthesis.parser.format_formula`, shared sub-DAGs print expanded.
    """
    text: dict[int, tuple[str, int]] = {}
    work: list[tuple[Expr, bool]] = [(e, False)]
    while work:
        n, ready = work.pop()
        if id(n) in text:
            continue
        if not ready and _kids(n):
            work.append((n, True))
            work.extend((m, False) for m in _kids(n) if id(m) not in text)
            continue
        text[id(n)] = _format_node(n, text)
    return text[id(e)][0]


def _format_node(n: Expr, text: Mapping[int, tuple[str, int]]) -> tuple[str, int]:
    def sub(m: Expr, need: int) -> str:
        s, prec = text[id(m)]
        return f"({s})" if prec < need else s

    if isinstance(n, BoolConst):
        return ("TRUE" if n.value else "FALSE"), _ATOM_PREC
    if isinstance(n, IntConst):
        return str(n.value), _ATOM_PREC
    if isinstance(n, Var):
        return n.name + ("'" if n.primed else ""), _ATOM_PREC
    if isinstance(n, Not):
        return "!" + sub(n.arg, _NOT_PREC), _NOT_PREC
    if isinstance(n, Add):
        return f"{sub(n.left, _ADD_PREC)} + {sub(n.right, _ADD_PREC + 1)}", _ADD_PREC
    if isinstance(n, Compare):
        return f"{sub(n.left, _ADD_PREC)} {n.op} {sub(n.right, _ADD_PREC)}", _CMP_PREC
    prec = _PREC[n.op]
    return f"{sub(n.left, prec)} {n.op} {sub(n.right, prec + 1)}", prec


# --------------------------------------------------------------------------- enumeration


def variable_order(variables: Sequence[Variable], uses: Sequence[set[str] | frozenset[str]]
                   ) -> list[Variable]:
    """A search order in which clauses become decidable early.

    Greedy: next the variable that completes the most clauses; ties go to the one read by more
    clauses, then to the smaller range, then to declaration order (so without clauses the
    order is the declared one). On the shared Slugs examples and the work-cell game this count
    beats weighting completions by range size (up to 2x faster, never slower).

    Args:
        variables: The variables to order.
        uses: Per clause, the names (among `variables`) it reads.
    """
    left = list(variables)
    rank = {v.name: i for i, v in enumerate(variables)}
    done: set[str] = set()
    order: list[Variable] = []
    while left:
        def score(v: Variable) -> tuple[int, int, int, int]:
            have = done | {v.name}
            complete = sum(1 for u in uses if v.name in u and u <= have)
            mentions = sum(1 for u in uses if v.name in u)
            return (complete, mentions, -v.size, -rank[v.name])

        best = max(left, key=score)
        left.remove(best)
        done.add(best.name)
        order.append(best)
    return order


class Enumerator:
    """Enumerates the valuations of some variables that satisfy a set of clauses.

    Backtracking search in :func:`variable_order`; each clause is checked as soon as every
    variable it reads (among `variables`, primed or not as selected) has a value, so large
    products are pruned early. The clauses are compiled once (one conjunction per search
    depth); :meth:`run` and :meth:`rows` may be called for many fixed contexts.

    Args:
        variables: The variables to assign (values within their declared range).
        clauses: Constraints (clauses or bare formulas) over the context and the variables.
        primed: True to assign next-state (primed) references, False for current ones.
    """

    def __init__(self, variables: Sequence[Variable], clauses: Sequence[Clause | Expr], *,
                 primed: bool) -> None:
        exprs = [c.expr if isinstance(c, Clause) else c for c in clauses]
        names = {v.name for v in variables}
        reads = [variables_of(e) for e in exprs]
        uses = [{n for n, p in r if p == primed and n in names} for r in reads]
        order = variable_order(variables, uses)
        index = {v.name: i for i, v in enumerate(order)}
        levels: list[list[Expr]] = [[] for _ in range(len(order) + 1)]
        for e, used in zip(exprs, uses, strict=True):
            levels[max((index[n] + 1 for n in used), default=0)].append(e)
        self._checks = [compile_clauses(lv) if lv else None for lv in levels]
        self._vars = [(v.name, tuple(v.values()), v.size) for v in order]
        self._primed = primed
        self.names: tuple[str, ...] = tuple(v.name for v in variables)
        """The assigned variables, in declaration order (the order of :meth:`rows`)."""
        self.order: tuple[str, ...] = tuple(v.name for v in order)
        """The assigned variables in search order."""
        self._resort = self.order != self.names
        self._row: Callable[[Mapping[str, Value]], tuple[Value, ...]] = (
            itemgetter(*self.names) if len(self.names) > 1
            else lambda a, names=self.names: tuple(a[n] for n in names))
        self.context = frozenset(n for r in reads for n, p in r
                                 if not (p == primed and n in names))
        """The names the clauses read from the context (not being assigned)."""

    def _search(self, cur: Mapping[str, Value], fixed: Env) -> Iterator[dict[str, Value]]:
        """Yields the working assignment at each solution (copy it before resuming)."""
        if self._primed:
            assign: dict[str, Value] = dict(fixed or {})
            c_view: Mapping[str, Value] = cur
            n_view: Env = assign
        else:
            assign = dict(cur)
            c_view, n_view = assign, fixed
        first, after, variables = self._checks[0], self._checks[1:], self._vars
        if first is not None and first(c_view, n_view) >= 0:
            return
        depth = len(variables)
        pos = [0] * depth
        k = 0
        while k >= 0:
            if k == depth:
                yield assign
                k -= 1
                continue
            name, values, size = variables[k]
            i = pos[k]
            if i == size:
                pos[k] = 0
                k -= 1
                continue
            assign[name] = values[i]
            pos[k] = i + 1
            chk = after[k]
            if chk is None or chk(c_view, n_view) < 0:
                k += 1

    def rows(self, cur: Mapping[str, Value], fixed: Env = None) -> Iterator[tuple[Value, ...]]:
        """Yields every satisfying valuation as a value tuple in the order of :attr:`names`.

        The tuples come in lexicographic order (each variable's values in declared order),
        whatever the search order, so results do not depend on the heuristic.

        Args:
            cur: Current-state values of the references not being assigned (the whole
                current state when assigning primed variables).
            fixed: Next-state values of other primed references (e.g. the next inputs when
                enumerating the system's answers).
        """
        row = self._row
        found = map(row, self._search(cur, fixed))
        return iter(sorted(found)) if self._resort else found

    def run(self, cur: Mapping[str, Value], fixed: Env = None) -> Iterator[dict[str, Value]]:
        """Like :meth:`rows`, yielding dicts name -> value (declaration order)."""
        names = self.names
        if self._resort:
            return (dict(zip(names, r, strict=True)) for r in self.rows(cur, fixed))
        return ({n: a[n] for n in names} for a in self._search(cur, fixed))


def legal_assignments(variables: Sequence[Variable], clauses: Sequence[Clause | Expr],
                      cur: Mapping[str, Value], *, primed: bool) -> Iterator[dict[str, Value]]:
    """Enumerates the valuations of `variables` satisfying every clause (see :class:`Enumerator`).

    Args:
        variables: The variables to assign.
        clauses: The constraints.
        cur: Fixed values of the other references.
        primed: True to assign primed references, False for current ones.

    Yields:
        Dicts name -> value of the assigned variables, in lexicographic value order.
    """
    yield from Enumerator(variables, clauses, primed=primed).run(cur)


# --------------------------------------------------------------------------- ranges


def _needs_range(v: Variable) -> bool:
    return not v.is_bool and (v.size & (v.size - 1)) != 0


def range_clause(v: Variable, primed: bool) -> Clause:
    """Slugs' range constraint ``lo <= v <= hi`` (primed or not) as a labelled clause."""
    ref = Var(v.name, primed)
    expr = BinOp("&", Compare("<=", IntConst(v.lo), ref), Compare("<=", ref, IntConst(v.hi)))
    mark = "'" if primed else ""
    return Clause(expr, 0, f"range of {v.name}", f"{v.lo} <= {v.name}{mark} <= {v.hi}")


def with_ranges(spec: Spec) -> dict[str, tuple[Clause, ...]]:
    """The spec's sections (tulip names) with Slugs' range constraints added to the owner's.

    Range constraints of integers whose range size is not a power of two go to the owner's INIT
    (unprimed) and TRANS (primed) sections; empty LIVENESS sections become the single line TRUE.
    """
    env_r = [v for v in spec.env_vars if _needs_range(v)]
    sys_r = [v for v in spec.sys_vars if _needs_range(v)]
    return {
        "env_init": (*spec.env_init, *(range_clause(v, False) for v in env_r)),
        "sys_init": (*spec.sys_init, *(range_clause(v, False) for v in sys_r)),
        "env_safety": (*spec.env_safety, *(range_clause(v, True) for v in env_r)),
        "sys_safety": (*spec.sys_safety, *(range_clause(v, True) for v in sys_r)),
        "env_prog": spec.env_prog or (Clause(BoolConst(True), 0, "no assumption", "TRUE"),),
        "sys_prog": spec.sys_prog or (Clause(BoolConst(True), 0, "no goal", "TRUE"),),
    }
