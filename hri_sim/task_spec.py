"""The paper's work-delivery GR(1) game, generated for any cell, and its realizability analysis.

The formalization follows ``shared/reference/README.md`` (the reconstructed model of Schlossman,
Kim, Topcu and Sentis, Sec. III): the robot's cell ``RS`` is an input reported by the robot layer,
the output ``Go`` is the commanded cell (the paper's action Go_Sj) and the environment assumes
``RS' = Go``. Every clause carries its paper label (Φd1 … Φd8, v1 … v4, Φ1) or says that it is an
``encoding`` step, an ``added`` frame condition or a modelling ``choice``; the labels become ``#``
comments in the written ``.structuredslugs`` file.

Generalization to N positions, L backlog levels and other rates:

* stations 0..N (0 = Inventory, N = Human Workstation); obstacles ``Oj`` at j = 1..N-1 (none for
  N = 1); the robot moves at most one cell per step (the robot transition system);
* ``tries`` counts drop-off attempts 0..T (T = ``dropoff_tries``); attempt T always succeeds
  (Φd4 for T = 2; for T = 1 the first attempt, Φd3, succeeds);
* v3 adds ``delta`` on arrival at N, saturating at L; v1/v2 decrease by at most
  ``move_decrease`` / ``dropoff_decrease`` units; Φd8 forces a decrease of 1..max(both) after a
  step on which BL stayed constant (memory flag ``c``).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from synthesis.spec import (
    Add,
    BinOp,
    Clause,
    Compare,
    Expr,
    IntConst,
    Not,
    Spec,
    Var,
    Variable,
)

__all__ = [
    "Analysis",
    "analyze",
    "EdgeExplanation",
    "explain_edge",
    "format_expr",
    "generate",
    "ParamsError",
    "parse_backlog_range",
    "realizable_initial_backlogs",
    "spec_text",
    "WorkCellParams",
]


class ParamsError(ValueError):
    """Impossible or ill-typed work-cell parameters (the message names the offending field)."""


_INT_FIELDS = (
    "positions",
    "levels",
    "delta",
    "move_decrease",
    "dropoff_decrease",
    "bl_min_exclusive",
    "bl_max",
    "dropoff_tries",
)
_BOOL_FIELDS = ("obstacles_at_start", "hf_init")


def _is_int(x: object) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def parse_backlog_range(value: object, where: str = "initial_backlog") -> tuple[int, int] | None:
    """Normalizes an initial-backlog setting to an inclusive ``(lo, hi)`` range of units.

    Args:
        value: ``None`` (BL free at t = 0), an int ``k``, a pair ``[lo, hi]`` or a string
            ``"k"`` / ``"lo..hi"``.
        where: Name used in error messages.

    Returns:
        ``(lo, hi)`` or ``None``.

    Raises:
        ParamsError: The value has none of these forms.
    """
    if value is None:
        return None
    if _is_int(value):
        return (int(value), int(value))  # type: ignore[arg-type]
    if isinstance(value, str):
        text = value.strip()
        lo_s, sep, hi_s = text.partition("..")
        try:
            lo = int(lo_s)
            hi = int(hi_s) if sep else lo
        except ValueError:
            raise ParamsError(
                f"{where}: expected an integer or a range 'lo..hi' in units, got {value!r}"
            ) from None
        return (lo, hi)
    if isinstance(value, Sequence) and len(value) == 2 and all(_is_int(v) for v in value):
        return (int(value[0]), int(value[1]))
    raise ParamsError(f"{where}: expected an integer, [lo, hi] or 'lo..hi', got {value!r}")


@dataclass(frozen=True)
class WorkCellParams:
    """Parameters of the work-delivery game (defaults: the paper's, Sec. III-IV).

    All backlog quantities are in *units*: BL takes the values 0..``levels`` and one unit is
    gamma = 100 / ``levels`` percent (3.3 % in the paper).

    Attributes:
        positions: N; stations 0..N, 0 = Inventory Station, N = Human Workstation, obstacles
            possible at 1..N-1.
        levels: Number of backlog units for 100 % (30).
        delta: Units added when the robot arrives at the workstation (15 = 50 %; v3).
        move_decrease: Largest decrease per step while the robot travels (2; v1, Φd6).
        dropoff_decrease: Largest decrease per drop-off step (5; v2, Φd7).
        bl_min_exclusive: Φ1's lower bound, G(BL > bl_min_exclusive) (0).
        bl_max: Φ1's upper bound, G(BL <= bl_max) (26 = 86.7 %).
        dropoff_tries: Drop-off attempts after which success is guaranteed (2; Φd3, Φd4).
        obstacles_at_start: Whether obstacles may be present at t = 0 (True).
        hf_init: The robot's hand is full at t = 0 (False).
        initial_backlog: Inclusive ``(lo, hi)`` range of BL at t = 0 written into ENV_INIT, or
            ``None`` for BL free (then the spec is realizable only if every value is).
    """

    positions: int = 3
    levels: int = 30
    delta: int = 15
    move_decrease: int = 2
    dropoff_decrease: int = 5
    bl_min_exclusive: int = 0
    bl_max: int = 26
    dropoff_tries: int = 2
    obstacles_at_start: bool = True
    hf_init: bool = False
    initial_backlog: tuple[int, int] | None = None

    def __post_init__(self) -> None:
        for name in _INT_FIELDS:
            value = getattr(self, name)
            if not _is_int(value):
                raise ParamsError(f"{name}: expected an integer, got {value!r}")
        for name in _BOOL_FIELDS:
            value = getattr(self, name)
            if not isinstance(value, bool):
                raise ParamsError(f"{name}: expected true or false, got {value!r}")
        object.__setattr__(
            self, "initial_backlog", parse_backlog_range(self.initial_backlog)
        )
        for message in self._problems():
            raise ParamsError(message)

    def _problems(self) -> Iterable[str]:
        """Yields a message for each violated constraint (the first one is raised)."""
        lv = self.levels
        if self.positions < 1:
            yield f"positions: need N >= 1 (stations 0..N), got {self.positions}"
        if lv < 1:
            yield f"levels: need at least 1 backlog unit, got {lv}"
        if not 1 <= self.delta <= lv:
            yield f"delta: must be in 1..levels = 1..{lv} units, got {self.delta}"
        if self.move_decrease < 0:
            yield f"move_decrease: a rate cannot be negative, got {self.move_decrease}"
        if self.dropoff_decrease < 0:
            yield f"dropoff_decrease: a rate cannot be negative, got {self.dropoff_decrease}"
        if not 0 <= self.bl_max <= lv:
            yield f"bl_max: must be within the levels 0..{lv}, got {self.bl_max}"
        if not 0 <= self.bl_min_exclusive < lv:
            yield f"bl_min_exclusive: must be within 0..{lv - 1}, got {self.bl_min_exclusive}"
        if self.bl_min_exclusive >= self.bl_max:
            yield (
                f"bounds: need bl_min_exclusive < bl_max (some BL with "
                f"{self.bl_min_exclusive} < BL <= {self.bl_max}), got "
                f"{self.bl_min_exclusive} and {self.bl_max}"
            )
        if self.dropoff_tries < 1:
            yield f"dropoff_tries: need at least 1 attempt, got {self.dropoff_tries}"
        if self.initial_backlog is not None:
            lo, hi = self.initial_backlog
            if not 0 <= lo <= hi <= lv:
                yield f"initial_backlog: need 0 <= lo <= hi <= levels = {lv}, got {lo}..{hi}"

    # ------------------------------------------------------------------ constructors

    @classmethod
    def paper(cls) -> WorkCellParams:
        """The paper's parameters (N = 3, 30 levels, delta 15, rates 2 and 5, 0 < BL <= 26)."""
        return cls()

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "[game]") -> WorkCellParams:
        """Builds parameters from a TOML table; missing keys keep the paper's values.

        Args:
            d: The table, keys named as the attributes (``initial_backlog`` may be an int,
                ``[lo, hi]`` or ``"lo..hi"``).
            where: Prefix for error messages (e.g. ``"scenarios/x.toml [game]"``).

        Raises:
            ParamsError: An unknown key, a wrong type or an impossible value; the message starts
                with `where` and names the key.
        """
        if not isinstance(d, Mapping):
            raise ParamsError(f"{where}: expected a table of game parameters, got {d!r}")
        known = {f.name for f in dataclasses.fields(cls)}
        for key in d:
            if key not in known:
                raise ParamsError(
                    f"{where}: unknown key {key!r} (known: {', '.join(sorted(known))})"
                )
        try:
            return cls(**dict(d))
        except ParamsError as e:
            raise ParamsError(f"{where}: {e}") from None

    def replace(self, **changes: Any) -> WorkCellParams:
        """A validated copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def to_mapping(self) -> dict[str, Any]:
        """The parameters as a plain dict (inverse of :meth:`from_mapping`)."""
        out = dataclasses.asdict(self)
        if self.initial_backlog is not None:
            out["initial_backlog"] = list(self.initial_backlog)
        return out

    # ------------------------------------------------------------------ units <-> percent

    @property
    def gamma_percent(self) -> float:
        """One backlog unit in percent (100 / levels; 3.33 % in the paper)."""
        return 100.0 / self.levels

    def units_to_percent(self, units: int) -> float:
        """Backlog units -> percent, exact (26 units of 30 -> 86.666…; shown as 86.7 %)."""
        return 100.0 * units / self.levels

    def percent_to_units(self, percent: float) -> int:
        """Percent -> the nearest backlog unit (halves round up: 50 % of 45 -> 23).

        Raises:
            ParamsError: `percent` is outside 0..100.
        """
        if not 0.0 <= percent <= 100.0:
            raise ParamsError(f"backlog percent must be in 0..100, got {percent}")
        return min(self.levels, math.floor(percent * self.levels / 100.0 + 0.5 + 1e-9))

    def format_percent(self, units: int) -> str:
        """Units shown as percent with one decimal, e.g. ``"86.7 %"``."""
        return f"{self.units_to_percent(units):.1f} %"

    @property
    def obstacle_cells(self) -> range:
        """Cells where obstacles may appear: 1..N-1."""
        return range(1, self.positions)

    @property
    def max_decrease(self) -> int:
        """Largest decrease in one step (Φd8's bound)."""
        return max(self.move_decrease, self.dropoff_decrease)


# ====================================================================== AST helpers


def _v(name: str, primed: bool = False) -> Var:
    return Var(name, primed)


def _n(value: int) -> IntConst:
    return IntConst(value)


def _eq(a: Expr, b: Expr | int) -> Compare:
    return Compare("=", a, _n(b) if isinstance(b, int) else b)


def _ne(a: Expr, b: int) -> Compare:
    return Compare("!=", a, _n(b))


def _fold(op: str, items: Sequence[Expr]) -> Expr:
    """Left-nested ``((a op b) op c)``, as Slugs and the reference file group them."""
    out = items[0]
    for x in items[1:]:
        out = BinOp(op, out, x)  # type: ignore[arg-type]
    return out


def _and(*items: Expr) -> Expr:
    return _fold("&", items)


def _or(*items: Expr) -> Expr:
    return _fold("|", items)


def _imp(a: Expr, b: Expr) -> Expr:
    return BinOp("->", a, b)


def _bl_minus(k: int) -> Expr:
    """``BL' = BL - k`` written without subtraction: ``BL' + k = BL`` (``BL' = BL`` for 0)."""
    nxt = _v("BL", True)
    return _eq(nxt, _v("BL")) if k == 0 else _eq(Add(nxt, _n(k)), _v("BL"))


def _decrease(lo: int, hi: int) -> Expr:
    """BL' ∈ {BL - lo, …, BL - hi} (no underflow: BL' is a value in range)."""
    return _or(*[_bl_minus(k) for k in range(lo, hi + 1)])


def _cmp_text(op: str, left: Expr, right: Expr) -> str:
    return f"{format_expr(left)} {op} {format_expr(right)}"


def format_expr(e: Expr) -> str:
    """Structured-Slugs text of an expression, fully parenthesized as in the reference file.

    Binary connectives are wrapped in parentheses, negations as ``!(…)``, comparisons and sums
    are bare (``BL' + 15``); this is the form the reference file uses, and Slugs parses it back
    to the same tree.
    """
    if isinstance(e, Var):
        return e.name + ("'" if e.primed else "")
    if isinstance(e, IntConst):
        return str(e.value)
    if isinstance(e, Not):
        return f"!({format_expr(e.arg)})"
    if isinstance(e, Compare):
        return _cmp_text(e.op, e.left, e.right)
    if isinstance(e, Add):
        return f"{format_expr(e.left)} + {format_expr(e.right)}"
    if isinstance(e, BinOp):
        return f"({format_expr(e.left)} {e.op} {format_expr(e.right)})"
    return "TRUE" if e.value else "FALSE"


def _clause(expr: Expr, label: str) -> Clause:
    return Clause(expr=expr, line=0, label=label, text=format_expr(expr))


# ====================================================================== the generator


def _variables(p: WorkCellParams) -> tuple[tuple[Variable, ...], tuple[Variable, ...]]:
    n = p.positions
    inputs = (
        Variable.integer("RS", 0, n),
        Variable.integer("BL", 0, p.levels),
        *[Variable.boolean(f"O{j}") for j in p.obstacle_cells],
        Variable.boolean("S"),
        Variable.boolean("c"),
        Variable.boolean("HF"),
        Variable.integer("tries", 0, p.dropoff_tries),
    )
    return inputs, (Variable.integer("Go", 0, n),)


def _env_init(p: WorkCellParams) -> tuple[Clause, ...]:
    out: list[Clause] = []
    bl = _v("BL")
    if p.initial_backlog is not None:
        lo, hi = p.initial_backlog
        pct = f"{p.format_percent(lo)} .. {p.format_percent(hi)}"
        within = _and(Compare(">=", bl, _n(lo)), Compare("<=", bl, _n(hi)))
        expr = _eq(bl, lo) if lo == hi else within
        out.append(_clause(expr, f"BL_init [paper]: BL_init in {lo}..{hi} ({pct})"))
    out.append(_clause(Not(_v("c")), "c init [added]: no 'BL constant' memory at t=0"))
    hf = _v("HF") if p.hf_init else Not(_v("HF"))
    out.append(_clause(hf, f"HF init [choice]: hand {'full' if p.hf_init else 'empty'} at t=0"))
    out.append(_clause(_eq(_v("tries"), 0), "tries init [choice]: tries=0"))
    out.append(_clause(_eq(_v("RS"), 0), "RS init [paper]: robot starts at the Inventory (0)"))
    if not p.obstacles_at_start:
        for j in p.obstacle_cells:
            out.append(_clause(Not(_v(f"O{j}")), f"obstacles at start [choice]: no O{j} at t=0"))
    return tuple(out)


def _motion(p: WorkCellParams, primed: bool) -> list[Clause]:
    """Robot transition system: from cell r the command is r-1, r or r+1 (within 0..N)."""
    when = "primed" if primed else "t=0"
    out = []
    for r in range(p.positions + 1):
        targets = [g for g in (r - 1, r, r + 1) if 0 <= g <= p.positions]
        rhs = _or(*[_eq(_v("Go", primed), g) for g in targets])
        label = f"motion [paper, robot TS]: from {r} ({when})"
        out.append(_clause(_imp(_eq(_v("RS", primed), r), rhs), label))
    return out


def _obstacle_safety(p: WorkCellParams, primed: bool) -> list[Clause]:
    """'The robot will not proceed toward a position that contains an obstacle.'"""
    when = "primed" if primed else "t=0"
    return [
        _clause(
            _imp(_and(_ne(_v("RS", primed), j), _v(f"O{j}", primed)), _ne(_v("Go", primed), j)),
            f"obstacle safety [paper]: no command into O{j} ({when})",
        )
        for j in p.obstacle_cells
    ]


def _sys_init(p: WorkCellParams) -> tuple[Clause, ...]:
    bl = _v("BL")
    phi1 = _and(Compare("<=", bl, _n(p.bl_max)), Compare(">", bl, _n(p.bl_min_exclusive)))
    return (
        *_motion(p, primed=False),
        *_obstacle_safety(p, primed=False),
        _clause(phi1, f"Φ1 [paper]: {p.bl_min_exclusive} < BL <= {p.bl_max} at t=0"),
    )


def _g4(p: WorkCellParams) -> Expr:
    """g4: the robot attempts a drop-off: arriving at 0, or retrying after a failed try."""
    arriving = _and(_ne(_v("RS"), 0), _eq(_v("RS", True), 0))
    retry_counts = range(1, p.dropoff_tries)
    if not retry_counts:
        return _and(arriving, _v("HF"))
    retry = _and(_or(*[_eq(_v("tries"), k) for k in retry_counts]), Not(_v("S")))
    return _and(_or(arriving, retry), _v("HF"))


def _obstacle_assumptions(p: WorkCellParams) -> list[Clause]:
    out = []
    for j in p.obstacle_cells:
        o, o1 = _v(f"O{j}"), _v(f"O{j}", True)
        out.append(_clause(_imp(o, Not(o1)), f"Φd2 [paper]: O{j} -> !O{j}' (obstacles leave)"))
        out.append(
            _clause(_imp(_eq(_v("RS", True), j), Not(o1)), f"Φd1 [paper]: RS'={j} -> !O{j}'")
        )
    return out


def _dropoff_assumptions(p: WorkCellParams) -> list[Clause]:
    hf, hf1, s, s1 = _v("HF"), _v("HF", True), _v("S"), _v("S", True)
    tries, tries1 = _v("tries"), _v("tries", True)
    t = p.dropoff_tries
    arrive = _and(_and(_ne(_v("RS"), 0), _eq(_v("RS", True), 0)), hf)
    out = [
        _clause(_imp(arrive, hf1), "Φd3 [paper] (HF part): arriving at 0 with HF keeps HF"),
        _clause(_imp(arrive, _eq(tries1, 1)), "Φd3 [paper] (tries part): first try, tries'=1"),
    ]
    if t == 1:
        out.append(_clause(_imp(arrive, s1), "Φd3 [paper] (S part): the only try succeeds"))
    for k in range(1, t):
        failed = _and(_and(_and(_eq(_v("RS"), 0), hf), Not(s)), _eq(tries, k))
        out.append(_clause(_imp(failed, hf1), f"Φd4 [paper] (HF part): try {k} failed"))
        label = f"Φd4 [paper] (tries part): tries'={k + 1}"
        out.append(_clause(_imp(failed, _eq(tries1, k + 1)), label))
        if k + 1 == t:
            out.append(_clause(_imp(failed, s1), f"Φd4 [paper] (S part): try {t} succeeds"))
    success = _and(_and(_eq(_v("RS"), 0), hf), s)
    out.append(_clause(_imp(success, Not(hf1)), "Φd5 [paper]: success empties the hand"))
    return out


def _hand_frames(p: WorkCellParams) -> list[Clause]:
    hf, hf1 = _v("HF"), _v("HF", True)
    at_n = _eq(_v("RS"), p.positions)
    out = [
        _clause(_imp(at_n, hf1), f"pickup [added]: at the workstation ({p.positions}) HF'"),
        _clause(
            _imp(_and(hf, Not(_and(_eq(_v("RS"), 0), _v("S")))), hf1),
            "HF frame [added]: HF persists until a successful drop-off",
        ),
        _clause(_imp(_and(Not(hf), Not(at_n)), Not(hf1)), "HF frame [added]: no spontaneous HF"),
        _clause(
            _imp(_eq(_v("tries", True), 1), _and(_eq(_v("RS"), 1), hf)),
            "tries frame [added]: tries'=1 only next to 0 with HF",
        ),
    ]
    for k in range(1, p.dropoff_tries):
        failed = _and(_and(_and(_eq(_v("RS"), 0), hf), Not(_v("S"))), _eq(_v("tries"), k))
        out.append(
            _clause(
                _imp(_eq(_v("tries", True), k + 1), failed),
                f"tries frame [added]: tries'={k + 1} only after failed try {k}",
            )
        )
    return out


def _backlog_assumptions(p: WorkCellParams) -> list[Clause]:
    n, lv, d = p.positions, p.levels, p.delta
    bl, bl1, rs, rs1 = _v("BL"), _v("BL", True), _v("RS"), _v("RS", True)
    not_at_n1 = _ne(rs1, n)
    wait = _eq(bl, 0)
    g4 = _g4(p)
    v3 = _and(
        _imp(Compare("<=", bl, _n(lv - d)), _eq(bl1, Add(bl, _n(d)))),
        _imp(Compare(">", bl, _n(lv - d)), _eq(bl1, lv)),
    )
    return [
        _clause(
            _imp(_and(_ne(rs, n), _eq(rs1, n)), v3),
            f"v3 [paper, saturation added]: arrival at {n}: BL'=min(BL+{d},{lv})",
        ),
        _clause(_imp(_and(_eq(rs, n), _eq(rs1, n)), _eq(bl1, bl)), f"v4 [paper]: at {n} BL'=BL"),
        _clause(
            _imp(_and(_and(not_at_n1, Not(g4)), Not(wait)), _decrease(0, p.move_decrease)),
            f"Φd6 [paper] (v1): moving, BL drops 0..{p.move_decrease}",
        ),
        _clause(
            _imp(_and(_and(not_at_n1, g4), Not(wait)), _decrease(0, p.dropoff_decrease)),
            f"Φd7 [paper] (v2): drop-off, BL drops 0..{p.dropoff_decrease}",
        ),
        _clause(_imp(_and(not_at_n1, wait), _eq(bl1, bl)), "wait [paper] (v4): BL=0 stays"),
        _clause(
            BinOp("<->", _v("c", True), _eq(bl1, bl)),
            "c memory [added]: c' <-> BL constant on this step",
        ),
        _clause(
            _imp(_and(_and(not_at_n1, _v("c")), Not(wait)), _decrease(1, p.max_decrease)),
            f"Φd8 [paper] (memory form): after a constant step BL drops 1..{p.max_decrease}",
        ),
    ]


def _env_trans(p: WorkCellParams) -> tuple[Clause, ...]:
    return (
        _clause(_eq(_v("RS", True), _v("Go")), "RS'=Go [encoding]: robot reaches its command"),
        *_obstacle_assumptions(p),
        *_dropoff_assumptions(p),
        *_hand_frames(p),
        *_backlog_assumptions(p),
    )


def _sys_trans(p: WorkCellParams) -> tuple[Clause, ...]:
    bl1 = _v("BL", True)
    return (
        *_motion(p, primed=True),
        *_obstacle_safety(p, primed=True),
        _clause(Compare("<=", bl1, _n(p.bl_max)), f"Φ1 [paper]: G BL'<={p.bl_max}"),
        _clause(
            Compare(">", bl1, _n(p.bl_min_exclusive)), f"Φ1 [paper]: G BL'>{p.bl_min_exclusive}"
        ),
    )


def generate(params: WorkCellParams | None = None) -> Spec:
    """Builds the work-delivery GR(1) game for a cell.

    Args:
        params: The cell; ``None`` for the paper's.

    Returns:
        The :class:`~synthesis.spec.Spec`: inputs RS, BL, O1..O{N-1}, S, c, HF, tries; output Go;
        each clause labelled with its paper label or its role (encoding/added/choice).
    """
    p = params or WorkCellParams.paper()
    inputs, outputs = _variables(p)
    goal = _and(_eq(_v("RS"), 0), _v("HF"))
    return Spec(
        env_vars=inputs,
        sys_vars=outputs,
        env_init=_env_init(p),
        sys_init=_sys_init(p),
        env_safety=_env_trans(p),
        sys_safety=_sys_trans(p),
        env_prog=(),
        sys_prog=(_clause(goal, "Φ1 [paper]: GF(RS=0 & HF), drop off infinitely often"),),
        source=None,
    )


def _header(p: WorkCellParams) -> str:
    pairs = ", ".join(f"{k}={v}" for k, v in p.to_mapping().items())
    return (
        "# Work delivery / pickup game (Schlossman, Kim, Topcu, Sentis), generated by "
        "hri_sim.task_spec.\n"
        "# RS (robot cell) is an INPUT reported by the robot layer; Go (commanded cell) is the "
        "OUTPUT; RS'=Go.\n"
        f"# parameters: {pairs}\n"
        f"# 1 backlog unit = {p.gamma_percent:.2f} %\n"
    )


def spec_text(params: WorkCellParams | None = None) -> str:
    """The generated game as ``.structuredslugs`` text (labels as ``#`` comments)."""
    from synthesis.parser import format_structured

    p = params or WorkCellParams.paper()
    return _header(p) + format_structured(generate(p))


# ====================================================================== analysis


@dataclass(frozen=True)
class EdgeExplanation:
    """Why one initial backlog just outside the realizable set is unrealizable.

    Attributes:
        backlog: The initial backlog (units).
        side: ``"below"`` or ``"above"`` the realizable range.
        summary: One line: the guarantee the environment breaks, when, and at which BL.
        play: The counterstrategy's losing play, one valuation per step (inputs and the robot's
            output), ending at the violation.
        table: The counterstrategy's own printable table of that play.
    """

    backlog: int
    side: str
    summary: str
    play: tuple[Mapping[str, int | bool], ...]
    table: str


@dataclass(frozen=True)
class Analysis:
    """Which initial backlogs make the game realizable, from one winning region.

    Attributes:
        params: The parameters analysed (``initial_backlog`` is ignored: BL is left free).
        realizable: Sorted initial backlogs (units) from which the robot wins (Slugs' default
            semantics: every input satisfying ENV_INIT with that BL has an output satisfying
            SYS_INIT inside the winning region).
        winning_states: Legal states (inputs and output) in the winning region.
        legal_states: Legal states of the game (all variables within their ranges).
        bdd_nodes: Nodes of the winning-region BDD.
        bdd_bits: Unprimed BDD bits of the game.
        seconds: Compile + solve time (s) of the one fixpoint computation.
        solve_seconds: The fixpoint alone (s).
        below: Why the first value below the range fails (None if there is none or not asked).
        above: Why the first value above the range fails.
    """

    params: WorkCellParams
    realizable: tuple[int, ...]
    winning_states: int
    legal_states: int
    bdd_nodes: int
    bdd_bits: int
    seconds: float
    solve_seconds: float
    below: EdgeExplanation | None = None
    above: EdgeExplanation | None = None

    @property
    def percent(self) -> tuple[float, float] | None:
        """``(low, high)`` percent of the realizable set, or None when it is empty."""
        if not self.realizable:
            return None
        p = self.params
        return (p.units_to_percent(self.realizable[0]), p.units_to_percent(self.realizable[-1]))

    @property
    def intervals(self) -> tuple[tuple[int, int], ...]:
        """The realizable set as maximal runs ``(lo, hi)`` of consecutive units."""
        runs: list[tuple[int, int]] = []
        for k in self.realizable:
            if runs and runs[-1][1] == k - 1:
                runs[-1] = (runs[-1][0], k)
            else:
                runs.append((k, k))
        return tuple(runs)

    def range_text(self) -> str:
        """E.g. ``"9..26 units = 30.0 % .. 86.7 %"`` (``"none"`` when empty)."""
        if not self.realizable:
            return "none"
        p = self.params
        parts = []
        for lo, hi in self.intervals:
            units = f"{lo}" if lo == hi else f"{lo}..{hi}"
            pct = p.format_percent(lo) if lo == hi else (
                f"{p.format_percent(lo)} .. {p.format_percent(hi)}"
            )
            parts.append(f"{units} units = {pct}")
        return ", ".join(parts)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready summary (the ``hri-sim analyze --json`` object)."""
        pct = self.percent
        out: dict[str, Any] = {
            "params": self.params.replace(initial_backlog=None).to_mapping(),
            "realizable_initial_backlog": list(self.realizable),
            "intervals": [list(r) for r in self.intervals],
            "percent": None if pct is None else [round(pct[0], 3), round(pct[1], 3)],
            "winning_states": self.winning_states,
            "legal_states": self.legal_states,
            "bdd_nodes": self.bdd_nodes,
            "bdd_bits": self.bdd_bits,
            "seconds": round(self.seconds, 4),
            "solve_seconds": round(self.solve_seconds, 4),
        }
        for name, edge in (("below", self.below), ("above", self.above)):
            if edge is not None:
                out[f"unrealizable_{name}"] = {
                    "backlog": edge.backlog,
                    "summary": edge.summary,
                    "play": [dict(s) for s in edge.play],
                }
        return out


def realizable_initial_backlogs(game: Any, winning: Any, levels: int) -> tuple[int, ...]:
    """Projects a winning region onto the initial backlog (BDD operations only).

    For Slugs' default semantics, value k is realizable iff
    ∀x. (θe(x) ∧ BL = k) → ∃y. θs(x, y) ∧ Win(x, y). The formula is computed once with BL kept
    free, ∀(inputs except BL). θe → ∃y. (θs ∧ Win), leaving a BDD over BL's bits, which is then
    read off for k = 0..levels.

    Args:
        game: A compiled game whose ENV_INIT leaves BL free (``synthesis.game.Game``).
        winning: The winning region (unprimed BDD).
        levels: BL's largest value.
    """
    bdd = game.bdd
    bl_bits = set(game.encoding.bits["BL"])
    good = bdd.exist(list(game.output_bits), game.sys_init & winning)
    per_input = ~game.env_init | good
    others = [b for b in game.input_bits if b not in bl_bits]
    on_bl = bdd.forall(others, per_input)
    out = []
    for k in range(levels + 1):
        if on_bl & game.encoding.state_bdd({"BL": k}) != bdd.false:
            out.append(k)
    return tuple(out)


def _edge_values(realizable: Sequence[int], p: WorkCellParams) -> tuple[int | None, int | None]:
    """The first unrealizable values below and above the realizable range (None if none)."""
    if not realizable:
        return None, None
    lo, hi = realizable[0] - 1, realizable[-1] + 1
    return (lo if lo >= 0 else None), (hi if hi <= p.levels else None)


def analyze(
    params: WorkCellParams | None = None, *, explain: bool = True, reorder: bool = True
) -> Analysis:
    """Solves the game once (BL free at t = 0) and reads off the realizable initial backlogs.

    Args:
        params: The cell (``initial_backlog`` is ignored); None for the paper's.
        explain: Also compute the counterstrategies' losing plays for the first unrealizable
            value below and above the range.
        reorder: Dynamic BDD variable reordering during compilation and solving.

    Returns:
        The :class:`Analysis`.
    """
    from synthesis.fixpoint import solve
    from synthesis.game import compile_spec

    p = (params or WorkCellParams.paper()).replace(initial_backlog=None)
    spec = generate(p)
    t0 = time.perf_counter()
    game = compile_spec(spec, reorder=reorder)
    t1 = time.perf_counter()
    solution = solve(game)
    t2 = time.perf_counter()
    win = solution.winning
    ks = realizable_initial_backlogs(game, win, p.levels)
    below = above = None
    if explain:
        lo, hi = _edge_values(ks, p)
        below = None if lo is None else explain_edge(p, lo, "below")
        above = None if hi is None else explain_edge(p, hi, "above")
    return Analysis(
        params=p,
        realizable=ks,
        winning_states=game.count_states(win & game.legal),
        legal_states=game.count_states(game.legal),
        bdd_nodes=_node_count(win),
        bdd_bits=len(game.state_bits),
        seconds=t2 - t0,
        solve_seconds=t2 - t1,
        below=below,
        above=above,
    )


def _node_count(u: Any) -> int:
    """Nodes of a dd BDD (``dag_size``; ``len`` for backends without it)."""
    size = getattr(u, "dag_size", None)
    return int(size) if size is not None else len(u)


def explain_edge(params: WorkCellParams, backlog: int, side: str) -> EdgeExplanation:
    """The environment's winning play from one unrealizable initial backlog.

    Args:
        params: The cell.
        backlog: An initial backlog (units) that is not realizable.
        side: ``"below"`` or ``"above"`` (for the report).

    Returns:
        The explanation: the counterstrategy's losing play (``synthesis.counter``) and a one-line
        summary naming the Φ1 guarantee that breaks, the step and the backlog there.

    Raises:
        ValueError: The value is realizable after all (no counterstrategy exists).
    """
    from synthesis.counter import counterstrategy

    p = params.replace(initial_backlog=(backlog, backlog))
    spec = generate(p)
    cs = counterstrategy(spec)
    if cs is None:
        raise ValueError(f"BL_init = {backlog} is realizable; nothing to explain")
    play = tuple(_step_valuation(step) for step in cs.losing_play())
    return EdgeExplanation(
        backlog=backlog,
        side=side,
        summary=_summarize_play(p, play),
        play=play,
        table=cs.format_table(),
    )


def _step_valuation(step: Any) -> dict[str, int | bool]:
    """One play step as a flat valuation (inputs, and the robot's output where it has one)."""
    if isinstance(step, Mapping):
        return dict(step)
    out: dict[str, int | bool] = {}
    for name in ("inputs", "outputs", "state"):
        part = getattr(step, name, None)
        if isinstance(part, Mapping):
            out.update(part)
    return out


def _summarize_play(p: WorkCellParams, play: Sequence[Mapping[str, int | bool]]) -> str:
    """Names the Φ1 bound the play breaks, when, and the obstacles that caused the delay."""
    obstacles = [
        f"O{j} at t={t}"
        for t, s in enumerate(play)
        for j in p.obstacle_cells
        if s.get(f"O{j}")
    ]
    blocked = f"; obstacles: {', '.join(obstacles)}" if obstacles else "; no obstacles"
    for t, s in enumerate(play):
        bl, rs = s.get("BL"), s.get("RS")
        if not isinstance(bl, int) or isinstance(bl, bool):
            continue
        if bl > p.bl_max:
            return (f"G(BL <= {p.bl_max}) fails at t={t} (BL = {bl}, robot at {rs})"
                    + (" before the robot can act" if t == 0 else "") + blocked)
        if bl <= p.bl_min_exclusive:
            return (f"G(BL > {p.bl_min_exclusive}) fails at t={t} (BL = {bl}, robot at {rs}, "
                    f"workstation is {p.positions}){blocked}")
    return "the environment prevents GF(RS=0 & HF) without breaking Φ1" + blocked
