"""Vectorised explicit-state verifier of explicit strategies (numpy + scipy's graph routines).

It decides the same four conditions as :mod:`synthesis.check` (initial coverage, safety,
completeness, liveness; see there) on a machine held as compact integer arrays, evaluating each
spec formula once over all nodes or all edges at a time instead of once per edge. Like
:mod:`synthesis.check` it shares no BDD or fixpoint code with the solver, and it shares none of
:mod:`synthesis.check`'s graph code either (only the result type and the spec's clause lists,
with Slugs' range constraints, from :func:`synthesis.explicit_eval.with_ranges`), so the two
verifiers check each other. A machine of 10 M transitions is checked in seconds.

Algorithm, on the arrays of :class:`MachineArrays`:

1. initial coverage: ENV_INIT and SYS_INIT evaluated on the initial nodes; the input
   valuations (robotics: states) that ENV_INIT (and SYS_INIT) allow are enumerated and looked
   up in the set of covered ones;
2. the *legal* edges (ENV_TRANS holds) are found for all edges at once; breadth-first search
   over them from the initial nodes (one vectorised layer at a time on int32 CSR arrays)
   gives the reachable nodes; SYS_TRANS is evaluated on their legal edges;
3. completeness: per reachable node the number of distinct next inputs among its legal
   successors equals the number of inputs ENV_TRANS allows from its state (counted once per
   distinct value of the variables ENV_TRANS reads in the current state);
4. liveness: per goal j, the strongly connected components of the reachable legal edges that
   do not satisfy goal j (``connected_components(connection="strong")``); a component with an
   inner edge for every ENV_LIVENESS line is a losing cycle.

Memory: node ids and values are int32 where they fit, the edge lists are not copied when every
node is reachable and every edge legal (the normal case), and :func:`read_arrays` reads a
strategy file node by node into these arrays, so a machine of m transitions costs a few tens
of bytes per transition at the peak, with no per-transition Python object.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from synthesis.assignments import Enumerator
from synthesis.check import VerifyResult
from synthesis.errors import StrategyFormatError
from synthesis.ranges import with_ranges
from synthesis.spec import (
    SLUGS_HEADER,
    BinOp,
    Bit,
    BoolConst,
    Clause,
    Compare,
    Expr,
    IntConst,
    Not,
    Spec,
    Var,
)
from synthesis.spec import Add as AddExpr
from synthesis.strategy_file import Machine, _Literal, _Object, _parse_int, load_machine

__all__ = ["MachineArrays", "read_arrays", "verify_arrays", "verify_fast"]

Array = np.ndarray
Columns = Callable[[str, bool], Array]


@dataclass(frozen=True)
class MachineArrays:
    """An explicit strategy as integer arrays (CSR successor lists).

    Attributes:
        names: Variable names, the column order of `values`.
        values: ``values[i, k]``: value of variable ``names[k]`` at node i (Booleans 0/1).
        indptr: Successors of node i are ``indices[indptr[i]:indptr[i + 1]]``.
        indices: Successor node ids, concatenated.
        initial: Initial node ids, in the machine's order.
    """

    names: tuple[str, ...]
    values: Array
    indptr: Array
    indices: Array
    initial: Array

    @property
    def n_nodes(self) -> int:
        return int(self.values.shape[0])

    @property
    def n_edges(self) -> int:
        return int(self.indices.shape[0])

    @staticmethod
    def of_machine(spec: Spec, m: Machine) -> MachineArrays:
        """Converts a :class:`synthesis.check.Machine` (per-node Python objects)."""
        names = tuple(v.name for v in spec.variables)
        values = np.array([[int(s[n]) for n in names] for s in m.states], dtype=np.int64)
        values = values.reshape(len(m.states), len(names))
        if values.size and -(2**31) <= values.min() and values.max() < 2**31:
            values = values.astype(np.int32)
        counts = np.fromiter((len(t) for t in m.succ), dtype=np.int64, count=len(m.succ))
        indptr = np.zeros(len(m.succ) + 1, dtype=np.int64)
        np.cumsum(counts, out=indptr[1:])
        small = np.int32 if len(m.succ) < 2**31 else np.int64
        indices = np.fromiter((t for ts in m.succ for t in ts), dtype=small,
                              count=int(indptr[-1]))
        initial = np.asarray(m.initial, dtype=small)
        return MachineArrays(names, values, indptr, indices, initial)


# --------------------------------------------------------------------------- streaming read

_WS = re.compile(r"[ \t\n\r]*")
_UINT = r"(?:0|[1-9][0-9]{0,9})"
# one node as our writers and Slugs lay it out (any whitespace between tokens): rank, state
# (a bit list or a flat object of scalars), trans (a list of node ids)
_FAST_NODE = re.compile(
    r'\{\s*"rank"\s*:\s*(' + _UINT + r')\s*,\s*"state"\s*:\s*(\[[^\[\]{}"]*\]|\{[^\[\]{}]*\})'
    r'\s*,\s*"trans"\s*:\s*\[\s*((?:' + _UINT + r'(?:\s*,\s*' + _UINT + r')*)?)\s*\]\s*\}')


class _Fallback(Exception):
    """The streaming reader met something it leaves to the full reader (and its messages)."""


class _Growing:
    """An int32 (or int64) numpy buffer that doubles when full."""

    def __init__(self, dtype: Any = np.int32, size: int = 1 << 12) -> None:
        self.data = np.empty(size, dtype=dtype)
        self.n = 0

    def extend(self, x: Array) -> None:
        k = self.n + x.size
        if k > self.data.size:
            grown = np.empty(max(k, 2 * self.data.size), dtype=self.data.dtype)
            grown[:self.n] = self.data[:self.n]
            self.data = grown
        self.data[self.n:k] = x
        self.n = k

    def array(self) -> Array:
        return self.data[:self.n].copy()


class _Reader:
    """A JSON text read in chunks, with the strategy reader's JSON hooks."""

    def __init__(self, f: IO[str], chunk: int) -> None:
        self.f = f
        self.chunk = chunk
        self.buf = ""
        self.pos = 0
        self.eof = False
        self.decoder = json.JSONDecoder(parse_int=_parse_int, parse_constant=_Literal,
                                        object_pairs_hook=_Object.of)

    def more(self) -> None:
        if self.eof:
            raise _Fallback("unexpected end of the document")
        text = self.f.read(max(self.chunk, len(self.buf) - self.pos))
        if not text:
            self.eof = True
        self.buf = self.buf[self.pos:] + text
        self.pos = 0

    def skip(self) -> None:
        while True:
            self.pos = _WS.match(self.buf, self.pos).end()  # type: ignore[union-attr]
            if self.pos < len(self.buf) or self.eof:
                return
            self.more()

    def char(self) -> str:
        self.skip()
        if self.pos >= len(self.buf):
            raise _Fallback("unexpected end of the document")
        c = self.buf[self.pos]
        self.pos += 1
        return c

    def value(self) -> Any:
        self.skip()
        while True:
            try:
                x, end = self.decoder.raw_decode(self.buf, self.pos)
            except json.JSONDecodeError:
                self.more()
                continue
            except RecursionError:
                raise _Fallback("nested too deeply") from None
            if end < len(self.buf) or self.eof:  # the value is delimited
                self.pos = end
                return x
            self.more()

    def fast_node(self) -> re.Match[str] | None:
        self.skip()
        while True:
            m = _FAST_NODE.match(self.buf, self.pos)
            if m is not None:
                self.pos = m.end()
                return m
            # not (yet) matched: either the node is incomplete in the buffer or not canonical
            try:
                self.decoder.raw_decode(self.buf, self.pos)
                return None  # complete but not in the canonical layout
            except json.JSONDecodeError:
                self.more()
            except RecursionError:
                raise _Fallback("nested too deeply") from None


