"""Skill primitives: small resumable state machines ticked at the control rate.

Each skill is an object with ``tick(dt) -> Status`` that reads the world through the World API
(named queries in SI units) and writes commands (base velocity, joint targets, gripper, grasp),
returning :data:`RUNNING` until it has :data:`SUCCEEDED`. Skills never step physics; the episode
loop does, between ticks. A skill interrupted (the executive holds the robot while the worker is
away) resumes where it was on the next tick. The composite skills of the executive are in
:mod:`hri_sim.cell.skills`.

Postures and frames: stations lie on the corridor along +x (``hri_sim.cell.layout``). The robot
travels and waits facing +y (:data:`READY_YAW`), so the base laser's ±2.1 rad sees both ways
along the corridor. The arm reaches forward horizontally (``arm_flex = -pi/2``); a hand target
is servoed in Cartesian space with the lift (height) and the omnidirectional base (x, y), which
is how the HSR itself reaches shelves. Every motion goes through the robot's velocity- and
acceleration-limited command layer (``hri_sim.cell.robot``): targets, never steps.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import numpy as np

__all__ = [
    "READY_YAW",
    "RUNNING",
    "SUCCEEDED",
    "ArmTo",
    "Call",
    "DriveTo",
    "Grasp",
    "LowerUntilContact",
    "Pause",
    "Seq",
    "ServoHand",
    "Skill",
    "Status",
    "Turn",
    "people_ahead",
    "wrap_angle",
]

Status = Literal["running", "succeeded"]
RUNNING: Status = "running"
SUCCEEDED: Status = "succeeded"

GRIPPER_CLOSED = -0.798
"""hand_motor_joint command that closes the hand fully (the grip torque squeezes the item)."""
READY_YAW = math.pi / 2
"""Base yaw while travelling and waiting (rad): facing +y, the laser covers ±x."""
MAX_SPEED = 0.22
"""The HSR's top base speed (m/s)."""
TURN_RATE = 0.8
"""Yaw rate (rad/s) of in-place turns: below the head pan's 1.0 rad/s limit, so the head keeps
looking at the workstation while the base turns under it."""
BASE_RADIUS = 0.215
"""Radius of the base (m)."""
LASER_SEES = 2.1 - 0.35
"""Largest angle (rad) between the base's heading and its direction of travel at which the base
laser (+-2.1 rad, `hri_sim.cell.robot.LASER_MAX_ANGLE`) still covers the way ahead, with a
0.35 rad margin for the width of the swept box."""

STOW = {"arm_lift_joint": 0.0, "arm_flex_joint": 0.0, "arm_roll_joint": 0.0,
        "wrist_flex_joint": -1.57, "wrist_roll_joint": 0.0}
"""Travel posture with an empty hand (the HSR's 'go' pose: arm folded down, wrist in)."""
CARRY = {"arm_lift_joint": 0.2, "arm_flex_joint": -0.3, "arm_roll_joint": 0.0,
         "wrist_flex_joint": -1.27, "wrist_roll_joint": 0.0}
"""Travel posture holding completed work (hand in front of the torso, item upright)."""
REACH = {"arm_flex_joint": -math.pi / 2, "arm_roll_joint": 0.0, "wrist_flex_joint": 0.0,
         "wrist_roll_joint": 0.0}
"""Forward reach: upper arm and hand horizontal (the lift sets the height)."""


class Skill(Protocol):
    """A resumable behaviour ticked at the control rate."""

    name: str

    def tick(self, dt: float) -> Status:
        """Advances by `dt` seconds; returns RUNNING or SUCCEEDED."""
        ...


