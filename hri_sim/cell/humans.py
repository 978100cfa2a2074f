"""People in the cell: obstacle people who walk their own routes, and the worker (seeded).

Obstacle people (:class:`Person`) are independent agents in continuous time: each walks seeded
routes (cross the corridor, stop in it for a while, walk along it, leave) at comfortable human
walking speeds, knowing nothing of spec steps, the robot's plan or the spec's assumptions; they
only keep out of the robot's way (walking, they do not step closer than their clearance;
standing, they step aside when it comes closer). The worker's breaks are a seeded schedule
(:class:`WorkerSchedule`) that her body follows (:class:`WorkerFigure`): she stands up, walks
away and comes back; she works only while seated.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hri_sim.cell.layout import DESK_TOP_Z, CellLayout
from hri_sim.cell.tables import from_table
from hri_sim.errors import ScheduleError


def _number(obj: Any, key: str, lo: float, *, strict: bool = False) -> None:
    v = getattr(obj, key)
    ok = isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
    if not ok or v < lo or (strict and v == lo):
        rel = ">" if strict else ">="
        raise ScheduleError(f"{type(obj).__name__}: key '{key}': must be a number {rel} {lo}, "
                            f"got {v!r}")


# ---- obstacle people ---------------------------------------------------------------------------
GAIT_SPEED = (1.27, 1.46)
"""Comfortable walking speeds (m/s): the range of the decade means for healthy adults aged
20-79 in R. W. Bohannon, "Comfortable and maximum walking speed of adults aged 20-79 years",
Age and Ageing 26(1):15-19, 1997 (127.2 cm/s, women in their seventies, to 146.2 cm/s, men in
their forties)."""

INTRUDER_CLEARANCE = 0.6
"""Distance (m) an intruder (the fault) keeps from the robot's centre: its 0.215 m radius, her
own half width and a few centimetres; she cuts in front of it, she does not walk into it."""

INTRUDE_COOLDOWN = 120.0
"""Seconds after an intrusion (the fault) before the same person intrudes again."""

ROUTE_KINDS = ("cross", "stop", "along")
"""What a person can do on a walk: cross the corridor, stop in it for a while, walk along it."""


@dataclass(frozen=True)
class PersonParams:
    """How the obstacle people walk (frozen, validated; SI units).

    People are independent agents in continuous time: each one follows seeded routes from the
    side of the corridor, at their own walking speed, with no knowledge of spec steps, of the
    robot's plan or of the spec's assumptions. The only thing they perceive is the robot's body,
    which they do not walk into (they keep `clearance` from its centre, wait, and after
    `patience` seconds give up the route and step back out of the corridor); standing or
    waiting in the corridor on a walk of their own (not a scripted visit or a fault), they step
    out of it, on the side away from the robot, when the robot moves closer than `clearance`
    (they keep their personal space, as people do).

    Attributes:
        speed: Range (lo, hi) of walking speeds (m/s) drawn per route (default: comfortable gait
            speeds of adults, :data:`GAIT_SPEED`).
        dwell: Range (lo, hi) of the time (s) a person stops in the corridor on a "stop" route
            (and pauses in its middle on a "cross" route: a tenth of it).
        rate: Random walks per second per person (a Poisson process; 0 for none).
        kinds: Weights of the route kinds ``cross``, ``stop`` and ``along``.
        visits: Scripted walks as (start s, cell, dwell s or NaN: drawn) triples; a person busy
            at the start time begins as soon as they are free.
        clearance: Distance (m) a person keeps from the robot's centre: walking, she does not
            step closer; standing, she steps aside when the robot comes closer. The default
            0.85 m is the robot's radius (0.215 m), her half width (about 0.2 m) and the inner
            edge of the personal zone between people, 0.45 m (E. T. Hall, *The Hidden
            Dimension*, 1966: personal distance 0.45-1.2 m).
        patience: Seconds a person waits for the robot before stepping back out.
        long_dwell: Range (lo, hi) of a "long" stop (s), used with probability `long_prob`
            (a fault: the spec assumes an obstacle leaves within one step).
        long_prob: Probability that a stop is long.
        intrude_prob: Each time she sees the robot set off toward her cell (within
            `intrude_range`, and she can get there first), the probability that she walks
            into that cell and stays a `long_dwell` (a fault: Φd1 and RS'=Go break).
        intrude_range: Distance (m) of the robot from the cell for `intrude_prob` to apply.
    """

    speed: tuple[float, float] = GAIT_SPEED
    dwell: tuple[float, float] = (2.0, 6.0)
    rate: float = 0.0
    kinds: tuple[float, float, float] = (0.4, 0.4, 0.2)
    visits: tuple[tuple[float, int, float], ...] = ()
    clearance: float = 0.85
    patience: float = 3.0
    long_dwell: tuple[float, float] = (15.0, 25.0)
    long_prob: float = 0.0
    intrude_prob: float = 0.0
    intrude_range: float = 2.5

    def __post_init__(self) -> None:
        for key in ("speed", "dwell", "long_dwell"):
            span = tuple(getattr(self, key))
            object.__setattr__(self, key, span)
            ok = len(span) == 2 and all(_finite(v) and v >= 0 for v in span)
            if not ok or span[1] < span[0] or (key == "speed" and span[0] <= 0):
                raise ScheduleError(f"PersonParams: key '{key}': must be [lo, hi] with "
                                    f"{'0 < ' if key == 'speed' else '0 <= '}lo <= hi, "
                                    f"got {list(span)!r}")
        _number(self, "rate", 0.0)
        kinds = tuple(self.kinds)
        object.__setattr__(self, "kinds", kinds)
        if len(kinds) != 3 or not all(_finite(v) and v >= 0 for v in kinds) or sum(kinds) <= 0:
            raise ScheduleError(f"PersonParams: key 'kinds': must be three weights >= 0 "
                                f"(cross, stop, along) with a positive sum, got {list(kinds)!r}")
        visits = tuple(tuple(v) for v in self.visits)
        object.__setattr__(self, "visits", visits)
        for v in visits:
            ok = (len(v) == 3 and _finite(v[0]) and v[0] >= 0 and isinstance(v[1], int)
                  and (math.isnan(v[2]) or (_finite(v[2]) and v[2] >= 0)))
            if not ok:
                raise ScheduleError(f"PersonParams: key 'visits': each visit must be "
                                    f"(time >= 0, cell, dwell >= 0 or nan), got {list(v)!r}")
        _number(self, "clearance", 0.0, strict=True)
        _number(self, "patience", 0.0)
        _probability(self, "long_prob")
        _probability(self, "intrude_prob")
        _number(self, "intrude_range", 0.0)

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "[people]") -> PersonParams:
        """Builds parameters from a TOML table; errors name `where` and the key."""
        return from_table(cls, d, where, ScheduleError)


def _finite(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _probability(obj: Any, key: str) -> None:
    _number(obj, key, 0.0)
    if getattr(obj, key) > 1:
        raise ScheduleError(f"{type(obj).__name__}: key '{key}': must be a probability <= 1, "
                            f"got {getattr(obj, key)!r}")


@dataclass(frozen=True)
class Waypoint:
    """A point of a route: walk there, then stand `dwell` seconds.

    Attributes:
        x: Floor x (m).
        y: Floor y (m).
        dwell: Seconds to stand after arriving.
    """

    x: float
    y: float
    dwell: float = 0.0


@dataclass(frozen=True)
class Route:
    """One walk of an obstacle person.

    Attributes:
        kind: ``"cross"``, ``"stop"``, ``"along"``, ``"back off"`` or ``"intrude"``.
        cell: The corridor cell the walk is about.
        speed: Walking speed (m/s).
        points: Waypoints in order; the last one lies off the corridor.
        reason: Why the walk started (``"scheduled"``, ``"random"``, ``"fault: ..."``).
    """

    kind: str
    cell: int
    speed: float
    points: tuple[Waypoint, ...]
    reason: str = "random"


class Person:
    """One obstacle person: an agent that walks seeded routes in continuous time.

    Between walks the person waits off the corridor (``park_distance`` to the side of the
    corridor axis, at the x of their own cell). :meth:`step` advances them; they perceive only
    the robot's base position and velocity (to keep out of its way, and for the intrusion
    fault), never the spec's steps or the robot's plan.

    Args:
        name: The figure's name in the world.
        layout: The cell's layout.
        cell: The person's own corridor cell (where their walks start).
        params: How they walk.
        rng: Their own generator (every draw of this person comes from it).
    """

    def __init__(self, name: str, layout: CellLayout, cell: int, params: PersonParams,
                 rng: np.random.Generator) -> None:
        if cell not in layout.corridor_cells:
            raise ScheduleError(f"person {name!r}: cell {cell} is not a corridor position "
                                f"{layout.corridor_cells}")
        self.name, self.layout, self.cell, self.params, self.rng = name, layout, cell, params, rng
        self.axis_y = layout.station_xy(0)[1]
        park = layout.home_park_xy(name)
        self.side = 1.0 if park[1] >= self.axis_y else -1.0
        self.x, self.y = layout.station_xy(cell)[0], self.axis_y + self.side * layout.park_distance
        self.yaw = -self.side * math.pi / 2  # facing the corridor
        self.t = 0.0
        self.route: Route | None = None
        self._leg = 0
        self._dwell_left = 0.0
        self._waited = 0.0
        self._visits = sorted(params.visits)
        self._visit = 0
        self.next_random = self._draw_gap(0.0)
        self._approach = False  # the robot is driving toward her cell (intrusion fault)
        self._long = False  # the last dwell drawn was a long stop (a fault)
        self._intrude_after = 0.0
        self.started: list[tuple[float, Route]] = []  # (time, route) of each walk begun

    # ---- drawing routes

    def _draw_gap(self, t: float) -> float:
        rate = self.params.rate
        return t + float(self.rng.exponential(1.0 / rate)) if rate > 0 else math.inf

    def _speed(self) -> float:
        lo, hi = self.params.speed
        return float(self.rng.uniform(lo, hi)) if hi > lo else float(lo)

    def _dwell(self) -> float:
        p = self.params
        self._long = p.long_prob > 0 and self.rng.random() < p.long_prob
        lo, hi = p.long_dwell if self._long else p.dwell
        return float(self.rng.uniform(lo, hi)) if hi > lo else float(lo)

    def _cell_point(self, cell: int, jitter: bool = True) -> tuple[float, float]:
        x, y = self.layout.station_xy(cell)
        if not jitter:
            return x, y
        return (x + float(self.rng.uniform(-0.15, 0.15)),
                y + float(self.rng.uniform(-0.15, 0.15)))

    def _off(self, x: float, side: float) -> Waypoint:
        return Waypoint(x, self.axis_y + side * self.layout.park_distance)

    def make_route(self, kind: str, cell: int, reason: str, dwell: float | None = None
                   ) -> Route:
        """A walk of the given kind about `cell`, from where the person stands now."""
        speed = self._speed()
        self._long = False
        d = self._dwell() if dwell is None or math.isnan(dwell) else float(dwell)
        if self._long:  # the fault: she stays, whoever comes (she does not make way)
            reason = "fault: a long stop"
        cx, cy = self._cell_point(cell)
        if kind == "cross":  # straight over, a short pause in the middle
            pts = (Waypoint(cx, cy, 0.1 * d), self._off(cx, -self.side))
        elif kind == "along":  # into the corridor, along it to a neighbouring cell, out
            cells = self.layout.corridor_cells
            others = [c for c in (cell - 1, cell + 1) if c in cells]
            if not others:
                return self.make_route("stop", cell, reason, dwell)
            other = others[int(self.rng.integers(len(others)))]
            ox, oy = self._cell_point(other)
            pts = (Waypoint(cx, cy, 0.0), Waypoint(ox, oy, 0.1 * d), self._off(ox, self.side))
        else:  # "stop" and "intrude": walk in, stand, walk back out
            pts = (Waypoint(cx, cy, d), self._off(cx, self.side))
        return Route(kind, cell, speed, pts, reason)

    def _random_route(self) -> Route:
        w = np.asarray(self.params.kinds, dtype=float)
        kind = ROUTE_KINDS[int(self.rng.choice(3, p=w / w.sum()))]
        return self.make_route(kind, self.cell, "random")

    def begin(self, route: Route) -> None:
        """Starts a walk now (the current one, if any, is dropped)."""
        self.route, self._leg, self._waited = route, 0, 0.0
        self._dwell_left = 0.0
        self.started.append((self.t, route))

    # ---- state

    @property
    def walking(self) -> bool:
        """Whether the person is on a walk (not waiting off the corridor)."""
        return self.route is not None

    # ---- stepping

    def step(self, dt: float, robot_xy: Sequence[float], robot_v: Sequence[float]) -> bool:
        """Advances the person by `dt` seconds; returns whether they moved.

        Args:
            dt: Time step (s), > 0.
            robot_xy: The robot base's position (m): the person sees the robot.
            robot_v: Its velocity (m/s).
        """
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        self.t += dt
        if self.route is None:
            self._maybe_start(dt, robot_xy, robot_v)
            if self.route is None:
                return False
        return self._walk(dt, robot_xy, robot_v)

    def _maybe_start(self, dt: float, robot_xy: Sequence[float], robot_v: Sequence[float]
                     ) -> None:
        t, p = self.t, self.params
        if self._visit < len(self._visits) and self._visits[self._visit][0] <= t + 1e-9:
            _, cell, dwell = self._visits[self._visit]
            self._visit += 1
            self.begin(self.make_route("stop", cell, "scheduled", dwell))
            return
        if p.intrude_prob > 0:
            target = self._robot_heading_cell(robot_xy, robot_v)
            new_approach = target is not None and not self._approach
            self._approach = target is not None
            if new_approach and t >= self._intrude_after and self.rng.random() < p.intrude_prob:
                self._intrude_after = t + INTRUDE_COOLDOWN
                lo, hi = p.long_dwell  # the intruder stays: the robot cannot arrive
                dwell = float(self.rng.uniform(lo, hi)) if hi > lo else float(lo)
                self.begin(self.make_route("intrude", target, "fault: into the robot's way",
                                           dwell))
                return
        if t >= self.next_random:
            self.next_random = self._draw_gap(t)
            self.begin(self._random_route())

    def _robot_heading_cell(self, robot_xy: Sequence[float], robot_v: Sequence[float]
                            ) -> int | None:
        """The person's own cell when the robot drives toward it within range and she can get
        there before it, else None."""
        vx, vy = float(robot_v[0]), float(robot_v[1])
        speed = math.hypot(vx, vy)
        if speed < 0.05:
            return None
        cx, cy = self.layout.station_xy(self.cell)
        dx, dy = cx - float(robot_xy[0]), cy - float(robot_xy[1])
        dist = math.hypot(dx, dy)
        if not 1.0 <= dist <= self.params.intrude_range or (
                dx * vx + dy * vy) < 0.8 * dist * speed:
            return None
        mine = math.hypot(cx - self.x, cy - self.y) / max(self.params.speed[0], 1e-9)
        return self.cell if mine + 1.0 < dist / speed else None  # only if she gets there first

    def _robot_closing_in(self, robot_xy: Sequence[float], robot_v: Sequence[float]) -> bool:
        """The robot, within `clearance` of her, moves toward her (faster than 2 cm/s)."""
        dx, dy = self.x - float(robot_xy[0]), self.y - float(robot_xy[1])
        d = math.hypot(dx, dy)
        if d >= self.params.clearance or d < 1e-9:
            return False
        return (float(robot_v[0]) * dx + float(robot_v[1]) * dy) / d > 0.02

    def _step_aside(self, robot_xy: Sequence[float], route: Route) -> None:
        """Gives up the walk and steps out of the corridor on the side away from the robot."""
        dy = self.y - float(robot_xy[1])
        side = (1.0 if dy > 0 else -1.0) if abs(dy) > 0.05 else self.side
        self.route, self._leg, self._waited, self._dwell_left = Route(
            "back off", route.cell, route.speed, (self._off(self.x, side),),
            "the robot comes close"), 0, 0.0, 0.0

    def _walk(self, dt: float, robot_xy: Sequence[float],
              robot_v: Sequence[float] = (0.0, 0.0)) -> bool:
        route = self.route
        assert route is not None
        if (route.kind not in ("back off", "intrude") and route.reason == "random"
                and (self._dwell_left > 0 or self._waited > 0)
                and self._robot_closing_in(robot_xy, robot_v)):
            # standing in the corridor (or waiting), she keeps her personal space: the robot
            # coming closer than `clearance`, she makes way, as people do; not on a scripted
            # visit (the scenario's crossings: she blocks the corridor as the experiment
            # asks) nor in a fault (a long stop stays, an intruder stays in its way)
            self._step_aside(robot_xy, route)
            route = self.route
        if self._dwell_left > 0:
            self._dwell_left -= dt
            if self._dwell_left > 1e-9:
                return False
            self._dwell_left = 0.0
            self._leg += 1
        if self._leg >= len(route.points):
            self.route = None
            return False
        wp = route.points[self._leg]
        dx, dy = wp.x - self.x, wp.y - self.y
        dist = math.hypot(dx, dy)
        move = min(route.speed * dt, dist)
        nx = self.x + (dx / dist * move if dist > 1e-9 else 0.0)
        ny = self.y + (dy / dist * move if dist > 1e-9 else 0.0)
        rx, ry = float(robot_xy[0]), float(robot_xy[1])
        d_now = math.hypot(self.x - rx, self.y - ry)
        d_next = math.hypot(nx - rx, ny - ry)
        clearance = INTRUDER_CLEARANCE if route.kind == "intrude" else self.params.clearance
        if d_next < clearance and d_next < d_now:  # the robot is in the way
            self._waited += dt
            if self._waited >= self.params.patience and route.kind != "back off":
                side = 1.0 if self.y >= self.axis_y else -1.0
                self.route, self._leg, self._waited = Route(
                    "back off", route.cell, route.speed, (self._off(self.x, side),),
                    "the robot is in the way"), 0, 0.0
            return False
        self._waited = 0.0
        moved = move > 0
        if dist > 1e-9:
            self.yaw = math.atan2(dy, dx)
        self.x, self.y = nx, ny
        if move >= dist - 1e-12:
            self.x, self.y = wp.x, wp.y
            if wp.dwell > 0:
                self._dwell_left = wp.dwell
            else:
                self._leg += 1
            if self._leg >= len(route.points):
                self.route = None
                side = 1.0 if self.y >= self.axis_y else -1.0
                self.side = side
        return moved


# ---- the worker --------------------------------------------------------------------------------
@dataclass(frozen=True)
class WorkerParams:
    """The worker's breaks (frozen, validated; SI units).

    Attributes:
        breaks: Scripted breaks as (start s, duration s) pairs, e.g. ((600, 180),) for the
            paper's three-minute absence.
        break_rate_per_hour: Rate of additional random breaks (Poisson), 0 for none.
        break_mean: Mean duration of a Poisson break (s, exponential).
        random_breaks: Number of further random breaks drawn once, at the start, within the
            `horizon`: each lasts Uniform(`random_break_duration`) seconds and starts
            uniformly between `break_margin` and `horizon - duration - break_margin` (at
            `break_margin` when that interval is empty).
        random_break_duration: Range (lo, hi) of such a break's duration (s).
        horizon: Length of the episode (s); needed (finite) when `random_breaks` > 0.
        break_margin: Least time (s) between such a break and the start or end of the horizon.
    """

    breaks: tuple[tuple[float, float], ...] = ()
    break_rate_per_hour: float = 0.0
    break_mean: float = 120.0
    random_breaks: int = 0
    random_break_duration: tuple[float, float] = (60.0, 180.0)
    horizon: float = math.inf
    break_margin: float = 60.0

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
        n = self.random_breaks
        if not isinstance(n, int) or isinstance(n, bool) or n < 0:
            raise ScheduleError(f"WorkerParams: key 'random_breaks': must be an integer >= 0, "
                                f"got {n!r}")
        span = tuple(self.random_break_duration)
        object.__setattr__(self, "random_break_duration", span)
        ok = len(span) == 2 and all(isinstance(v, int | float) and not isinstance(v, bool)
                                    and math.isfinite(v) and v >= 0 for v in span)
        if not ok or span[1] < span[0]:
            raise ScheduleError(f"WorkerParams: key 'random_break_duration': must be "
                                f"[lo, hi] with 0 <= lo <= hi, got {list(span)!r}")
        _number(self, "break_margin", 0.0)
        if n > 0:
            _number(self, "horizon", 0.0, strict=True)
        elif not (isinstance(self.horizon, int | float) and self.horizon > 0):
            raise ScheduleError(f"WorkerParams: key 'horizon': must be a number > 0, "
                                f"got {self.horizon!r}")

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "[worker]") -> WorkerParams:
        """Builds parameters from a TOML table; errors name `where` and the key."""
        return from_table(cls, d, where, ScheduleError)


@dataclass(frozen=True)
class WorkerState:
    """The worker at one instant (frozen).

    Attributes:
        t: Time (s).
        present: At her desk.
        random_break_end: End (s) of the current Poisson break, or -inf.
        next_random_break: Start (s) of the next Poisson break, or inf.
        drawn_breaks: The breaks drawn at the start (`WorkerParams.random_breaks`), as
            (start s, end s) pairs.
    """

    t: float
    present: bool
    random_break_end: float = -math.inf
    next_random_break: float = math.inf
    drawn_breaks: tuple[tuple[float, float], ...] = ()


@dataclass(frozen=True)
class WorkerSchedule:
    """Presence of the worker over time: scripted breaks plus optional random ones."""

    params: WorkerParams

    def _away(self, t: float, drawn: tuple[tuple[float, float], ...]) -> bool:
        for s, d in self.params.breaks:  # plain loops: called every control tick
            if s <= t < s + d:
                return True
        for a, b in drawn:
            if a <= t < b:
                return True
        return False

    def _draw_next(self, t: float, rng: np.random.Generator) -> float:
        rate = self.params.break_rate_per_hour
        return t + float(rng.exponential(3600.0 / rate)) if rate > 0 else math.inf

    def _draw_breaks(self, rng: np.random.Generator) -> tuple[tuple[float, float], ...]:
        """The `random_breaks` breaks within the horizon (two draws each: length, start)."""
        p = self.params
        lo, hi = p.random_break_duration
        margin = p.break_margin
        out = []
        for _ in range(p.random_breaks):
            length = float(rng.uniform(lo, hi)) if hi > lo else float(lo)
            latest = max(margin, p.horizon - length - margin)
            start = float(rng.uniform(margin, latest)) if latest > margin else margin
            out.append((start, start + length))
        return tuple(sorted(out))

    def initial(self, rng: np.random.Generator) -> WorkerState:
        """Returns the state at t = 0 (draws the `random_breaks` first, then the Poisson)."""
        drawn = self._draw_breaks(rng)
        return WorkerState(0.0, not self._away(0.0, drawn),
                           next_random_break=self._draw_next(0.0, rng), drawn_breaks=drawn)

    def step(self, state: WorkerState, dt: float, rng: np.random.Generator) -> WorkerState:
        """Advances the worker by `dt` seconds (pure: returns a new state)."""
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        t = state.t + dt
        end, nxt = state.random_break_end, state.next_random_break
        if t >= nxt:
            end = t + float(rng.exponential(self.params.break_mean))
            nxt = self._draw_next(end, rng)
        present = not (t < end or self._away(t, state.drawn_breaks))
        return WorkerState(t, present, end, nxt, state.drawn_breaks)


_SEATED_LEGS = {"rise": 0.0, "hip_left": math.pi / 2, "hip_right": math.pi / 2,
                "knee_left": -math.pi / 2, "knee_right": -math.pi / 2}
_STANDING_LEGS = {"rise": 0.42, "hip_left": 0.0, "hip_right": 0.0, "knee_left": 0.0,
                  "knee_right": 0.0}
ARM_OFFER = {"shoulder": 0.0, "elbow": 0.0}
"""Her right arm held out, palm up, at the hand-over point (the model's drawn pose)."""
ARM_REST = {"shoulder": -0.7, "elbow": 0.7}
"""Her right arm pulled back, the hand above the desk near her body."""
ARM_SPEED = 1.5
"""How fast she moves her arm (rad/s per joint)."""


class WorkerFigure:
    """The worker's body: sits at her desk, and on a break stands up and walks away.

    Follows her :class:`WorkerSchedule` (when she wants to be away) with her own body: at a
    break's start she stands up (``stand_time``), walks at her gait speed along a path from the
    seat to an exit away from the corridor, waits there, and at the break's end walks back and
    sits down. She is working (the backlog falls) only while seated. No pose ever jumps: her
    mocap frame moves at most ``speed * dt`` per step.

    Args:
        seat_xy: Her seat (m).
        speed: Her walking speed (m/s).
        exit_offset: Where she goes, relative to the seat (m): away from the desk and corridor
            (she first steps beside her chair, on that side).
        stand_time: Seconds to stand up or sit down.
    """

    def __init__(self, seat_xy: tuple[float, float], speed: float = 1.3,
                 exit_offset: tuple[float, float] = (1.5, -3.0), stand_time: float = 1.0) -> None:
        self.seat = (float(seat_xy[0]), float(seat_xy[1]))
        self.speed, self.stand_time = float(speed), float(stand_time)
        sx, sy = self.seat
        side = -0.7 if exit_offset[1] < 0 else 0.7  # beside the chair first, then away
        self.path = ((sx, sy + side), (sx + exit_offset[0], sy + exit_offset[1]))
        self.x, self.y, self.yaw = sx, sy, 0.0
        self.phase = "seated"  # seated, standing_up, walking_out, away, walking_back, sitting
        self._timer = 0.0
        self._leg = 0
        self.arm = dict(ARM_OFFER)
        self.hands: WorkerHands | None = None
        """Her hand's tasks (`WorkerHands`), when a world is attached (episodes)."""
        self._wants_present = True

    @property
    def seated(self) -> bool:
        """Whether she sits at her desk (and works)."""
        return self.phase == "seated"

    @property
    def standing(self) -> bool:
        """Whether her body is upright (walking or waiting), for the figure's pose."""
        return self.phase in ("walking_out", "away", "walking_back")

    def joint_targets(self, dt: float, robot_near: bool) -> dict[str, float]:
        """Her joint servo targets after `dt`: legs by phase, the arm toward its goal.

        Seated, she holds her arm out while the robot is near (it comes to give or take
        work) and rests it otherwise; standing up or sitting down blends the leg poses over
        `stand_time`; on her feet her arm rests.

        With `hands` attached, a task of her hand (take, offer, put down) sets every joint
        while it runs; she then stands at her desk.

        Args:
            dt: Time step (s).
            robot_near: Whether she sees the robot at her workstation.
        """
        ph = self.phase
        if self.hands is not None:
            t = self.hands.targets(dt, ph == "seated", not self._wants_present)
            if t is not None:
                return t
        if ph in ("standing_up", "sitting"):
            u = 1.0 - max(0.0, self._timer) / self.stand_time if self.stand_time > 0 else 1.0
            a, b = (_SEATED_LEGS, _STANDING_LEGS) if ph == "standing_up" else (
                _STANDING_LEGS, _SEATED_LEGS)
            legs = {k: a[k] + (b[k] - a[k]) * u for k in a}
        else:
            legs = dict(_SEATED_LEGS if ph == "seated" else _STANDING_LEGS)
        goal = ARM_OFFER if ph == "seated" and robot_near else ARM_REST
        step = ARM_SPEED * dt
        for k, v in goal.items():
            cur = self.arm[k]
            self.arm[k] = cur + max(-step, min(step, v - cur))
        return {**legs, **self.arm}

    def step(self, dt: float, wants_present: bool) -> bool:
        """Advances her by `dt`; returns whether her floor pose changed.

        With `hands` attached she leaves only with empty hands (her hand puts down what it
        holds first), and while her hand works she stands a step closer to the desk.
        """
        self._wants_present = wants_present
        ph = self.phase
        if ph == "seated":
            hands = self.hands
            busy = hands is not None and (hands.busy or hands.world.worker_item() is not None)
            goal = hands.frame if hands is not None and hands.busy else self.seat
            moved = False
            dx, dy = goal[0] - self.x, goal[1] - self.y
            dist = math.hypot(dx, dy)
            if dist > 1e-9:
                move = min(dist, 0.3 * dt)  # a small step toward the desk or back
                self.x += dx / dist * move
                self.y += dy / dist * move
                moved = True
            if not wants_present and not busy and not moved:
                self.phase, self._timer = "standing_up", self.stand_time
            return moved
        if ph in ("standing_up", "sitting"):
            self._timer -= dt
            if self._timer <= 1e-9:
                self.phase = "walking_out" if ph == "standing_up" else "seated"
                self._leg = 0
                if self.phase == "seated":
                    self.yaw = 0.0
                    return True
            return False
        if ph == "away":
            if wants_present:
                self.phase, self._leg = "walking_back", 0
            return False
        out = ph == "walking_out"
        points = self.path if out else (*reversed(self.path[:-1]), self.seat)
        tx, ty = points[self._leg]
        dx, dy = tx - self.x, ty - self.y
        dist = math.hypot(dx, dy)
        move = self.speed * dt
        if dist > 1e-9:
            self.yaw = math.atan2(dy, dx) + math.pi  # the figure's -x is its front
        if move < dist:
            self.x += dx / dist * move
            self.y += dy / dist * move
            return True
        self.x, self.y = tx, ty
        self._leg += 1
        if self._leg >= len(points):
            if out:
                self.phase = "away"
            else:
                self.phase, self._timer = "sitting", self.stand_time
        return True


# ---- the worker's hands -------------------------------------------------------------------------
PAD_OPEN, PAD_SHUT = 0.07, 0.11
"""Her pad servo targets (m of travel from her widest span, 22 cm): relaxed (4 cm apart), and
closed past any item (the force cap pinches). Before a pinch she opens them only 7 mm wider
than the item (`_aperture`), so they fit beside items standing next to it."""
_PAD_REACH, _PAD_HALF = 0.11, 0.003  # m: pad travel (from wide open), pad half thickness
RELEASE_SQUEEZE = 2.5
"""Pinch (N, each finger, `World.gripper_squeeze`) of the robot's fingers on the item she holds
out at which she lets go: half the weight of the heaviest item (the 0.5 kg box), so that with
the fingers' friction (1) their pinch carries it. In human hand-overs the giver releases as the
receiver's grip takes over the load (W. P. Chan et al., "Grip forces and load forces in
handovers", HRI 2012), not at first touch."""
HAND_SPEED = 2.0
"""Top speed (rad/s) of her fastest arm joint on a reach (all joints arrive together)."""
ROBOT_HAND_WAIT = 15.0
"""Longest time (s) she holds her hand up, clear, for the robot's hand to withdraw from over her
desk before she lowers her arm to rest."""
DESK_HALF = (0.3, 0.6)
"""Half sizes (m) of her desk's top along x and y (assets/cell/desk.xml)."""
STEP_IN = 0.2
"""How far (m) she steps from her seat toward the desk to work standing at it."""
OFFER_POINT = (-0.11, -0.15, 0.97)
"""Where she holds completed work out for the robot: the item's centre, desk frame (m) with z
above the floor (where her open palm used to present it)."""
_DOWN = (0.0, 0.0, -1.0)
SATCHEL_TILT = 0.2
"""Tilt (rad) of her hand from pointing straight down as she reaches into the satchel: her
fingertips lean toward the robot's torso and her palm (8 cm across, 4 to 16 cm above the pinch)
back toward her, so the palm stays clear of the torso (5 mm behind the satchel's front wall) even
for an item standing against that wall; straight down it would touch it. She keeps the tilt
until she has laid the item on her desk (the item stays upright in her pinch); more tilt would
take her hand out of reach of the desk slots near her body."""
_REACH_GUESS = {"waist": 0.6, "shoulder_in": 0.0, "shoulder": 0.3, "elbow": 0.0, "wrist": -1.0,
                "twist": 0.0}  # a first guess of a reach forward and down
_ALONG_X, _ALONG_Y = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)

