"""Scenarios: frozen, validated episode configurations loaded from TOML files.

A scenario file has the tables below; every key is optional (defaults are the paper's cell) and
unknown keys are errors. ``[cell]`` and ``[game]`` are validated by their owners
(:meth:`hri_sim.cell.layout.CellLayout.from_mapping`, :meth:`hri_sim.game.params.WorkCellParams.
from_mapping`); the other tables are defined here.

``[worker]``
    ``initial_backlog_percent`` (number or ``[lo, hi]`` sampled per seed), ``rate`` (backlog
    units the worker completes per t_d, number or ``[lo, hi]``; the paper's gamma is 1 unit),
    ``noise`` (relative standard deviation of the rate), ``breaks`` (list of
    ``{start, duration}`` in seconds), ``random_breaks`` (count drawn per episode) and
    ``random_break_duration`` (``[lo, hi]`` seconds).
``[people]``
    ``crossings`` (list of ``{cell, time}`` with an optional ``dwell`` in seconds: at ``time``
    (or as soon as they are free) a person walks into corridor cell ``cell``, stands there
    ``dwell`` seconds, drawn from ``dwell`` below when not given, and walks back out; people do
    not know the spec's steps), ``rate_per_step`` (expected random walks per person per t_d
    seconds: a Poisson process in continuous time), ``speed`` (walking speed, m/s, number or
    ``[lo, hi]`` drawn per walk; default the comfortable gait speeds of adults, 1.27..1.46) and
    ``dwell`` (``[lo, hi]`` seconds a person stops in the corridor, default ``[2, 6]``).
``[perception]``
    Sensor noise and detector errors (all 0 by default): ``laser_miss_prob``,
    ``laser_range_noise`` (m), ``camera_miss_prob``, ``camera_false_prob``; the detector's
    thresholds ``min_pixels``, ``worker_min_pixels`` and frame size ``camera_width``,
    ``camera_height`` (see ``hri_sim.cell.perception.PerceptionParams``).
``[dropoff]``
    ``fail_tries`` (1-based indices of first drop-off tries, counted over the episode, that
    are disturbed), ``failure_prob`` (each first try is disturbed at random with this
    probability) and ``disturbances`` (what a disturbed try meets, drawn per try:
    ``mislocalize`` (default), ``clutter``, ``slip``); physics decides whether it fails.
``[timing]``
    ``t_d`` (seconds per spec wait step, 10), ``control_dt`` (0.1 s), ``physics_dt`` (0.002 s),
    ``dropoff_timeout`` (35 s), ``head_check_period`` (5 s), ``observer_dt`` (0.05 s).
``[faults]``
    ``enabled`` (false) and what it turns on: ``long_block_prob`` (a person's stop in the
    corridor lasts 1.5..2.5 t_d: Φd2 broken), ``intrude_target_prob`` (each time the robot
    sets off toward a person's cell, the person walks into it first and stays: Φd1 broken),
    ``double_failure_prob`` (the second drop-off try fails as well: Φd4 broken),
    ``worker_speedup`` (the worker works this many times faster than assumed: Φd6/Φd7).
``[clerk]``
    The Inventory clerk's own schedule (``hri_sim.cell.clerk.ClerkParams``): ``delay``
    (``[lo, hi]`` s of reaction before each job, default ``[1, 3]``), ``speed`` (m/s of its
    hand, 0.8), ``busy_prob`` (before a job it is busy elsewhere with this probability, 0)
    and ``busy`` (``[lo, hi]`` s of such an absence, ``[30, 90]``): a slow clerk leaves the
    counter cluttered and the satchel empty.
``[episode]``
    ``duration`` (seconds), ``seed`` (int), ``controller`` (``"synthesized"`` or ``"naive"``),
    ``strategy`` (the synthesized strategy's move preferences, one of
    ``hri_sim.game.motion.STRATEGIES``, e.g. ``"default"`` or ``"motion-aware"``).
"""

