"""The Inventory's clerk: a scripted hand that clears the counter and loads the satchel.

The clerk is a scripted human at the Inventory whose hand runs on a gantry with its own
actuated joints (assets/cell/clerk.xml: x, y, z slides, a yaw hinge, two force-limited pads).
Its script knows nothing of the spec or of the robot's plan; like a person it looks at the
counter, the stock shelf and the robot's satchel (by place: `World.item_place`, never by an
item's name) and does, on its own seeded schedule, one job at a time:

* **clear**: an item resting on the counter, with the robot's hand away from it, is gripped
  by its narrow ends near its top (the pads close by contact; friction carries it), lifted and
  stood on a free slot of the stock shelf behind the counter;
* **load**: while the robot holds its satchel at the counter's edge (backed up to it, still)
  and the satchel has room, a stock item is carried over the satchel, lowered until it almost
  touches the satchel's floor and let go, standing.

When the robot comes back from a drop-off empty-handed, the clerk fetches a stock item and
holds it ready over the docking point (so the load takes seconds once the satchel arrives).
Each job starts after a reaction delay drawn from the clerk's own generator (`ClerkParams`),
so a slow clerk leaves the counter cluttered and the satchel empty: a world fault that the
monitors see through the spec's assumptions, never scripted away. Nothing here writes a pose:
the clerk's hand moves by its servos (targets ramped at the clerk's speeds), items by contact.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["CLERK_BEAM_Z", "Clerk", "ClerkParams", "dock_point"]

CLERK_BEAM_Z = 1.4
"""Height (m) of the gantry beam: the hand's height is CLERK_BEAM_Z + z (clerk.xml)."""
TRAVEL_Z = 1.05
"""Grip-point height (m) at which the hand travels between counter, shelf and satchel."""
HOVER_Z = 0.5
"""Height (m) of a staged item's bottom while it waits over the docking point (the satchel's
walls end at 0.385 m)."""
GRIP_BELOW_TOP = 0.04
"""The pads grip an item this far (m) below its top (they span 3.5 cm either side)."""
PAD_OPEN = 0.125
"""Distance (m) from the grip point to a pad fully open (clerk.xml)."""
PAD_CLEARANCE = 0.025
"""How far (m) beyond an item's end the pads open before closing on it."""
DOCK_GAP = 0.015
"""The robot stops its satchel's rear wall this far (m) short of the counter's edge."""
SATCHEL_BACK = 0.265
"""Distance (m) from the base centre to the outside of the satchel's rear wall (robot.xml)."""
SATCHEL_GAP = 0.016
"""Least gap (m) the clerk leaves between two items in the satchel: the worker's pads reach
in between (worker.xml)."""
SATCHEL_INNER = 0.04
"""Satchel-local x (m) of the inner faces of its front and rear walls (robot.xml)."""
SATCHEL_CAPACITY = 2
"""Items the clerk puts into the satchel at most."""
STOCK_PITCH = 0.07
"""Spacing (m) of the stock shelf's slots (items stand side by side, long axis along y)."""


def dock_point(world: Any, y: float) -> tuple[float, float]:
    """Base (x, y) at which the robot, facing +x, presents its satchel at the counter."""
    return (world.counter_front_x() + DOCK_GAP + SATCHEL_BACK, y)


@dataclass(frozen=True)
class ClerkParams:
    """The clerk's own schedule and speeds (scenario table ``[clerk]``).

    Attributes:
        delay: Reaction delay (s) before each job, drawn uniformly from [lo, hi].
        speed: Top speed (m/s) of the hand along each slide (a person's hand carries a light
            object at about 1 m/s).
        busy_prob: Probability that, before a job, the clerk is busy elsewhere for a time
            drawn from `busy` (a slow clerk: the counter stays cluttered, the satchel empty).
        busy: [lo, hi] seconds of such an absence.
    """

    delay: tuple[float, float] = (1.0, 3.0)
    speed: float = 0.8
    busy_prob: float = 0.0
    busy: tuple[float, float] = (30.0, 90.0)


@dataclass
class _Move:
    """Hand target (world grip point, yaw) and pad opening (m from the grip point)."""

    x: float
    y: float
    z: float
    yaw: float
    pads: float
    tol: float = 0.01


