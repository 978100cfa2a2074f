"""Scripted people: obstacle people crossing the corridor and the worker's breaks (pure, seeded)."""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from hri_sim.layout import CellLayout


class ScheduleError(ValueError):
    """Invalid schedule parameters; the message names where and which key."""


def _number(obj: Any, key: str, lo: float, *, strict: bool = False) -> None:
    v = getattr(obj, key)
    ok = isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
    if not ok or v < lo or (strict and v == lo):
        rel = ">" if strict else ">="
        raise ScheduleError(f"{type(obj).__name__}: key '{key}': must be a number {rel} {lo}, "
                            f"got {v!r}")


def _from_mapping(cls: type, d: Mapping[str, Any], where: str) -> Any:
    if not isinstance(d, Mapping):
        raise ScheduleError(f"{where}: must be a table, got {type(d).__name__}")
    known = sorted(f.name for f in fields(cls))
    unknown = sorted(set(d) - set(known))
    if unknown:
        raise ScheduleError(f"{where}: unknown key '{unknown[0]}' (known: {known})")
    kwargs = {k: tuple(tuple(x) if isinstance(x, list) else x for x in v)
              if isinstance(v, list) else v for k, v in d.items()}
    try:
        return cls(**kwargs)
    except ScheduleError as e:
        raise ScheduleError(f"{where}: {str(e).split(': ', 1)[1]}") from None


# ---- obstacle people ---------------------------------------------------------------------------
class Phase(enum.Enum):
    """What an obstacle person is doing."""

    AWAY = "away"          # waiting off the corridor
    WALKING_IN = "walking_in"
    STANDING = "standing"  # standing in their corridor cell (an obstacle O_j)
    LEAVING = "leaving"


@dataclass(frozen=True)
class PersonParams:
    """Timing of one obstacle person's corridor crossings (frozen, validated; SI units).

    Attributes:
        speed: Walking speed (m/s).
        dwell: Time standing in the corridor cell (s). Keep it below the spec step t_d so an
            obstacle never lasts two spec steps (the paper's assumption O_j -> !O_j').
        gap_mean: Mean time (s) between the end of one crossing and the next (random visits).
        gap_min: Minimum such time (s); the gap is gap_min + Exponential(gap_mean - gap_min).
        first_visit: Time of the first random visit (s); None draws it like a gap.
        visits: Scripted visit start times (s), increasing; when given, there are no random
            visits.
    """

    speed: float = 1.0
    dwell: float = 6.0
    gap_mean: float = 90.0
    gap_min: float = 30.0
    first_visit: float | None = None
    visits: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        _number(self, "speed", 0.0, strict=True)
        _number(self, "dwell", 0.0)
        _number(self, "gap_min", 0.0)
        _number(self, "gap_mean", self.gap_min)
        if self.first_visit is not None:
            _number(self, "first_visit", 0.0)
        visits = tuple(self.visits)
        object.__setattr__(self, "visits", visits)
        ok = all(isinstance(v, int | float) and not isinstance(v, bool) and v >= 0
                 for v in visits)
        if not ok or any(b <= a for a, b in zip(visits, visits[1:], strict=False)):
            raise ScheduleError(f"PersonParams: key 'visits': must be increasing times >= 0, "
                                f"got {list(visits)!r}")

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "[people]") -> PersonParams:
        """Builds parameters from a TOML table; errors name `where` and the key."""
        return _from_mapping(cls, d, where)


@dataclass(frozen=True)
class PersonState:
    """An obstacle person at one instant (frozen).

    Attributes:
        t: Time (s).
        phase: What they are doing.
        x: Floor position x (m).
        y: Floor position y (m).
        yaw: Facing direction (rad).
        timer: Time left standing (STANDING) or until the next visit (AWAY) (s).
        visit: Index of the next scripted visit.
    """

    t: float
    phase: Phase
    x: float
    y: float
    yaw: float
    timer: float
    visit: int = 0

    @property
    def in_corridor(self) -> bool:
        """True while standing in the corridor cell (the spec's obstacle O_j)."""
        return self.phase is Phase.STANDING