def _read_streaming(spec: Spec, f: IO[str], chunk: int
                    ) -> tuple[MachineArrays, Array, dict[str, Any], int]:
    """Reads a strategy document node by node into arrays (see :func:`read_arrays`)."""
    from synthesis.strategy_file import _bit_decoder, _check_variables, _valuation

    r = _Reader(f, chunk)
    head: dict[str, Any] = {}
    names = tuple(v.name for v in spec.variables)
    values = _Growing(np.int64)
    ranks = _Growing(np.int32)
    indices = _Growing(np.int32)
    counts = _Growing(np.int64)
    if r.char() != "{":
        raise _Fallback("not an object")
    c = r.char()
    while c != "}":
        r.pos -= 1
        key = r.value()
        if not isinstance(key, str) or r.char() != ":" or key in head:
            raise _Fallback("bad key")
        if key != "nodes":
            head[key] = r.value()
        else:
            head[key] = None
            variables = head.get("variables")
            decode = None
            if isinstance(variables, list) and variables and all(
                    isinstance(x, str) for x in variables):
                decode = _bit_decoder(spec, variables)
            elif isinstance(variables, list):
                _check_variables(spec, variables)
            else:
                raise _Fallback("no variables before the nodes")
            if r.char() != "{":
                raise _Fallback("nodes not an object")
            k = 0
            d = r.char()
            while d != "}":
                r.pos -= 1
                node_key = r.value()
                if node_key != str(k) or r.char() != ":":
                    raise _Fallback("node ids not in order")
                path = f"$.nodes.{node_key}"
                m = r.fast_node()
                if m is not None:
                    rank = int(m.group(1))
                    st = r.decoder.decode(m.group(2))
                    trans = np.fromstring(m.group(3), dtype=np.int64, sep=",")
                else:
                    node = r.value()
                    if not isinstance(node, Mapping) or getattr(node, "duplicates", ()) or (
                            set(node) - {"rank", "state", "trans"}) or "state" not in node:
                        raise _Fallback("bad node")
                    rank = node.get("rank", 0)
                    st = node["state"]
                    t = node.get("trans", [])
                    if not (isinstance(rank, int) and not isinstance(rank, bool) and rank >= 0
                            and isinstance(t, list) and all(
                                isinstance(x, int) and not isinstance(x, bool) for x in t)):
                        raise _Fallback("bad node")
                    trans = np.asarray(t, dtype=np.int64)
                state = (decode(st, f"{path}.state") if decode is not None
                         else _valuation(spec, spec.variables, st, f"{path}.state"))
                values.extend(np.fromiter((int(state[n]) for n in names), dtype=np.int64,
                                          count=len(names)))
                ranks.extend(np.asarray([rank], dtype=np.int64))
                if trans.size and (trans.min() < 0 or trans.max() >= 2**31 - 1):
                    raise _Fallback("node id out of range")
                indices.extend(trans)
                counts.extend(np.asarray([trans.size]))
                k += 1
                d = r.char()
                if d == ",":
                    d = r.char()  # the next key's quote: the loop steps back onto it
                    if d == "}":
                        raise _Fallback("trailing comma")
                    continue
                if d != "}":
                    raise _Fallback("bad separator")
        c = r.char()
        if c == ",":
            c = r.char()
            if c == "}":
                raise _Fallback("trailing comma")
            continue
        if c != "}":
            raise _Fallback("bad separator")
    r.skip()
    if r.pos != len(r.buf) or not r.eof and r.f.read(1):
        raise _Fallback("text after the document")
    n = ranks.n
    vals = values.array().reshape(n, len(names))
    lo, hi = (int(vals.min()), int(vals.max())) if vals.size else (0, 0)
    if -(2**31) <= lo and hi < 2**31:
        vals = vals.astype(np.int32)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts.array(), out=indptr[1:])
    return (MachineArrays(names, vals, indptr, indices.array(), np.empty(0, dtype=np.int32)),
            ranks.array(), head, n)


