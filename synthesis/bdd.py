"""BDD backend selection (``dd.cudd`` preferred, ``dd.autoref`` fallback) and fast primitives.

The solver needs only a handful of operations beyond Boolean connectives: relational products
(``and_exists``, ``or_forall``), variable swapping (priming), model counting and node counts.
:class:`Kit` binds them to the backend in use, so the fixpoint code never branches on it.
With CUDD, ``and_exists``/``or_forall`` are single calls to ``Cudd_bddAndAbstract`` and
priming is ``Cudd_bddSwapVariables``.
"""

from __future__ import annotations

import importlib
import sys
import threading
import types
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, Protocol

from synthesis.record import Record

__all__ = [
    "REORDER_POLICIES",
    "BDDManager",
    "Kit",
    "Reordering",
    "backend_of",
    "import_backend",
    "kit_for",
    "make_manager",
    "reorder_policy",
]

BACKENDS: tuple[str, ...] = ("cudd", "autoref")
"""Backend names in order of preference (modules ``dd.cudd`` and ``dd.autoref``)."""


class BDDManager(Protocol):
    """The part of dd's ``BDD`` interface this package uses (``dd._abc.BDD``)."""

    vars: Any
    true: Any
    false: Any

    def declare(self, *names: str) -> None: ...

    def var(self, name: str) -> Any: ...

    def exist(self, qvars: Iterable[str], u: Any) -> Any: ...

    def forall(self, qvars: Iterable[str], u: Any) -> Any: ...

    def let(self, definitions: Mapping[str, Any], u: Any) -> Any: ...

    def count(self, u: Any, nvars: int | None = None) -> float: ...

    def support(self, u: Any) -> set[str]: ...

    def pick_iter(self, u: Any, care_vars: Iterable[str] | None = None) -> Any: ...

    def cube(self, dvars: Mapping[str, bool]) -> Any: ...

    def configure(self, **kw: Any) -> dict[str, Any]: ...


_INITIAL_CACHE = 2**14
"""Initial CUDD computed-table slots (see :func:`make_manager`)."""

_GRAPH_ONLY_DEPENDENCY = "networkx"
"""dd imports this at start-up (``dd._utils``) only for its ``to_nx`` graph exports."""

_DEFERRED_WITH_CUDD: tuple[str, ...] = ("dd._copy", "dd._parser", "dd.autoref", "dd.bdd",
                                        "pickle", "pprint", "shlex", "subprocess", "textwrap",
                                        "traceback")
"""Modules ``dd.cudd`` and ``dd._utils`` import at load time but use only in features this
package leaves alone; :func:`import_backend` defers their loading to their first use.

In dd 0.6 they are touched only inside functions: ``_copy`` in ``BDD.copy``/``dump``/``load``
(JSON files, copying to another manager), ``_parser`` (with astutils and ply) in
``BDD.add_expr``, ``autoref`` in ``copy``/``dump``, ``bdd`` (dd's pure-Python BDD, with
inspect) in ``pick_iter``, ``pickle`` in the module-level ``dump``/``load``, ``pprint``
nowhere, ``textwrap`` in error messages, ``subprocess``/``shlex`` in ``_utils``' DOT rendering;
``traceback`` (with linecache and tokenize) is what ``logging``, loaded for ``dd.cudd``'s logger,
needs only to format exceptions.
The solver calls none of these on the ``solve`` path. ``dd._abc``, ``logging``, ``typing``
(read while ``dd.cudd`` loads) and ``dd._utils`` (``BDD()`` calls ``_utils.total_memory``)
load as usual."""


class _DeferOptional:
    """Makes one optional dependency look absent while it is on ``sys.meta_path``.

    A duck-typed meta-path finder (``find_spec`` only): ``importlib.abc`` would cost more to
    import than the finder saves on small specs.
    """

    def __init__(self, name: str) -> None:
        self.name = name

    def find_spec(self, fullname: str, path: Any, target: Any = None) -> None:
        if fullname == self.name or fullname.startswith(self.name + "."):
            raise ImportError(f"{fullname} is not loaded with dd by this package "
                              "(dd's networkx graph exports are unused here)", name=fullname)
        return None