@dataclass(frozen=True)
class PersonSchedule:
    """One obstacle person: walks from a parking spot into a corridor cell, stands, leaves.

    Attributes:
        params: Timing.
        cell: Corridor station index 1..N-1 the person stands in.
        stand_xy: Floor point (m) where they stand (the station).
        park_xy: Floor point (m) where they wait off the corridor.
    """

    params: PersonParams
    cell: int
    stand_xy: tuple[float, float]
    park_xy: tuple[float, float]

    @classmethod
    def for_layout(cls, layout: CellLayout, name: str, params: PersonParams,
                   cell: int | None = None) -> PersonSchedule:
        """Places `name` (one of layout.people) at `cell` (default: their own corridor cell)."""
        park = layout.home_park_xy(name)
        if cell is None:
            cell = layout.cell_of(park[0], layout.origin[1])
        if cell is None or cell not in layout.corridor_cells:
            raise ScheduleError(f"person {name!r}: cell {cell} is not a corridor position "
                                f"{layout.corridor_cells}")
        stand = layout.station_xy(cell)
        return cls(params, cell, stand, (stand[0], park[1]))

    def _gap(self, rng: np.random.Generator) -> float:
        p = self.params
        extra = p.gap_mean - p.gap_min
        return p.gap_min + (float(rng.exponential(extra)) if extra > 0 else 0.0)

    def _next_visit(self, t: float, visit: int, rng: np.random.Generator) -> tuple[float, int]:
        """Returns (time until the next visit, scripted index) from time t."""
        visits = self.params.visits
        if visits:
            while visit < len(visits) and visits[visit] < t:
                visit += 1
            return (visits[visit] - t if visit < len(visits) else math.inf), visit
        return self._gap(rng), visit

    def initial(self, rng: np.random.Generator) -> PersonState:
        """Returns the state at t = 0: away, parked, waiting for the first visit."""
        p = self.params
        if p.visits:
            timer, visit = self._next_visit(0.0, 0, rng)
        else:
            timer, visit = (p.first_visit if p.first_visit is not None else self._gap(rng)), 0
        x, y = self.park_xy
        yaw = math.atan2(self.stand_xy[1] - y, self.stand_xy[0] - x)
        return PersonState(0.0, Phase.AWAY, x, y, yaw, timer, visit)

    def step(self, state: PersonState, dt: float, rng: np.random.Generator, *,
             blocked: bool = False) -> PersonState:
        """Advances the person by `dt` seconds (pure: returns a new state).

        Args:
            state: The current state.
            dt: Time step (s), > 0.
            rng: Generator for the random gaps between visits.
            blocked: The robot is in (or entering) this person's cell: a person due to walk in
                waits at the parking spot until it is free (the paper's assumption that an
                obstacle never appears where the robot is).
        """
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        t = state.t + dt
        if state.phase is Phase.AWAY:
            timer = state.timer - dt
            if timer <= 0 and not blocked:
                return replace(state, t=t, phase=Phase.WALKING_IN, timer=0.0)
            return replace(state, t=t, timer=timer)
        if state.phase is Phase.STANDING:
            timer = state.timer - dt
            if timer <= 0:
                return replace(state, t=t, phase=Phase.LEAVING, timer=0.0,
                               yaw=state.yaw + math.pi)
            return replace(state, t=t, timer=timer)
        target = self.stand_xy if state.phase is Phase.WALKING_IN else self.park_xy
        dx, dy = target[0] - state.x, target[1] - state.y
        dist = math.hypot(dx, dy)
        move = self.params.speed * dt
        if move < dist:
            f = move / dist
            return replace(state, t=t, x=state.x + f * dx, y=state.y + f * dy,
                           yaw=math.atan2(dy, dx))
        if state.phase is Phase.WALKING_IN:
            return replace(state, t=t, x=target[0], y=target[1], phase=Phase.STANDING,
                           timer=self.params.dwell)
        timer, visit = self._next_visit(t, state.visit + 1 if self.params.visits else 0, rng)
        return replace(state, t=t, x=target[0], y=target[1], phase=Phase.AWAY, timer=timer,
                       visit=visit)


# ---- the worker --------------------------------------------------------------------------------
@dataclass(frozen=True)
class WorkerParams:
    """The worker's breaks (frozen, validated; SI units).

    Attributes:
        breaks: Scripted breaks as (start s, duration s) pairs, e.g. ((600, 180),) for the
            paper's three-minute absence.
        break_rate_per_hour: Rate of additional random breaks (Poisson), 0 for none.
        break_mean: Mean duration of a random break (s, exponential).
    """

    breaks: tuple[tuple[float, float], ...] = ()
    break_rate_per_hour: float = 0.0
    break_mean: float = 120.0

    def __post_init__(self) -> None:
        breaks = tuple(tuple(b) for b in self.breaks)
        object.__setattr__(self, "breaks", breaks)
        for b in breaks:
            ok = len(b) == 2 and all(isinstance(v, int | float) and not isinstance(v, bool)
                                     and v >= 0 for v in b)
            if not ok:
                raise ScheduleError(f"WorkerParams: key 'breaks': each break must be "
                                    f"[start, duration] with numbers >= 0, got {list(b)!r}")
        _number(self, "break_rate_per_hour", 0.0)
        _number(self, "break_mean", 0.0, strict=True)

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "[worker]") -> WorkerParams:
        """Builds parameters from a TOML table; errors name `where` and the key."""
        return _from_mapping(cls, d, where)


@dataclass(frozen=True)
class WorkerState:
    """The worker at one instant (frozen).

    Attributes:
        t: Time (s).
        present: At her desk.
        random_break_end: End (s) of the current random break, or -inf.
        next_random_break: Start (s) of the next random break, or inf.
    """

    t: float
    present: bool
    random_break_end: float = -math.inf
    next_random_break: float = math.inf


@dataclass(frozen=True)
class WorkerSchedule:
    """Presence of the worker over time: scripted breaks plus optional random ones."""

    params: WorkerParams

    def _scripted_away(self, t: float) -> bool:
        return any(s <= t < s + d for s, d in self.params.breaks)

    def _draw_next(self, t: float, rng: np.random.Generator) -> float:
        rate = self.params.break_rate_per_hour
        return t + float(rng.exponential(3600.0 / rate)) if rate > 0 else math.inf

    def initial(self, rng: np.random.Generator) -> WorkerState:
        """Returns the state at t = 0."""
        return WorkerState(0.0, not self._scripted_away(0.0),
                           next_random_break=self._draw_next(0.0, rng))

    def step(self, state: WorkerState, dt: float, rng: np.random.Generator) -> WorkerState:
        """Advances the worker by `dt` seconds (pure: returns a new state)."""
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        t = state.t + dt
        end, nxt = state.random_break_end, state.next_random_break
        if t >= nxt:
            end = t + float(rng.exponential(self.params.break_mean))
            nxt = self._draw_next(end, rng)
        present = not (self._scripted_away(t) or t < end)
        return WorkerState(t, present, end, nxt)
