"""Explicit strategies (Mealy machines over reachable states) and their JSON and DOT exports.

:class:`ExplicitStrategy` holds a whole machine in memory; :func:`write_stream` writes the same
JSON documents (byte for byte) node by node from a :class:`synthesis.strategy.MachineWalk`,
holding no transitions and no document in memory: the way ``gr1-synth strategy`` exports.
"""

from __future__ import annotations

import json
from array import array
from collections.abc import Iterable, Mapping, Sequence
from typing import IO, Any, overload

from synthesis.coder import Coder
from synthesis.spec import Spec

__all__ = ["FORMAT_NAME", "ExplicitStrategy", "write_stream"]

FORMAT_NAME = "hri-cell-strategy"
"""Value of the ``format`` key of our JSON strategy files."""

Value = int | bool


def _typecode(lo: int, hi: int) -> str:
    """The smallest signed ``array`` type code holding every integer in lo..hi."""
    for code in ("b", "h", "i", "q"):
        bits = array(code).itemsize * 8
        if -(1 << (bits - 1)) <= lo and hi < 1 << (bits - 1):
            return code
    raise OverflowError(f"values {lo}..{hi} do not fit 64 bits")


class _States(Sequence[Mapping[str, Value]]):
    """Node valuations as a read-only sequence of dicts, made on access from one array."""

    __slots__ = ("_names", "_bools", "_flat", "_width")

    def __init__(self, names: tuple[str, ...], bools: tuple[bool, ...], flat: array) -> None:
        self._names, self._bools, self._flat = names, bools, flat
        self._width = len(names)

    def __len__(self) -> int:
        return len(self._flat) // self._width if self._width else 0

    @overload
    def __getitem__(self, i: int) -> Mapping[str, Value]: ...

    @overload
    def __getitem__(self, i: slice) -> Sequence[Mapping[str, Value]]: ...

    def __getitem__(self, i: int | slice) -> Any:
        if isinstance(i, slice):
            return tuple(self[k] for k in range(*i.indices(len(self))))
        n = len(self)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError("node id out of range")
        w = self._width
        row = self._flat[i * w:(i + 1) * w]
        return {name: (bool(x) if b else x)
                for name, b, x in zip(self._names, self._bools, row, strict=True)}


class _Successors(Sequence[tuple[int, ...]]):
    """Successor lists as a read-only sequence of tuples over two arrays (CSR layout)."""

    __slots__ = ("_indptr", "_indices")

    def __init__(self, indptr: array, indices: array) -> None:
        self._indptr, self._indices = indptr, indices

    def __len__(self) -> int:
        return len(self._indptr) - 1

    @overload
    def __getitem__(self, i: int) -> tuple[int, ...]: ...

    @overload
    def __getitem__(self, i: slice) -> Sequence[tuple[int, ...]]: ...

    def __getitem__(self, i: int | slice) -> Any:
        if isinstance(i, slice):
            return tuple(self[k] for k in range(*i.indices(len(self))))
        n = len(self)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError("node id out of range")
        return tuple(self._indices[self._indptr[i]:self._indptr[i + 1]])