_DEFER_LOCK = threading.RLock()


class _DeferredModule(types.ModuleType):
    """A module whose code runs on the first look-up of an attribute it does not have yet.

    The module object is the real one (in ``sys.modules`` and as its package's attribute from
    the start); its ``__spec__``, ``__name__``, ``__file__`` ... are set as for any module, so
    re-imports and import-lock checks (which read ``__spec__``) do not trigger loading; any
    other attribute (``dd._copy.copy_bdd``, ``pickle.dumps``, ``from pickle import x``) runs
    the module's code into this very object first, then the object is a plain module.
    Unlike :class:`importlib.util.LazyLoader`, whose modules load on any attribute access
    including ``__spec__`` (so on every re-import). ``dir()`` loads it too; only ``__doc__``
    reads None until then.
    """

    def __dir__(self) -> list[str]:
        _load_deferred(self)
        return dir(self)

    def __getattr__(self, name: str) -> Any:
        if type(self) is not _DeferredModule:  # loaded (or loading): a genuine miss
            raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
        _load_deferred(self)
        return getattr(self, name)


def _load_deferred(module: types.ModuleType) -> None:
    """Runs a deferred module's code into it (once; it is a plain module from then on)."""
    with _DEFER_LOCK:
        if type(module) is _DeferredModule:
            module.__class__ = types.ModuleType
            try:
                module.__spec__.loader.exec_module(module)  # type: ignore[union-attr]
            except BaseException:
                module.__class__ = _DeferredModule
                raise


class _DeferLoader:
    """Loader wrapper: creates the module as the real loader would, runs its code later."""

    def __init__(self, loader: Any) -> None:
        self.loader = loader

    def create_module(self, spec: Any) -> Any:
        return self.loader.create_module(spec)

    def exec_module(self, module: types.ModuleType) -> None:
        spec = module.__spec__
        spec.loader = module.__loader__ = self.loader  # type: ignore[union-attr]
        module.__class__ = _DeferredModule


class _DeferUntilUsed:
    """Meta-path finder giving `names` (pure-Python modules) a deferred loader."""

    def __init__(self, names: Iterable[str]) -> None:
        self.names = frozenset(names)

    def find_spec(self, fullname: str, path: Any, target: Any = None) -> Any:
        if fullname not in self.names:
            return None
        from importlib.machinery import PathFinder, SourceFileLoader, SourcelessFileLoader

        spec = PathFinder.find_spec(fullname, path)
        if spec is None or not isinstance(spec.loader, SourceFileLoader | SourcelessFileLoader):
            return None  # not found, or not plain Python: the usual import (or its error)
        spec.loader = _DeferLoader(spec.loader)
        return spec


def deferred_modules() -> list[str]:
    """Names of the modules :func:`import_backend` deferred that have not been used yet."""
    return sorted(name for name in _DEFERRED_WITH_CUDD
                  if type(sys.modules.get(name)) is _DeferredModule)