from __future__ import annotations

import math
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hri_sim.cell.clerk import ClerkParams
from hri_sim.cell.humans import GAIT_SPEED
from hri_sim.cell.layout import CellLayout
from hri_sim.cell.perception import PerceptionParams
from hri_sim.errors import ScenarioError
from hri_sim.game.motion import STRATEGIES
from hri_sim.game.params import WorkCellParams
from hri_sim.loop.controllers import CONTROLLERS

__all__ = [
    "CONTROLLERS",
    "Break",
    "Crossing",
    "DropoffConfig",
    "EpisodeConfig",
    "FaultsConfig",
    "PeopleConfig",
    "Scenario",
    "ScenarioError",
    "TimingConfig",
    "WorkerConfig",
    "load",
    "loads",
]

_TABLES = ("cell", "game", "worker", "people", "perception", "dropoff", "timing", "faults",
           "episode", "clerk")


# --------------------------------------------------------------------------- value checks


class _Checker:
    """Reads typed values out of one TOML table and raises :class:`ScenarioError` on bad input.

    Args:
        source: The file name used in messages.
        text: The file's text (to find the line of a key), or ``""``.
        table: The table name, e.g. ``"worker"``.
        data: The table's contents.
    """

    def __init__(self, source: str, text: str, table: str, data: Mapping[str, Any]) -> None:
        self.source, self.text, self.table, self.data = source, text, table, data

    def where(self, key: str | None = None) -> str:
        """``file:line: [table] key`` for messages.

        The line is the key's, else its table's; for a table the file does not have (its
        defaults), line 1.
        """
        line = _find_line(self.text, self.table, key) or 1
        return f"{self.source}:{line}: [{self.table}]" + (f" {key}" if key else "")

    def fail(self, key: str | None, message: str) -> ScenarioError:
        """Returns the error to raise for `key`."""
        return ScenarioError(f"{self.where(key)}: {message}")

    def check_keys(self, known: Sequence[str]) -> None:
        """Raises on any key not in `known`."""
        for key in self.data:
            if key not in known:
                raise self.fail(key, f"unknown key (known: {', '.join(sorted(known))})")

    def number(self, key: str, default: float, lo: float, hi: float = math.inf) -> float:
        """A finite number in ``[lo, hi]``."""
        value = self.data.get(key, default)
        return self._number_value(key, value, lo, hi)

    def _number_value(self, key: str, value: Any, lo: float, hi: float) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(key, f"expected a number, got {value!r}")
        x = float(value)
        if not math.isfinite(x) or not lo <= x <= hi:
            raise self.fail(key, f"must be in [{lo}, {hi}], got {value!r}")
        return x

    def number_or_range(
        self, key: str, default: float, lo: float, hi: float = math.inf
    ) -> tuple[float, float]:
        """A number ``x`` (returned as ``(x, x)``) or a pair ``[a, b]`` with ``a <= b``."""
        value = self.data.get(key, default)
        if isinstance(value, list):
            if len(value) != 2:
                raise self.fail(key, f"expected a number or [lo, hi], got {value!r}")
            a = self._number_value(key, value[0], lo, hi)
            b = self._number_value(key, value[1], lo, hi)
            if a > b:
                raise self.fail(key, f"range [{a}, {b}] is empty (lo > hi)")
            return (a, b)
        x = self._number_value(key, value, lo, hi)
        return (x, x)

    def integer(self, key: str, default: int, lo: int, hi: int | None = None) -> int:
        """An integer in ``[lo, hi]``."""
        value = self.data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(key, f"expected an integer, got {value!r}")
        if value < lo or (hi is not None and value > hi):
            raise self.fail(key, f"must be in [{lo}, {hi if hi is not None else '∞'}], got {value}")
        return value

    def boolean(self, key: str, default: bool) -> bool:
        """``true`` or ``false``."""
        value = self.data.get(key, default)
        if not isinstance(value, bool):
            raise self.fail(key, f"expected true or false, got {value!r}")
        return value

    def string(self, key: str, default: str, choices: Sequence[str]) -> str:
        """One of `choices`."""
        value = self.data.get(key, default)
        if value not in choices:
            raise self.fail(key, f"expected one of {', '.join(choices)}, got {value!r}")
        return str(value)

    def table_list(self, key: str) -> list[_Checker]:
        """A list of inline tables (``key = [{...}, ...]`` or ``[[table.key]]``)."""
        value = self.data.get(key, [])
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            raise self.fail(key, f"expected a list of tables, got {value!r}")
        return [_Checker(self.source, self.text, f"{self.table}.{key}", v) for v in value]

    def int_list(self, key: str, lo: int) -> tuple[int, ...]:
        """A list of integers >= `lo`."""
        value = self.data.get(key, [])
        ok = isinstance(value, list) and all(
            isinstance(v, int) and not isinstance(v, bool) and v >= lo for v in value
        )
        if not ok:
            raise self.fail(key, f"expected a list of integers >= {lo}, got {value!r}")
        return tuple(value)


