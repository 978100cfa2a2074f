"""The explicit Mealy machine of a symbolic strategy: reachable (state, goal) nodes and edges.

Nodes are (full valuation, goal index), starting with goal 0; each node has one successor per
legal next input, in the order of the transducer's choices. With CUDD the move BDDs are walked
directly. :func:`synthesis.strategy.explicit` is the public entry point.
"""

from __future__ import annotations

from array import array
from collections.abc import Iterator, Sequence
from typing import Any

from synthesis.encoding import BDD
from synthesis.explicit import ExplicitStrategy, _typecode
from synthesis.transducer import Transducer

__all__ = ["MachineWalk", "enumerate_machine"]


def _initial_states(t: Transducer, all_initial: bool) -> list[dict[str, bool]]:
    g = t.game
    bdd = t.bdd
    # sorted by bits: pick_iter's order follows Python's (per-process randomised) set order,
    # and the initial nodes' order fixes the numbering of the whole exported machine
    order = g.state_bits
    if all_initial or t.robotics:
        u = g.env_init & g.sys_init & t.solution.winning
        found = [dict(a) for a in bdd.pick_iter(u, care_vars=set(g.state_bits))]
        return sorted(found, key=lambda a: tuple(a[b] for b in order))
    out = []
    inputs = sorted(bdd.pick_iter(g.env_init, care_vars=set(g.input_bits)),
                    key=lambda a: tuple(a[b] for b in g.input_bits))
    for a in inputs:
        u = t.initial_choice(t.inputs.decode(a))
        if u != bdd.false:
            out.append({**a, **next(iter(bdd.pick_iter(u, care_vars=set(g.output_bits))))})
    return out


def _minterm_codes(bdd: Any, u: BDD, order: Sequence[str], care: set[str]) -> Iterator[int]:
    """Satisfying assignments of `u` over the bits `order`, each packed into an integer.

    Bit k of a code is the value of ``order[k]``. With CUDD the BDD is walked directly
    (complement edges handled), expanding the don't-care bits of each cube; other backends use
    ``pick_iter``. The order of the codes is that of the walk (low branch first, then the
    don't-care bits counted up with the first free bit varying slowest).
    """
    if type(bdd).__module__ != "dd.cudd":
        for a in bdd.pick_iter(u, care_vars=care):
            yield sum(1 << k for k, b in enumerate(order) if a[b])
        return
    pos = {b: k for k, b in enumerate(order)}
    full = (1 << len(order)) - 1
    true, false = bdd.true, bdd.false
    # a cube is (BDD, bits fixed to 1, bits fixed at all)
    stack: list[tuple[Any, int, int]] = [(u, 0, 0)]
    while stack:
        f, ones, fixed = stack.pop()
        if f == false:
            continue
        if f != true:
            lo, hi = f.low, f.high
            if f.negated:
                lo, hi = ~lo, ~hi
            bit = 1 << pos[f.var]
            stack.append((hi, ones | bit, fixed | bit))
            stack.append((lo, ones, fixed | bit))
            continue
        free = full & ~fixed
        if not free:
            yield ones
            continue
        bits = [1 << k for k in range(len(order)) if free >> k & 1]
        bits.reverse()  # the first free bit is the most significant digit of the count
        for combo in range(1 << len(bits)):
            code = ones
            for m, bit in enumerate(bits):
                if combo >> m & 1:
                    code |= bit
            yield code


class MachineWalk:
    """The reachable Mealy machine of a transducer, produced node by node (breadth first).

    ``initial`` lists the initial node ids; iterating yields ``(id, values, rank, successors)``
    for ids 0, 1, 2, ... each once its successors are known, so a writer can emit it and drop
    it: only the node table stays in memory, never the transitions (see
    :func:`synthesis.explicit.write_stream`). The node table is one integer per node (the state
    bits packed, times the number of goals, plus the goal index) in a list and a dict from that
    integer to the node id: no per-node tuples.
    """

    def __init__(self, t: Transducer, all_initial: bool = True) -> None:
        g = t.game
        self.t = t
        self.spec = g.spec
        self.robotics = t.robotics
        self._order = tuple(g.state_bits)
        self._goals = max(1, t.n_goals)
        self._ids: dict[int, int] = {}
        self._keys: list[int] = []
        order = self._order
        init = [self._node(sum(1 << k for k, b in enumerate(order) if s[b]) * self._goals)
                for s in _initial_states(t, all_initial)]
        self.initial: tuple[int, ...] = tuple(dict.fromkeys(init))

    def __len__(self) -> int:
        """Nodes found so far (all of them once the iteration is over)."""
        return len(self._keys)

    def _node(self, key: int) -> int:
        idx = self._ids.get(key)
        if idx is None:
            idx = len(self._keys)
            self._ids[key] = idx
            self._keys.append(key)
        return idx

    def __iter__(self) -> Iterator[tuple[int, dict[str, Any], int, list[int]]]:
        t = self.t
        bdd = t.bdd
        order = self._order
        goals = self._goals
        primed_order = tuple(b + "'" for b in order)
        care = set(primed_order)
        decode = t.state_coder.decode
        ids, node = self._ids, self._node
        head = 0
        while head < len(self._keys):
            code, j = divmod(self._keys[head], goals)
            bits = {b: bool(code >> k & 1) for k, b in enumerate(order)}
            c1, c23 = t.options(bits, j)
            out: list[int] = []
            for u, jn in ((c1, t.next_goal(j)), (c23, j)):
                if u == bdd.false:
                    continue
                for c in _minterm_codes(bdd, u, primed_order, care):
                    key = c * goals + jn
                    idx = ids.get(key)
                    out.append(node(key) if idx is None else idx)
            yield head, decode(bits), j, out
            head += 1


def enumerate_machine(t: Transducer, all_initial: bool) -> ExplicitStrategy:
    """The reachable machine of `t` (see :func:`synthesis.strategy.explicit`), in memory.

    The walk's nodes go straight into the machine's integer arrays (no per-node objects kept).
    """
    walk = MachineWalk(t, all_initial)
    spec = walk.spec
    names = tuple(v.name for v in spec.variables)
    lo = min((0, *(v.lo for v in spec.variables if not v.is_bool)))
    hi = max((1, *(v.hi for v in spec.variables if not v.is_bool)))
    values = array(_typecode(lo, hi))
    ranks = array("i")
    indptr = array("q", [0])
    indices = array("i")
    for _, state, rank, out in walk:
        values.extend([int(state[n]) for n in names])
        ranks.append(rank)
        if len(walk) >= 2**31 and indices.typecode == "i":
            indices = array("q", indices)
        indices.extend(out)
        indptr.append(len(indices))
    return ExplicitStrategy.from_arrays(spec, values, ranks, indptr, indices, walk.initial,
                                        walk.robotics)
