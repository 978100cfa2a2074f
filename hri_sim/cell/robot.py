"""The HSR model: its MJCF part, a cached name->id index and robot queries in SI units."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hri_sim.resources import assets_dir

if TYPE_CHECKING:  # pragma: no cover
    import mujoco
    from dm_control import mjcf

ASSETS = assets_dir()
"""The MJCF assets (package data of an installed package, else the source tree's assets/)."""
ROBOT_XML = ASSETS / "hsr" / "robot.xml"
"""The robot-only MJCF (menagerie style)."""
PREFIX = "hsrb"
"""Namespace of the robot in the composed cell (its MJCF model name)."""

MAX_BASE_SPEED = 0.22
"""Maximum planar speed of the HSR's omnidirectional base (m/s, Toyota's specification)."""
MAX_YAW_RATE = 1.0
"""Maximum yaw rate of the base (rad/s; our choice, the URDF does not state one)."""
MAX_BASE_ACCEL = 1.0
"""Base acceleration limit (m/s^2): ``linear_acceleration_limit`` of Toyota's
tmc_velocity_acceleration_limiter (hsr-project/tmc_navigation, config/velocity_acceleration_limiter
.yaml); also the model's ctrlrange of the base actuators (see assets/hsr/README.md)."""
MAX_YAW_ACCEL = 1.0
"""Base yaw acceleration limit (rad/s^2): that limiter's ``angular_acceleration_limit``."""
JOINT_VELOCITY_LIMITS: dict[str, float] = {
    "arm_lift_joint": 0.2, "arm_flex_joint": 1.2, "arm_roll_joint": 2.0,
    "wrist_flex_joint": 1.5, "wrist_roll_joint": 1.5, "head_pan_joint": 1.0,
    "head_tilt_joint": 1.0, "hand_motor_joint": 1.0}
"""Joint velocity limits (m/s or rad/s), hsrb_description ``robots/hsrb4s.urdf`` ``<limit
velocity>``; the model's ctrlrange of each integrated-velocity servo."""
TRACKING_GUARD: dict[str, float] = {"arm_lift_joint": 0.03}
"""Largest lead (m or rad) of a servo set-point over its joint; 0.2 rad for the others. A joint
held back (blocked, wedged) does not see its set-point run away and snap it free too fast; 0.2
rad lets each servo (kp, kv from robot.xml) lead by what full speed needs (at most 0.11). The
lift's stiff screw servo lags 1.05 cm at 0.19 m/s and its set-point advances 1.9 cm per 0.1 s
command period: 3 cm keeps its full speed. On the
hand 0.2 rad at kp 20 saturates the grip at its 1 N m torque, on an item between the fingers or
closing freely; the model's finger damping (robot.xml) caps the free fingers at 0.91 rad/s."""
_DEFAULT_GUARD = 0.2
COMMAND_MARGIN = 0.95
"""Set-points move at most at this fraction of a joint's velocity limit (the servo lags and
settles onto the set-point; the margin keeps the joint itself under the limit)."""
BASE_COMMAND_MARGIN = 0.98
"""The base is commanded at most this fraction of its top speed and yaw rate: the arm's
reaction while the base drives (the arm stows on the way) pushes it up to 0.2 % over."""

ARM_JOINTS: tuple[str, ...] = (
    "arm_lift_joint", "arm_flex_joint", "arm_roll_joint", "wrist_flex_joint", "wrist_roll_joint")
"""The 5-DOF arm, by URDF joint name, base to hand."""
HEAD_JOINTS: tuple[str, ...] = ("head_pan_joint", "head_tilt_joint")
ACTUATOR_OF_JOINT: dict[str, str] = {
    "arm_lift_joint": "arm_lift", "arm_flex_joint": "arm_flex", "arm_roll_joint": "arm_roll",
    "wrist_flex_joint": "wrist_flex", "wrist_roll_joint": "wrist_roll",
    "head_pan_joint": "head_pan", "head_tilt_joint": "head_tilt", "hand_motor_joint": "grip"}
"""Position actuator commanding each joint (actuators are named for the command)."""
BASE_JOINTS: tuple[str, str, str] = ("base_x_joint", "base_y_joint", "base_yaw_joint")
BASE_ACTUATORS: tuple[str, str, str] = ("base_vx", "base_vy", "base_wz")

GRIPPER_OPEN = 1.0
"""hand_motor_joint angle (rad) for a wide-open hand (URDF range -0.798..1.24)."""
GRIPPER_CLOSED = -0.798
"""hand_motor_joint angle (rad) commanded to close the hand fully."""

LASER_MIN_ANGLE = -2.1
LASER_MAX_ANGLE = 2.1
LASER_BEAMS = 241
"""Beams of the simulated base laser (URDF: 721 over +-2.1 rad; 241 gives 1.0 deg steps)."""
LASER_RANGE_MIN = 0.05
LASER_RANGE_MAX = 10.0
"""Range limits (m). Beams that hit nothing within the maximum read `LASER_RANGE_MAX`."""
_LASER_GEOMGROUP = np.array([1, 1, 0, 0, 0, 0], dtype=np.uint8)  # cell + people; not the robot

HEAD_CAMERA = "head_rgbd"
HEAD_HFOV_DEG = 60.0
"""Horizontal field of view of the head RGB-D camera (deg)."""


def load_mjcf() -> mjcf.RootElement:
    """Returns the robot's MJCF part (without its keyframe, which only fits the robot alone)."""
    from dm_control import mjcf

    model = mjcf.from_path(str(ROBOT_XML))
    for key in list(model.keyframe.key):
        key.remove()
    return model


@functools.cache
def home_pose() -> dict[str, float]:
    """Returns the robot's ``home`` keyframe from robot.xml as {joint name: position}."""
    import mujoco

    model = mujoco.MjModel.from_xml_path(str(ROBOT_XML))
    key = model.key("home")
    return {model.joint(j).name: float(key.qpos[model.jnt_qposadr[j]])
            for j in range(model.njnt)}


def _id(model: mujoco.MjModel, kind: str, name: str) -> int:
    import mujoco

    obj = {"joint": mujoco.mjtObj.mjOBJ_JOINT, "actuator": mujoco.mjtObj.mjOBJ_ACTUATOR,
           "site": mujoco.mjtObj.mjOBJ_SITE, "body": mujoco.mjtObj.mjOBJ_BODY,
           "sensor": mujoco.mjtObj.mjOBJ_SENSOR, "camera": mujoco.mjtObj.mjOBJ_CAMERA,
           "geom": mujoco.mjtObj.mjOBJ_GEOM}[kind]
    i = mujoco.mj_name2id(model, obj, name)
    if i < 0:
        raise KeyError(f"no {kind} named {name!r} in the model")
    return int(i)


@dataclass(frozen=True)
class RobotIndex:
    """Addresses of the robot's joints, actuators, sensors, sites and bodies, cached once.

    Attributes:
        qpos: {joint name (unprefixed): qpos address}.
        dof: {joint name: dof address}.
        actuator: {actuator name (unprefixed): actuator id}.
        act: {actuator name: address of its activation (the servo set-point) in ``data.act``}.
        force_adr: sensordata address of the wrist force (3 values).
        torque_adr: sensordata address of the wrist torque (3 values).
        ft_site: Site id of the wrist F/T sensor.
        laser_site: Site id of the base laser (x forward, z up).
        grasp_site: Site id between the fingertips.
        tray_site: Site id on the tray's floor.
        base_body: Body id of the base (``base_footprint``).
        hand_body: Body id of the palm (grasp welds attach here).
        tray_body: Body id of the tray.
        camera: Camera id of ``head_rgbd``.
        hand_geoms: Geom ids of the palm and both fingers.
        bodies: Ids of all robot bodies.
    """

    qpos: dict[str, int]
    dof: dict[str, int]
    actuator: dict[str, int]
    act: dict[str, int]
    force_adr: int
    torque_adr: int
    ft_site: int
    laser_site: int
    grasp_site: int
    tray_site: int
    base_body: int
    hand_body: int
    tray_body: int
    camera: int
    hand_geoms: frozenset[int]
    bodies: frozenset[int]

    @classmethod
    def from_model(cls, model: mujoco.MjModel, prefix: str = PREFIX) -> RobotIndex:
        """Looks every name up once in a compiled model whose robot names carry `prefix`/."""
        p = f"{prefix}/" if prefix else ""
        joints = (*BASE_JOINTS, "torso_lift_joint", *HEAD_JOINTS, *ARM_JOINTS,
                  "hand_motor_joint", "hand_r_proximal_joint")
        jid = {j: _id(model, "joint", p + j) for j in joints}
        actuators = (*BASE_ACTUATORS, *ACTUATOR_OF_JOINT.values())
        base = _id(model, "body", p + "base_footprint")
        bodies = frozenset(b for b in range(model.nbody) if _is_descendant(model, b, base))
        return cls(
            qpos={j: int(model.jnt_qposadr[i]) for j, i in jid.items()},
            dof={j: int(model.jnt_dofadr[i]) for j, i in jid.items()},
            actuator={a: _id(model, "actuator", p + a) for a in actuators},
            act={a: int(model.actuator_actadr[_id(model, "actuator", p + a)])
                 for a in actuators},
            force_adr=int(model.sensor_adr[_id(model, "sensor", p + "wrist_ft_sensor_force")]),
            torque_adr=int(model.sensor_adr[_id(model, "sensor", p + "wrist_ft_sensor_torque")]),
            ft_site=_id(model, "site", p + "wrist_ft_sensor"),
            laser_site=_id(model, "site", p + "base_range_sensor"),
            grasp_site=_id(model, "site", p + "grasp_site"),
            tray_site=_id(model, "site", p + "tray_site"),
            base_body=base,
            hand_body=_id(model, "body", p + "hand_palm_link"),
            tray_body=_id(model, "body", p + "tray_link"),
            camera=_id(model, "camera", p + HEAD_CAMERA),
            hand_geoms=frozenset(_id(model, "geom", p + g)
                                 for g in ("palm_collision", "hand_l_finger", "hand_r_finger")),
            bodies=bodies,
        )


def _is_descendant(model: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body > 0:
        if body == ancestor:
            return True
        body = int(model.body_parentid[body])
    return ancestor == 0


class Robot:
    """Robot-level queries and commands on a compiled model, in SI units.

    Args:
        model: The compiled cell (or robot scene) model.
        data: Its data.
        prefix: Namespace of the robot's names in `model` ("" for robot.xml alone).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, prefix: str = PREFIX) -> None:
        self.model = model
        self.data = data
        self.index = RobotIndex.from_model(model, prefix)
        angles = np.linspace(LASER_MIN_ANGLE, LASER_MAX_ANGLE, LASER_BEAMS)
        self._laser_angles = angles
        self._laser_local = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], 1)
        self._ray_geomid = np.zeros(LASER_BEAMS, dtype=np.int32)
        self._ray_dist = np.zeros(LASER_BEAMS, dtype=np.float64)
        self._renderers: dict[tuple[int, int, bool], mujoco.Renderer] = {}
        idx = self.index
        self._joint_of = {a: j for j, a in ACTUATOR_OF_JOINT.items()}
        self._servo_act = np.array([idx.act[a] for a in self._joint_of], dtype=np.intp)
        self._servo_ctrl = np.array([idx.actuator[a] for a in self._joint_of], dtype=np.intp)
        self._servo_qpos = np.array([idx.qpos[j] for j in self._joint_of.values()], dtype=np.intp)
        self._servo_vmax = np.array([JOINT_VELOCITY_LIMITS[j] for j in self._joint_of.values()])
        self._servo_guard = np.array([TRACKING_GUARD.get(j, _DEFAULT_GUARD)
                                      for j in self._joint_of.values()])
        self._servo_lo = model.actuator_actrange[self._servo_ctrl, 0].copy()
        self._servo_hi = model.actuator_actrange[self._servo_ctrl, 1].copy()
        self._servo_target = np.zeros(len(self._servo_act))
        self._base_act = np.array([idx.act[a] for a in BASE_ACTUATORS], dtype=np.intp)
        self._base_ctrl = np.array([idx.actuator[a] for a in BASE_ACTUATORS], dtype=np.intp)
        self._base_cmd = np.zeros(3)
        # Limit statistics over the robot's actuated joints (see `limit_ratios`).
        self._vel_dof = np.array([idx.dof[j] for j in self._joint_of.values()], dtype=np.intp)
        self._base_dof = np.array([idx.dof[j] for j in BASE_JOINTS], dtype=np.intp)
        actuators = np.array([idx.actuator[a] for a in (*BASE_ACTUATORS, *self._joint_of)],
                             dtype=np.intp)
        self._force_ids = actuators
        self._force_max = np.abs(model.actuator_forcerange[actuators]).max(axis=1)
        self.max_velocity_ratio = 0.0
        self.max_velocity_ratio_joint = ""
        self.max_force_ratio = 0.0
        self.max_force_ratio_actuator = ""
        self.sync_commands()

    # ---- the command layer (what the real robot's controllers do) ----------------------------
    def sync_commands(self) -> None:
        """Takes the current servo set-points (activations) as the targets; stops the base."""
        self._servo_target[:] = self.data.act[self._servo_act]
        self._base_cmd[:] = 0.0

    def apply_commands(self, dt: float) -> None:
        """Turns the targets into the actuators' controls for the next `dt` seconds.

        Joint servos get the set-point velocity that reaches the target in `dt`, capped at the
        joint's velocity limit (the model caps it too: ctrlrange), and never let the set-point
        lead its joint by more than `TRACKING_GUARD`. The base gets the acceleration that
        reaches the commanded velocity in `dt`, the planar vector capped at `MAX_BASE_ACCEL`
        (and each axis by the model's ctrlrange). Controls are constant over `dt`, so a target
        is reached exactly, without overshoot, when it is within one tick's reach.
        """
        if dt <= 0:
            return
        d = self.data
        act = d.act[self._servo_act]
        q = d.qpos[self._servo_qpos]
        goal = np.minimum(np.maximum(self._servo_target, q - self._servo_guard),
                          q + self._servo_guard)
        vmax = COMMAND_MARGIN * self._servo_vmax
        v = ((goal - act) / dt).clip(-vmax, vmax)  # (np.clip's own method: no dispatch)
        # Velocity feedback: a joint pushed along faster than the margin (the arm's swing
        # loading the lift, say) gets its set-point slowed in that direction.
        qd = d.qvel[self._vel_dof]
        over = np.abs(qd) / self._servo_vmax - COMMAND_MARGIN
        slow = (over > 0.0) & (qd * v > 0.0)
        v = np.where(slow, v * (1.0 - 10.0 * over).clip(0.0, 1.0), v)
        d.ctrl[self._servo_ctrl] = v
        a = (self._base_cmd - d.act[self._base_act]) / dt
        lin = math.hypot(a[0], a[1])
        if lin > MAX_BASE_ACCEL:
            a[:2] *= MAX_BASE_ACCEL / lin
        a[2] = min(max(a[2], -MAX_YAW_ACCEL), MAX_YAW_ACCEL)
        d.ctrl[self._base_ctrl] = a

    def record_limits(self) -> None:
        """Updates the episode maxima of |velocity| / limit and |actuator force| / force limit."""
        d = self.data
        ratios = np.abs(d.qvel[self._vel_dof]) / self._servo_vmax
        k = int(np.argmax(ratios))
        if ratios[k] > self.max_velocity_ratio:
            self.max_velocity_ratio = float(ratios[k])
            self.max_velocity_ratio_joint = list(self._joint_of.values())[k]
        vb = d.qvel[self._base_dof]
        for ratio, name in ((math.hypot(vb[0], vb[1]) / MAX_BASE_SPEED, "base (planar)"),
                            (abs(vb[2]) / MAX_YAW_RATE, BASE_JOINTS[2])):
            if ratio > self.max_velocity_ratio:
                self.max_velocity_ratio, self.max_velocity_ratio_joint = float(ratio), name
        forces = np.abs(d.actuator_force[self._force_ids]) / self._force_max
        k = int(np.argmax(forces))
        if forces[k] > self.max_force_ratio:
            self.max_force_ratio = float(forces[k])
            self.max_force_ratio_actuator = (*BASE_ACTUATORS, *self._joint_of)[k]

    def limit_ratios(self) -> tuple[float, float]:
        """(max |joint velocity| / velocity limit, max |actuator force| / force limit) so far.

        Over the robot's actuated joints (arm, head, hand, and the base: planar speed against
        `MAX_BASE_SPEED`, yaw rate against `MAX_YAW_RATE`), sampled by `record_limits` (the
        world calls it after each batch of physics steps, i.e. at the control rate).
        """
        return self.max_velocity_ratio, self.max_force_ratio

    # ---- base ---------------------------------------------------------------------------------
    def base_pose(self) -> tuple[float, float, float]:
        """Returns the base's planar pose (x, y, yaw) in the world frame (m, m, rad)."""
        q = self.data.qpos
        i = self.index.qpos
        return (float(q[i["base_x_joint"]]), float(q[i["base_y_joint"]]),
                float(q[i["base_yaw_joint"]]))

    def base_velocity(self) -> tuple[float, float, float]:
        """Returns the base's world-frame velocity (vx, vy, wz) (m/s, m/s, rad/s)."""
        v = self.data.qvel
        i = self.index.dof
        return (float(v[i["base_x_joint"]]), float(v[i["base_y_joint"]]),
                float(v[i["base_yaw_joint"]]))

    def set_base_velocity(self, vx: float, vy: float, wz: float) -> None:
        """Commands a world-frame base velocity; the planar speed is clipped to 0.22 m/s.

        The direction is kept when clipping; the yaw rate is clipped to `MAX_YAW_RATE`. The
        base reaches it under the acceleration limit (`apply_commands`, at the next step).
        """
        speed = math.hypot(vx, vy)
        top = BASE_COMMAND_MARGIN * MAX_BASE_SPEED
        if speed > top:
            vx, vy = vx * top / speed, vy * top / speed
        yaw_top = BASE_COMMAND_MARGIN * MAX_YAW_RATE
        self._base_cmd[:] = (vx, vy, min(max(wz, -yaw_top), yaw_top))

    def set_base_pose(self, x: float, y: float, yaw: float) -> None:
        """Teleports the base (for set-up and tests) and stops it."""
        i, d = self.index.qpos, self.index.dof
        for joint, value in zip(BASE_JOINTS, (x, y, yaw), strict=True):
            self.data.qpos[i[joint]] = value
            self.data.qvel[d[joint]] = 0.0
        self.data.act[self._base_act] = 0.0
        self.data.ctrl[self._base_ctrl] = 0.0
        self.set_base_velocity(0.0, 0.0, 0.0)

    # ---- arm, head, gripper ------------------------------------------------------------------
    def arm_joint_positions(self) -> dict[str, float]:
        """Returns the five arm joint positions {URDF joint name: m or rad}."""
        return {j: float(self.data.qpos[self.index.qpos[j]]) for j in ARM_JOINTS}

    def head_joint_positions(self) -> dict[str, float]:
        """Returns {head_pan_joint, head_tilt_joint: rad}."""
        return {j: float(self.data.qpos[self.index.qpos[j]]) for j in HEAD_JOINTS}

    def set_joint_targets(self, targets: dict[str, float]) -> None:
        """Sets joint position targets by joint name, clipped to each joint's range.

        The servo set-point moves toward the target at most at the joint's velocity limit
        (`apply_commands`); the target itself is not a step into the servo.

        Raises:
            KeyError: for a name that is not a commanded arm, head or hand joint.
        """
        order = list(self._joint_of.values())
        for joint, value in targets.items():
            if joint not in ACTUATOR_OF_JOINT:
                raise KeyError(f"no commanded joint {joint!r}; known: {sorted(ACTUATOR_OF_JOINT)}")
            k = order.index(joint)
            self._servo_target[k] = min(max(float(value), self._servo_lo[k]), self._servo_hi[k])

    def set_arm_targets(self, targets: dict[str, float]) -> None:
        """Sets arm targets {arm joint name: m or rad}; see `set_joint_targets`."""
        bad = sorted(set(targets) - set(ARM_JOINTS))
        if bad:
            raise KeyError(f"not an arm joint: {bad[0]!r}; arm joints: {ARM_JOINTS}")
        self.set_joint_targets(targets)

    def arm_targets(self) -> dict[str, float]:
        """Returns the current arm servo targets {arm joint name: m or rad}."""
        order = list(self._joint_of.values())
        return {j: float(self._servo_target[order.index(j)]) for j in ARM_JOINTS}

    def set_head(self, pan: float, tilt: float) -> None:
        """Points the head (rad): pan + turns left, tilt + looks up (URDF axis -y)."""
        self.set_joint_targets({"head_pan_joint": pan, "head_tilt_joint": tilt})

    def set_gripper(self, opening: float) -> None:
        """Commands the hand_motor_joint angle (rad): `GRIPPER_OPEN` .. `GRIPPER_CLOSED`."""
        self.set_joint_targets({"hand_motor_joint": opening})

    def gripper_opening(self) -> float:
        """Returns the measured hand_motor_joint angle (rad)."""
        return float(self.data.qpos[self.index.qpos["hand_motor_joint"]])

    def hand_position(self) -> np.ndarray:
        """Returns the world position (m) of the grasp point between the fingertips."""
        return self.data.site_xpos[self.index.grasp_site].copy()

    def set_joint_positions(self, positions: dict[str, float]) -> None:
        """Teleports joints (set-up only) and sets their servo set-points and targets to match."""
        order = list(self._joint_of.values())
        for joint, value in positions.items():
            self.data.qpos[self.index.qpos[joint]] = value
            self.data.qvel[self.index.dof[joint]] = 0.0
            if joint in ACTUATOR_OF_JOINT:
                a = ACTUATOR_OF_JOINT[joint]
                self.data.act[self.index.act[a]] = value
                self.data.ctrl[self.index.actuator[a]] = 0.0
                self._servo_target[order.index(joint)] = value

    # ---- sensors ------------------------------------------------------------------------------
    def wrist_wrench(self) -> tuple[np.ndarray, np.ndarray]:
        """Returns the wrist F/T reading (force N, torque N m), each (3,), in the sensor frame.

        MuJoCo's convention: the force the arm exerts on the hand side of the sensor (the hand,
        its fingers and anything held), so holding still it reads the hand's weight upward.
        """
        s = self.data.sensordata
        f, t = self.index.force_adr, self.index.torque_adr
        return s[f:f + 3].copy(), s[t:t + 3].copy()

    def wrist_force_world(self) -> np.ndarray:
        """Returns the wrist force rotated into the world frame (N), (3,)."""
        force, _ = self.wrist_wrench()
        return self.data.site_xmat[self.index.ft_site].reshape(3, 3) @ force

    def laser_angles(self) -> np.ndarray:
        """Returns the beam angles (rad) in the laser frame, -2.1..2.1, (LASER_BEAMS,)."""
        return self._laser_angles.copy()

    def laser_ranges(self) -> np.ndarray:
        """Casts the laser beams and returns their ranges (m), (LASER_BEAMS,).

        Rays start at the laser site (0.1675, 0, 0.1844) in the base frame, in the base's
        horizontal plane, and see geom groups 0 (cell) and 1 (people), not the robot itself.
        Beams that hit nothing within `LASER_RANGE_MAX` read `LASER_RANGE_MAX`.
        """
        import mujoco

        m, d = self.model, self.data
        mujoco.mj_kinematics(m, d)
        site = self.index.laser_site
        rot = d.site_xmat[site].reshape(3, 3)
        vec = (self._laser_local @ rot.T).reshape(-1)
        mujoco.mj_multiRay(m, d, d.site_xpos[site], vec, _LASER_GEOMGROUP, 1, -1,
                           self._ray_geomid, self._ray_dist, None, LASER_BEAMS, LASER_RANGE_MAX)
        dist = self._ray_dist.copy()
        dist[(dist < 0) | (dist > LASER_RANGE_MAX)] = LASER_RANGE_MAX
        return np.maximum(dist, LASER_RANGE_MIN)

    def laser_pose(self) -> tuple[float, float, float, float]:
        """Returns the laser site's world pose (x, y, z, yaw) (m, rad)."""
        import mujoco

        mujoco.mj_kinematics(self.model, self.data)
        site = self.index.laser_site
        x, y, z = (float(v) for v in self.data.site_xpos[site])
        rot = self.data.site_xmat[site].reshape(3, 3)
        return x, y, z, math.atan2(float(rot[1, 0]), float(rot[0, 0]))

    def laser_points(self) -> np.ndarray:
        """Returns the world positions (m) of the laser hits, (LASER_BEAMS, 3); NaN for no hit."""
        ranges = self.laser_ranges()
        site = self.index.laser_site
        rot = self.data.site_xmat[site].reshape(3, 3)
        points = self.data.site_xpos[site] + (self._laser_local * ranges[:, None]) @ rot.T
        points[ranges >= LASER_RANGE_MAX] = np.nan
        return points

    # ---- camera -------------------------------------------------------------------------------
    def _renderer(self, width: int, height: int, depth: bool) -> mujoco.Renderer:
        import mujoco

        key = (width, height, depth)
        if key not in self._renderers:
            r = mujoco.Renderer(self.model, height=height, width=width)
            if depth:
                r.enable_depth_rendering()
            self._renderers[key] = r
        return self._renderers[key]

    def _render(self, width: int, height: int, depth: bool) -> np.ndarray:
        import mujoco

        if width <= 0 or height <= 0:
            raise ValueError(f"image size must be positive, got {width}x{height}")
        cam = self.index.camera
        half = math.radians(HEAD_HFOV_DEG) / 2
        saved = float(self.model.cam_fovy[cam])
        self.model.cam_fovy[cam] = math.degrees(2 * math.atan(math.tan(half) * height / width))
        try:
            mujoco.mj_kinematics(self.model, self.data)
            mujoco.mj_camlight(self.model, self.data)
            r = self._renderer(width, height, depth)
            vopt = mujoco.MjvOption()
            vopt.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = 0  # no ray lines in the image
            r.update_scene(self.data, camera=cam, scene_option=vopt)
            # Software (CPU) rendering: shadows and reflections cost much and add nothing here.
            r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
            r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
            return r.render().copy()
        finally:
            self.model.cam_fovy[cam] = saved

    def head_image(self, width: int = 320, height: int = 240) -> np.ndarray:
        """Renders the head RGB-D camera's colour image (height, width, 3) uint8, 60 deg hfov."""
        return self._render(width, height, depth=False)

    def head_depth(self, width: int = 320, height: int = 240) -> np.ndarray:
        """Renders the head camera's depth image (height, width) in metres."""
        return self._render(width, height, depth=True)

    def close(self) -> None:
        """Frees the offscreen renderers."""
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()


# ---- the head camera as a segmentation + depth sensor (used by hri_sim.cell.perception) ----
_LIVE: set[int] = set()  # ids of the HeadCameras holding a GL context
_EVER = [False]  # whether this process ever opened one


def live_gl_contexts() -> int:
    """How many :class:`HeadCamera` GL contexts this process holds open."""
    return len(_LIVE)


def gl_used() -> bool:
    """Whether this process ever opened a :class:`HeadCamera` GL context.

    A process that has must not fork workers that render: EGL state does not survive a fork
    (the forked workers hang in their first render), even after the context was freed.
    Campaigns then start their workers fresh (``hri_sim.loop.campaign``).
    """
    return _EVER[0]


class HeadCamera:
    """Offscreen segmentation + depth of one camera, in a single render pass.

    Uses MuJoCo's segmentation rendering (``mjRND_SEGMENT`` with ``mjRND_IDCOLOR``: each geom
    is drawn in a flat colour encoding its scene index) and reads the depth buffer of the same
    pass; depth is converted to metric distance along the view axis with the model's clip planes,
    and every pixel is back-projected through the OpenGL camera's frustum (``MjvGLCamera``).

    Args:
        model: The compiled model.
        data: Its data (read only: kinematics must be current).
        camera: Camera name.
        width: Image width (pixels).
        height: Image height (pixels).
        hfov_deg: Horizontal field of view; the vertical one follows from the aspect ratio.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, camera: str, width: int,
                 height: int, hfov_deg: float = HEAD_HFOV_DEG) -> None:
        import mujoco

        self.model, self.data = model, data
        self.width, self.height = int(width), int(height)
        self.cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self.cam_id < 0:
            raise KeyError(f"no camera {camera!r} in the model")
        self.fovy = math.degrees(2 * math.atan(math.tan(math.radians(hfov_deg) / 2)
                                               * height / width))
        self._gl = mujoco.GLContext(self.width, self.height)
        _LIVE.add(id(self))
        _EVER[0] = True
        self._gl.make_current()
        self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._scene = mujoco.MjvScene(model, maxgeom=max(100, 2 * model.ngeom))
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = self.cam_id
        self._opt = mujoco.MjvOption()
        self._opt.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = 0
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        self._rgb = np.empty((self.height, self.width, 3), np.uint8)
        self._depth = np.empty((self.height, self.width), np.float32)
        ext = model.stat.extent
        self._near, self._far = model.vis.map.znear * ext, model.vis.map.zfar * ext

    def capture(self) -> tuple[np.ndarray, np.ndarray]:
        """Renders one frame: (geom id per pixel (h, w), world points (h, w, 3), NaN = none).

        Brings the kinematics and camera poses up to date first (``mj_kinematics``,
        ``mj_camlight``), so the frame shows the current state.
        """
        import mujoco

        m = self.model
        mujoco.mj_kinematics(m, self.data)
        mujoco.mj_camlight(m, self.data)
        saved = float(m.cam_fovy[self.cam_id])
        m.cam_fovy[self.cam_id] = self.fovy
        try:
            self._gl.make_current()
            mujoco.mjv_updateScene(m, self.data, self._opt, None, self._cam,
                                   mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        finally:
            m.cam_fovy[self.cam_id] = saved
        flags = self._scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = 1
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 1
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        mujoco.mjr_render(self._rect, self._scene, self._con)
        mujoco.mjr_readPixels(self._rgb, self._depth, self._rect, self._con)
        rgb = np.flipud(self._rgb).astype(np.int64)
        seg = rgb[..., 0] + (rgb[..., 1] << 8) + (rgb[..., 2] << 16)  # 0 = background
        n = self._scene.ngeom
        lut = np.full(n + 1, -1, dtype=np.int64)
        for g in self._scene.geoms[:n]:
            if g.segid >= 0 and g.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                lut[g.segid + 1] = g.objid
        geom = lut[np.minimum(seg, n)]
        z = np.flipud(self._depth).astype(np.float64)
        near, far = self._near, self._far
        dist = 2.0 * far * near / ((far + near) - (2.0 * z - 1.0) * (far - near))
        glc = self._scene.camera[0]
        top, bottom = glc.frustum_top, glc.frustum_bottom
        half_w = 0.5 * (top - bottom) * self.width / self.height
        u = (np.arange(self.width) + 0.5) / self.width
        v = (np.arange(self.height) + 0.5) / self.height
        xs = glc.frustum_center + (2.0 * u - 1.0) * half_w
        ys = top - v * (top - bottom)
        fwd = np.asarray(glc.forward, dtype=float)
        up = np.asarray(glc.up, dtype=float)
        right = np.cross(fwd, up)
        near_plane = glc.frustum_near
        rays = (xs[None, :, None] * right + ys[:, None, None] * up) / near_plane + fwd
        points = np.asarray(glc.pos, dtype=float) + rays * dist[..., None]
        points[geom < 0] = np.nan
        return geom, points

    def close(self) -> None:
        """Frees the GL context (idempotent)."""
        if self._gl is not None:
            self._con.free()
            self._gl.free()
            self._gl = None
            _LIVE.discard(id(self))