def read_arrays(spec: Spec, path: str | Path, *, chunk: int = 1 << 20
                ) -> tuple[MachineArrays, int]:
    """Reads a strategy file (our JSON or Slugs') into arrays, streaming.

    The text is read in chunks of `chunk` characters and each node goes straight into int32
    arrays: no document, node objects or per-transition Python objects are kept (a node's
    ``trans`` list in the layout our writers and Slugs use is parsed by numpy; other layouts
    through the JSON decoder, one node at a time). The header is checked like
    :func:`synthesis.strategy_file.load_machine` does; whatever the streaming reader does not
    accept as written (another key order, a bad value, a syntax error...) is read again by
    :func:`synthesis.strategy_file.read_json` and ``load_machine``, so the error messages (JSON
    path, file:line:col) are theirs.

    Returns:
        The arrays (``initial`` filled in) and the number of goals (``goals`` key, else the
        spec's).

    Raises:
        StrategyFormatError: The file is not a strategy for this spec.
    """
    from synthesis.strategy_file import (
        _STRATEGY_KEYS,
        _check_header,
        _id_list,
        _object,
        load_machine,
        read_json,
    )

    try:
        with open(path, encoding="utf-8") as f:
            a, ranks, head, n = _read_streaming(spec, f, chunk)
        data = _Object(head)
        _object(data, "$", _STRATEGY_KEYS, "a strategy")
        _check_header(spec, data)
        goals = data.get("goals")
        if goals is not None and a.n_nodes and int(ranks.max()) >= goals:
            raise _Fallback("rank beyond goals")
        if a.indices.size and int(a.indices.max()) >= n:
            raise _Fallback("unknown node")
        init = data.get("initial")
        if init is None:
            table = _Table(a, np.arange(n), booleans=_booleans(spec))
            clauses = with_ranges(spec)
            ok = table.all_hold(clauses["env_init"] + clauses["sys_init"])
            initial = np.flatnonzero(ok).astype(np.int32)
        else:
            initial = np.asarray(_id_list(init, "$.initial", n, "initial"), dtype=np.int32)
        out = MachineArrays(a.names, a.values, a.indptr, a.indices, initial)
        return out, (goals if goals is not None else max(1, len(spec.sys_prog)))
    except (_Fallback, StrategyFormatError, UnicodeDecodeError, OSError, ValueError):
        pass
    data = read_json(path)
    m = load_machine(spec, data)
    goals = data.get("goals") if isinstance(data, Mapping) else None
    return MachineArrays.of_machine(spec, m), (goals if goals is not None
                                               else max(1, len(spec.sys_prog)))