def _find_line(text: str, table: str, key: str | None) -> int | None:
    """The 1-based line of ``key =`` inside ``[table]`` (or of the header), if it can be found."""
    if not text:
        return None
    head = table.split(".")[0]
    lines = text.splitlines()
    start = None
    header = re.compile(r"^\s*\[+\s*" + re.escape(head) + r"(\.[^\]]*)?\s*\]+")
    for i, line in enumerate(lines):
        if header.match(line):
            start = i
            break
    if start is None:
        return _top_line(text, head)
    if key is None:
        return start + 1
    pattern = re.compile(r"^\s*" + re.escape(key.split(".")[-1]) + r"\s*=")
    for i in range(start + 1, len(lines)):
        if re.match(r"^\s*\[", lines[i]) and not header.match(lines[i]):
            break
        if pattern.match(lines[i]) or re.search(r"[{,]\s*" + re.escape(key) + r"\s*=", lines[i]):
            return i + 1
    return start + 1


def _top_line(text: str, name: str) -> int | None:
    """The 1-based line where top-level `name` is defined (``[name]``, ``[[name...]]``,
    ``name = ...`` or a dotted ``name.key = ...``), if it can be found."""
    quoted = re.escape(name)
    pattern = re.compile(r"^\s*(\[+\s*(" + quoted + r'|"' + quoted + r'")\s*[\].]|(' + quoted
                         + r'|"' + quoted + r'")\s*[=.])')
    for i, line in enumerate(text.splitlines()):
        if pattern.match(line):
            return i + 1
    return None


_TOML_AT = re.compile(r"\s*\(at (?:line (\d+), column (\d+)|end of document)\)\s*$")


def _toml_error(source: str, text: str, e: Exception) -> ScenarioError:
    """``file:line:col: TOML syntax error: ...`` from tomllib's message."""
    message = str(e)
    m = _TOML_AT.search(message)
    if m is None:
        return ScenarioError(f"{source}:1: TOML syntax error: {message}")
    if m.group(1):
        line, col = int(m.group(1)), int(m.group(2))
    else:  # at the end of the document: its last line
        lines = text.split("\n")
        line, col = len(lines), len(lines[-1]) + 1
    return ScenarioError(f"{source}:{line}:{col}: TOML syntax error: {message[:m.start()]}")


# --------------------------------------------------------------------------- tables


@dataclass(frozen=True)
class Break:
    """A scripted worker break.

    Attributes:
        start: Simulated time the worker leaves, seconds.
        duration: How long she is away, seconds.
    """

    start: float
    duration: float


