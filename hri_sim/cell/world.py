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
IK_SETTLED = 1e-7
"""`World.worker_arm_ik` stops once an iteration moves no joint of her arm by this much (rad):
the target is out of her reach (or her joint ranges) and the solution has settled where it
stays (measured on 780 solves of paper_bl30: within 1e-6 rad of what 150 iterations reach,
the remaining error within 1e-7 m, with a seventh of the iterations)."""
PARK_Z = -20.0
"""Height (m) at which absent people are parked: out of every ray's and camera's reach."""
COMMAND_PERIOD = 0.1
"""Longest batch of physics steps (s) between two updates of the robot's command layer: the
robot's controllers run at least at 10 Hz however `World.step` is called."""


def _lapack_solve() -> Any:
    """numpy's own LAPACK kernel behind ``np.linalg.solve`` for one right-hand side (the same
    arithmetic, without the wrapper's checks: ~10 us a call), else ``np.linalg.solve``. Only
    for systems known to be regular (`_WorkerArm.solve`'s damped one is positive definite)."""
    try:
        from numpy.linalg import _umath_linalg  # type: ignore[attr-defined]

        kernel = _umath_linalg.solve1
    except (ImportError, AttributeError):  # pragma: no cover - another numpy layout
        return np.linalg.solve

    def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return kernel(a, b, signature="dd->d")

    return solve


_solve = _lapack_solve()


def _yaw_quat(yaw: float) -> np.ndarray:
    return np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