@dataclass
class Clerk:
    """The clerk's behaviour, ticked by the episode at the control rate.

    Args:
        world: The World (clerk section of `hri_sim.cell.items.ItemsMixin`).
        rng: The clerk's own generator (its delays).
        params: Its schedule and speeds.

    Attributes:
        log: (time, text) of every job started, finished or given up.
        cleared: Items taken off the counter to the stock.
        loaded: Items stood in the satchel.
    """

    world: Any
    rng: np.random.Generator
    params: ClerkParams = field(default_factory=ClerkParams)
    log: list[tuple[float, str]] = field(default_factory=list)
    cleared: int = 0
    loaded: int = 0
    _job: Iterator[None] | None = None
    _job_name: str = ""
    _wait: float = 0.0
    _cmd: dict[str, float] = field(default_factory=dict)
    _target: _Move | None = None

    def __post_init__(self) -> None:
        self._wait = self._delay()

    # ---- geometry ------------------------------------------------------------------------
    def _origin(self) -> np.ndarray:
        return self.world.clerk_origin()

    def _hand(self) -> tuple[float, float, float, float]:
        q = self.world.clerk_joint_positions()
        o = self._origin()
        return (o[0] + q["x"], o[1] + q["y"], o[2] + CLERK_BEAM_Z + q["z"], q["yaw"])

    def _counter_items(self) -> list[str]:
        w = self.world
        places = w.item_places()  # one look for all items (the same as item_place each)
        return [n for n in w.items() if places[n] == "counter" and w.item_on_counter(n)]

    def _stock_items(self) -> list[str]:
        w = self.world
        places = w.item_places()
        return [n for n in w.items() if places[n] == "stock"]

    def _satchel_items(self) -> list[str]:
        w = self.world
        places = w.item_places()
        return [n for n in w.items() if places[n] == "satchel"]

    def _free_stock_slot(self) -> tuple[float, float] | None:
        c = self.world.stock_position()
        hx, _ = self.world.stock_half_size()
        taken = [self.world.item_position(n)[0] for n in self._stock_items()]
        k = 0
        while True:
            x = c[0] + hx - 0.05 - k * STOCK_PITCH
            if x < c[0] - hx + 0.04:
                return None
            if all(abs(x - t) > 0.05 for t in taken):
                return float(x), float(c[1])
            k += 1

    def satchel_docked(self) -> bool:
        """Whether the robot holds its satchel at the counter's edge, facing the corridor."""
        w = self.world
        x, y, yaw = w.robot.base_pose()
        dx, _ = dock_point(w, y)
        speed = float(np.linalg.norm(w.robot.base_velocity()[:2]))
        return abs(x - dx) < 0.04 and abs(math.remainder(yaw, 2 * math.pi)) < 0.08 \
            and speed < 0.03 and abs(y - w.counter_drop_position()[1]) < 0.45

    def _robot_coming(self) -> bool:
        """The robot is back at the Inventory with empty hands (it will present its satchel)."""
        w = self.world
        x, y, _ = w.robot.base_pose()
        sx, sy = w.station_xy(0)
        return w.holding() is None and math.hypot(x - sx, y - sy) < 0.6

    def _home(self) -> tuple[float, float]:
        """Where the hand waits between jobs: over the stock shelf, out of the robot's reach."""
        c = self.world.stock_position()
        return float(c[0]), float(c[1])

    def _satchel_slot(self, half_w: float) -> float | None:
        """Satchel-local x at which an item `half_w` thick (half) stands with `SATCHEL_GAP`
        to the items already there and 4 mm to the walls (the worker's pads need the gap), or
        None when it does not fit."""
        w = self.world
        pos, rot = w.satchel_frame()
        spans = []
        for n in self._satchel_items():
            c, _, _, hw, _ = w.item_box(n)
            x = float((rot.T @ (c - pos))[0])
            spans.append((x - hw, x + hw))
        lo, hi = -SATCHEL_INNER + half_w + 0.004, SATCHEL_INNER - half_w - 0.004
        best: tuple[float, float] | None = None
        for x in np.linspace(lo, hi, 33):
            gap = min((max(a - (x + half_w), (x - half_w) - b) for a, b in spans), default=1.0)
            if gap >= SATCHEL_GAP and (best is None or gap > best[1] + 1e-9
                                       or (abs(gap - best[1]) < 1e-9 and abs(x) < abs(best[0]))):
                best = (float(x), gap)
        if best is None:
            return None
        if not spans:
            return 0.0 if half_w <= SATCHEL_INNER - 0.004 else None
        return best[0]

    def _robot_arm_away(self, xy: tuple[float, float]) -> bool:
        """The robot's hand is well away from (x, y) or folded low (stowed)."""
        hand = self.world.robot.hand_position()
        return bool(math.hypot(hand[0] - xy[0], hand[1] - xy[1]) > 0.45 or hand[2] < 0.6)

    def _robot_hand_clear(self, item: str) -> bool:
        w = self.world
        d = np.linalg.norm(w.robot.hand_position()[:2] - w.item_position(item)[:2])
        return bool(d > 0.35) and w.holding() != item

    # ---- servo ---------------------------------------------------------------------------
    def _servo(self, dt: float) -> bool:
        """Ramps the commanded joints toward the target; True once the joints are there."""
        m = self._target
        if m is None:
            return True
        o = self._origin()
        goal = {"x": m.x - o[0], "y": m.y - o[1], "z": m.z - o[2] - CLERK_BEAM_Z,
                "yaw": m.yaw, "pad_a": PAD_OPEN - m.pads}
        q = self.world.clerk_joint_positions()
        if not self._cmd:
            self._cmd = {k: q[k] for k in goal}
        rate = {"x": self.params.speed, "y": self.params.speed, "z": self.params.speed,
                "yaw": 1.5, "pad_a": 0.4}
        for k, g in goal.items():
            step = rate[k] * dt
            self._cmd[k] += min(max(g - self._cmd[k], -step), step)
        self.world.set_clerk_targets(self._cmd)
        arrived = all(abs(self._cmd[k] - goal[k]) < 1e-9 for k in goal)
        near = all(abs(q[k] - goal[k]) < m.tol for k in ("x", "y", "z")) \
            and abs(q["yaw"] - goal["yaw"]) < 0.05
        return arrived and near

    def _go(self, move: _Move, timeout: float = 15.0,
            abort: Callable[[], bool] | None = None) -> Iterator[None]:
        self._target = move
        self._done_moving = False
        t = 0.0
        while not self._done_moving and t < timeout:
            if abort is not None and abort():
                self._aborted = True
                break
            yield
            t += self._dt
        self._done_moving = False

    _done_moving: bool = False
    _aborted: bool = False
    _clutter_at: tuple[float, float] | None = None
    _dt: float = 0.1

    # ---- jobs ----------------------------------------------------------------------------
    def _pick(self, item: str) -> Iterator[None]:
        """Grips `item` by its ends near the top and lifts it to travel height."""
        w = self.world
        c, yaw, half_l, _, half_h = w.item_box(item)
        h = self._hand()
        open_w = half_l + PAD_CLEARANCE
        grip_z = float(c[2] + half_h - GRIP_BELOW_TOP)
        yield from self._go(_Move(h[0], h[1], TRAVEL_Z, h[3], open_w))
        yield from self._go(_Move(float(c[0]), float(c[1]), TRAVEL_Z, yaw, open_w))
        yield from self._go(_Move(float(c[0]), float(c[1]), grip_z, yaw, open_w), timeout=6.0)
        yield from self._go(_Move(float(c[0]), float(c[1]), grip_z, yaw, -0.03), timeout=1.0)
        for _ in range(15):
            if w.clerk_holds(item):
                break
            yield
        yield from self._go(_Move(float(c[0]), float(c[1]), TRAVEL_Z, yaw, -0.03))

    def _put(self, item: str, x: float, y: float, floor_z: float, yaw: float) -> Iterator[None]:
        """Carries the held item to (x, y), lowers it to 1 cm above `floor_z`, lets go."""
        w = self.world
        _, _, half_l, _, half_h = w.item_box(item)
        grip_z = floor_z + 0.01 + 2 * half_h - GRIP_BELOW_TOP
        h = self._hand()
        yield from self._go(_Move(h[0], h[1], TRAVEL_Z, h[3], -0.03))  # straight up first
        yield from self._go(_Move(x, y, TRAVEL_Z, yaw, -0.03))
        yield from self._go(_Move(x, y, grip_z, yaw, -0.03, tol=0.006), timeout=6.0)
        yield from self._go(_Move(x, y, grip_z, yaw, half_l + PAD_CLEARANCE), timeout=1.0)
        for _ in range(5):
            yield
        yield from self._go(_Move(x, y, TRAVEL_Z, yaw, half_l + PAD_CLEARANCE))

    def _clear(self, item: str) -> Iterator[None]:
        slot = self._free_stock_slot()
        if slot is None:
            self._note(f"the stock shelf is full: {item} stays on the counter")
            return
        yield from self._pick(item)
        if not self.world.clerk_holds(item):
            self._note(f"could not grip {item} on the counter")
            yield from self._go(_Move(*self._hand()[:2], TRAVEL_Z, self._hand()[3], PAD_OPEN))
            return
        yield from self._put(item, *slot, float(self.world.stock_position()[2]), math.pi / 2)
        if self.world.item_place(item) == "stock":
            self.cleared += 1
            self._note(f"{item}: counter -> stock")
        else:
            self._note(f"{item} did not land on the stock shelf ({self.world.item_place(item)})")

    def _stage_and_load(self, item: str) -> Iterator[None]:
        w = self.world
        yield from self._pick(item)
        if not w.clerk_holds(item):
            self._note(f"could not grip {item} on the stock shelf")
            yield from self._go(_Move(*self._hand()[:2], TRAVEL_Z, self._hand()[3], PAD_OPEN))
            return
        _, _, _, _, half_h = w.item_box(item)
        hover_z = HOVER_Z + 2 * half_h - GRIP_BELOW_TOP
        # it waits with the item over the stock shelf, out of the robot's reach, until the
        # satchel is docked
        yield from self._go(_Move(*self._home(), TRAVEL_Z, math.pi / 2, -0.03))
        waited = 0.0
        while not self.satchel_docked():
            if waited > 60.0 or (not self._robot_coming() and waited > 20.0):
                self._note(f"the robot did not come: {item} back to the stock")
                slot = self._free_stock_slot()
                if slot is not None:
                    yield from self._put(item, *slot, float(w.stock_position()[2]), math.pi / 2)
                return
            yield
            waited += self._dt
        pos, rot = w.satchel_frame()
        yield from self._go(_Move(float(pos[0]), float(pos[1]), TRAVEL_Z, math.pi / 2, -0.03),
                            abort=lambda: not self.satchel_docked())
        yield from self._go(_Move(float(pos[0]), float(pos[1]), hover_z, math.pi / 2, -0.03),
                            abort=lambda: not self.satchel_docked())
        pos, rot = w.satchel_frame()
        _, _, _, half_w, _ = w.item_box(item)
        local_x = self._satchel_slot(half_w)
        if local_x is None:  # the satchel filled up meanwhile
            self._note(f"no room for {item} in the satchel: back to the stock")
            slot = self._free_stock_slot()
            if slot is not None:
                yield from self._put(item, *slot, float(w.stock_position()[2]), math.pi / 2)
            return
        target = pos + rot @ np.array([local_x, 0.0, 0.0])
        yaw = (math.atan2(rot[1, 1], rot[0, 1])) % math.pi  # satchel's y axis: the item's long
        yield from self._go(_Move(float(target[0]), float(target[1]), hover_z, yaw, -0.03))
        yield from self._put_down_here(item, float(pos[2]), yaw)
        if w.item_place(item) == "satchel":
            self.loaded += 1
            self._note(f"{item}: stock -> satchel")
        else:
            self._note(f"{item} did not land in the satchel ({w.item_place(item)})")

    def _put_down_here(self, item: str, floor_z: float, yaw: float) -> Iterator[None]:
        """Lowers the held item into the satchel below the hand; if the robot drives off
        meanwhile, the clerk lifts the item back up (and keeps it)."""
        w = self.world
        _, _, half_l, _, half_h = w.item_box(item)
        x, y, _, _ = self._hand()
        grip_z = floor_z + 0.01 + 2 * half_h - GRIP_BELOW_TOP
        self._aborted = False

        def undocked() -> bool:
            return not self.satchel_docked()

        yield from self._go(_Move(x, y, grip_z, yaw, -0.03, tol=0.01), timeout=3.0,
                            abort=undocked)
        if self._aborted:
            self._note(f"the satchel left while {item} was lowered into it")
            yield from self._go(_Move(x, y, TRAVEL_Z, yaw, -0.03))
            slot = self._free_stock_slot()
            if slot is not None and w.clerk_holds(item):
                yield from self._put(item, *slot, float(w.stock_position()[2]), math.pi / 2)
            return
        yield from self._go(_Move(x, y, grip_z, yaw, half_l + PAD_CLEARANCE), timeout=1.0)
        for _ in range(5):
            yield
        yield from self._go(_Move(x, y, TRAVEL_Z, yaw, half_l + PAD_CLEARANCE))

    def _go_home(self) -> Iterator[None]:
        h = self._hand()
        yield from self._go(_Move(h[0], h[1], TRAVEL_Z, h[3], PAD_OPEN - 0.01))
        yield from self._go(_Move(*self._home(), TRAVEL_Z, math.pi / 2, PAD_OPEN - 0.01))

    def _note(self, text: str) -> None:
        self.log.append((round(self.world.time, 3), text))

    def request_clutter(self, xy: np.ndarray) -> None:
        """Asks the clerk to set a stock item down on the counter at (x, y) (its next job)."""
        self._clutter_at = (float(xy[0]), float(xy[1]))

    def _clutter(self, item: str, xy: tuple[float, float]) -> Iterator[None]:
        w = self.world
        yield from self._pick(item)
        if not w.clerk_holds(item):
            self._note(f"could not grip {item} on the stock shelf")
            return
        waited = 0.0
        while not self._robot_arm_away(xy) or self._robot_near_spot(xy):
            yield  # the robot's arm is already there: never reach into it
            waited += self._dt
            if waited > 15.0 or w.holding() is None:  # too late: the robot put its item down
                self._note(f"the robot was there first: {item} back to the stock")
                slot = self._free_stock_slot()
                if slot is not None:
                    yield from self._put(item, *slot, float(w.stock_position()[2]), math.pi / 2)
                return
        yield from self._put(item, *xy, float(w.counter_drop_position()[2]), math.pi / 2)
        self._note(f"{item}: stock -> counter (set down where the robot places)")

    def _robot_near_spot(self, xy: tuple[float, float]) -> bool:
        hand = self.world.robot.hand_position()
        return bool(math.hypot(hand[0] - xy[0], hand[1] - xy[1]) < 0.4)

    def _next_job(self) -> tuple[str, Iterator[None]] | None:
        w = self.world
        if self._clutter_at is not None:
            xy, self._clutter_at = self._clutter_at, None
            for item in self._stock_items():
                return f"set {item} down on the counter", self._clutter(item, xy)
        room = len(self._satchel_items()) < SATCHEL_CAPACITY
        if room and (self._robot_coming() or self.satchel_docked()):
            # from the stock, else straight from the counter once the robot's hand is clear
            counter = [n for n in self._counter_items() if self._robot_hand_clear(n)]
            for item in (*self._stock_items(), *counter):
                _, _, _, half_w, _ = w.item_box(item)
                if w.item_upright(item) and self._satchel_slot(half_w) is not None:
                    return f"load {item}", self._stage_and_load(item)
        for item in self._counter_items():
            if self._robot_hand_clear(item) and not self._robot_coming_to(item):
                return f"clear {item}", self._clear(item)
        return None

    def _robot_coming_to(self, item: str) -> bool:
        """The robot is placing at the counter (its arm out over it): wait for it."""
        w = self.world
        _, _, yaw = w.robot.base_pose()
        return w.holding() is not None and abs(math.remainder(yaw - math.pi, 2 * math.pi)) < 0.5

    # ---- tick ----------------------------------------------------------------------------
    def tick(self, dt: float) -> None:
        """One control tick: continue the current job, or pick the next after a delay."""
        self._dt = dt
        if self._target is not None:
            self._done_moving = self._servo(dt)
        if self._job is not None:
            try:
                next(self._job)
                return
            except StopIteration:
                self._job = None
                if self._job_name != "home":  # back over the stock shelf, then a pause
                    self._note(f"done: {self._job_name}")
                    self._job_name, self._job = "home", self._go_home()
                    return
                self._wait = self._delay()
        if self._wait > 0.0:
            self._wait -= dt
            return
        nxt = self._next_job()
        if nxt is None:
            return
        self._job_name, self._job = nxt
        self._note(f"start: {self._job_name}")

    def _delay(self) -> float:
        p = self.params
        lo, hi = p.delay
        t = float(self.rng.uniform(lo, hi)) if hi > lo else float(lo)
        if p.busy_prob > 0 and self.rng.random() < p.busy_prob:
            blo, bhi = p.busy
            t += float(self.rng.uniform(blo, bhi)) if bhi > blo else float(blo)
        return t