@dataclass(frozen=True)
class WorkerConfig:
    """The worker at the workstation and her backlog.

    Attributes:
        initial_backlog_percent: BL at t = 0 in percent, as ``(lo, hi)``; sampled per seed when
            ``lo < hi``.
        rate: Backlog units completed per t_d while working, as ``(lo, hi)`` (sampled per seed).
        noise: Relative standard deviation of the working rate (0 = deterministic).
        breaks: Scripted breaks.
        random_breaks: Number of random breaks drawn per episode.
        random_break_duration: Range of a random break's duration, seconds.
    """

    initial_backlog_percent: tuple[float, float] = (30.0, 30.0)
    rate: tuple[float, float] = (1.0, 1.0)
    noise: float = 0.0
    breaks: tuple[Break, ...] = ()
    random_breaks: int = 0
    random_break_duration: tuple[float, float] = (60.0, 180.0)


@dataclass(frozen=True)
class Crossing:
    """A scripted person crossing into a corridor cell.

    Attributes:
        cell: Corridor cell 1..N-1.
        time: Earliest simulated time, seconds; the person walks in during the first spec step
            starting at or after it in which the assumptions allow it (the robot neither in nor
            heading for the cell, the cell empty at the step's start).
    """

    cell: int
    time: float
    dwell: float | None = None


@dataclass(frozen=True)
class PeopleConfig:
    """Obstacle people crossing the corridor.

    Attributes:
        crossings: Scripted crossings.
        rate_per_step: Expected random walks per person per t_d seconds.
        speed: Range of walking speeds (m/s).
        dwell: Range of times a person stops in the corridor (s).
    """

    crossings: tuple[Crossing, ...] = ()
    rate_per_step: float = 0.0
    speed: tuple[float, float] = GAIT_SPEED
    dwell: tuple[float, float] = (2.0, 6.0)


@dataclass(frozen=True)
class DropoffConfig:
    """Scripted and random drop-off failures (first tries only; see :class:`FaultsConfig`).

    Attributes:
        fail_tries: 1-based indices of the episode's first tries that fail.
        failure_prob: Probability that any other first try fails.
        disturbances: What a failing ("disturbed") try meets, one drawn per try from this list
            (`hri_sim.cell.skills.DISTURBANCES`): ``mislocalize`` (the counter is perceived
            0.25-0.40 m off), ``clutter`` (the clerk sets a stock item down where the robot
            places), ``slip`` (the grip relaxes while lowering). The knob sets the
            disturbance; whether the try fails is physics.
    """

    fail_tries: tuple[int, ...] = ()
    failure_prob: float = 0.0
    disturbances: tuple[str, ...] = ("mislocalize",)


@dataclass(frozen=True)
class TimingConfig:
    """Rates and timeouts.

    Attributes:
        t_d: Duration of a spec wait step (and the least duration of any spec step), s.
        control_dt: Control tick (skills, executive, humans, backlog), s.
        physics_dt: MuJoCo time step, s; `control_dt` must be an integer multiple of it.
        dropoff_timeout: A drop-off try lasting longer counts as failed (paper: 35 s).
        head_check_period: Period of the head check for worker presence (paper: 5 s).
        observer_dt: Period of ``on_physics`` observer callbacks, s (a multiple of control_dt).
    """

    t_d: float = 10.0
    control_dt: float = 0.1
    physics_dt: float = 0.002
    dropoff_timeout: float = 35.0
    head_check_period: float = 5.0
    observer_dt: float = 0.1

    @property
    def substeps(self) -> int:
        """Physics steps per control tick."""
        return round(self.control_dt / self.physics_dt)

    @property
    def ticks_per_td(self) -> int:
        """Control ticks per t_d."""
        return round(self.t_d / self.control_dt)


