"""The executive's skill library: one composite skill per sub-task of a spec step.

Built from the primitives of :mod:`hri_sim.cell.primitives` (re-exported here). The robot
turns to -x to place completed work on the inventory counter and to +x to work at the desk.

Items move by physics only, and the robot holds nothing by a weld: the completed work is taken
from the worker's hand with a friction grasp (the fingers close on it at 1 N m; she lets go
when their pinch carries it), carried, lowered onto the counter until the wrist force/torque sensor
shows contact, and released there (it then rests on the counter by contact). The deliverables
stand in the satchel on the rear of the base, out of the arm's reach, so at the desk the robot
turns its back to her and she takes one with her own hand (her pads pinch it by friction) and
lays it on her desk; when the robot comes for work she holds the oldest item on her desk out
(`hri_sim.cell.humans.WorkerHands`). After a drop-off the robot backs its satchel up to the
counter and the Inventory's clerk (:mod:`hri_sim.cell.clerk`, its own actuated hand) stands a
stock item in it: no pose write anywhere after reset. A drop-off try succeeds (S) when the
wrist force shows contact at the counter's height while the gripper still holds the item: a
mislocalized counter, an item left where the robot places (a cluttered counter) or an item that
slipped out of the grasp make it fail, by physics.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hri_sim.cell.clerk import dock_point
from hri_sim.cell.primitives import (
    CARRY,
    GRIPPER_CLOSED,
    MAX_SPEED,
    REACH,
    READY_YAW,
    RUNNING,
    STOW,
    SUCCEEDED,
    TURN_RATE,
    ArmTo,
    Call,
    DriveTo,
    Grasp,
    LowerUntilContact,
    Pause,
    Seq,
    ServoHand,
    Skill,
    Status,
    Turn,
    people_ahead,
    wrap_angle,
)

__all__ = [
    "CARRY",
    "GRIPPER_CLOSED",
    "MAX_SPEED",
    "READY_YAW",
    "REACH",
    "RUNNING",
    "STOW",
    "SUCCEEDED",
    "TURN_RATE",
    "ArmTo",
    "Call",
    "DriveTo",
    "Grasp",
    "LowerUntilContact",
    "Pause",
    "Seq",
    "ServoHand",
    "Skill",
    "Skills",
    "Status",
    "Turn",
    "people_ahead",
    "wrap_angle",
]


# --------------------------------------------------------------------------- the library


def _stations_of(world: Any) -> list[tuple[float, float]]:
    """Station (x, y) for j = 0..N, from the world's layout."""
    out: list[tuple[float, float]] = []
    while True:
        try:
            x, y = world.station_xy(len(out))
        except (ValueError, IndexError):
            return out
        out.append((float(x), float(y)))


def _fixed(where: Callable[[], np.ndarray], offset: tuple[float, float, float]
           ) -> Callable[[], np.ndarray]:
    """A target fixed at `where() + offset` the first time it is asked for."""
    memo: list[np.ndarray] = []

    def target() -> np.ndarray:
        if not memo:
            memo.append(np.asarray(where(), dtype=float) + np.asarray(offset))
        return memo[0]

    return target


@dataclass
class _GraspLazy:
    """:class:`Grasp` of the item chosen when the skill runs (``chosen[0]``)."""

    name: str
    world: Any
    chosen: list[str]
    _inner: Grasp | None = None

    def tick(self, dt: float) -> Status:
        """Delegates to a Grasp of the chosen item."""
        if self._inner is None:  # what is between the fingers, else what she held out
            self._inner = Grasp(self.name, self.world, self.world.holding() or self.chosen[0])
        return self._inner.tick(dt)


@dataclass
class _WaitFor:
    """Holds the base still until `cond()` (then succeeds) or `timeout` s of waiting."""

    name: str
    world: Any
    cond: Callable[[], bool]
    timeout: float
    _elapsed: float = 0.0

    def tick(self, dt: float) -> Status:
        """Checks the condition; counts the wait."""
        self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
        if self.cond():
            return SUCCEEDED
        self._elapsed += dt
        return SUCCEEDED if self._elapsed + 1e-9 >= self.timeout else RUNNING