def import_backend(name: str) -> types.ModuleType:
    """Imports ``dd.<name>`` without letting dd pull in networkx, deferring what it rarely uses.

    ``dd._utils`` (imported by every dd backend) runs ``import networkx`` inside
    ``try/except ImportError`` and only ``to_nx`` (graph export) uses it; networkx costs about
    0.12 s CPU at start-up, more than a small solve. While dd's modules load, a meta-path
    finder answers ``networkx`` with ImportError, so dd takes its own supported
    "networkx not installed" branch; the finder is removed right after, so other code can
    still import networkx normally. If networkx is already imported, ``sys.modules`` is
    consulted before any finder and dd gets it as usual.

    For ``cudd``, the modules of :data:`_DEFERRED_WITH_CUDD` not yet imported are, while
    ``dd.cudd`` loads, imported as deferred modules (:class:`_DeferredModule`): present in
    ``sys.modules`` at once, their code run on their first use, whoever uses them (dd's own
    ``add_expr``, ``dump``, ``copy``, or any later ``import pickle``). That saves about 25 ms
    of start-up (astutils and ply, json, shelve, subprocess' friends, inspect, pickle).
    dd itself is not modified; the finders are on ``sys.meta_path`` only during the import.
    """
    qualified = f"dd.{name}"
    module = sys.modules.get(qualified)
    if module is not None:
        return module
    finders: list[Any] = [_DeferOptional(_GRAPH_ONLY_DEPENDENCY)]
    if name == "cudd":
        finders.append(_DeferUntilUsed(_DEFERRED_WITH_CUDD))
    sys.meta_path[:0] = finders
    try:
        return importlib.import_module(qualified)
    finally:
        for finder in finders:
            sys.meta_path.remove(finder)


SMALL_GAME_VARIABLES = 64
"""BDD variables (unprimed and primed bits) up to which a game counts as small for
:func:`memory_estimate`: 32 state bits, every Slugs example but basicEvasion and the whole
work-delivery family of ``scripts/bench_e2e.py`` (22-27 bits), whose CUDD memory stays under
13 MB; measured there, the 64 MiB target changes no solve time beyond noise (work_n5_l240_slow,
work_n4_l240_slow, work_n5_l120_slow: 0.60-0.64, 0.50-0.52, 0.34-0.39 s either way) and saves
the 8 ms of the default's initialisation (work_n8_l30_free: 0.090 -> 0.082 s)."""

SMALL_GAME_MEMORY = 2**26
"""CUDD's memory target (bytes) for a small game, instead of dd's default 1 GiB."""


def memory_estimate(variables: int | None) -> int | None:
    """The ``memory_estimate`` for CUDD's ``Cudd_Init`` given the BDD variables to declare.

    ``Cudd_Init`` allocates and clears a "death row" (a buffer of delayed dereferences) of
    2**floor(log2(maxMemory / 32 / 5 / 4)) pointers: 8 MB for dd's default 1 GiB, about 8 ms of
    page faults here, more than a small game's whole solve. dd's ``BDD.__init__`` then enables
    dynamic reordering, and ``Cudd_AutodynEnable`` shrinks that buffer to one entry for good
    (CUDD 3.0 never grows it again), so the buffer is never used. The other things the target
    sets are limits a small game does not come near: table growth without collection up to
    maxMemory / 160 slots (419 k at 64 MiB), aggressive collection once CUDD holds over 0.9 x
    maxMemory (58 MB), and a reserve of maxMemory / 64 bytes kept for out-of-memory handling.
    So a game of at most :data:`SMALL_GAME_VARIABLES` variables gets :data:`SMALL_GAME_MEMORY`
    (about 0.9 ms for ``Cudd_Init``); larger games (where 8 ms is noise and memory may grow
    past 58 MB), or an unknown size, dd's default (None).
    The estimate changes only speed and memory, never a result.
    """
    if variables is not None and variables <= SMALL_GAME_VARIABLES:
        return SMALL_GAME_MEMORY
    return None