@dataclass(frozen=True)
class FaultsConfig:
    """Deliberate breaks of the spec's assumptions (all off unless ``enabled``).

    Attributes:
        enabled: Master switch; when false every fault below is inactive.
        long_block_prob: Probability a crossing person stays for a second step (Φd2).
        intrude_target_prob: Probability per step that a person walks into the robot's target
            corridor cell (Φd1, and RS'=Go when the robot cannot arrive).
        double_failure_prob: Probability a second drop-off try fails too (Φd4's S part).
        worker_speedup: Factor on the worker's rate (> 1: faster than the spec assumes).
    """

    enabled: bool = False
    long_block_prob: float = 0.0
    intrude_target_prob: float = 0.0
    double_failure_prob: float = 0.0
    worker_speedup: float = 1.0

    def active(self, name: str) -> float:
        """The value of fault `name` if faults are enabled, else its neutral value."""
        if not self.enabled:
            return 1.0 if name == "worker_speedup" else 0.0
        return float(getattr(self, name))


@dataclass(frozen=True)
class EpisodeConfig:
    """Episode defaults (the CLI may override them).

    Attributes:
        duration: Simulated seconds.
        seed: Seed of the episode's generator.
        controller: ``"synthesized"`` or ``"naive"``.
        strategy: Preferences among the winning moves of the synthesized strategy.
    """

    duration: float = 600.0
    seed: int = 0
    controller: str = "synthesized"
    strategy: str = "default"


@dataclass(frozen=True)
class Scenario:
    """One validated scenario file.

    Attributes:
        name: File stem (e.g. ``paper_bl30``).
        source: Path the scenario was loaded from (``"<string>"`` for text).
        cell: The cell layout.
        game: The game's parameters, with ``initial_backlog`` set (from the file's ``[game]`` or
            else from ``[worker] initial_backlog_percent``).
        worker, people, perception, dropoff, timing, faults, episode: The tables above.
    """

    name: str
    source: str
    cell: CellLayout
    game: WorkCellParams
    worker: WorkerConfig = field(default_factory=WorkerConfig)
    people: PeopleConfig = field(default_factory=PeopleConfig)
    perception: PerceptionParams = field(default_factory=PerceptionParams)
    dropoff: DropoffConfig = field(default_factory=DropoffConfig)
    timing: TimingConfig = field(default_factory=TimingConfig)
    faults: FaultsConfig = field(default_factory=FaultsConfig)
    episode: EpisodeConfig = field(default_factory=EpisodeConfig)
    clerk: ClerkParams = field(default_factory=ClerkParams)


# --------------------------------------------------------------------------- parsing


def _clerk(c: _Checker) -> ClerkParams:
    c.check_keys(("delay", "speed", "busy_prob", "busy"))
    d = ClerkParams()
    return ClerkParams(
        delay=c.number_or_range("delay", d.delay[0], 0.0, 3600.0) if "delay" in c.data
        else d.delay,
        speed=c.number("speed", d.speed, 0.05, 1.5),
        busy_prob=c.number("busy_prob", d.busy_prob, 0.0, 1.0),
        busy=c.number_or_range("busy", d.busy[0], 0.0, 3600.0) if "busy" in c.data
        else d.busy,
    )


def _worker(c: _Checker) -> WorkerConfig:
    c.check_keys(
        (
            "initial_backlog_percent",
            "rate",
            "noise",
            "breaks",
            "random_breaks",
            "random_break_duration",
        )
    )
    breaks = []
    for b in c.table_list("breaks"):
        b.check_keys(("start", "duration"))
        breaks.append(Break(b.number("start", 0.0, 0.0), b.number("duration", 60.0, 0.0)))
    return WorkerConfig(
        initial_backlog_percent=c.number_or_range("initial_backlog_percent", 30.0, 0.0, 100.0),
        rate=c.number_or_range("rate", 1.0, 0.0, 100.0),
        noise=c.number("noise", 0.0, 0.0, 1.0),
        breaks=tuple(sorted(breaks, key=lambda b: b.start)),
        random_breaks=c.integer("random_breaks", 0, 0, 100),
        random_break_duration=c.number_or_range("random_break_duration", 120.0, 0.0),
    )