_TOP_GRIP = 0.022  # m below an item's top: her pads (4 cm tall) pinch its top edge
_CLEAR = 0.03  # m an item she carries clears the desk top or the satchel's walls


class WorkerHands:
    """What her right hand does: takes deliverables out of the satchel, picks work off her
    desk and holds it out for the robot, puts down what she holds before a break.

    Pure behaviour over a world's queries (item places and poses, the robot's pose, her pads'
    contacts, the inverse kinematics of her arm): it returns her joint servo targets each tick
    and never moves anything itself. She acts on what she sees: the robot backed up to her desk
    with something in its satchel (she takes it), the robot facing her desk (she offers the
    oldest item on her desk), the robot's fingers pinching what she offers (she lets go), the
    robot's hand reaching over her desk (she keeps her own hand out of its way).

    Args:
        world: The World (``hri_sim.cell.world.World``).
        emit: Event sink ``emit(kind, text, level)``.
    """

    def __init__(self, world: Any, emit: Any = None) -> None:
        self.world = world
        self.emit = emit or (lambda kind, text, level="info": None)
        layout = world.layout
        self.desk = layout.desk_xy
        sx, sy = layout.worker_xy
        self.frame = (sx - STEP_IN, sy)
        self.task: str | None = None
        self._script: Any = None
        self._targets: dict[str, float] = {}
        self.desk_order: list[str] = [i for i, p in world.item_places().items() if p == "desk"]
        self.leaving = False
        self._served = False  # she took a deliverable from the robot still at her workstation

    # ---- what she sees

    def _satchel_item(self) -> str | None:
        """An item in the satchel when the robot has backed its satchel up to her desk."""
        w = self.world
        tray = w.satchel_position()
        if abs(tray[0] - (self.desk[0] - 0.365)) > 0.08 or abs(tray[1] - self.desk[1]) > 0.15:
            return None
        if np.linalg.norm(w.robot.base_velocity()[:2]) > 0.03:
            return None
        inside = [i for i, p in w.item_places().items() if p == "satchel"]
        if not inside:
            return None
        return max(inside, key=lambda i: float(w.item_position(i)[0] - tray[0]))  # nearest her

    def _robot_near(self) -> bool:
        x, y, _ = self.world.robot.base_pose()
        return math.hypot(x - self.desk[0], y - self.desk[1]) < 1.4

    def _robot_hand_over_desk(self) -> bool:
        """The robot's hand reaches in over her desk (past its front edge): she keeps her own
        hand out of its way until it has withdrawn."""
        hand = self.world.robot.hand_position()
        return bool(hand[0] > self.desk[0] - DESK_HALF[0] and abs(hand[1] - self.desk[1])
                    < DESK_HALF[1] + 0.1)

    def _robot_wants_work(self) -> bool:
        """The robot at her workstation holding nothing, facing her desk (it comes for work)
        or just served by her (she took a deliverable: the pickup comes next)."""
        w = self.world
        if not self._robot_near() or w.holding() is not None:
            return False
        yaw = w.robot.base_pose()[2]
        facing = abs(math.atan2(math.sin(yaw), math.cos(yaw))) < 0.5
        return facing or self._served

    def _desk_items(self) -> list[str]:
        places = self.world.item_places()
        self.desk_order = [i for i in self.desk_order if places.get(i) == "desk"]
        self.desk_order += [i for i, p in places.items()
                            if p == "desk" and i not in self.desk_order]
        return list(self.desk_order)

    def _free_slot(self) -> np.ndarray:
        w = self.world
        taken = [w.item_position(i)[:2] for i in self._desk_items()]
        for k in range(6):
            p = w.desk_slot_position(k)
            if all(np.linalg.norm(p[:2] - t) > 0.08 for t in taken):
                return p
        return w.desk_slot_position(len(taken))

    @property
    def busy(self) -> bool:
        """Whether her hand is on a task (taking, offering, putting down)."""
        return self._script is not None

    # ---- ticking

    def targets(self, dt: float, at_desk: bool, leaving: bool) -> dict[str, float] | None:
        """Her joint targets after `dt` while a task runs, else None (her arm is free).

        Args:
            dt: Control tick (s).
            at_desk: She is at her desk (seated phase): she may start a task.
            leaving: She wants to go on a break: she finishes by putting down what she holds.
        """
        self.leaving = leaving
        if self._script is None and at_desk and not self._robot_hand_over_desk():
            held = self.world.worker_item()
            if leaving and held is not None:
                self._start("put_down", self._put_down(held))
            elif not leaving and held is None:
                item = self._satchel_item()
                if item is not None:
                    self._start("take", self._take(item))
                elif self._robot_wants_work() and self._desk_items():
                    self._start("offer", self._offer(self._desk_items()[0]))
        if not self._robot_near():
            self._served = False
        if self._script is None:
            return None
        try:
            self._targets = next(self._script)(dt)
        except StopIteration:
            if self.task == "take" and self._robot_near():
                self._served = True
            elif self.task == "offer":
                self._served = False
            self._script, self.task = None, None
            return None
        return dict(self._targets)

    def _start(self, task: str, script: Any) -> None:
        self.task, self._script = task, script
        self._targets = self.world.worker_joint_positions()
        self.emit("worker", f"her hand: {task}", "debug")

    # ---- motion scripts (generators of per-tick target functions)

    def _posture(self) -> dict[str, float]:
        return dict(_STANDING_LEGS)

    def _goal(self, point: np.ndarray, pinch: tuple[float, float, float],
              seed: dict[str, float], aim: Sequence[float] = _DOWN) -> dict[str, float]:
        """Her arm's joints for `point`; from the last solution, else from fresh guesses."""
        best: tuple[dict[str, float], float] | None = None
        for guess in (seed, _REACH_GUESS, {}):
            q, err = self.world.worker_arm_ik(point, aim, pinch, self._posture(), seed=guess,
                                              frame=self.frame)
            if best is None or err < best[1]:
                best = (q, err)
            if err < 0.005:
                break
        assert best is not None
        return best[0]

    def _move(self, point: Any, pinch: tuple[float, float, float], pads: float,
              speed: float = HAND_SPEED, aim: Sequence[float] = _DOWN) -> Any:
        """Moves her grip site along a straight line to `point` (world, m), then lets her arm
        settle there. The line is cut into 2 cm pieces, each solved by inverse kinematics and
        followed in joint space with her fastest joint at most at `speed`."""
        w = self.world
        start_p = w.worker_grip_position()
        end_p = np.asarray(point, dtype=float)
        pieces = max(1, math.ceil(float(np.linalg.norm(end_p - start_p)) / 0.02))
        prev = dict(self._targets)
        seed = {j: prev[j] for j in ARM_JOINTS if j in prev}
        for k in range(1, pieces + 1):
            goal = self._goal(start_p + (end_p - start_p) * (k / pieces), pinch, seed, aim)
            seed = goal
            span = max(abs(goal[j] - prev.get(j, goal[j])) for j in goal)
            steps = max(1, math.ceil(span / (speed * 0.1)))
            for i in range(1, steps + 1):
                u = i / steps
                arm = {j: prev.get(j, g) + (g - prev.get(j, g)) * u for j, g in goal.items()}
                yield lambda dt, arm=arm: {**self._posture(), **arm, "pad_a": pads,
                                           "pad_b": pads}
            prev = {**prev, **goal}
        yield from self._settle(pads)

    def _settle(self, pads: float, seconds: float = 1.5) -> Any:
        """Holds the targets until her arm joints are within 4 mrad of them (or `seconds`)."""
        for _ in range(max(1, round(seconds / 0.1))):
            q = self.world.worker_joint_positions()
            if all(abs(q[j] - self._targets.get(j, q[j])) < 0.004 for j in ARM_JOINTS):
                return
            yield lambda dt: {**self._targets, "pad_a": pads, "pad_b": pads}

    def _stand(self, seconds: float = 1.0) -> Any:
        """Stands up to her desk (legs blended to standing over `seconds`)."""
        start = dict(self._targets)
        steps = max(1, round(seconds / 0.1))
        for k in range(1, steps + 1):
            u = k / steps
            legs = {j: start.get(j, g) + (g - start.get(j, g)) * u
                    for j, g in _STANDING_LEGS.items()}
            yield lambda dt, legs=legs: {**self._targets, **legs}

    def _hold(self, seconds: float, pads: float) -> Any:
        for _ in range(max(1, round(seconds / 0.1))):
            yield lambda dt: {**self._targets, "pad_a": pads, "pad_b": pads}

    def _top(self, item: str) -> float:
        return float(self.world.item_top(item)[2])

    def _pinch_axis(self, item: str) -> tuple[float, float, float]:
        """The item's thinnest horizontal axis (world), along which she pinches it."""
        ax = self.world.item_thin_axis(item)
        return (float(ax[0]), float(ax[1]), 0.0)

    def _aperture(self, item: str, pinch: tuple[float, float, float]) -> float:
        """Pad travel that leaves 7 mm between each pad and the item's faces across `pinch`."""
        ext = self.world.item_extent(item)
        half = float(abs(pinch[0]) * ext[0] + abs(pinch[1]) * ext[1])
        return max(0.0, _PAD_REACH - (half + 0.007 + _PAD_HALF))

    def _grasp(self, item: str, pinch: tuple[float, float, float], dy: float = 0.0,
               slow: float = 0.3, dx: float = 0.0, aim: Sequence[float] = _DOWN) -> Any:
        """Above `item` (`dx`, `dy` m along x, y from its middle), down to its top edge, pads
        closing until both touch it (or 1.5 s); her hand pointing along `aim`."""
        w = self.world
        p = w.item_top(item)  # she aims at its top edge (it may lean in the satchel)
        ready = self._aperture(item, pinch)
        # on the way over her hand stays as open as it is (it may have just let go of another
        # item, still between her pads); above this one it closes to the ready span
        transit = min(ready, float(self._targets.get("pad_a", ready)))
        yield from self._move((p[0] + dx, p[1] + dy, p[2] + 0.05), pinch, transit, speed=0.6,
                              aim=aim)
        p = w.item_top(item)
        yield from self._move((p[0] + dx, p[1] + dy, p[2] - _TOP_GRIP), pinch, ready,
                              speed=slow, aim=aim)
        for _ in range(15):
            yield lambda dt: {**self._targets, "pad_a": PAD_SHUT, "pad_b": PAD_SHUT}
            if w.worker_holds(item):
                break
        yield from self._hold(0.3, PAD_SHUT)

    def _lay_down(self, item: str, pinch: tuple[float, float, float],
                  aim: Sequence[float] = _DOWN) -> Any:
        """Carries the pinched item over a free desk slot, lowers it onto the desk, lets go
        (her hand pointing along `aim` throughout, as when she took it: the item stays upright
        in her pinch)."""
        w = self.world
        offset = w.worker_grip_position() - w.item_position(item)
        slot = self._free_slot() + np.array([offset[0], offset[1], 0.0])
        hang = self._top(item) - float(self.world.worker_grip_position()[2])
        height = 2 * self.world._half_height(item)
        carry = slot[2] + 2 * height + _CLEAR - hang  # over items standing on the desk
        g = self.world.worker_grip_position()
        if g[2] < carry:
            yield from self._move((g[0], g[1], carry), pinch, PAD_SHUT, speed=0.8, aim=aim)
        yield from self._move((slot[0], slot[1], carry), pinch, PAD_SHUT, aim=aim)
        yield from self._move((slot[0], slot[1], slot[2] + height - hang + 0.004), pinch,
                              PAD_SHUT, speed=0.4, aim=aim)
        yield from self._hold(0.3, PAD_SHUT)
        wide = min(PAD_OPEN, self._aperture(item, pinch))  # open past the item's faces
        yield from self._hold(0.5, wide)
        g = self.world.worker_grip_position()
        yield from self._move((g[0], g[1], g[2] + 0.1), pinch, wide, aim=aim)
        if self.world.item_place(item) == "desk" and item not in self.desk_order:
            self.desk_order.append(item)

    def _rest(self) -> Any:
        """Back to her resting arm, seated (the figure's own arm targets take over): first up,
        clear of whatever stands on her desk, then in and down, once the robot's hand is not
        over her desk (her arm comes down in front of her body: it would sweep through a hand
        still reaching over the desk; she waits up to `ROBOT_HAND_WAIT` s for it to withdraw).
        """
        g = self.world.worker_grip_position()
        clear = DESK_TOP_Z + 0.3
        if g[2] < clear:
            yield from self._move((g[0], g[1], clear), _ALONG_X, PAD_OPEN)
        for _ in range(round(ROBOT_HAND_WAIT / 0.1)):
            if not self._robot_hand_over_desk():
                break
            yield lambda dt: {**self._targets, "pad_a": PAD_OPEN, "pad_b": PAD_OPEN}
        start = dict(self._targets)
        goal = {**_SEATED_LEGS, "waist": 0.0, "shoulder_in": 0.0, **ARM_REST, "wrist": 0.0,
                "twist": 0.0}
        span = max(abs(goal[k] - start.get(k, goal[k])) for k in goal if k in ARM_JOINTS)
        steps = max(10, math.ceil(span / (HAND_SPEED * 0.1)))
        for k in range(1, steps + 1):
            u = k / steps
            t = {j: start.get(j, g) + (g - start.get(j, g)) * u for j, g in goal.items()}
            yield lambda dt, t=t: {**t, "pad_a": PAD_OPEN, "pad_b": PAD_OPEN}

    def _satchel_aim(self) -> tuple[float, float, float]:
        """Where her hand points to reach into the satchel: down, tilted by `SATCHEL_TILT`
        toward the robot's torso (her fingers toward it, her palm and wrist back toward her)."""
        w = self.world
        tray = w.satchel_position()
        x, y, _ = w.robot.base_pose()
        fx, fy = float(tray[0] - x), float(tray[1] - y)  # from the torso to the satchel
        n = math.hypot(fx, fy)
        if n < 1e-9:
            return _DOWN
        s, c = math.sin(SATCHEL_TILT), math.cos(SATCHEL_TILT)
        return (-s * fx / n, -s * fy / n, -c)

    def _take(self, item: str) -> Any:
        """Takes `item` out of the satchel and lays it on her desk.

        Her hand goes over the desk's front edge, down in front of it (below the robot's head,
        which overhangs the satchel), and pinches the item's top corners across its width
        (items stand close side by side in the satchel: her pads fit beside its narrow ends,
        not between two items); lifted clear of the satchel's walls and the desk, it is laid
        on a free slot of her desk.
        """
        w = self.world
        thin = self._pinch_axis(item)
        pinch = (-thin[1], thin[0], 0.0)  # across its width: items stand close in the satchel
        p = w.item_position(item)
        y = float(p[1])
        edge = self.desk[0] - 0.3
        aim = self._satchel_aim()
        yield from self._stand()
        for point, speed in (((edge + 0.05, y, 1.0), HAND_SPEED), ((edge - 0.02, y, 0.98),
                             HAND_SPEED), ((edge - 0.02, y, 0.55), 0.8)):
            if self.leaving:  # a break before she has it: she leaves it in the satchel
                yield from self._rest()
                return
            yield from self._move(point, pinch, self._aperture(item, pinch), speed=speed,
                                  aim=aim)
        if self.leaving:
            yield from self._rest()
            return
        # Her palm (8 cm across, along the item's thin side here) would brush the robot's torso,
        # which stands just behind the satchel: she pinches the item off-centre, toward her
        # desk, as far as its thickness allows (4 mm of pad left on its end faces), her hand
        # tilted (`SATCHEL_TILT`) so that the palm above the pinch leans back toward her.
        toward_desk = max(0.0, float(w.item_extent(item)[0]) - 0.004)
        yield from self._grasp(item, pinch, dx=toward_desk, aim=aim)
        if not w.worker_holds(item):
            self.emit("worker", f"she missed {item} in the satchel", "warn")
            yield from self._hold(0.3, PAD_OPEN)
            g = w.worker_grip_position()
            yield from self._move((g[0], g[1], 0.62), pinch, PAD_OPEN, aim=aim)
        else:
            yield from self._lay_down(item, pinch, aim)
            if (not self.leaving and self._robot_near() and w.holding() is None
                    and self._desk_items()):
                # the robot will ask for completed work next: she holds it out right away
                self.task = "offer"
                yield from self._offer(self._desk_items()[0], stand=False)
                return
        yield from self._rest()

    def _offer(self, item: str, stand: bool = True) -> Any:
        """Picks `item` off her desk and holds it out until the robot's fingers hold it."""
        w = self.world
        pinch = self._pinch_axis(item)
        if stand:
            yield from self._stand()
        yield from self._grasp(item, pinch, slow=0.6)
        if not w.worker_holds(item):
            yield from self._rest()
            return
        ox, oy, oz = OFFER_POINT
        hang = self._top(item) - float(w.worker_grip_position()[2])
        top = oz + w._half_height(item)
        g = w.worker_grip_position()
        yield from self._move((g[0], g[1], top - hang + 0.08), pinch, PAD_SHUT, speed=0.8)
        yield from self._move((self.desk[0] + ox, self.desk[1] + oy, top - hang), _ALONG_Y,
                              PAD_SHUT)
        away = 0.0
        # she lets go when she feels the robot's fingers take it (their pinch would carry it),
        # not when they merely touch it: open fingers brushing the item hold nothing
        while not (w.gripper_holds(item) and w.gripper_squeeze(item) >= RELEASE_SQUEEZE):
            away = 0.0 if self._robot_near() else away + 0.1
            # leaving, she takes it back, unless the robot's fingers are at it already
            if (self.leaving and not w.hand_touches(item)) or away > 5.0 \
                    or w.worker_item() != item:
                if w.worker_item() == item:
                    yield from self._lay_down(item, _ALONG_Y)
                yield from self._rest()
                return
            yield lambda dt: {**self._targets, "pad_a": PAD_SHUT, "pad_b": PAD_SHUT}
        self.emit("worker", f"she lets go of {item}: the robot holds it", "info")
        wide = min(PAD_OPEN, self._aperture(item, _ALONG_Y))
        yield from self._hold(0.6, wide)
        g = w.worker_grip_position()  # back toward her from where she held it (never after it)
        back = max(float(g[0]), self.desk[0] + OFFER_POINT[0]) + 0.05
        yield from self._move((back, g[1], g[2] + 0.1), _ALONG_Y, wide)
        yield from self._rest()

    def _put_down(self, item: str) -> Any:
        """Before a break: lays what she holds on her desk."""
        yield from self._lay_down(item, self._pinch_axis(item))
        yield from self._rest()


ARM_JOINTS = ("waist", "shoulder_in", "shoulder", "elbow", "wrist", "twist")