class ExplicitStrategy:
    """A finite Mealy machine implementing a strategy, held as compact integer arrays.

    The machine is stored in ``array`` module arrays: the values of all variables of all nodes
    in one flat array (row i = node i, columns in the spec's variable order, Booleans as 0/1,
    the smallest integer type that holds every value), the goal ranks in another, and the
    successor lists in CSR form (``indptr``, ``indices``). The attributes below are read-only
    sequence views that build a node's dict or tuple when it is accessed, so a machine of n
    nodes and m transitions costs a few bytes per node and 4 (or 8) per transition instead of
    a dict per node and a tuple per successor list.

    Attributes:
        spec: The specification it implements.
        states: Full valuation (inputs and outputs) of every node; the index is the node id.
        ranks: Index of the SYS_LIVENESS goal each node pursues (Slugs' ``rank``).
        succ: Successor node ids of every node (one per legal next input).
        initial: Initial node ids.
        robotics: Whether it was built for Slugs' robotics initial semantics.
    """

    __slots__ = ("spec", "initial", "robotics", "values", "rank_array", "indptr", "indices",
                 "_states", "_succ")

    def __init__(self, spec: Spec, states: Iterable[Mapping[str, Value]],
                 ranks: Iterable[int], succ: Iterable[Iterable[int]], initial: Iterable[int],
                 robotics: bool = False) -> None:
        names = tuple(v.name for v in spec.variables)
        lo = min((0, *(v.lo for v in spec.variables if not v.is_bool)))
        hi = max((1, *(v.hi for v in spec.variables if not v.is_bool)))
        values = array(_typecode(lo, hi))
        for s in states:
            values.extend(int(s[n]) for n in names)
        rank_array = array("i", ranks)
        indptr = array("q", [0])
        indices = array("q")
        for out in succ:
            indices.extend(out)
            indptr.append(len(indices))
        self._init(spec, values, rank_array, indptr, indices, tuple(initial), robotics)

    @classmethod
    def from_arrays(cls, spec: Spec, values: array, ranks: array, indptr: array,
                    indices: array, initial: Iterable[int], robotics: bool = False
                    ) -> ExplicitStrategy:
        """A machine from its arrays (taken over, not copied; see the class docstring)."""
        self = cls.__new__(cls)
        self._init(spec, values, ranks, indptr, indices, tuple(initial), robotics)
        return self

    def _init(self, spec: Spec, values: array, ranks: array, indptr: array, indices: array,
              initial: tuple[int, ...], robotics: bool) -> None:
        n = len(ranks)
        width = len(spec.variables)
        if len(values) != n * width or len(indptr) != n + 1 or indptr[-1] != len(indices):
            raise ValueError("inconsistent machine arrays")
        if len(indices) and (min(indices) < 0 or max(indices) >= n):
            raise ValueError("a successor names an unknown node")
        # compact the successor ids to 32 bits when they fit
        if indices.typecode != "i" and n < 2**31:
            indices = array("i", indices)
        setter = object.__setattr__
        setter(self, "spec", spec)
        setter(self, "initial", initial)
        setter(self, "robotics", robotics)
        setter(self, "values", values)
        setter(self, "rank_array", ranks)
        setter(self, "indptr", indptr)
        setter(self, "indices", indices)
        names = tuple(v.name for v in spec.variables)
        setter(self, "_states", _States(names, tuple(v.is_bool for v in spec.variables), values))
        setter(self, "_succ", _Successors(indptr, indices))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"ExplicitStrategy is immutable (cannot set {name!r})")

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        return (_rebuild, (self.spec, self.values, self.rank_array, self.indptr, self.indices,
                           self.initial, self.robotics))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ExplicitStrategy):
            return NotImplemented
        return (self.spec == other.spec and self.initial == other.initial
                and self.robotics == other.robotics and self.ranks == other.ranks
                and list(self.values) == list(other.values)
                and self.indptr == other.indptr and list(self.indices) == list(other.indices))

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (f"ExplicitStrategy({len(self)} nodes, {self.n_edges} transitions, "
                f"{len(self.initial)} initial)")

    @property
    def states(self) -> Sequence[Mapping[str, Value]]:
        """Full valuation of every node (a dict made on access)."""
        return self._states

    @property
    def ranks(self) -> array:
        """Goal index of every node (an ``array('i')``: indexing gives Python ints)."""
        return self.rank_array

    @property
    def succ(self) -> Sequence[tuple[int, ...]]:
        """Successor ids of every node (a tuple made on access)."""
        return self._succ

    def __len__(self) -> int:
        return len(self.rank_array)

    @property
    def n_edges(self) -> int:
        """Number of transitions."""
        return len(self.indices)

    def to_json(self) -> dict[str, Any]:
        """Our format: variable-level names and values, initial nodes and goal ranks."""
        spec = self.spec
        nodes = {
            str(i): _json_node(spec, self.ranks[i], s, self.succ[i])
            for i, s in enumerate(self.states)
        }
        return {**_json_head(spec, self.robotics, self.initial), "nodes": nodes}

    def to_slugs_json(self) -> dict[str, Any]:
        """Slugs' ``--explicitStrategy --jsonOutput`` layout plus a top-level ``initial`` list."""
        spec = self.spec
        coder = Coder(spec.variables)
        nodes = {str(i): _slugs_node(coder, self.ranks[i], s, self.succ[i])
                 for i, s in enumerate(self.states)}
        return {"version": 0, "slugs": "0.0.1", "variables": list(coder.names), "nodes": nodes,
                "initial": list(self.initial)}

    def to_dot(self, *, max_nodes: int = 2000) -> str:
        """Graphviz DOT text (node label: goal rank and the variable values).

        Raises:
            ValueError: The machine has more than `max_nodes` nodes.
        """
        if len(self.states) > max_nodes:
            raise ValueError(f"{len(self.states)} nodes is too many for DOT (max {max_nodes})")
        spec = self.spec
        lines = ["digraph strategy {", '  rankdir=LR; node [shape=box, fontname="monospace"];',
                 '  init [shape=point];']
        for i, s in enumerate(self.states):
            vals = "\\n".join(f"{v.name}={int(s[v.name])}" for v in spec.variables)
            lines.append(f'  n{i} [label="{i} (goal {self.ranks[i]})\\n{vals}"];')
        lines.extend(f"  init -> n{i};" for i in self.initial)
        for i, out in enumerate(self.succ):
            lines.extend(f"  n{i} -> n{t};" for t in out)
        lines.append("}")
        return "\n".join(lines) + "\n"