def make_manager(backend: str | None = None, *, reorder: bool | str = True,
                 variables: int | None = None) -> BDDManager:
    """Creates a BDD manager.

    Args:
        backend: ``"cudd"`` or ``"autoref"``; None picks the first importable one.
        reorder: Enable dynamic variable reordering (sifting) where supported: a bool or a
            policy name (:data:`REORDER_POLICIES`; every policy but ``never`` starts enabled,
            :class:`Reordering` then applies it).
        variables: How many BDD variables the caller will declare, when known: sizes CUDD's
            memory target (:func:`memory_estimate`).

    Returns:
        A fresh manager with no variables.

    Raises:
        ImportError: The requested backend is not installed.
        synthesis.errors.BackendUnavailable: No backend was requested and none imports (an
            ImportError; the CLIs report it in one line).
        ValueError: Unknown backend name.
    """
    names = BACKENDS if backend is None else (backend,)
    for name in names:
        if name not in BACKENDS:
            raise ValueError(f"unknown BDD backend {name!r} (choose from {', '.join(BACKENDS)})")
        try:
            module = import_backend(name)
        except ImportError:
            if backend is not None:
                raise
            continue
        # CUDD's computed table starts at 2**14 slots instead of dd's 2**18 and grows by
        # itself (Cudd's cache resizing on a high hit rate), which small specs notice; large
        # games reach the same cache. The memory target: see memory_estimate.
        manager = (module.BDD(memory_estimate=memory_estimate(variables),
                              initial_cache_size=_INITIAL_CACHE)
                   if name == "cudd" else module.BDD())
        manager.configure(reordering=reorder_policy(reorder) != "never")
        return manager
    from synthesis.errors import BackendUnavailable

    raise BackendUnavailable("no BDD backend: install dd (with dd.cudd) or make dd.autoref "
                             f"importable (Python {sys.executable})")


REORDER_POLICIES: tuple[str, ...] = ("adaptive", "always", "compile", "never")
"""Dynamic variable reordering policies (see :class:`Reordering`); the first is the default."""


def reorder_policy(reorder: bool | str) -> str:
    """The policy name for a ``reorder`` argument: True is the default policy, False ``never``.

    Raises:
        ValueError: Unknown policy name.
    """
    if reorder is True:
        return REORDER_POLICIES[0]
    if reorder is False:
        return "never"
    if reorder not in REORDER_POLICIES:
        raise ValueError(f"unknown reordering policy {reorder!r} "
                         f"(choose from {', '.join(REORDER_POLICIES)})")
    return str(reorder)


COMPILE_MAX_GROWTH = 1.1
"""CUDD's ``max_growth`` while a game is compiled (and for its one sift after): sifting stops
moving a variable once the BDDs grow past this factor of the best size seen (CUDD's default,
1.2, applies again for the fixpoint). Compiling sifts small, fast-changing BDDs many times, and
a tighter bound makes each sift cheaper: over the 65 games of ``scripts/bench_e2e.py`` plus the
six cinderella n6 games, compile + solve took 0.88 x as long (geometric mean, in process, 5
rotated rounds; work_n8_l120_free 115 -> 82 ms, cinderella_n5c2_6 141 -> 80 ms), the worst case
cinderella_n6c1_14 1.15 x (1.92 -> 2.19 s, within this machine's noise there); 1.05 was
cheaper still on the small games but 10 x slower on cinderella_n6c2_13 (orders that are too
poor for the fixpoint), and 1.1 for the fixpoint too lost on the cinderella n6 games."""