class _WorkerArm:
    """The worker alone, for the inverse kinematics of her arm (`World.worker_arm_ik`).

    A scratch model of her figure on its mocap frame, compiled once from the same part
    (assets/cell/worker.xml) and given the cell's own numbers for every body, joint and site
    (so its kinematics are the cell's, to the bit): forward kinematics and the grip site's
    Jacobian then cost a dozen bodies instead of the whole cell. Nothing in the simulation is
    read or written but through `solve`'s arguments.

    Args:
        model: The cell's compiled model.
        worker: Her namespace in it (``layout.worker``).
        arm_range: Joint ranges of `WORKER_ARM` (rad), one row each.
    """

    _BODY = ("body_pos", "body_quat", "body_ipos", "body_iquat", "body_mass", "body_inertia",
             "body_sameframe", "body_simple")
    _JOINT = ("jnt_pos", "jnt_axis")
    _SITE = ("site_pos", "site_quat", "site_sameframe")
    _FLAGS = ("jnt_type", "jnt_bodyid", "body_parentid", "site_bodyid")

    def __init__(self, model: mujoco.MjModel, worker: str, arm_range: np.ndarray) -> None:
        from dm_control import mjcf

        from hri_sim.cell.scene import _load_part

        root = mjcf.RootElement(model=f"{worker}_arm")
        frame = root.attach(_load_part("worker.xml", worker))
        frame.mocap = "true"
        m = mujoco.MjModel.from_xml_string(root.to_xml_string())

        def ids(kind: mujoco.mjtObj, n: int) -> tuple[list[int], list[int]]:
            names = [mujoco.mj_id2name(m, kind, i) for i in range(n)]
            full = [mujoco.mj_name2id(model, kind, name) for name in names]
            if min(full) < 0:
                raise RuntimeError(f"the worker's scratch model names {names} unknown to the cell")
            return list(range(n)), full

        bodies = ids(mujoco.mjtObj.mjOBJ_BODY, m.nbody)
        bodies = (bodies[0][1:], bodies[1][1:])  # the world is the world
        joints = ids(mujoco.mjtObj.mjOBJ_JOINT, m.njnt)
        sites = ids(mujoco.mjtObj.mjOBJ_SITE, m.nsite)
        for names, (mine, full) in ((self._BODY, bodies), (self._JOINT, joints),
                                    (self._SITE, sites)):
            for name in names:
                getattr(m, name)[mine] = getattr(model, name)[full]
        qadr_m, qadr_f = m.jnt_qposadr[joints[0]], model.jnt_qposadr[joints[1]]
        m.qpos0[qadr_m] = model.qpos0[qadr_f]
        if m.nq != m.njnt or m.nv != m.njnt:
            raise RuntimeError("the worker's joints are not all hinges and slides")
        parent_full = {f: p for p, f in zip(*bodies, strict=True)}  # cell id -> mine
        for name in self._FLAGS:
            mine, full = (sites if name.startswith("site") else joints if name.startswith("jnt")
                          else bodies)
            a, b = getattr(m, name)[mine], getattr(model, name)[full]
            if name in ("body_parentid", "jnt_bodyid", "site_bodyid"):
                b = np.array([parent_full.get(int(f), 0) for f in b])
            if not np.array_equal(a, b):
                raise RuntimeError(f"the worker's scratch model differs from the cell's: {name}")
        self.model, self.data = m, mujoco.MjData(m)
        self._full_qadr = np.asarray(qadr_f, dtype=int)
        self._qadr_of = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j).split("/", 1)[1]:
                         int(m.jnt_qposadr[j]) for j in range(m.njnt)}
        self._mine_qadr = np.asarray(qadr_m, dtype=int)
        arm_q = [self._qadr_of[j] for j in WORKER_ARM]
        arm_v = [int(m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{worker}/{j}")])
                 for j in WORKER_ARM]
        n = len(WORKER_ARM)
        if arm_q != list(range(arm_q[0], arm_q[0] + n)) or arm_v != list(range(arm_v[0],
                                                                               arm_v[0] + n)):
            raise RuntimeError(f"the worker's arm joints {WORKER_ARM} are not consecutive")
        self._arm_q = slice(arm_q[0], arm_q[0] + n)  # qpos (a view: the solver's state)
        self._arm_cols = slice(arm_v[0], arm_v[0] + n)  # Jacobian columns
        self._lo, self._hi = (np.array(arm_range[:, k], dtype=float) for k in (0, 1))
        self._damping = 1e-4 * np.eye(n)
        self._jacp, self._jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        self._site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{worker}/grip_site")
        self._body = int(m.site_bodyid[self._site])
        self._mocap = int(m.body_mocapid[bodies[0][0]])

    def solve(self, target: np.ndarray | Sequence[float], point: Sequence[float],
              pinch: Sequence[float], joints: Mapping[str, float], qpos: np.ndarray,
              frame: tuple[float, float], quat: np.ndarray) -> tuple[dict[str, float], float]:
        """`World.worker_arm_ik` on the scratch model: her joints start at the cell's `qpos`
        (full-model vector), then `joints` (names of hers; others ignored); her frame at
        `frame` (x, y; z = 0) turned by `quat` (wxyz)."""
        m, d = self.model, self.data
        d.qpos[self._mine_qadr] = qpos[self._full_qadr]
        d.mocap_pos[self._mocap] = (frame[0], frame[1], 0.0)
        d.mocap_quat[self._mocap] = quat
        for j, v in joints.items():
            a = self._qadr_of.get(j)
            if a is not None:
                d.qpos[a] = v
        # Damped least squares, the same arithmetic as numpy's cross/vstack/norm/clip on the
        # 6 x 6 system, written out on floats and views (numpy's wrappers cost ~10x the math).
        wx0, wx1, wx2 = (-float(v) for v in point)  # the hand's local +x points to the wrist
        w0, w1, w2 = wz = tuple(float(v) for v in pinch)
        wz_neg = (-w0, -w1, -w2)
        g0, g1, g2 = (float(v) for v in np.asarray(target, dtype=float))
        xm, sp = d.xmat[self._body], d.site_xpos[self._site]
        arm, jacp, jacr = d.qpos[self._arm_q], self._jacp, self._jacr
        cols = self._arm_cols
        jac = np.empty((6, 6), order="F")  # as numpy's column pick + vstack made it
        err, moved = math.inf, math.inf
        for _ in range(150):
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            r = xm.tolist()
            x0, x1, x2, z0, z1, z2 = r[0], r[3], r[6], r[2], r[5], r[8]
            p0, p1, p2 = wz if z0 * w0 + z1 * w1 + z2 * w2 >= 0 else wz_neg
            s0, s1, s2 = sp.tolist()
            ep = (g0 - s0, g1 - s1, g2 - s2)
            er = (0.5 * ((x1 * wx2 - x2 * wx1) + (z1 * p2 - z2 * p1)),
                  0.5 * ((x2 * wx0 - x0 * wx2) + (z2 * p0 - z0 * p2)),
                  0.5 * ((x0 * wx1 - x1 * wx0) + (z0 * p1 - z1 * p0)))
            e_pos, e_rot = np.array(ep), np.array(er)
            err = math.sqrt(e_pos.dot(e_pos)) + 0.05 * math.sqrt(e_rot.dot(e_rot))
            if err < 0.002 or moved < IK_SETTLED:
                break
            mujoco.mj_jacSite(m, d, jacp, jacr, self._site)
            jac[:3] = jacp[:, cols]
            np.multiply(jacr[:, cols], 0.15, out=jac[3:])
            e = np.array((*ep, 0.15 * er[0], 0.15 * er[1], 0.15 * er[2]))  # (e_pos, 0.15 e_rot)
            dq = jac.T @ _solve(jac @ jac.T + self._damping, e)
            dq *= min(1.0, 0.2 / max(1e-9, float(np.abs(dq).max())))
            q = arm + dq
            np.maximum(q, self._lo, out=q)
            np.minimum(q, self._hi, out=q)
            moved = float(np.abs(q - arm).max())
            arm[:] = q
        return dict(zip(WORKER_ARM, arm.tolist(), strict=True)), err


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
        r, h = self._robot_geoms, self._human_geoms
        # pair[g1, g2]: one of the two geoms is the robot's, the other a person's
        self._robot_person_pair = (r[:, None] & h[None, :]) | (h[:, None] & r[None, :])
        wp = f"{self.layout.worker}/"
        self._worker_qpos = {j: int(self.model.jnt_qposadr[robot_mod._id(self.model, "joint",
                                                                          wp + j)])
                             for j in (*WORKER_SEATED, "pad_a", "pad_b")}
        self._worker_dof = [int(self.model.jnt_dofadr[robot_mod._id(self.model, "joint", wp + j)])
                            for j in WORKER_ARM]
        self._worker_range = np.array([self.model.jnt_range[robot_mod._id(
            self.model, "joint", wp + j)] for j in WORKER_ARM])
        self._pad_of = {self.index.worker_pads[0]: "a", self.index.worker_pads[1]: "b"}
        self._arm = _WorkerArm(self.model, self.layout.worker, self._worker_range)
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
        return bool(self._robot_person_pair[g[:, 0], g[:, 1]].any())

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
        return self._hand_touches()[1]

    def worker_pads_touch(self, item: str | None = None) -> bool:
        """Whether one of her pads touches `item` (any item when None)."""
        touches = self._pad_touches()
        return bool(touches) if item is None else item in touches

    def worker_holds(self, item: str) -> bool:
        """Whether she pinches `item`: both pads touch it, near her grip site (no weld)."""
        self._item_geoms(item)
        return self._worker_pinches(item, self._pad_touches())

    def _worker_pinches(self, item: str, touches: Mapping[str, set[str]],
                        grip: np.ndarray | None = None) -> bool:
        """`worker_holds` given her pads' contacts and her grip site's position (None: now,
        looked up only once both pads touch)."""
        if {"a", "b"} - touches.get(item, set()):
            return False
        if grip is None:
            grip = self.worker_grip_position()
        d = np.linalg.norm(self.item_position(item) - grip)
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
        At most 150 iterations; it stops when the error is below 2 mm or the solution has
        settled (`IK_SETTLED`). Runs on a scratch model of her alone (`_WorkerArm`).

        Returns:
            (joint angles of `WORKER_ARM`, remaining error: position error in m plus 0.05 m
            per radian of orientation error).
        """
        x, y, _ = self._person_pose.get(self.layout.worker, (*self.layout.worker_xy, 0.0))
        if frame is not None:
            x, y = float(frame[0]), float(frame[1])
        mocap = self._mocap(self.layout.worker)
        arm_seed = {j: v for j, v in (seed or {}).items() if j in WORKER_ARM}
        return self._arm.solve(target, point, pinch, {**posture, **arm_seed}, self.data.qpos,
                               (x, y), self.data.mocap_quat[mocap])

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