def _people(c: _Checker, positions: int) -> PeopleConfig:
    c.check_keys(("crossings", "rate_per_step", "speed", "dwell"))
    crossings = []
    for x in c.table_list("crossings"):
        x.check_keys(("cell", "time", "dwell"))
        if positions < 2:
            raise x.fail("cell", "this cell has no corridor cells (positions < 2)")
        dwell = x.number("dwell", 0.0, 0.0, 3600.0) if "dwell" in x.data else None
        crossings.append(Crossing(x.integer("cell", 1, 1, positions - 1),
                                  x.number("time", 0.0, 0), dwell))
    speed = c.number_or_range("speed", GAIT_SPEED[0], 0.1, 3.0)
    if "speed" not in c.data:
        speed = GAIT_SPEED
    return PeopleConfig(
        crossings=tuple(sorted(crossings, key=lambda x: (x.time, x.cell))),
        rate_per_step=c.number("rate_per_step", 0.0, 0.0, 1.0),
        speed=speed,
        dwell=c.number_or_range("dwell", 2.0, 0.0, 3600.0) if "dwell" in c.data else (2.0, 6.0),
    )


def _perception(c: _Checker) -> PerceptionParams:
    return _owned(PerceptionParams.from_mapping, c.data, c)


def _dropoff(c: _Checker) -> DropoffConfig:
    c.check_keys(("fail_tries", "failure_prob", "disturbances"))
    from hri_sim.cell.skills import DISTURBANCES

    kinds = c.data.get("disturbances", ["mislocalize"])
    if not isinstance(kinds, list) or not kinds or not all(k in DISTURBANCES for k in kinds):
        raise c.fail("disturbances", f"expected a non-empty list of {list(DISTURBANCES)}, "
                     f"got {kinds!r}")
    return DropoffConfig(
        fail_tries=c.int_list("fail_tries", 1),
        failure_prob=c.number("failure_prob", 0.0, 0.0, 1.0),
        disturbances=tuple(kinds),
    )


def _timing(c: _Checker) -> TimingConfig:
    c.check_keys(
        ("t_d", "control_dt", "physics_dt", "dropoff_timeout", "head_check_period", "observer_dt")
    )
    t = TimingConfig(
        t_d=c.number("t_d", 10.0, 0.1, 3600.0),
        control_dt=c.number("control_dt", 0.1, 1e-3, 1.0),
        physics_dt=c.number("physics_dt", 0.002, 1e-5, 0.05),
        dropoff_timeout=c.number("dropoff_timeout", 35.0, 1.0, 3600.0),
        head_check_period=c.number("head_check_period", 5.0, 0.1, 600.0),
        observer_dt=c.number("observer_dt", 0.1, 1e-3, 10.0),
    )
    for small, big, key in (
        ("physics_dt", "control_dt", "control_dt"),
        ("control_dt", "t_d", "t_d"),
        ("control_dt", "observer_dt", "observer_dt"),
    ):
        ratio = getattr(t, big) / getattr(t, small)
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise c.fail(key, f"{big} = {getattr(t, big)} is not an integer multiple of {small}")
    return t


def _faults(c: _Checker) -> FaultsConfig:
    c.check_keys(
        ("enabled", "long_block_prob", "intrude_target_prob", "double_failure_prob",
         "worker_speedup")
    )
    return FaultsConfig(
        enabled=c.boolean("enabled", False),
        long_block_prob=c.number("long_block_prob", 0.0, 0.0, 1.0),
        intrude_target_prob=c.number("intrude_target_prob", 0.0, 0.0, 1.0),
        double_failure_prob=c.number("double_failure_prob", 0.0, 0.0, 1.0),
        worker_speedup=c.number("worker_speedup", 1.0, 0.0, 100.0),
    )


def _episode(c: _Checker) -> EpisodeConfig:
    c.check_keys(("duration", "seed", "controller", "strategy"))
    return EpisodeConfig(
        duration=c.number("duration", 600.0, 0.0, 7 * 24 * 3600.0),
        seed=c.integer("seed", 0, 0),
        controller=c.string("controller", "synthesized", CONTROLLERS),
        strategy=c.string("strategy", "default", tuple(STRATEGIES)),
    )