class Reordering:
    """When a manager reorders its variables (CUDD's group sifting).

    Policies:

    * ``always``: dynamic reordering during compilation and all fixpoint work, plus one sift
      of the compiled game (CUDD's trigger: whenever the live nodes double since the last
      reordering). Every policy but ``never`` sifts with :data:`COMPILE_MAX_GROWTH` until
      that sift is done, with CUDD's own ``max_growth`` after.
    * ``compile``: as ``always`` while compiling and the one sift, then off.
    * ``never``: no reordering at all (the declaration order: inputs, then outputs).
    * ``adaptive`` (default): as ``compile``, then CUDD's dynamic reordering is switched back
      on only when (a) the live nodes exceed ``growth`` times those of the sifted game (taken
      as at least ``floor``) at two readings in a row, still within ``near_peak`` of the
      largest count read since the last switch (not after the iterates collapsed), and (b)
      either they are still rising (at least ``rising`` times the previous reading) and the
      BDD work done since the last switch (CUDD's count of computed-table look-ups, one per
      recursive step of every operation) is at least ``payback`` times the estimated cost of
      one sift at the current size (live nodes times variables: sifting moves every variable
      through every level), or that work is at least ``payback_flat`` times the estimate
      (a long solve at a steady size). While it is on, the estimated cost of the reorderings
      CUDD makes is charged against the work done since compiling; once it exceeds ``budget``
      times that work it is switched off again, and (a) and (b) start over from the current
      size.

    Why both: the live-node count alone does not tell a game whose iterates are large but
    cheap (cinderella-stepmother n6c2_14: 25 k live nodes after four fixpoint steps, 0.08 s of
    solving left, where two sifts cost 0.6 s) from one whose iterates are large and slow
    (n6c1_14: 34-47 k live nodes for 3 s of steps, twice as fast with reordering). The work
    since the last switch, measured against what a sift would cost, is the rent-or-buy test:
    a sift is bought once the game has spent about as much on operations as the sift costs.
    Since the fixpoint grows its targets incrementally (:mod:`synthesis.fixpoint`) it does
    fewer look-ups per live node, and the look-up ratio alone no longer separates the two
    cinderella families (0.12-0.24 on n6c1_14/15 where an early sift wins, 0.07-0.26 on
    n6c2_13 where it loses); the growth does: n6c1's live nodes grow 1.4-2.3x between the
    readings that cross the limit, n6c2_13's stop growing (52 k, 52 k, 68 k, 69 k, 62 k), and
    the work-delivery games hover near the limit (9.1 k, 10.5 k: 1.15x), where a sift at
    9-10 k nodes costs more than the rest of their solve. basicEvasion grows slowly (47-74 k,
    1.15x per reading) for 20 s with look-ups at 10-17 sift estimates: ``payback_flat``.

    The counts are read (``statistics(exact_node_count=False)``: counters plus a scan of the
    unique table's and the cache's slots, 0.3-0.6 ms on the larger games, cheaper than counting
    referenced nodes) at checkpoints 1..4 and then with a geometric back-off (the next reading
    after a quarter more checkpoints), so a solve of N steps pays for about 4 ln N readings and
    a game that blows up in its first steps (cinderella-stepmother: 2 k to 26 k live nodes in 7
    steps) is caught in time; while the live nodes are at most ``far`` of the limit the next
    reading waits until the checkpoints have doubled (small games: about log2 N readings of
    30-70 us each). A game compiled to at most ``floor`` live nodes has its look-up count first
    read when it outgrows ``floor`` (most small games never do, and skip ``statistics()``); its
    work is counted from that reading. Every quantity the decisions use is a count (checkpoints,
    nodes, look-ups, reorderings), none a clock, so the same spec always reorders at the same
    points: the variable order, and with it the numbering of exported strategy nodes, is
    reproducible. (The ``autoref`` backend has no look-up counter: there the work test always
    passes.)
    """

    def __init__(self, manager: BDDManager, policy: bool | str = "adaptive", *,
                 growth: float = 4.0, floor: int = 2048, backoff: float = 0.25,
                 payback: float = 0.15, budget: float = 0.2,
                 near_peak: float = 0.75, rising: float = 1.25,
                 payback_flat: float = 5.0, far: float = 0.25) -> None:
        self.manager = manager
        self.policy = reorder_policy(policy)
        self.growth = growth
        self.floor = floor
        self.backoff = backoff
        self.payback = payback
        self.budget = budget
        self.near_peak = near_peak
        self.rising = rising
        self.payback_flat = payback_flat
        self.far = far
        self.limit: int | None = None
        self.enabled_at: int | None = None
        self.readings = 0
        self.switches = 0
        self.enabled = False
        self._count = 0
        self._next = 1
        self._vars = 1
        self._work0 = 0.0  # look-ups when the fixpoint work began
        self._mark = 0.0  # look-ups at the last switch
        self._reorderings = 0
        self._charged = 0.0
        self._peak = 0
        self._large = False
        self._above = False
        self._growth: float | None = None  # CUDD's own max_growth, restored after compiling
        self._last = 0  # live nodes at the previous reading
        self._counted = False  # whether the look-up count's starting point has been read
        manager.configure(reordering=self.policy != "never")
        if self.policy != "never" and backend_of(manager) == "cudd":
            self._growth = float(manager.configure()["max_growth"])
            manager.configure(max_growth=COMPILE_MAX_GROWTH)

    def _read(self) -> tuple[int, float, int]:
        """(live nodes, computed-table look-ups so far, reorderings so far)."""
        stats = getattr(self.manager, "statistics", None)
        if stats is None or backend_of(self.manager) != "cudd":
            return len(self.manager), float("inf"), 0  # type: ignore[arg-type]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # dd's note on the unit of 'mem'
            st = stats(exact_node_count=False)
        return int(st["n_nodes"]), float(st["cache_lookups"]), int(st["n_reorderings"])

    def _baseline(self) -> int:
        """Reads the counts the work test starts from; returns the live nodes."""
        live, lookups, reorderings = self._read()
        self._work0 = self._mark = lookups
        self._reorderings = reorderings
        self._counted = True
        return live

    def _sift_cost(self, live: int) -> float:
        return float(live) * self._vars

    def after_compile(self) -> None:
        """Sifts the compiled game once and applies the policy's fixpoint-time setting."""
        if self.policy == "never":
            return
        self.manager.reorder()  # type: ignore[attr-defined]
        if self._growth is not None:
            self.manager.configure(max_growth=self._growth)
        if self.policy == "always":
            return
        self.manager.configure(reordering=False)
        if self.policy == "adaptive":
            self._vars = max(1, len(getattr(self.manager, "vars", ())))
            live = len(self.manager)  # type: ignore[arg-type]
            if live > self.floor:
                live = self._baseline()
            # else the look-up count is first read when the manager outgrows `floor` (small
            # games, most of which never do, skip dd's 100-150 us statistics() call)
            self.limit = int(self.growth * max(live, self.floor))

    def _far_below(self, live: int) -> None:
        """Far below the limit (at most ``far`` of it): the next reading after twice the
        checkpoints so far instead of a quarter more (a small game's solve of N steps then
        pays for about log2 N readings, not 4 ln N)."""
        if not self.enabled and live <= self.far * self.limit:  # type: ignore[operator]
            self._next = 2 * self._count

    def checkpoint(self) -> None:
        """Called between fixpoint steps: switches dynamic reordering on or off (``adaptive``)."""
        if self.limit is None:
            return
        self._count += 1
        if self._count < self._next:
            return
        self._next = self._count + max(1, int(self._count * self.backoff))
        self.readings += 1
        if not self.enabled and not self._large:
            # small managers: counting referenced nodes (a walk of the unique table) is the
            # cheaper reading (10 us against dd's statistics' 150 us on the small examples)
            live = len(self.manager)  # type: ignore[arg-type]
            self._large = live > self.floor
            if live <= self.limit:
                self._peak = max(self._peak, live)
                self._above = False
                self._last = live
                self._far_below(live)
                return
        live, lookups, reorderings = self._read()
        if not self._counted:  # first reading of a manager that started small
            self._work0 = self._mark = lookups
            self._reorderings = reorderings
            self._counted = True
        self._large = live > self.floor
        self._far_below(live)
        if self.enabled:
            if reorderings > self._reorderings:
                self._charged += (reorderings - self._reorderings) * self._sift_cost(live)
                self._reorderings = reorderings
            if self._charged > self.budget * (lookups - self._work0):
                self.manager.configure(reordering=False)
                self.enabled = False
                self.switches += 1
                self._mark = lookups
                self._peak = self._last = live
                self._above = False
                self.limit = int(self.growth * max(live, self.floor))
            return
        self._peak = max(self._peak, live)
        above, self._above = self._above, live > self.limit
        last, self._last = self._last, live
        work = lookups - self._mark
        sift = self._sift_cost(live)
        if (above and self._above and live >= self.near_peak * self._peak
                and ((live >= self.rising * last and work >= self.payback * sift)
                     or work >= self.payback_flat * sift)):
            self.manager.configure(reordering=True)
            self.enabled = True
            self.switches += 1
            self._reorderings = reorderings
            if self.enabled_at is None:
                self.enabled_at = live