def _rebuild(spec: Spec, values: array, ranks: array, indptr: array, indices: array,
             initial: tuple[int, ...], robotics: bool) -> ExplicitStrategy:
    """Unpickles an :class:`ExplicitStrategy`."""
    return ExplicitStrategy.from_arrays(spec, values, ranks, indptr, indices, initial, robotics)


def _json_head(spec: Spec, robotics: bool, initial: Iterable[int]) -> dict[str, Any]:
    variables = [
        {"name": v.name, "owner": "env" if spec.is_input(v.name) else "sys",
         "type": "bool" if v.is_bool else "int",
         **({} if v.is_bool else {"lo": v.lo, "hi": v.hi})}
        for v in spec.variables
    ]
    return {
        "format": FORMAT_NAME,
        "version": 1,
        "spec": spec.source,
        "semantics": "robotics" if robotics else "default",
        "inputs": list(spec.input_names),
        "outputs": list(spec.output_names),
        "variables": variables,
        "goals": len(spec.sys_prog) or 1,
        "initial": list(initial),
    }


def _json_node(spec: Spec, rank: int, state: Mapping[str, Value], succ: Iterable[int]
               ) -> dict[str, Any]:
    return {"rank": rank, "state": {v.name: state[v.name] for v in spec.variables},
            "trans": list(succ)}


def _slugs_node(coder: Coder, rank: int, state: Mapping[str, Value], succ: Iterable[int]
                ) -> dict[str, Any]:
    return {"rank": rank, "state": coder.vector(state), "trans": list(succ)}


def write_stream(walk: Any, fmt: str, out: IO[str]) -> tuple[int, int]:
    """Writes a machine node by node as our JSON (``fmt="json"``) or Slugs' (``"slugs-json"``).

    The text equals ``json.dumps(doc, separators=(",", ":")) + "\n"`` of
    :meth:`ExplicitStrategy.to_json` / :meth:`ExplicitStrategy.to_slugs_json` of the same
    machine. Each node is written as soon as the walk yields it (its successors known) and then
    dropped, so memory holds the walk's node table only.

    Args:
        walk: A :class:`synthesis.strategy.MachineWalk` (``spec``, ``robotics``, ``initial``,
            and iteration over ``(id, values, rank, successors)``).
        fmt: ``"json"`` or ``"slugs-json"``.
        out: A text stream.

    Returns:
        (nodes, transitions) written.
    """
    if fmt not in ("json", "slugs-json"):
        raise ValueError(f"unknown strategy format {fmt!r}")
    spec = walk.spec
    dumps = json.JSONEncoder(separators=(",", ":")).encode
    coder = Coder(spec.variables)
    if fmt == "json":
        head = dumps(_json_head(spec, walk.robotics, walk.initial))
        out.write(head[:-1] + ',"nodes":{')
        tail = "}}\n"
    else:
        out.write('{"version":0,"slugs":"0.0.1","variables":' + dumps(list(coder.names))
                  + ',"nodes":{')
        tail = '},"initial":' + dumps(list(walk.initial)) + "}\n"
    n_nodes = n_edges = 0
    for i, state, rank, succ in walk:
        if n_nodes:
            out.write(",")
        node = (_json_node(spec, rank, state, succ) if fmt == "json"
                else _slugs_node(coder, rank, state, succ))
        out.write(f'"{i}":' + dumps(node))
        n_nodes += 1
        n_edges += len(succ)
    out.write(tail)
    return n_nodes, n_edges