@dataclass
class _While:
    """Runs `steps` in sequence while `keep()` holds; when it fails first, the base stops,
    `on_stop()` is called and the skill succeeds (what follows decides what to do)."""

    keep: Callable[[], bool]
    steps: list[Any]
    world: Any
    on_stop: Callable[[], None]
    name: str = "while"

    def tick(self, dt: float) -> Status:
        """Checks the condition, then ticks the steps."""
        while self.steps:
            if not self.keep():
                self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
                self.steps.clear()
                self.on_stop()
                return SUCCEEDED
            if self.steps[0].tick(dt) != SUCCEEDED:
                return RUNNING
            self.steps.pop(0)
        return SUCCEEDED


@dataclass
class _Unless:
    """Runs `steps` in sequence unless `skip()` is true when it starts."""

    skip: Callable[[], bool]
    steps: list[Any]
    name: str = "unless"
    _go: bool | None = None

    def tick(self, dt: float) -> Status:
        """Decides once, then ticks the steps."""
        if self._go is None:
            self._go = not self.skip()
        if not self._go:
            return SUCCEEDED
        while self.steps:
            if self.steps[0].tick(dt) != SUCCEEDED:
                return RUNNING
            self.steps.pop(0)
        return SUCCEEDED


def _no_laser() -> np.ndarray:
    """No obstacle check (backing up to the desk, where only the desk is ahead)."""
    return np.zeros((0, 2))


FACE_COUNTER_YAW = math.pi
"""Base yaw at the inventory counter (it lies on -x beyond station 0)."""
FACE_DESK_YAW = 0.0
"""Base yaw at the workstation desk (on +x beyond station N)."""
HEAD_PAN_RANGE = (-3.84, 1.75)
"""head_pan_joint limits (rad)."""
HEAD_HALF_FOV = math.radians(30.0)
"""Half the head camera's 60 deg horizontal field of view."""
ITEM_CLEARANCE = 0.05
"""Height (m) above the counter at which the item starts its descent."""
WORK_ITEM_HALF_HEIGHT = 0.07
"""Half height (m) of a completed-work box (assets/cell/work_item.xml)."""
MAKE_ROOM = 0.35
"""Distance (m) the base backs away from the workstation before the arm swings out."""
SATCHEL_REACH = 0.17
"""How far (m) past station N the base backs up to present the satchel: its rear wall (0.265 m
behind the base centre) then stops 1.5 cm short of the desk's edge (the satchel carries by
contact: bumping the desk would shake deliverables out)."""
REACH_LIFT = 0.45
"""arm_lift (m) at which the arm swings out toward the worker: the hand passes above the desk."""
GRASP_DEPTH = 0.06
"""How far (m) inside an item's near edge the robot's grasp site goes (its palm stays 2.5 cm
clear of the edge: the grasp site lies 0.085 m beyond the palm)."""
HANDOVER_WAIT = 25.0
"""Longest wait (s) at the desk with the satchel presented for the worker to take an item."""
OFFER_SLACK = 0.08
"""The robot goes for the work she holds out only while it stays within this distance (m) of
her hand-over point (in her hand): when she takes it back (a break, she changed her mind) the
hand stops short of it instead of following it onto her desk."""
OFFER_WAIT = 15.0
"""Longest wait (s), arm out, for the worker to hold completed work out."""
COUNTER_ROOM = 0.35
"""Distance (m) the base backs away from station 0 before the arm swings out over the counter."""
COUNTER_LIFT = 0.55
"""arm_lift (m) of the swing out over the counter: the hand passes above its top."""
PLACEMENT_ERROR = (0.25, 0.40)
"""Range (m) of the mislocalization of the counter on a disturbed try (uniform): the drop point
is perceived this far toward the robot. The counter's front edge lies 0.20 m from the true drop
point and the item reaches 0.06 m either side of the hand: from 0.26 m on, the item comes down
in front of the counter (no contact); at 0.25 m its edge may catch the counter's."""