def backend_of(manager: BDDManager) -> str:
    """The backend name (``"cudd"`` or ``"autoref"``) of a manager."""
    module = type(manager).__module__
    return "cudd" if module == "dd.cudd" else "autoref"


class Kit(Record, frozen=True):
    """Backend-bound primitives.

    Attributes:
        manager: The BDD manager.
        backend: ``"cudd"`` or ``"autoref"``.
        and_exists: ``(u, v, qvars) -> exists qvars. u & v``.
        or_forall: ``(u, v, qvars) -> forall qvars. u | v``.
        swap: ``(u, pairs) -> u`` with each pair's variables exchanged (pairs: a dict a -> b).
    """

    manager: BDDManager
    backend: str
    and_exists: Callable[[Any, Any, Sequence[str]], Any]
    or_forall: Callable[[Any, Any, Sequence[str]], Any]
    swap: Callable[[Any, Mapping[str, str]], Any]

    def dag_size(self, u: Any) -> int:
        """Number of BDD nodes reachable from `u`."""
        return int(u.dag_size)


def kit_for(manager: BDDManager) -> Kit:
    """Returns the primitives for `manager`'s backend."""
    backend = backend_of(manager)
    if backend == "cudd":
        cudd = import_backend("cudd")

        # Cudd_bddSwapVariables; `pairs` must be a dict (dd checks it, never modifies it)
        swap_cudd = manager._swap  # type: ignore[attr-defined]
        return Kit(manager, backend, cudd.and_exists, cudd.or_forall, swap_cudd)

    def and_exists(u: Any, v: Any, qvars: Sequence[str]) -> Any:
        return manager.exist(qvars, u & v)

    def or_forall(u: Any, v: Any, qvars: Sequence[str]) -> Any:
        return manager.forall(qvars, u | v)

    def swap(u: Any, pairs: Mapping[str, str]) -> Any:
        both = dict(pairs)
        both.update({b: a for a, b in pairs.items()})
        return manager.let(both, u)

    return Kit(manager, backend, and_exists, or_forall, swap)


# --------------------------------------------------------------------------- queries shared by
# strategy extraction and counterstrategies


def holds(manager: BDDManager, bits: Mapping[str, bool], u: Any) -> bool:
    """Whether the full assignment `bits` of u's support satisfies `u`."""
    return manager.let(bits, u) == manager.true  # type: ignore[attr-defined]


def first_layer(manager: BDDManager, layers: Sequence[Any], bits: Mapping[str, bool]) -> int:
    """Least index of an increasing sequence of sets that holds the state (-1 if none).

    Binary search: fixpoint iterates grow monotonically, so membership is monotone in the index.
    """
    if not layers or not holds(manager, bits, layers[-1]):
        return -1
    lo, hi = 0, len(layers) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if holds(manager, bits, layers[mid]):
            hi = mid
        else:
            lo = mid + 1
    return lo


def lexmin(manager: BDDManager, u: Any, order: Sequence[str]) -> Any:
    """Keeps, for every valuation of the other bits, the lexicographically least `order` bits."""
    false = manager.false  # type: ignore[attr-defined]
    for k, b in enumerate(order):
        if u == false:
            return u
        vb = manager.var(b)
        can0 = manager.exist(order[k:], u & ~vb)
        u = u & (~vb | ~can0)
    return u