def wrap_angle(a: float) -> float:
    """An angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


def _yaw_rate(rate: float) -> float:
    """A yaw-rate command capped at :data:`TURN_RATE`."""
    return min(max(rate, -TURN_RATE), TURN_RATE)


def people_ahead(points_xy: np.ndarray, base_xy: Sequence[float], heading: Sequence[float],
                 distance: float, half_width: float = 0.3) -> bool:
    """Whether some laser hit lies in the box the base would sweep in the next `distance` m.

    Args:
        points_xy: Laser hits, world frame (k, 2).
        base_xy: Base centre.
        heading: Unit travel direction (world frame).
        distance: Look-ahead beyond the base's rim, metres.
        half_width: Half width of the swept box, metres.
    """
    if len(points_xy) == 0:
        return False
    rel = np.asarray(points_xy) - np.asarray(base_xy, dtype=float)
    h = np.asarray(heading, dtype=float)
    along = rel @ h
    across = np.abs(rel @ np.array([-h[1], h[0]]))
    return bool(np.any((along > 0.0) & (along <= BASE_RADIUS + distance) & (across <= half_width)))


@dataclass
class Seq:
    """Runs skills one after another (a SMACH ``Sequence``); succeeds after the last."""

    name: str
    steps: list[Skill]

    def tick(self, dt: float) -> Status:
        """Ticks the current step; moves to the next on success (same tick)."""
        while self.steps:
            if self.steps[0].tick(dt) != SUCCEEDED:
                return RUNNING
            self.steps.pop(0)
        return SUCCEEDED


@dataclass
class Call:
    """Runs a function once and succeeds (e.g. activate the grasp weld)."""

    name: str
    fn: Callable[[], Any]

    def tick(self, dt: float) -> Status:
        """Calls the function."""
        self.fn()
        return SUCCEEDED


@dataclass
class Pause:
    """Waits a fixed time (e.g. for the gripper to close), holding the base still."""

    name: str
    world: Any
    seconds: float
    _elapsed: float = 0.0

    def tick(self, dt: float) -> Status:
        """Counts down."""
        self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
        self._elapsed += dt
        return SUCCEEDED if self._elapsed + 1e-9 >= self.seconds else RUNNING


@dataclass
class Turn:
    """Turns the base in place to a yaw (proportional yaw-rate control)."""

    name: str
    world: Any
    yaw: float
    tol: float = 0.02
    gain: float = 4.0

    def tick(self, dt: float) -> Status:
        """Commands a yaw rate toward the target."""
        _, _, yaw = self.world.robot.base_pose()
        err = wrap_angle(self.yaw - yaw)
        if abs(err) <= self.tol:
            self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
            return SUCCEEDED
        rate = _yaw_rate(self.gain * err)
        self.world.robot.set_base_velocity(0.0, 0.0, rate)
        return RUNNING


@dataclass
class DriveTo:
    """Drives the base to a point at a fixed yaw, stopping while a person is ahead.

    Velocity control at most :data:`MAX_SPEED`, slowing down within ``slow_radius`` of the goal.
    Every tick it reads the base laser; a hit in the box the base would sweep within
    ``stop_distance`` makes it stop and wait (it never drives into an occupied cell).

    Attributes:
        blocked_time: Seconds spent stopped for a person.
    """

    name: str
    world: Any
    xy: tuple[float, float]
    yaw: float
    laser_xy: Callable[[], np.ndarray]
    tol: float = 0.02
    stop_distance: float = 0.5
    slow_radius: float = 0.25
    laser_every: int = 2
    blocked_time: float = 0.0
    _ticks: int = 0
    _blocked: bool = False

    def tick(self, dt: float) -> Status:
        """Commands the base velocity for this tick."""
        x, y, yaw = self.world.robot.base_pose()
        ex, ey = self.xy[0] - x, self.xy[1] - y
        dist = math.hypot(ex, ey)
        eyaw = wrap_angle(self.yaw - yaw)
        if dist <= self.tol and abs(eyaw) <= 0.03:
            self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
            return SUCCEEDED
        speed = MAX_SPEED * min(1.0, dist / self.slow_radius)
        heading = (ex / dist, ey / dist) if dist > 1e-9 else (1.0, 0.0)
        travel = math.atan2(heading[1], heading[0])
        if (dist > 0.05 and abs(wrap_angle(travel - yaw)) > LASER_SEES
                and abs(wrap_angle(travel - self.yaw)) <= LASER_SEES):
            # the way ahead lies behind the laser's view, and turning toward the goal's yaw
            # brings it into view: turn first, then go (it never drives blind into a person;
            # backing up to the desk or the counter, with the goal's yaw facing away from the
            # way, stays as it is: only the desk or counter is there)
            self.world.robot.set_base_velocity(0.0, 0.0, _yaw_rate(2.5 * eyaw))
            return RUNNING
        look = min(self.stop_distance, dist + 0.05)  # nothing beyond the goal (counter, desk)
        if self._ticks % self.laser_every == 0:  # the scan runs at half the control rate
            self._blocked = dist > 0.05 and people_ahead(self.laser_xy(), (x, y), heading, look)
        self._ticks += 1
        if self._blocked:
            self.blocked_time += dt
            self.world.robot.set_base_velocity(0.0, 0.0, _yaw_rate(2.0 * eyaw))
            return RUNNING
        self.world.robot.set_base_velocity(speed * heading[0], speed * heading[1],
                                     _yaw_rate(2.5 * eyaw))
        return RUNNING


@dataclass
class ArmTo:
    """Sets arm joint targets and waits until the joints are within `tol` (or `timeout`)."""

    name: str
    world: Any
    targets: dict[str, float]
    tol: float = 0.03
    timeout: float = 4.0
    _elapsed: float = 0.0
    _sent: bool = False

    def tick(self, dt: float) -> Status:
        """Commands the targets once, then watches the joints."""
        if not self._sent:
            self.world.robot.set_arm_targets(self.targets)
            self._sent = True
        self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
        self._elapsed += dt
        q = self.world.robot.arm_joint_positions()
        err = max(abs(q[j] - v) for j, v in self.targets.items())
        if err <= self.tol or self._elapsed >= self.timeout:
            return SUCCEEDED
        return RUNNING


@dataclass
class ServoHand:
    """Moves the grasp point to a world position: lift for height, base for x and y.

    The arm is held in :data:`REACH`; each tick the lift target is corrected by the height
    error and the base gets a velocity proportional to the horizontal error (clipped), so the
    hand converges whatever the exact link lengths are.
    """

    name: str
    world: Any
    target: Callable[[], np.ndarray]
    yaw: float
    tol: float = 0.01
    gain: float = 3.0
    max_speed: float = 0.2
    timeout: float = 15.0
    _elapsed: float = 0.0

    def tick(self, dt: float) -> Status:
        """One servo update."""
        self._elapsed += dt
        goal = np.asarray(self.target(), dtype=float)
        hand = np.asarray(self.world.robot.hand_position(), dtype=float)
        err = goal - hand
        q = self.world.robot.arm_joint_positions()
        lift = min(max(q["arm_lift_joint"] + err[2], 0.0), 0.69)
        self.world.robot.set_arm_targets({**REACH, "arm_lift_joint": lift})
        _, _, yaw = self.world.robot.base_pose()
        v = self.gain * err[:2]
        n = float(np.linalg.norm(v))
        if n > self.max_speed:
            v = v * self.max_speed / n
        if float(np.linalg.norm(err)) <= self.tol or self._elapsed >= self.timeout:
            self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
            return SUCCEEDED
        self.world.robot.set_base_velocity(float(v[0]), float(v[1]),
                                     _yaw_rate(2.5 * wrap_angle(self.yaw - yaw)))
        return RUNNING


@dataclass
class LowerUntilContact:
    """Lowers the held item slowly until the wrist force shows contact (a drop-off try).

    The force is read in the world frame; its vertical component while the item hangs free is
    averaged over the first ``settle`` seconds as the baseline. Contact with the counter carries
    part of the item's weight, so the vertical force changes by more than ``threshold`` newtons
    (on two consecutive ticks): that is success, and the lift stops there. The hand never goes
    below ``floor_z()`` (from the perceived counter height): held there for ``settle`` seconds
    without contact, the skill ends with ``contact`` False (a failed try, ¬S).

    Attributes:
        contact: True once contact was sensed.
    """

    name: str
    world: Any
    floor_z: Callable[[], float]
    threshold: float = 1.5
    speed: float = 0.04
    settle: float = 0.4
    contact: bool = False
    _elapsed: float = 0.0
    _baseline: list[float] | None = None
    _lift: float | None = None
    _count: int = 0
    _at_floor: float = 0.0

    def tick(self, dt: float) -> Status:
        """Lowers by ``speed * dt`` and checks the force."""
        self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
        self._elapsed += dt
        fz = float(self.world.robot.wrist_force_world()[2])
        q = self.world.robot.arm_joint_positions()["arm_lift_joint"]
        if self._elapsed < self.settle:
            self._baseline = (self._baseline or []) + [fz]
            self._lift = q
            return RUNNING
        base = sum(self._baseline or [fz]) / len(self._baseline or [fz])
        if abs(fz - base) > self.threshold:
            self._count += 1
            if self._count >= 2:
                self.contact = True
                self.world.robot.set_arm_targets({**REACH, "arm_lift_joint": q})
                return SUCCEEDED
        else:
            self._count = 0
        floor_lift = q + (self.floor_z() - float(self.world.robot.hand_position()[2]))
        lift = (self._lift if self._lift is not None else q) - self.speed * dt
        if lift <= max(floor_lift, 0.0):
            self._at_floor += dt
            if self._at_floor >= self.settle:  # as low as is safe, and still no contact
                return SUCCEEDED
        self._lift = max(lift, floor_lift, 0.0)
        self.world.robot.set_arm_targets({**REACH, "arm_lift_joint": self._lift})
        return RUNNING


@dataclass
class Grasp:
    """Closes the gripper on an item; succeeds once the fingers hold it by friction."""

    name: str
    world: Any
    item: str
    close_time: float = 0.6
    timeout: float = 3.0
    _elapsed: float = 0.0

    def tick(self, dt: float) -> Status:
        """Closes the fingers (full grip torque); succeeds once they hold the item by friction."""
        self.world.robot.set_base_velocity(0.0, 0.0, 0.0)
        self.world.robot.set_gripper(GRIPPER_CLOSED)
        self._elapsed += dt
        if self._elapsed < self.close_time:
            return RUNNING
        if self.world.grasp(self.item) or self._elapsed >= self.timeout:
            return SUCCEEDED
        return RUNNING