# --------------------------------------------------------------------------- formulas on arrays


def _evaluator(expr: Expr, columns: Columns, size: int) -> Array:
    """Evaluates `expr` elementwise; `columns(name, primed)` gives a variable's value array."""
    memo: dict[int, Array] = {}

    def ev(e: Expr) -> Any:
        key = id(e)
        if key in memo:
            return memo[key]
        if isinstance(e, BoolConst):
            out: Any = np.bool_(e.value)
        elif isinstance(e, IntConst):
            out = np.int64(e.value)
        elif isinstance(e, Var):
            out = columns(e.name, e.primed)
        elif isinstance(e, Bit):  # a Slugs bit name: bit `index` of v - lo
            out = ((np.asarray(columns(e.name, e.primed), dtype=np.int64) - e.lo)
                   >> e.index & 1).astype(bool)
        elif isinstance(e, Not):
            out = ~_as_bool(ev(e.arg))
        elif isinstance(e, BinOp):
            a, b = _as_bool(ev(e.left)), _as_bool(ev(e.right))
            if e.op == "&":
                out = a & b
            elif e.op == "|":
                out = a | b
            elif e.op == "->":
                out = ~a | b
            elif e.op == "<->":
                out = a == b
            elif e.op == "^":
                out = a != b
            else:  # pragma: no cover - the parser admits no other connective
                raise ValueError(f"unknown connective {e.op!r}")
        elif isinstance(e, Compare):
            a, b = ev(e.left), ev(e.right)
            out = {"=": np.equal, "!=": np.not_equal, "<": np.less, "<=": np.less_equal,
                   ">": np.greater, ">=": np.greater_equal}[e.op](a, b)
        elif isinstance(e, AddExpr):
            out = np.add(ev(e.left), ev(e.right), dtype=np.int64)
        else:  # pragma: no cover
            raise TypeError(f"not an expression: {e!r}")
        memo[key] = out
        return out

    result = _as_bool(ev(expr))
    return np.broadcast_to(result, (size,))


