"""The MuJoCo work cell: the compiled model of robot, cell, people and items, and its queries.

The cell's MJCF is composed in `hri_sim.cell.scene`; the items (friction grasps, where each
item is) live in `hri_sim.cell.items` (`ItemsMixin`, part of `World`); the geometry description
for the recorder in `hri_sim.cell.geometry` (its names are re-exported here).
"""

from __future__ import annotations

import ctypes.util
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

# Headless by default: EGL renders offscreen on CPU (Mesa) without a display, when libEGL is
# installed. Must be set before mujoco is imported anywhere in the process (scene, items and
# geometry are imported below, after it); an explicit MUJOCO_GL from the user wins.
if "MUJOCO_GL" not in os.environ and ctypes.util.find_library("EGL"):
    os.environ["MUJOCO_GL"] = "egl"

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from hri_sim.cell import robot as robot_mod  # noqa: E402
from hri_sim.cell.clerk import SATCHEL_CAPACITY  # noqa: E402
from hri_sim.cell.geometry import (  # noqa: E402, F401  (re-exported for the recorder)
    BodyInfo,
    GeomShape,
    model_bodies,
    model_description,
    model_geometry,
    model_name,
    moving_bodies,
    root_body,
)
from hri_sim.cell.items import GRASP_RADIUS, ItemsMixin  # noqa: E402, F401
from hri_sim.cell.layout import CellLayout  # noqa: E402
from hri_sim.cell.scene import CELL_ASSETS, CellIndex, build_cell  # noqa: E402, F401

WORKER_SEATED = {"rise": 0.0, "hip_left": math.pi / 2, "hip_right": math.pi / 2,
                 "knee_left": -math.pi / 2, "knee_right": -math.pi / 2, "waist": 0.0,
                 "shoulder_in": 0.0, "shoulder": 0.0, "elbow": 0.0, "wrist": 0.0, "twist": 0.0,
                 "pad_a": 0.07, "pad_b": 0.07}
"""The worker's joint targets seated at her desk, arm held out at the hand-over point, pads
relaxed (4 cm apart)."""
WORKER_ARM = ("waist", "shoulder_in", "shoulder", "elbow", "wrist", "twist")
"""The worker's joints that place her hand (solved by `World.worker_arm_ik`)."""
PAD_CLOSED = 0.11
"""Pad servo target (m of travel) when pinching: past any item, so the force cap decides."""
WORKER_GRIP_RADIUS = 0.06
"""An item pinched by her pads has its nearest point within this distance (m) of her grip
site (the point between the pads)."""
PARK_Z = -20.0
"""Height (m) at which absent people are parked: out of every ray's and camera's reach."""
COMMAND_PERIOD = 0.1
"""Longest batch of physics steps (s) between two updates of the robot's command layer: the
robot's controllers run at least at 10 Hz however `World.step` is called."""


def _yaw_quat(yaw: float) -> np.ndarray:
    return np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