DISTURBANCES = ("mislocalize", "clutter", "slip")
"""What a disturbed drop-off try meets (the scenario's ``[dropoff] disturbances``)."""
SLIP_SQUEEZE = (0.005, 0.03)
"""Range (rad, uniform) of a relaxed grip: the gripper's target moves to this much inside the
fingers' measured angle, so the squeeze falls from its 1 N m to 20 N m/rad x squeeze
(0.1..0.6 N m). Measured on the 0.5 kg box lowered at 4 cm/s: 0.01 rad drops it, 0.02 holds
it after a 1 cm slide, 0.04 holds it; whether it slips out is physics."""
RETRY_SHIFT = 0.2
"""A retry puts the item down this far (m, along the counter) from the previous try's spot."""
CLUTTER_MARGIN = 0.05
"""Contact felt more than this (m) above the counter's height is on something else (¬S)."""
RESTOCK_WAIT = 6.0
"""Longest wait (s) with the satchel presented to the clerk."""
TURN_CLEARANCE = 0.06
"""How far (m) the base drives away from the docking point before it may turn: the satchel's
corners (0.29 m from the base centre) then clear the counter's edge."""


@dataclass
class WaitFor:
    """Holds the base still until `done()` or `timeout` seconds (then succeeds anyway)."""

    name: str
    world: Any
    done: Callable[[], bool]
    timeout: float
    _elapsed: float = 0.0

    def tick(self, dt: float) -> Status:
        """Checks the condition."""
        self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
        self._elapsed += dt
        return SUCCEEDED if self.done() or self._elapsed >= self.timeout else RUNNING