def _unique(x: Array) -> Array:
    """Sorted distinct values (by sorting: numpy's hash-based ``unique`` is slower here)."""
    if x.size == 0:
        return x
    y = np.sort(x)
    keep = np.empty(y.size, dtype=bool)
    keep[0] = True
    np.not_equal(y[1:], y[:-1], out=keep[1:])
    return y[keep]


def _as_bool(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return x if x.dtype == np.bool_ else x != 0
    return np.bool_(x)


_CHUNK = 1 << 20
"""Rows per evaluation block: formulas over more rows are evaluated block by block, so the
intermediate arrays of a formula (columns, sums, comparisons) never exceed a block."""


class _Table:
    """Column access for formulas over some nodes (cur) and, for edges, their targets (nxt)."""

    def __init__(self, arrays: MachineArrays, cur: Array, nxt: Array | None = None,
                 booleans: frozenset[str] = frozenset()):
        self.arrays = arrays
        self.cur = cur
        self.nxt = nxt
        self.booleans = booleans
        self.size = int(cur.shape[0])
        self._col = {n: k for k, n in enumerate(arrays.names)}
        self._cache: dict[tuple[str, bool], Array] = {}

    def column(self, name: str, primed: bool) -> Array:
        """Values of a variable (bool arrays for Boolean variables, int64 otherwise)."""
        key = (name, primed)
        if key not in self._cache:
            rows = self.nxt if primed else self.cur
            if rows is None:
                raise ValueError(f"{name}' in a state formula")
            col = self.arrays.values[rows, self._col[name]]
            self._cache[key] = col != 0 if name in self.booleans else col
        return self._cache[key]

    def holds(self, expr: Expr) -> Array:
        if self.size <= _CHUNK:
            return _evaluator(expr, self.column, self.size)
        out = np.empty(self.size, dtype=bool)
        for lo in range(0, self.size, _CHUNK):
            out[lo:lo + _CHUNK] = self._part(lo).holds(expr)
        return out

    def all_hold(self, clauses: Sequence[Clause]) -> Array:
        if self.size > _CHUNK:
            out = np.empty(self.size, dtype=bool)
            for lo in range(0, self.size, _CHUNK):
                out[lo:lo + _CHUNK] = self._part(lo).all_hold(clauses)
            return out
        ok = np.ones(self.size, dtype=bool)
        for c in clauses:
            ok &= self.holds(c.expr)
        return ok

    def _part(self, lo: int) -> _Table:
        """The rows lo .. lo + _CHUNK as a table of their own (columns cached per part)."""
        hi = min(lo + _CHUNK, self.size)
        return _Table(self.arrays, self.cur[lo:hi], None if self.nxt is None else self.nxt[lo:hi],
                      self.booleans)

    def first_failing(self, clauses: Sequence[Clause], row: int) -> Clause:
        """The first clause false at position `row` (it must exist)."""
        sub = _Table(self.arrays, self.cur[row:row + 1],
                     None if self.nxt is None else self.nxt[row:row + 1], self.booleans)
        for c in clauses:
            if not bool(sub.holds(c.expr)[0]):
                return c
        raise AssertionError("no failing clause")  # pragma: no cover


def _booleans(spec: Spec) -> frozenset[str]:
    return frozenset(v.name for v in spec.variables if v.is_bool)


def _describe(section: str, clause: Clause) -> str:
    return f"{SLUGS_HEADER[section]} {clause.describe()}"  # type: ignore[index]


# --------------------------------------------------------------------------- the checks


def _check_initial(spec: Spec, clauses: Mapping[str, tuple[Clause, ...]], a: MachineArrays,
                   robotics: bool) -> VerifyResult | None:
    init = a.initial
    table = _Table(a, init, booleans=_booleans(spec))
    env_ok = table.all_hold(clauses["env_init"])
    sys_ok = table.all_hold(clauses["sys_init"])
    bad = np.flatnonzero(env_ok & ~sys_ok)
    if bad.size:
        k = int(bad[0])
        c = table.first_failing(clauses["sys_init"], k)
        node = int(init[k])
        return VerifyResult(False, f"initial node {node} breaks {_describe('sys_init', c)}",
                            node, c)
    names = spec.input_names if not robotics else tuple(v.name for v in spec.variables)
    cols = [a.names.index(n) for n in names]
    covered = {tuple(int(x) for x in row) for row in a.values[init[env_ok]][:, cols]}
    pool = spec.env_vars if not robotics else spec.variables
    cons = clauses["env_init"] + (clauses["sys_init"] if robotics else ())
    for val in Enumerator(pool, cons, primed=False).run({}):
        if tuple(int(val[n]) for n in names) not in covered:
            shown = ", ".join(f"{n}={val[n]}" for n in names)
            what = "input" if not robotics else "initial state"
            return VerifyResult(False, f"no initial node for the {what} {shown}", None, None)
    return None


def _reachable(a: MachineArrays, starts: Array, src: Array, dst: Array) -> Array:
    """Nodes reachable from `starts` along the edges src -> dst (sorted ids; src sorted).

    Breadth-first search one layer at a time on a CSR copy of the edges (int32 ids): memory is
    the edge list plus the current layer's successors, with no graph library conversion.
    """
    n = a.n_nodes
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=indptr[1:])
    seen = np.zeros(n, dtype=bool)
    frontier = _unique(starts.astype(np.int64))
    seen[frontier] = True
    while frontier.size:
        lo = indptr[frontier]
        cnt = indptr[frontier + 1] - lo
        total = int(cnt.sum())
        if total == 0:
            break
        offs = np.repeat(lo - (np.cumsum(cnt) - cnt), cnt)
        offs += np.arange(total, dtype=np.int64)
        nxt = dst[offs]
        del offs
        nxt = nxt[~seen[nxt]]
        frontier = _unique(nxt.astype(np.int64))
        seen[frontier] = True
    return np.flatnonzero(seen)