class World(ItemsMixin):
    """The compiled work cell and the only gateway (with `robot.Robot`) to its MuJoCo arrays.

    `step` calls `mujoco.mj_step` on the compiled model; everything else is a named query or
    command in SI units. Teleports (`set_item_pose`, `place_item_*`) are set-up and
    bookkeeping helpers, not physics.

    Args:
        layout: The cell's layout (default: the paper's N = 3 cell).
        timestep: Physics time step (s); default 0.002.

    Attributes:
        model: The cell's ``mujoco.MjModel``; outside tools (observers) may read it, never write.
        data: The cell's ``mujoco.MjData``; the same read-only contract.
        robot: The HSR (:class:`hri_sim.cell.robot.Robot`): its pose, sensors and commands.
        layout: The cell's :class:`CellLayout`.
    """

    def __init__(self, layout: CellLayout | None = None, *, timestep: float | None = None) -> None:
        from dm_control import mjcf

        self.layout = layout or CellLayout.paper()
        self.mjcf_model = build_cell(self.layout)
        if timestep is not None:
            if not timestep > 0:
                raise ValueError(f"timestep must be positive, got {timestep}")
            self.mjcf_model.option.timestep = timestep
        self.physics = mjcf.Physics.from_mjcf_model(self.mjcf_model)
        self.model: mujoco.MjModel = self.physics.model.ptr
        self.data: mujoco.MjData = self.physics.data.ptr
        self.robot = robot_mod.Robot(self.model, self.data)
        self.index = CellIndex.from_model(self.model, self.layout)
        self._fingers = {robot_mod._id(self.model, "geom", f"{robot_mod.PREFIX}/{g}"): k
                         for g, k in (("hand_l_finger", "l"), ("hand_r_finger", "r"),
                                      ("palm_collision", "palm"))}
        self._geom_item = {g: item for item, geoms in self.index.item_geoms.items()
                           for g in geoms}
        self._held: str | None = None
        self._resetting = True
        self.teleports = 0
        """Item pose writes since the last `reset` (0 in an honest episode)."""
        self.teleport_log: list[tuple[float, str]] = []
        self._person_pose: dict[str, tuple[float, float, float]] = {}
        self._present: dict[str, bool] = {}
        names = [self.model.geom(g).name or "" for g in range(self.model.ngeom)]
        humans = tuple(f"{p}/" for p in (*(self.layout.people or ()), self.layout.worker))
        self._robot_geoms = np.array([n.startswith(f"{robot_mod.PREFIX}/") for n in names])
        self._actuator = {self.model.actuator(a).name: a for a in range(self.model.nu)}
        hand = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"{self.layout.worker}/hand")
        self._worker_hand_body = int(hand) if hand >= 0 else self.index.person_body[
            self.layout.worker]
        self._human_geoms = np.array([n.startswith(humans) for n in names])
        wp = f"{self.layout.worker}/"
        self._worker_qpos = {j: int(self.model.jnt_qposadr[robot_mod._id(self.model, "joint",
                                                                          wp + j)])
                             for j in (*WORKER_SEATED, "pad_a", "pad_b")}
        self._worker_dof = [int(self.model.jnt_dofadr[robot_mod._id(self.model, "joint", wp + j)])
                            for j in WORKER_ARM]
        self._worker_range = np.array([self.model.jnt_range[robot_mod._id(
            self.model, "joint", wp + j)] for j in WORKER_ARM])
        self._pad_of = {self.index.worker_pads[0]: "a", self.index.worker_pads[1]: "b"}
        self._ik_data = mujoco.MjData(self.model)
        self.reset()
        self._add_home_key()

    # ---- set-up -------------------------------------------------------------------------------
    def reset(self) -> None:
        """Resets to the start of an episode.

        The robot is in its home pose at station 0 facing the workstation (+x); people wait
        off the corridor; the worker sits at the desk, her hands empty; the work items lie on
        her desk (`desk_slot_position`: work she has to offer when the robot first comes for
        it); the first deliverables are in the robot's tray, further ones on the Inventory's
        stock shelf.
        """
        m, d = self.model, self.data
        self._resetting = True
        self.teleports = 0
        self.teleport_log: list[tuple[float, str]] = []
        mujoco.mj_resetData(m, d)
        self._held = None
        d.eq_active[:] = m.eq_active0
        for eq in self.index.weld.values():
            d.eq_active[eq] = 0
        self.robot.set_joint_positions(robot_mod.home_pose())
        self.robot.set_base_pose(*self.layout.station_xy(0), 0.0)
        for name in self.layout.people or ():
            self.set_person_pose(name, *self.layout.home_park_xy(name), math.pi / 2)
            self.set_person_present(name, True)
        self.set_person_pose(self.layout.worker, *self.layout.worker_xy, 0.0)
        self.set_person_present(self.layout.worker, True)
        self.set_worker_joint_targets(WORKER_SEATED)
        mujoco.mj_forward(m, d)
        for k, name in enumerate(self.layout.work_items):
            self.place_item_on_desk(name, slot=k)
        for k, name in enumerate(self.layout.deliverables):
            if k < SATCHEL_CAPACITY:
                self.place_item_in_tray(name)
            else:  # the rest wait on the Inventory's stock shelf
                self.place_item_on_stock(name, slot=k - SATCHEL_CAPACITY)
        mujoco.mj_forward(m, d)
        self.robot.sync_commands()
        self._resetting = False

    def _add_home_key(self) -> None:
        self.mjcf_model.keyframe.add(
            "key", name="home", time=0.0, qpos=self.data.qpos.copy(), ctrl=self.data.ctrl.copy(),
            mpos=self.data.mocap_pos.reshape(-1).copy(),
            mquat=self.data.mocap_quat.reshape(-1).copy())

    def to_xml(self) -> str:
        """Returns the composed MJCF (self-contained: no external files), with a home key."""
        return self.mjcf_model.to_xml_string()

    # ---- time ---------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time (s)."""
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        """Physics time step (s)."""
        return float(self.model.opt.timestep)

    def step(self, n: int = 1) -> None:
        """Advances the physics by `n` bare `mujoco.mj_step` calls.

        In batches of at most `COMMAND_PERIOD`: before each, the robot's command layer sets
        the actuator controls (velocity- and acceleration-limited,
        `robot.Robot.apply_commands`); after it, the limit statistics are updated
        (`robot.Robot.record_limits`).
        """
        dt = float(self.model.opt.timestep)
        chunk = max(1, round(COMMAND_PERIOD / dt))
        while n > 0:
            k = min(n, chunk)
            self.robot.apply_commands(k * dt)
            mujoco.mj_step(self.model, self.data, nstep=k)
            self.robot.record_limits()
            self.update_held()
            n -= k
        # Derived positions (xpos, site_xpos) follow the state now: whoever reads them next
        # (skills, the clerk, an observer) sees the same values, so observers that ask
        # kinematic queries cannot change the episode.
        mujoco.mj_kinematics(self.model, self.data)

    def forward(self) -> None:
        """Recomputes derived quantities (positions, sensors) without advancing time."""
        mujoco.mj_forward(self.model, self.data)

    def warnings(self) -> int:
        """Returns the number of MuJoCo warnings raised so far (all kinds)."""
        return int(np.sum(self.data.warning.number))

    def has_nan(self) -> bool:
        """Returns True when the state holds a NaN or infinity."""
        return not (np.all(np.isfinite(self.data.qpos)) and np.all(np.isfinite(self.data.qvel)))

    # ---- people -------------------------------------------------------------------------------
    def people(self) -> tuple[str, ...]:
        """Returns the obstacle people's names (the worker is not among them)."""
        return tuple(self.layout.people or ())

    def _mocap(self, name: str) -> int:
        try:
            return self.index.person_mocap[name]
        except KeyError:
            known = sorted(self.index.person_mocap)
            raise KeyError(f"unknown person {name!r}; known: {known}") from None

    def set_person_pose(self, name: str, x: float, y: float, yaw: float) -> None:
        """Moves a person (or the worker) kinematically to floor pose (x m, y m, yaw rad)."""
        mid = self._mocap(name)
        self._person_pose[name] = (float(x), float(y), float(yaw))
        if self._present.get(name, True):
            self.data.mocap_pos[mid] = (x, y, 0.0)
        self.data.mocap_quat[mid] = _yaw_quat(yaw)

    def set_person_present(self, name: str, present: bool) -> None:
        """Shows a person at their last pose, or parks them out of sight (absent).

        Only for tests and tools (episodes walk people away instead): nothing is moved for
        them, so an item the worker pinches goes with her hand (put it down first).
        """
        mid = self._mocap(name)
        self._present[name] = bool(present)
        x, y, _ = self._person_pose.get(name, (0.0, 0.0, 0.0))
        self.data.mocap_pos[mid] = (x, y, 0.0) if present else (x, y, PARK_Z)

    def robot_touches_people(self) -> bool:
        """Whether some robot geom is in contact with a person's or the worker's geom now."""
        n = int(self.data.ncon)
        if n == 0:
            return False
        g = self.data.contact.geom[:n]
        r, h = self._robot_geoms, self._human_geoms
        return bool(np.any((r[g[:, 0]] & h[g[:, 1]]) | (r[g[:, 1]] & h[g[:, 0]])))

    def robot_person_contact_pairs(self) -> list[tuple[str, str]]:
        """(robot geom, person geom) names of every robot-person contact now."""
        d = self.data
        r, h = self._robot_geoms, self._human_geoms
        out = []
        for c in range(int(d.ncon)):
            g1, g2 = int(d.contact.geom[c][0]), int(d.contact.geom[c][1])
            if r[g2] and h[g1]:
                g1, g2 = g2, g1
            if r[g1] and h[g2]:
                out.append((self._geom_name(g1), self._geom_name(g2)))
        return out

    def _geom_name(self, g: int) -> str:
        name = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, g)
        if name:
            return name
        body_id = int(self.model.geom_bodyid[g])
        body = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_BODY, body_id)
        return f"{body}#geom{g}"

    # ---- worker (people) ------------------------------------------------------------------------
    def set_worker_joint_targets(self, targets: Mapping[str, float]) -> None:
        """Sets the worker's own joint servos (``rise``, ``hip_left``, ..., ``elbow``, ``wrist``,
        ``twist``, ``pad_a``, ``pad_b``; rad, m)."""
        prefix = f"{self.layout.worker}/"
        for joint, value in targets.items():
            a = self._actuator.get(prefix + joint)
            if a is None:
                raise KeyError(f"the worker has no joint servo {joint!r}")
            self.data.ctrl[a] = value

    def person_present(self, name: str) -> bool:
        """Returns whether `name` is in the scene."""
        self._mocap(name)
        return self._present.get(name, True)

    def person_position(self, name: str) -> np.ndarray:
        """Returns the floor position (x, y, 0) of a person (m); z = PARK_Z when absent."""
        return self.data.mocap_pos[self._mocap(name)].copy()

    @property
    def worker_present(self) -> bool:
        """Whether the worker is at her desk (in the scene, her frame within 0.3 m of her seat)."""
        name = self.layout.worker
        if not self.person_present(name):
            return False
        x, y, _ = self.data.mocap_pos[self._mocap(name)]
        sx, sy = self.layout.worker_xy
        return bool(math.hypot(x - sx, y - sy) <= 0.3)

    def worker_hand_position(self) -> np.ndarray:
        """Returns the world position (m) of the worker's open right palm."""
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xpos[self.index.worker_hand_site].copy()

    def worker_grip_position(self) -> np.ndarray:
        """Returns the world position (m) of the point between her finger pads."""
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xpos[self.index.worker_grip_site].copy()

    def worker_joint_positions(self) -> dict[str, float]:
        """Her joint angles now (rad; m for ``rise`` and the pads)."""
        return {j: float(self.data.qpos[a]) for j, a in self._worker_qpos.items()}

    def _pad_touches(self) -> dict[str, set[str]]:
        """{item: her pads ("a", "b") touching it} now, by contact."""
        return self._touching(self._pad_of)

    def worker_pads_touch(self, item: str | None = None) -> bool:
        """Whether one of her pads touches `item` (any item when None)."""
        touches = self._pad_touches()
        return bool(touches) if item is None else item in touches

    def worker_holds(self, item: str) -> bool:
        """Whether she pinches `item`: both pads touch it, near her grip site (no weld)."""
        self._item_geoms(item)
        if {"a", "b"} - self._pad_touches().get(item, set()):
            return False
        d = np.linalg.norm(self.item_position(item) - self.worker_grip_position())
        return bool(d <= WORKER_GRIP_RADIUS + self._half_height(item))

    def worker_item(self) -> str | None:
        """The item she pinches between her pads, or None."""
        for item in self._pad_touches():
            if self.worker_holds(item):
                return item
        return None

    def worker_arm_ik(self, target: np.ndarray | Sequence[float], point: Sequence[float],
                      pinch: Sequence[float], posture: Mapping[str, float],
                      seed: Mapping[str, float] | None = None,
                      frame: Sequence[float] | None = None) -> tuple[dict[str, float], float]:
        """Her arm's joint angles that put her grip site at `target` (m, world).

        Solved on a scratch copy of the state (nothing in the simulation moves): damped least
        squares on the Jacobian of her grip site over `WORKER_ARM`, inside the joint ranges,
        with the hand pointing along `point` (unit, world; the pads beyond her fingertips) and
        the pads closing along `pinch` (either sense). Her legs and rise are `posture`, her
        floor frame `frame` (x, y; default: where she stands now), `seed` the first guess.

        Returns:
            (joint angles of `WORKER_ARM`, remaining error: position error in m plus 0.05 m
            per radian of orientation error).
        """
        m, d = self.model, self._ik_data
        d.qpos[:] = self.data.qpos
        d.mocap_pos[:] = self.data.mocap_pos
        d.mocap_quat[:] = self.data.mocap_quat
        x, y, _ = self._person_pose.get(self.layout.worker, (*self.layout.worker_xy, 0.0))
        if frame is not None:
            x, y = float(frame[0]), float(frame[1])
        d.mocap_pos[self._mocap(self.layout.worker)] = (x, y, 0.0)
        arm_seed = {j: v for j, v in (seed or {}).items() if j in WORKER_ARM}
        for j, v in {**posture, **arm_seed}.items():
            if j in self._worker_qpos:
                d.qpos[self._worker_qpos[j]] = v
        site = self.index.worker_grip_site
        body = int(m.site_bodyid[site])
        want_x = -np.asarray(point, dtype=float)  # the hand's local +x points back to the wrist
        want_z = np.asarray(pinch, dtype=float)
        goal = np.asarray(target, dtype=float)
        qadr = [self._worker_qpos[j] for j in WORKER_ARM]
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        err = math.inf
        for _ in range(150):
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            rot = d.xmat[body].reshape(3, 3)
            zc = rot[:, 2]
            z_goal = want_z if zc @ want_z >= 0 else -want_z
            e_pos = goal - d.site_xpos[site]
            e_rot = 0.5 * (np.cross(rot[:, 0], want_x) + np.cross(zc, z_goal))
            err = float(np.linalg.norm(e_pos)) + 0.05 * float(np.linalg.norm(e_rot))
            if err < 0.002:
                break
            mujoco.mj_jacSite(m, d, jacp, jacr, site)
            jac = np.vstack([jacp[:, self._worker_dof], 0.15 * jacr[:, self._worker_dof]])
            e = np.concatenate([e_pos, 0.15 * e_rot])
            dq = jac.T @ np.linalg.solve(jac @ jac.T + 1e-4 * np.eye(6), e)
            dq *= min(1.0, 0.2 / max(1e-9, float(np.max(np.abs(dq)))))
            q = d.qpos[qadr] + dq
            d.qpos[qadr] = np.clip(q, self._worker_range[:, 0], self._worker_range[:, 1])
        return {j: float(d.qpos[a]) for j, a in zip(WORKER_ARM, qadr, strict=True)}, err

    # ---- layout and recorder ------------------------------------------------------------------
    def station_xy(self, j: int) -> tuple[float, float]:
        """Returns the floor position (x, y) of station j (m)."""
        return self.layout.station_xy(j)

    def body_poses(self) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
        """Returns (body names, world positions (n, 3), quaternions wxyz (n, 4)), world excluded."""
        return (self.index.body_names, self.data.xpos[1:].copy(), self.data.xquat[1:].copy())

    def geoms(self) -> tuple[GeomShape, ...]:
        """Static description of every visible geom (groups 0-2), for the recorder."""
        return tuple(model_geometry(self.model))

    def bodies(self) -> tuple[BodyInfo, ...]:
        """Every body (world included) with its root body and whether it moves, for the recorder."""
        return model_bodies(self.model)

    def describe(self) -> dict[str, Any]:
        """The model's joints, actuators, sensors, cameras, laser and sizes (``hri-sim model``)."""
        d = model_description(self.model)
        sizes = {k: d.pop(k) for k in ("nq", "nv", "nu", "nbody", "ngeom", "timestep")}
        d["laser"] = {"beams": int(self.robot.laser_angles().size), "method": "mj_multiRay"}
        return d | sizes

    def close(self) -> None:
        """Frees renderers."""
        self.robot.close()