class Skills:
    """The skill library of the executive, bound to one world.

    Args:
        world: The World (``hri_sim.cell.world.World`` or a fake with the same methods).
        laser_xy: Returns the current laser hits in the world frame, (k, 2).
        work_items: Names of the completed-work items.
        deliverables: Names of the deliverables.
        emit: Event sink ``emit(kind, text, level)``.
        on_deliver: Called when a deliverable is handed over (the backlog's refill).
        rng: Draws the disturbances of disturbed drop-off tries (the episode's drop-off
            generator; default: a fixed seed).
        disturbances: What a disturbed try meets, drawn per try (`DISTURBANCES`).
        on_clutter: Asks the Inventory's clerk to set an item down at (x, y) on the counter
            (a ``clutter`` disturbance; the episode wires it to ``Clerk.request_clutter``).
    """

    def __init__(self, world: Any, laser_xy: Callable[[], np.ndarray],
                 work_items: Sequence[str], deliverables: Sequence[str],
                 emit: Callable[[str, str, str], None],
                 on_deliver: Callable[[], None] = lambda: None,
                 rng: np.random.Generator | None = None,
                 disturbances: Sequence[str] = ("mislocalize",),
                 on_clutter: Callable[[np.ndarray], None] = lambda xy: None) -> None:
        self.world = world
        self.on_deliver = on_deliver
        self.laser_xy = laser_xy
        self.work_items = tuple(work_items)
        self.deliverables = tuple(deliverables)
        self.emit = emit
        self.rng = rng if rng is not None else np.random.default_rng(0)
        unknown = sorted(set(disturbances) - set(DISTURBANCES))
        if unknown or not disturbances:
            raise ValueError(f"disturbances must be some of {DISTURBANCES}, got {disturbances}")
        self.disturbances = tuple(disturbances)
        self.on_clutter = on_clutter
        self.disturbance_log: list[tuple[float, str]] = []
        self._lower: LowerUntilContact | None = None
        self._placed = False
        self._tries = 0  # drop-off tries since the last release
        self._worker_away = False
        self.counts = {"deliveries": 0, "pickups": 0, "dropoffs": 0}
        self.stations = _stations_of(world)
        self.n = len(self.stations) - 1
        self._pan: float | None = None

    # ---- geometry ---------------------------------------------------------------------

    def _station(self, j: int) -> tuple[float, float]:
        return self.stations[j]

    def _drop_point(self) -> np.ndarray:
        p = np.asarray(self.world.counter_drop_position(), dtype=float).copy()
        p[1] -= 0.15  # beside the counter's spare-item slots
        return p

    # ---- composite skills (one per sub-task of the executive) ------------------------

    def ready(self, station: int) -> Skill:
        """Arm in the travel posture, base back on its station facing +y (laser along x)."""
        return Seq("ready", [
            ArmTo("stow", self.world, dict(STOW)),
            Turn("face_corridor", self.world, READY_YAW),
            DriveTo("on_station", self.world, self._station(station), READY_YAW, self.laser_xy),
        ])

    def navigate(self, station: int) -> Skill:
        """Drive to a station along the corridor, turning to face +y, stowing the arm on the way.

        The arm folds while the base drives (the joints are independent and velocity-limited,
        the base's servo holds its course against the arm's reaction); arriving, the skill
        waits for the arm to be stowed.
        """
        world = self.world
        return Seq(f"navigate_{station}", [
            Call("stow", lambda: world.robot.set_arm_targets(dict(STOW))),
            DriveTo(f"drive_{station}", world, self._station(station), READY_YAW,
                    self.laser_xy),
            ArmTo("stowed", world, dict(STOW)),
        ])

    def place_on_counter(self, disturbed: bool = False) -> Skill:
        """A drop-off try: face the counter, hold the item above it, lower until contact.

        The robot raises the lift (posture kept) and backs away from the counter before the arm
        swings out (a low or near arm would ram the cabinet), brings the item over its
        perceived drop point and lowers it until the wrist force shows contact. Success is
        that contact (:attr:`dropoff_contact`); lowered to the lowest safe height without it,
        the try fails (¬S), decided by physics; so does contact felt with an empty gripper
        (the item slipped out) or well above the counter's height (something lies there). A
        retry puts the item down `RETRY_SHIFT` along the counter from the last spot. With
        `disturbed` the try meets one of the scenario's `disturbances`: ``mislocalize`` (the
        perceived drop point lies `PLACEMENT_ERROR` toward the robot, so the item may come
        down over the counter's front edge or in front of it), ``clutter`` (the clerk is asked
        to set an item down at the drop point; whether it is there in time is its own
        schedule) or ``slip`` (the grip relaxes to `SLIP_SQUEEZE` before the descent). What
        happens then (contact, a tilt off the edge, a slip, nothing) is physics.
        """
        world = self.world
        x0, y0 = self._station(0)
        drop = self._drop_point()
        drop[1] += RETRY_SHIFT * self._tries  # a retry puts the item down beside the last spot
        self._tries += 1
        kind = None
        if disturbed:
            kind = self.disturbances[0] if len(self.disturbances) == 1 else str(
                self.rng.choice(self.disturbances))
            self.disturbance_log.append((round(world.time, 3), kind))
        if kind == "mislocalize":
            lo, hi = PLACEMENT_ERROR
            drop[0] += float(self.rng.uniform(lo, hi))  # the counter lies on -x: toward +x
        elif kind == "clutter":
            self.on_clutter(drop[:2].copy())
        squeeze = float(self.rng.uniform(*SLIP_SQUEEZE)) if kind == "slip" else 0.0

        def weaken() -> None:  # the grip relaxes (a worn or badly seated grasp)
            if kind == "slip":  # closing is toward GRIPPER_CLOSED (negative)
                world.robot.set_gripper(world.robot.gripper_opening() - squeeze)
        held = world.holding()
        half = WORK_ITEM_HALF_HEIGHT
        if held is not None:
            half += float(world.robot.hand_position()[2] - world.item_position(held)[2])
        above = drop + np.array([0.0, 0.0, half + ITEM_CLEARANCE])
        floor = float(drop[2] + half - 0.03)
        lower = LowerUntilContact("lower_until_contact", world, lambda: floor)
        self._lower = lower
        self._placed = False
        expected = float(drop[2] + half)  # hand height when the item's bottom meets the top
        raised: dict[str, float] = {}

        def judge() -> None:
            """S: the wrist force felt contact, at the counter's height, with the item held."""
            z = float(world.robot.hand_position()[2])
            holds = world.holding() is not None
            high = z > expected + CLUTTER_MARGIN
            self._placed = lower.contact and holds and not high
            if holds and kind == "slip":
                world.robot.set_gripper(GRIPPER_CLOSED)  # held on: full grip again
            if lower.contact and not holds:
                self.emit("dropoff", "the wrist force shows contact but the gripper is empty "
                          "(the item slipped)", "warn")
            elif lower.contact and high:
                self.emit("dropoff", f"contact {z - expected:.2f} m above the counter: "
                          "something is in the way (a cluttered counter)", "warn")

        def raise_lift() -> None:  # the lift rises (posture kept) while the base makes room
            raised.update({**world.robot.arm_joint_positions(), "arm_lift_joint": COUNTER_LIFT})
            world.robot.set_arm_targets(raised)

        return Seq("place_on_counter", [
            Call("raise", raise_lift),
            Turn("face_counter", world, FACE_COUNTER_YAW),
            DriveTo("make_room", world, (x0 + COUNTER_ROOM, y0), FACE_COUNTER_YAW, _no_laser),
            ArmTo("raised", world, raised),
            ArmTo("reach_out", world, {**REACH, "arm_lift_joint": COUNTER_LIFT}),
            ServoHand("reach_counter", world, lambda: above, FACE_COUNTER_YAW),
            Call("grip", weaken),
            lower,
            Call("judge", judge),
        ])

    def dropoff_contact(self) -> bool:
        """Whether the last drop-off try placed the item: the wrist force sensed contact at
        the counter's height while the gripper still held the item (the robot's verdict)."""
        return self._lower is not None and self._placed

    def release_on_counter(self) -> Skill:
        """Opens the hand on the counter (the item stays), lifts clear, has the satchel restocked.

        After the release the arm retracts and stows, and the robot presents its satchel to
        the Inventory's clerk (:meth:`restock`) before it gets ready.
        """
        world = self.world

        def release() -> None:
            name = world.release()
            self._tries = 0
            if name is not None:
                self.counts["dropoffs"] += 1
                self.emit("dropoff", f"{name} released on the counter", "info")

        return Seq("release_on_counter", [
            Call("release", release),
            Call("open", lambda: world.robot.set_gripper(1.0)),
            Pause("let_go", world, 0.4),
            # back until the hand is 5 cm clear of the counter's edge (the item was put down
            # 0.20 m behind it), then the arm folds
            ServoHand("retract", world, _fixed(world.robot.hand_position, (0.25, 0.0, 0.08)),
                      FACE_COUNTER_YAW, tol=0.03, timeout=4.0),
            # the arm folds while the base turns its satchel to the counter (the hand, clear
            # of the counter's edge, swings away from it)
            Call("stow", lambda: world.robot.set_arm_targets(dict(STOW))),
            self.restock(),
        ])

    def _worker_item(self) -> str | None:
        """The item the worker pinches between her pads (found by place, not by name)."""
        for name, place in self.world.item_places().items():
            if place == "worker_hand":
                return name
        return None

    def _offered(self) -> str | None:
        """The item she holds out: in her hand, still, at her hand-over point."""
        name = self._worker_item()
        if name is None:
            return None
        w = self.world
        near = np.linalg.norm(w.item_position(name) - w.worker_offer_position()) < 0.06
        return name if near and w.item_speed(name) < 0.03 else None

    def take_work(self) -> Skill:
        """Take the completed work from the worker's hand: reach, wait for her to hold it out,
        grasp by friction (she lets go when the fingers' pinch carries it), retract.

        She picks the oldest item on her desk and holds it out when she sees the robot facing
        her desk; the item is chosen when she holds it out and followed while reaching, so a
        break in between (she puts it down) does not leave a stale target; the hand lines up
        with it 12 cm short of it, and stops short when she takes it back (it leaves her
        hand-over point, `OFFER_SLACK`) instead of following it onto her desk. Without an offer
        within `OFFER_WAIT` the skill gives up (no pickup) and retracts: the robot is free.
        """
        world = self.world
        if world.holding() is not None:
            return Seq("take_work", [])
        chosen: list[str] = []

        def offered() -> bool:
            item = self._offered()
            if item is not None:
                chosen[:] = [item]
            return item is not None

        def at(offset: tuple[float, float, float]) -> Callable[[], np.ndarray]:
            def target() -> np.ndarray:
                # nothing offered, or an item already between the fingers (she let it go into
                # the open hand: it rides with the hand, so following it would never end):
                # stay where the hand is
                if not chosen or world.holding() is not None:
                    return np.asarray(world.robot.hand_position())
                # the fingers close GRASP_DEPTH m inside the item's near edge: deeper, the
                # palm would push a long item (a folder held out edgewise) out of her pinch
                depth = max(0.0, float(world.item_extent(chosen[0])[0]) - GRASP_DEPTH)
                return (np.asarray(world.item_position(chosen[0])) + np.asarray(offset)
                        - np.array([depth, 0.0, 0.0]))
            return target

        def still_offered() -> bool:
            """She still holds the chosen item out (in her hand, at her hand-over point), or
            it is already between the fingers."""
            if not chosen:
                return False
            item = chosen[0]
            if world.holding() == item:
                return True
            near = np.linalg.norm(world.item_position(item) - world.worker_offer_position())
            return world.item_place(item) == "worker_hand" and bool(near < OFFER_SLACK)

        def withdrawn() -> None:
            self.emit("pickup", f"the worker took {chosen[0]} back: the hand stops short of it",
                      "warn")
            chosen.clear()

        def picked() -> None:
            held = world.holding()  # whatever she gave (after a break: maybe another item)
            if chosen and held is not None:
                self.counts["pickups"] += 1
                self.emit("pickup", f"took {held} from the worker", "info")
            else:
                what = chosen[0] if chosen else "nothing (she held out no work)"
                self.emit("pickup", f"could not grasp {what}", "error")

        xn, yn = self._station(self.n)
        return Seq("take_work", [
            # Make room (turning to the desk on the way) before the arm swings out: from the
            # station a horizontal arm would end beyond her hand; from here it ends short of
            # the desk's edge whatever its height on the way up.
            Call("raise", lambda: world.robot.set_arm_targets(
                {**STOW, "arm_lift_joint": REACH_LIFT})),
            DriveTo("make_room", world, (xn - MAKE_ROOM, yn), FACE_DESK_YAW, _no_laser),
            Call("open", lambda: world.robot.set_gripper(1.0)),
            ArmTo("raised", world, {**STOW, "arm_lift_joint": REACH_LIFT}),
            ArmTo("reach_out", world, {**REACH, "arm_lift_joint": REACH_LIFT}),
            _WaitFor("worker_offers", world, offered, OFFER_WAIT),
            _Unless(lambda: not chosen, [
                _While(still_offered, [
                    # lined up with the item before going in: coming in 2 cm off to one side,
                    # the open fingers would meet the item's end instead of closing around it
                    ServoHand("pre_grasp", world, at((-0.12, 0.0, 0.0)), FACE_DESK_YAW,
                              tol=0.01),
                    ServoHand("to_item", world, at((0.0, 0.0, 0.0)), FACE_DESK_YAW, tol=0.012),
                ], world, withdrawn),
                _Unless(lambda: not chosen, [_GraspLazy("grasp", world, chosen)]),
            ]),
            Call("picked", picked),
            ServoHand("retract", world, _fixed(world.robot.hand_position, (-0.25, 0.0, 0.03)),
                      FACE_DESK_YAW, tol=0.03, timeout=4.0),
        ])

    def _tray_item(self) -> str | None:
        """An item in the satchel (found by place: whatever its name, it is a deliverable)."""
        for name in self.world.items():
            if self.world.in_satchel(name):
                return name
        return None

    def hand_over(self) -> Skill:
        """Hand over a deliverable: present the satchel at the desk; she takes one out.

        The satchel is on the rear of the base, so the robot turns its back to the desk and
        backs up to it; the worker reaches into it, pinches an item, lifts it out and lays it
        on her desk. The delivery (`on_deliver`) happens when an item that was in the satchel
        has left it and is in her hand or on her desk; if that does not happen within
        `HANDOVER_WAIT` (she is away, she missed) no delivery is reported and the robot goes.
        """
        world = self.world
        n = self.n
        xn, yn = self._station(n)
        before: list[str] = []

        def note() -> None:
            before[:] = [i for i, p in world.item_places().items() if p == "satchel"]
            if not before:
                self.emit("delivery", "no deliverable in the satchel", "error")

        def out() -> list[str]:  # left the satchel (lifted above its walls) into her hand/desk
            return [i for i in before if not world.in_satchel(i)
                    and world.item_place(i) in ("worker_hand", "desk")]

        def taken() -> bool:
            return bool(out())

        def done() -> None:
            gone = out()
            if not gone:
                if before:
                    self.emit("delivery", "the worker did not take a deliverable from the "
                              "satchel", "warn")
                return
            self.on_deliver()
            self.counts["deliveries"] += 1
            self.emit("delivery", f"{gone[0]} handed over to the worker", "info")

        return Seq("hand_over", [
            ArmTo("stow", world, dict(STOW)),
            Turn("back_to_desk", world, FACE_COUNTER_YAW),
            # the satchel's rear wall stops 1.5 cm short of the desk's edge
            DriveTo("present_satchel", world, (xn + SATCHEL_REACH, yn), FACE_COUNTER_YAW,
                    _no_laser),
            Call("note", note),
            _WaitFor("worker_takes", world, lambda: not before or taken(), HANDOVER_WAIT),
            Call("take", done),
            Pause("clear", world, 1.0),  # her hand lifts the item clear of the walls
            DriveTo("back_to_station", world, (xn, yn), FACE_COUNTER_YAW, _no_laser),
            Turn("face_corridor", world, READY_YAW),
        ])

    def restock(self) -> Skill:
        """Presents the satchel to the Inventory's clerk, who loads a stock item into it.

        The satchel is on the rear of the base: the robot turns its back to the counter (by
        way of facing the corridor, so the head keeps the workstation in view) and backs up
        until the satchel's rear wall is `hri_sim.cell.clerk.DOCK_GAP` short of the counter's
        edge, waits (`RESTOCK_WAIT` at most) until one more item stands in the satchel and the
        clerk's hand is clear of it, and drives forward until it may turn. The clerk keeps its
        own schedule: a slow clerk leaves the satchel as it was (an event, and later a delivery
        without a deliverable: the world's fault, seen by the monitors).
        """
        world = self.world
        _, y0 = self._station(0)
        dock = dock_point(world, y0)
        before: list[int] = []

        def count() -> int:
            return sum(1 for n in world.items() if world.in_satchel(n))

        def loaded() -> bool:
            if not before:
                before.append(count())
            grip = world.clerk_grip_position()
            pos, _ = world.satchel_frame()
            clear = grip[2] > pos[2] + 0.3 or float(np.linalg.norm(grip[:2] - pos[:2])) > 0.25
            return count() > before[0] and clear

        def report() -> None:
            if before and count() > before[0]:
                self.counts["restocks"] = self.counts.get("restocks", 0) + 1
                self.emit("restock", "the clerk loaded the satchel", "info")
            else:
                self.emit("restock", "the satchel was not loaded (the clerk was not ready)",
                          "warn")

        return Seq("restock", [
            # via READY_YAW: the head's pan range lets it keep the workstation in view that way
            Turn("face_corridor", world, READY_YAW, tol=0.15),
            Turn("satchel_to_counter", world, FACE_DESK_YAW),
            DriveTo("present_satchel", world, dock, FACE_DESK_YAW, _no_laser),
            Call("count", lambda: before.append(count()) if not before else None),
            WaitFor("clerk_loads", world, loaded, timeout=RESTOCK_WAIT),
            Call("report", report),
            # forward until the satchel's corners clear the counter when the base turns
            DriveTo("clear_counter", world, (dock[0] + TURN_CLEARANCE, y0), FACE_DESK_YAW,
                    _no_laser),
        ])

    # ---- always-on behaviours ---------------------------------------------------------

    def hold(self) -> None:
        """Holds the robot while the executive waits (the arm servos hold their targets).

        While the worker is away, a robot that was reaching toward her backs off to where its
        arm swings out (`MAKE_ROOM` before the workstation): nothing of it stays in the space
        of her hand and desk, and it is free to go whatever the executive does next. It stays
        where it is while its hand and hers touch the same item (the head check missed her in
        the middle of a hand-over).
        """
        w = self.world
        if self._worker_away and not self._hand_over_contact():
            x, y, yaw = w.robot.base_pose()
            xn, yn = self._station(self.n)
            facing_desk = abs(wrap_angle(yaw - FACE_DESK_YAW)) < 0.5
            if facing_desk and x > xn - MAKE_ROOM + 0.02 and abs(y - yn) < 0.5:
                w.robot.set_base_velocity(-0.15, 0.0, 0.0)
                return
        w.robot.set_base_velocity(0.0, 0.0, 0.0)

    def _hand_over_contact(self) -> bool:
        """The robot's hand and her pads touch the same item (a hand-over under way): backing
        off then would pull it out of her fingers (the head check may miss her meanwhile)."""
        w = self.world
        return any(w.hand_touches(i) and w.worker_pads_touch(i) for i in w.items())

    def worker_seen_changed(self, seen: bool) -> None:
        """The executive's head check noticed the worker leave (False) or come back (True)."""
        self._worker_away = not seen

    def _worker_bearing(self) -> tuple[float, float]:
        x, y, _ = self.world.robot.base_pose()
        wx, wy = self.stations[self.n]
        wx += 1.3  # the worker sits beyond the desk
        return math.atan2(wy - y, wx - x), math.hypot(wx - x, wy - y)

    def look_at_workstation(self) -> None:
        """Points the head toward the workstation (the pan nearest the last one, in range)."""
        _, _, yaw = self.world.robot.base_pose()
        bearing, _ = self._worker_bearing()
        pan = wrap_angle(bearing - yaw)
        lo, hi = HEAD_PAN_RANGE
        options = [p for p in (pan, pan - 2 * math.pi, pan + 2 * math.pi) if lo <= p <= hi]
        last = self._pan if self._pan is not None else 0.0
        best = min(options, key=lambda p: abs(p - last)) if options else min(max(pan, lo), hi)
        if self._pan is None or abs(best - self._pan) > 0.005:
            self.world.robot.set_head(best, 0.0)
            self._pan = best

    def worker_visible(self) -> bool:
        """The head check: the worker is present and inside the head camera's field of view.

        A geometric stand-in for the paper's OpenPose detection on the head RGB-D stream.
        """
        if not self.world.worker_present:
            return False
        _, _, yaw = self.world.robot.base_pose()
        pan = self.world.robot.head_joint_positions()["head_pan_joint"]
        bearing, dist = self._worker_bearing()
        return abs(wrap_angle(yaw + pan - bearing)) <= HEAD_HALF_FOV and dist < 10.0