def _input_keys(spec: Spec, a: MachineArrays, rows: Array) -> Array:
    """An integer per row identifying its input valuation (mixed radix over the inputs)."""
    key = np.zeros(rows.size, dtype=np.int64)
    stride = 1
    for v in spec.env_vars:
        k = a.names.index(v.name)
        size = (1 << max(1, (v.size - 1).bit_length())) if not v.is_bool else 2
        key += (a.values[rows, k].astype(np.int64) - v.lo) * stride
        stride *= size
        if stride >= 1 << 62:
            raise OverflowError("too many input bits for integer keys")
    return key


def _check_complete(spec: Spec, clauses: Mapping[str, tuple[Clause, ...]], a: MachineArrays,
                    reach: Array, src: Array, dst: Array, legal: Array) -> VerifyResult | None:
    env_t = clauses["env_safety"]
    enum = Enumerator(spec.env_vars, env_t, primed=True)
    # distinct legal next inputs per reachable node
    ls, ld = (src, dst) if legal.all() else (src[legal], dst[legal])
    node_keys = _input_keys(spec, a, np.arange(a.n_nodes))  # one key per node, not per edge
    n_keys = int(np.max(node_keys)) + 1 if node_keys.size else 1
    if n_keys < 2**31:
        node_keys = node_keys.astype(np.int32)
    keys = node_keys[ld]
    if n_keys * max(a.n_nodes, 1) < 2**31:  # (source, input) pairs as int32, sorted in place
        pair = ls.astype(np.int32) * np.int32(n_keys)
        pair += keys
        del keys
        pair.sort()
        first = np.ones(pair.size, dtype=bool)
        np.not_equal(pair[1:], pair[:-1], out=first[1:])
        have = np.bincount(pair[first] // n_keys, minlength=a.n_nodes)
        del pair, first
    elif n_keys <= (1 << 62) // max(a.n_nodes, 1):
        pair = _unique(ls.astype(np.int64) * n_keys + keys)
        have = np.bincount(pair // n_keys, minlength=a.n_nodes)
    else:
        pairs = np.unique(np.stack([ls, keys], axis=1), axis=0)
        have = np.bincount(pairs[:, 0], minlength=a.n_nodes)
    # number of legal next inputs per reachable node, per distinct context of ENV_TRANS
    context = sorted(enum.context)
    ctx_cols = [a.names.index(n) for n in context]
    need = np.zeros(a.n_nodes, dtype=np.int64)
    if ctx_cols:
        ctx_rows, inverse = np.unique(a.values[reach][:, ctx_cols], axis=0, return_inverse=True)
        counts = np.empty(len(ctx_rows), dtype=np.int64)
        for r, row in enumerate(ctx_rows):
            cur = {n: _value(spec, n, int(x)) for n, x in zip(context, row, strict=True)}
            counts[r] = sum(1 for _ in enum.run(cur))
        need[reach] = counts[np.asarray(inverse).reshape(-1)]
    else:
        need[reach] = sum(1 for _ in enum.run({}))
    short = reach[have[reach] < need[reach]]
    if short.size == 0:
        return None
    i = int(short[0])
    state = {n: _value(spec, n, int(x)) for n, x in zip(a.names, a.values[i], strict=True)}
    succ = a.indices[a.indptr[i]:a.indptr[i + 1]]
    got = {tuple(int(x) for x in row) for row in
           a.values[succ][:, [a.names.index(n) for n in spec.input_names]]}
    for val in enum.run(state):
        if tuple(int(val[n]) for n in spec.input_names) not in got:
            shown = ", ".join(f"{n}'={val[n]}" for n in spec.input_names)
            return VerifyResult(False, f"node {i} has no successor for the legal input {shown}",
                                i, None)
    return VerifyResult(False, f"node {i} lacks a successor for some legal input", i, None)


def _value(spec: Spec, name: str, x: int) -> int | bool:
    return bool(x) if spec.var(name).is_bool else x


def _check_liveness(clauses: Mapping[str, tuple[Clause, ...]], a: MachineArrays, src: Array,
                    dst: Array, booleans: frozenset[str]) -> VerifyResult | None:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    table = _Table(a, src, dst, booleans=booleans)
    env_live = [table.holds(c.expr) for c in clauses["env_prog"]]
    n = a.n_nodes
    for goal in clauses["sys_prog"]:
        keep = ~table.holds(goal.expr)
        s, d = src[keep], dst[keep]
        if s.size == 0:
            continue
        # CSR built directly (s is sorted): int32 ids and float64 weights, the types csgraph
        # works in, so it makes no converted copy of the edges
        indptr = np.zeros(n + 1, dtype=np.int32 if s.size < 2**31 else np.int64)
        np.cumsum(np.bincount(s, minlength=n), out=indptr[1:])
        graph = csr_matrix((np.ones(s.size), d.astype(np.int32, copy=False), indptr),
                           shape=(n, n))
        n_comp, labels = connected_components(graph, directed=True, connection="strong")
        inner = labels[s] == labels[d]
        bad = np.zeros(n_comp, dtype=bool)
        bad[labels[s[inner]]] = True  # components with a cycle
        for live in env_live:
            seen = np.zeros(n_comp, dtype=bool)
            seen[labels[s[inner & live[keep]]]] = True
            bad &= seen
        if bad.any():
            members = np.flatnonzero(bad[labels] & np.isin(np.arange(n), s[inner]))
            node = int(members.min())
            size = int(np.count_nonzero(labels == labels[node]))
            return VerifyResult(
                False,
                f"reachable cycle through node {node} ({size} nodes) satisfies every "
                f"ENV_LIVENESS line but never {_describe('sys_prog', goal)}",
                node, goal)
    return None


def verify_arrays(spec: Spec, a: MachineArrays, *, robotics: bool = False) -> VerifyResult:
    """Checks a machine held as arrays (the same verdict as :func:`synthesis.check.verify`)."""
    if a.indices.size and (a.indices.min() < 0 or a.indices.max() >= a.n_nodes):
        return VerifyResult(False, "a transition names an unknown node")
    clauses = with_ranges(spec)
    booleans = _booleans(spec)
    small = np.int32 if max(a.n_nodes, a.n_edges) < 2**31 - 1 else np.int64
    if a.values.dtype != np.int32 and a.values.size and (
            np.iinfo(np.int32).min <= a.values.min() and a.values.max() <= np.iinfo(np.int32).max):
        a = MachineArrays(a.names, a.values.astype(np.int32), a.indptr, a.indices, a.initial)
    bad = _check_initial(spec, clauses, a, robotics)
    if bad is not None:
        return bad
    src_all = np.repeat(np.arange(a.n_nodes, dtype=small), np.diff(a.indptr))
    dst_all = a.indices.astype(small, copy=False)
    legal_all = _Table(a, src_all, dst_all, booleans).all_hold(clauses["env_safety"])
    init = a.initial[_Table(a, a.initial, booleans=booleans).all_hold(clauses["env_init"])]
    every = bool(legal_all.all())  # a strategy's successors are normally all legal
    reach = (_reachable(a, init, src_all, dst_all) if every else
             _reachable(a, init, src_all[legal_all], dst_all[legal_all]))
    if reach.size == a.n_nodes:  # no copies of the edge lists when all nodes are reachable
        src, dst, legal = src_all, dst_all, legal_all
    else:
        on = np.zeros(a.n_nodes, dtype=bool)
        on[reach] = True
        from_reach = on[src_all]
        src, dst = src_all[from_reach], dst_all[from_reach]
        legal = legal_all[from_reach]
        del src_all, dst_all, legal_all, from_reach
    ls, ld = (src, dst) if every else (src[legal], dst[legal])
    table = _Table(a, ls, ld, booleans)
    ok = table.all_hold(clauses["sys_safety"])
    if not ok.all():
        k = int(np.flatnonzero(~ok)[0])
        c = table.first_failing(clauses["sys_safety"], k)
        i, t = int(ls[k]), int(ld[k])
        return VerifyResult(False, f"edge {i} -> {t} breaks {_describe('sys_safety', c)}", i, c)
    bad = _check_complete(spec, clauses, a, reach, src, dst, legal)
    if bad is not None:
        return bad
    bad = _check_liveness(clauses, a, ls, ld, booleans)
    if bad is not None:
        return bad
    return VerifyResult(True, f"verified: {reach.size} reachable nodes")


def verify_fast(spec: Spec, strategy: Mapping[str, Any] | Machine | MachineArrays | str | Path,
                *, robotics: bool = False) -> VerifyResult:
    """Like :func:`synthesis.check.verify`, vectorised (see the module docstring).

    `strategy` may be a parsed document, a machine, its arrays or a file path (then read
    streaming by :func:`read_arrays`, holding only the arrays).

    Raises:
        synthesis.check.StrategyFormatError: The document is not a strategy for this spec.
    """
    if isinstance(strategy, MachineArrays):
        arrays = strategy
    elif isinstance(strategy, str | Path):
        arrays, _ = read_arrays(spec, strategy)
    else:
        m = strategy if isinstance(strategy, Machine) else load_machine(spec, strategy)
        arrays = MachineArrays.of_machine(spec, m)
    return verify_arrays(spec, arrays, robotics=robotics)