def _owned(make: Any, data: Mapping[str, Any], c: _Checker) -> Any:
    """Calls another module's ``from_mapping`` and turns its errors into ScenarioErrors."""
    try:
        return make(data, c.where())
    except ScenarioError:
        raise
    except (ValueError, TypeError, KeyError) as e:
        text = str(e)
        prefix = c.where()
        rest = text[len(prefix):].lstrip(": ") if text.startswith(prefix) else text
        key = re.match(r"([A-Za-z_]+): ", rest)
        if key and key.group(1) in c.data:  # the owner names the field: point at its line
            raise ScenarioError(f"{c.where(key.group(1))}: {rest[key.end():]}") from None
        raise ScenarioError(f"{prefix}: {rest}") from None


def _game(c: _Checker, worker: WorkerConfig) -> WorkCellParams:
    params: WorkCellParams = _owned(WorkCellParams.from_mapping, c.data, c)
    if params.initial_backlog is not None:
        return params
    lo, hi = worker.initial_backlog_percent
    try:
        units = (params.percent_to_units(lo), params.percent_to_units(hi))
        return params.replace(initial_backlog=units)
    except ValueError as e:
        raise ScenarioError(f"{c.where()}: initial backlog: {e}") from None


def loads(text: str, source: str = "<string>") -> Scenario:
    """Parses and validates a scenario from TOML text.

    Args:
        text: The TOML document.
        source: The file name used in messages and as ``Scenario.source``.

    Returns:
        The validated scenario.

    Raises:
        ScenarioError: TOML syntax errors, unknown tables or keys, wrong types, values out of
            range; the message names the file, the line when known, the table and the key.
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise _toml_error(source, text, e) from None
    for table, value in doc.items():
        line = _top_line(text, table) or 1
        if not isinstance(value, dict):
            what = f"unknown key {table}" if table not in _TABLES else f"{table} must be a table"
            raise ScenarioError(f"{source}:{line}: {what} at the top level, got {value!r} "
                                f"(a scenario has the tables {', '.join(_TABLES)})")
        if table not in _TABLES:
            raise ScenarioError(f"{source}:{line}: unknown table [{table}] (known: "
                                f"{', '.join(_TABLES)})")

    def checker(name: str) -> _Checker:
        return _Checker(source, text, name, doc.get(name, {}))

    worker = _worker(checker("worker"))
    game = _game(checker("game"), worker)
    cell: CellLayout = _owned(CellLayout.from_mapping, doc.get("cell", {}), checker("cell"))
    if cell.positions != game.positions:
        raise ScenarioError(
            f"{checker('cell').where()}: the cell has {cell.positions} positions but [game] "
            f"positions = {game.positions}"
        )
    return Scenario(
        name=Path(source).stem,
        source=source,
        cell=cell,
        game=game,
        worker=worker,
        people=_people(checker("people"), game.positions),
        perception=_perception(checker("perception")),
        dropoff=_dropoff(checker("dropoff")),
        timing=_timing(checker("timing")),
        faults=_faults(checker("faults")),
        episode=_episode(checker("episode")),
        clerk=_clerk(checker("clerk")),
    )


def load(path: str | Path) -> Scenario:
    """Loads and validates a scenario file.

    Args:
        path: A ``.toml`` file, or the name of a bundled scenario (``paper_bl30``; see
            :func:`hri_sim.resources.resolve_scenario`: an existing path always wins).

    Returns:
        The validated scenario.

    Raises:
        ScenarioError: The file cannot be read or is invalid (see :func:`loads`).
    """
    from hri_sim.resources import resolve_scenario

    p = resolve_scenario(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(f"{p}: cannot read scenario: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        data = e.object
        line = data.count(b"\n", 0, e.start) + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise ScenarioError(f"{p}:{line}:{col}: not UTF-8 text (byte 0x{data[e.start]:02x})"
                            ) from None
    return loads(text, str(p))
