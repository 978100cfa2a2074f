"""The items of the cell as the World sees them: friction grasps, where each item is, set-up.

`ItemsMixin` is part of `hri_sim.cell.world.World` (it uses the world's model, data, index,
robot and layout). The robot's gripper holds an item by contact and friction only; the
satchel by contact; the worker between the two finger pads of her right hand (contact and
friction, `World.worker_holds`). No weld holds any item. Every item pose write after reset is
counted (`teleports`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import mujoco
import numpy as np

from hri_sim.cell import robot as robot_mod
from hri_sim.cell.layout import COUNTER_TOP_Z, DESK_TOP_Z
from hri_sim.cell.scene import WELD_KINDS as _WELD_KINDS

if TYPE_CHECKING:  # pragma: no cover
    from hri_sim.cell.layout import CellLayout
    from hri_sim.cell.scene import CellIndex

GRASP_RADIUS = 0.06
"""An item held by the fingers has its centre within this distance (m) of the grasp site."""
_TRAY_SLOT_DX = 0.04  # m between deliverables standing side by side in the satchel
DESK_SLOTS = ((-0.1, -0.35), (-0.2, -0.35), (-0.1, 0.03), (-0.2, 0.03), (0.0, -0.25),
              (0.0, 0.03))
"""Where the worker stands items on her desk (m, desk frame: +x toward her, y along the desk):
within her standing reach, either side of the line along which the robot reaches for the work
she holds out."""


@dataclass(frozen=True)
class _ClerkIndex:
    """Ids of the Inventory clerk's parts (assets/cell/clerk.xml, namespace ``clerk/``)."""

    frame_body: int
    qpos: dict[str, int]
    actuator: dict[str, int]
    pads: dict[int, str]
    grip_site: int
    stock_site: int
    stock_top: int

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> _ClerkIndex:
        joints = ("x", "y", "z", "yaw", "pad_a", "pad_b")
        rid = robot_mod._id
        return cls(
            frame_body=int(model.body_parentid[rid(model, "body", "clerk/carriage_x")]),
            qpos={j: int(model.jnt_qposadr[rid(model, "joint", f"clerk/{j}")]) for j in joints},
            actuator={j: rid(model, "actuator", f"clerk/{j}") for j in joints[:5]},
            pads={rid(model, "geom", "clerk/pad_a"): "a", rid(model, "geom", "clerk/pad_b"): "b"},
            grip_site=rid(model, "site", "clerk/grip_site"),
            stock_site=rid(model, "site", "clerk/stock_site"),
            stock_top=rid(model, "geom", "clerk/stock_top"),
        )


class _Frame(NamedTuple):
    """A body's or geom's pose as floats: position (3), rotation (9, row-major), half sizes."""

    pos: list[float]
    rot: list[float]
    half: list[float]

    def local(self, p: list[float]) -> tuple[float, float, float]:
        """World point `p` in this frame (rotation transposed times the offset)."""
        (ox, oy, oz), r = self.pos, self.rot
        dx, dy, dz = p[0] - ox, p[1] - oy, p[2] - oz
        return (r[0] * dx + r[3] * dy + r[6] * dz, r[1] * dx + r[4] * dy + r[7] * dz,
                r[2] * dx + r[5] * dy + r[8] * dz)


class _PlaceContext(NamedTuple):
    """What `ItemsMixin.item_place` judges every item against (`_place_context`)."""

    held: str | None
    pads: dict[str, set[str]]
    clerk_pads: dict[str, set[str]]
    tray: _Frame
    tops: tuple[tuple[_Frame, str], ...]


class ItemsMixin:
    """Grasping and items (part of `World`)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    robot: robot_mod.Robot
    index: CellIndex
    layout: CellLayout
    teleports: int
    teleport_log: list[tuple[float, str]]
    _held: str | None
    _resetting: bool
    _fingers: dict[int, str]
    _geom_item: dict[int, str]
    _item_order: list[str]
    _robot_geoms: np.ndarray

    time: Any
    worker_hand_position: Any
    worker_holds: Any
    _worker_pinches: Any
    _pad_touches: Any

    # ---- grasping (by contact and friction: no weld on the robot's side) ---------------------
    def _touching(self, parts: Mapping[int, str]) -> dict[str, set[str]]:
        """{item: names of the `parts` (geom id -> name) touching it} now, by contact.

        One vectorized pass over the contacts (items and parts looked up in per-geom tables);
        items appear in the order of their first contact, as a loop over the contacts finds
        them."""
        d = self.data
        n = int(d.ncon)
        if n == 0:
            return {}
        role, part_names = self._contact_roles(parts)
        r = role[d.contact.geom[:n]]  # (n, 2): part k -> k + 1, item k -> -(k + 1), else 0
        hits = (r[:, 0] * r[:, 1] < 0).nonzero()[0]
        if hits.size == 0:
            return {}
        items = self._item_order
        out: dict[str, set[str]] = {}
        for a, b in r[hits].tolist():
            part, item = (a, b) if a > 0 else (b, a)
            out.setdefault(items[-item - 1], set()).add(part_names[part - 1])
        return out

    def _contact_roles(self, parts: Mapping[int, str]) -> tuple[np.ndarray, list[str]]:
        """Per-geom table of `parts` and items for `_touching` (built once per parts map)."""
        cache = self.__dict__.setdefault("_roles_cache", {})
        hit = cache.get(id(parts))
        if hit is not None and hit[0] is parts and hit[1] == parts:
            return hit[2], hit[3]
        if "_item_order" not in self.__dict__:
            self.__dict__["_item_order"] = sorted(set(self._geom_item.values()))
        order = {item: k for k, item in enumerate(self._item_order)}
        role = np.zeros(self.model.ngeom, dtype=np.int64)
        for g, item in self._geom_item.items():
            role[g] = -(order[item] + 1)
        names = list(parts.values())
        for k, g in enumerate(parts):
            if role[g] < 0:
                raise ValueError(f"geom {g} is both an item's and a part ({parts[g]!r})")
            role[g] = k + 1
        cache[id(parts)] = (parts, dict(parts), role, names)
        return role, names

    def _hand_touches(self) -> tuple[dict[str, set[str]], dict[str, set[str]],
                                     dict[str, set[str]]]:
        """`_touching` of the robot's fingers, her pads and the clerk's pads now, in one pass
        over the contacts, remembered for the geom pairs in contact (all three depend on them
        alone). Each map is what `_touching` gives for its parts (the same items, names and
        order). The maps are shared between callers until the contacts change: read only."""
        d = self.data
        n = int(d.ncon)
        if n == 0:
            return {}, {}, {}
        geom = d.contact.geom[:n]
        key = geom.tobytes()
        memo = self.__dict__.get("_hand_touch_memo")
        if memo is not None and memo[0] == key:
            return memo[1]
        role, parts = self._hand_roles()
        r = role[geom]  # (n, 2): part k -> k + 1, item k -> -(k + 1), else 0
        hits = (r[:, 0] * r[:, 1] < 0).nonzero()[0]
        out: tuple[dict[str, set[str]], ...] = ({}, {}, {})
        if hits.size:
            items = self._item_order
            for a, b in r[hits].tolist():
                part, item = (a, b) if a > 0 else (b, a)
                which, name = parts[part - 1]
                out[which].setdefault(items[-item - 1], set()).add(name)
        touches = (out[0], out[1], out[2])
        self.__dict__["_hand_touch_memo"] = (key, touches)
        return touches

    def _hand_roles(self) -> tuple[np.ndarray, list[tuple[int, str]]]:
        """Per-geom table for `_hand_touches`: items as in `_contact_roles`, the parts of the
        fingers (0), her pads (1) and the clerk's pads (2) numbered one after the other."""
        cached = self.__dict__.get("_hand_roles_cache")
        if cached is not None:
            return cached
        maps = (self._fingers, self._pad_of, self._clerk.pads)  # type: ignore[attr-defined]
        role, _ = self._contact_roles({})
        role = role.copy()
        parts: list[tuple[int, str]] = []
        for which, m in enumerate(maps):
            for g, name in m.items():
                if role[g] != 0:
                    raise ValueError(f"geom {g} ({name!r}) is an item's or another hand's part")
                parts.append((which, name))
                role[g] = len(parts)
        self.__dict__["_hand_roles_cache"] = (role, parts)
        return role, parts

    def _finger_touches(self) -> dict[str, set[str]]:
        """{item: names of the robot's hand geoms ("l", "r", "palm") touching it} now."""
        return self._hand_touches()[0]

    def gripper_holds(self, item: str) -> bool:
        """Whether both fingers touch `item` and it lies between them (a friction grasp)."""
        self._item_geoms(item)
        touch = self._finger_touches().get(item, set())
        near = np.linalg.norm(self.item_position(item) - self.robot.hand_position()) <= GRASP_RADIUS
        return {"l", "r"} <= touch and bool(near)

    def gripper_squeeze(self, item: str) -> float:
        """How hard the robot's fingers pinch `item` now (N): of the two fingers' contact forces
        on it, each taken along the line from that finger to the other (a finger that only
        brushes the item, or pushes it sideways, adds nothing), the smaller one. What a person
        holding the item feels when the robot's grip takes it; 0 when a finger does not press."""
        self._item_geoms(item)
        d = self.data
        item_of = self._geom_item
        sides: dict[str, list[int]] = {}
        for g, k in self._fingers.items():
            sides.setdefault(k, []).append(g)
        if not {"l", "r"} <= sides.keys():
            return 0.0
        centre = {k: np.mean([d.geom_xpos[g] for g in sides[k]], axis=0) for k in ("l", "r")}
        axis = centre["r"] - centre["l"]
        n = float(np.linalg.norm(axis))
        if n < 1e-9:
            return 0.0
        inward = {"l": axis / n, "r": -axis / n}  # the way each finger presses to pinch
        press = {"l": 0.0, "r": 0.0}
        f6 = np.zeros(6)
        for c in range(d.ncon):
            g1, g2 = int(d.contact.geom1[c]), int(d.contact.geom2[c])
            if item_of.get(g2) == item and self._fingers.get(g1) in press:
                k, sign = self._fingers[g1], 1.0  # the force on geom2 (the item) by geom1
            elif item_of.get(g1) == item and self._fingers.get(g2) in press:
                k, sign = self._fingers[g2], -1.0  # the force on geom1 is the opposite
            else:
                continue
            mujoco.mj_contactForce(self.model, d, c, f6)
            frame = d.contact.frame[c].reshape(3, 3)
            on_item = sign * (frame.T @ f6[:3])
            press[k] += float(on_item @ inward[k])
        return max(0.0, min(press.values()))

    def holding(self) -> str | None:
        """Returns the item the gripper holds by contact, or None (a pure query).

        Held means both fingers touch it and it lies within `GRASP_RADIUS` of the grasp site;
        an item already held stays held while one finger still touches it there (contacts
        flicker by a step or two under vibration). The hysteresis advances only with physics
        (`update_held`, after each batch of steps), so observers that ask do not change it.
        """
        return self._judge_held(self._held)

    def update_held(self) -> None:
        """Advances the grasp hysteresis (the world calls it after each batch of steps)."""
        self._held = self._judge_held(self._held)

    def _judge_held(self, held: str | None) -> str | None:
        touches = self._finger_touches()
        if not touches:  # no finger touches an item: nothing is held (most of the time)
            return None
        hand = self.robot.hand_position()
        if held is not None:
            t = touches.get(held, set())
            near = np.linalg.norm(self.item_position(held) - hand) <= GRASP_RADIUS
            if t & {"l", "r"} and near:
                return held
        for item, t in touches.items():
            if {"l", "r"} <= t and np.linalg.norm(self.item_position(item) - hand) <= GRASP_RADIUS:
                return item
        return None

    def hand_touches(self, item: str) -> bool:
        """Returns True when the palm or a finger is in contact with `item`."""
        self._item_geoms(item)
        return item in self._finger_touches()

    def grasp(self, item: str) -> bool:
        """The robot's side of a grasp: True once its closed fingers hold `item` by friction.

        The skill closes the gripper (`set_gripper`); this only checks, by contact, that both
        fingers touch the item between them. When they do, whoever held it before lets go (the
        satchel's or the worker's hold is released: she feels the pull), and the item is
        carried by friction alone; it can slip. Returns False when the hand holds another item
        or the fingers do not hold this one. Whoever held it before (the worker's pads) lets
        go on her own when she feels it held (`World.gripper_holds`).
        """
        self._item_geoms(item)
        return self.holding() == item

    def release(self) -> str | None:
        """Opens the gripper; returns the name of the item it held (or None).

        The item is left to physics (on the counter it rests there by contact).
        """
        name = self.holding()
        self.robot.set_gripper(robot_mod.GRIPPER_OPEN)
        self._held = None
        return name

    # ---- items --------------------------------------------------------------------------------
    def _item_geoms(self, item: str) -> frozenset[int]:
        try:
            return self.index.item_geoms[item]
        except KeyError:
            known = sorted(self.index.item_body)
            raise KeyError(f"unknown item {item!r}; known: {known}") from None

    def items(self) -> tuple[str, ...]:
        """Returns the names of all items (work items, then deliverables)."""
        return tuple(self.index.item_body)

    def item_position(self, name: str) -> np.ndarray:
        """Returns the item's world position (m), (3,)."""
        self._item_geoms(name)
        adr = self.index.item_qpos[name]
        return self.data.qpos[adr:adr + 3].copy()

    def item_welds(self, name: str) -> tuple[str, ...]:
        """Returns which welds hold `name`: always () (no item is welded; kept for callers)."""
        return tuple(k for k in _WELD_KINDS if self.data.eq_active[self.index.weld[(k, name)]])

    def set_item_pose(self, name: str, pos: np.ndarray | tuple[float, float, float],
                      quat: np.ndarray | tuple[float, ...] = (1.0, 0.0, 0.0, 0.0)) -> None:
        """Teleports an item and stops it (no item is ever welded: `WELD_KINDS` is empty).

        Set-up only: after `reset` every call is counted in `teleports` (the episode summary's
        ``teleports``), since nothing but physics should move an item.
        """
        self._item_geoms(name)
        if not self._resetting:
            self.teleports += 1
            self.teleport_log.append((round(self.time, 6), name))
        q, v = self.index.item_qpos[name], self.index.item_dof[name]
        self.data.qpos[q:q + 3] = pos
        self.data.qpos[q + 3:q + 7] = np.asarray(quat, dtype=float) / np.linalg.norm(quat)
        self.data.qvel[v:v + 6] = 0.0
        mujoco.mj_kinematics(self.model, self.data)

    def _half_height(self, name: str) -> float:
        return float(max(self.model.geom_size[g][2] for g in self._item_geoms(name)))

    def in_satchel(self, name: str) -> bool:
        """Whether the item stands inside the robot's satchel (the walled tray), by geometry."""
        mujoco.mj_kinematics(self.model, self.data)
        return self._in_satchel(name)

    def _in_satchel(self, name: str, tray: _Frame | None = None) -> bool:
        """`in_satchel` on the positions as they are (the caller ran the kinematics); `tray`:
        the tray body's `_Frame` when the caller has it."""
        if tray is None:
            body = self.robot.index.tray_body
            tray = _Frame(self.data.xpos[body].tolist(), self.data.xmat[body].tolist(), [])
        adr = self.index.item_qpos[name]
        lx, ly, lz = tray.local(self.data.qpos[adr:adr + 3].tolist())
        return abs(lx) < 0.05 and abs(ly) < 0.12 and 0.0 < lz < 0.15

    def place_item_in_tray(self, name: str) -> None:
        """Stands an item in the robot's satchel (a teleport: set-up and restock bookkeeping)."""
        names = (*self.layout.deliverables, *self.layout.work_items)
        slot = names.index(name) if name in names else 0
        site = self.robot.index.tray_site
        mujoco.mj_kinematics(self.model, self.data)
        rot = self.data.site_xmat[site].reshape(3, 3)
        dx = (slot % 2 - 0.5) * _TRAY_SLOT_DX
        pos = self.data.site_xpos[site] + rot @ np.array(
            [dx, 0.0, self._half_height(name) + 0.001])
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, self.data.site_xmat[site])
        self.set_item_pose(name, pos, quat)

    def place_item_on_counter(self, name: str, slot: int = 0) -> None:
        """Stands an item on the inventory counter (teleport; slots step along the counter)."""
        base = self.data.site_xpos[self.index.counter_site]
        pos = (base[0], base[1] + 0.3 - 0.15 * slot, COUNTER_TOP_Z + self._half_height(name))
        self.set_item_pose(name, pos)

    def item_thin_axis(self, name: str) -> np.ndarray:
        """The world direction (unit, horizontal) of the item's thinnest horizontal side."""
        mujoco.mj_kinematics(self.model, self.data)
        g = min(self._item_geoms(name))
        rot = self.data.geom_xmat[g].reshape(3, 3)
        size = self.model.geom_size[g]
        horiz = [k for k in range(3) if abs(rot[2, k]) < 0.7]
        k = min(horiz, key=lambda k: size[k]) if horiz else 0
        ax = rot[:, k].copy()
        ax[2] = 0.0
        n = float(np.linalg.norm(ax))
        return ax / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])

    def item_top(self, name: str) -> np.ndarray:
        """The centre (m) of the item's upper face, as it stands (tilted or not)."""
        mujoco.mj_kinematics(self.model, self.data)
        g = min(self._item_geoms(name))
        rot = self.data.geom_xmat[g].reshape(3, 3)
        k = int(np.argmax(np.abs(rot[2])))
        up = rot[:, k] * (1.0 if rot[2, k] > 0 else -1.0)
        return self.data.geom_xpos[g] + up * self.model.geom_size[g][k]

    def item_extent(self, name: str) -> np.ndarray:
        """The item's half extents (m) along the world axes x, y, z (of its box, as it lies)."""
        mujoco.mj_kinematics(self.model, self.data)
        g = min(self._item_geoms(name))
        return np.abs(self.data.geom_xmat[g].reshape(3, 3)) @ self.model.geom_size[g]

    def item_speed(self, name: str) -> float:
        """The item's linear speed (m/s)."""
        v = self.index.item_dof[name]
        return float(np.linalg.norm(self.data.qvel[v:v + 3]))

    def worker_offer_position(self) -> np.ndarray:
        """Where the worker holds completed work out for the robot (the item's centre, m)."""
        from hri_sim.cell.humans import OFFER_POINT

        x, y = self.layout.desk_xy
        return np.array([x + OFFER_POINT[0], y + OFFER_POINT[1], OFFER_POINT[2]])

    def satchel_position(self) -> np.ndarray:
        """The world position (m) of the robot's satchel (its tray body)."""
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.xpos[self.robot.index.tray_body].copy()

    def desk_slot_position(self, slot: int) -> np.ndarray:
        """The point (m) on the desk top of the worker's slot `slot` (`DESK_SLOTS`)."""
        dx, dy = DESK_SLOTS[slot % len(DESK_SLOTS)]
        x, y = self.layout.desk_xy
        return np.array([x + dx, y + dy, DESK_TOP_Z])
    def place_item_on_stock(self, name: str, slot: int = 0) -> None:
        """Stands an item on the Inventory's stock shelf, long side along y (teleport: set-up;
        slots step from the shelf's counter side backwards, as the clerk fills them)."""
        from hri_sim.cell.clerk import STOCK_PITCH

        c = self.stock_position()
        hx, _ = self.stock_half_size()
        yaw = np.pi / 2 if self._item_long_axis(name) == 0 else 0.0
        pos = (c[0] + hx - 0.05 - STOCK_PITCH * slot, c[1], c[2] + self._half_height(name))
        self.set_item_pose(name, pos, (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)))

    def _item_long_axis(self, name: str) -> int:
        g = min(self._item_geoms(name))
        h = self.model.geom_size[g]
        return 0 if h[0] > h[1] else 1

    def place_item_on_desk(self, name: str, slot: int = 0) -> None:
        """Stands an item upright in the worker's desk slot `slot` (a teleport: set-up only),
        its thin side facing her (as she lays items down)."""
        pos = self.desk_slot_position(slot) + np.array([0.0, 0.0, self._half_height(name)])
        self.set_item_pose(name, pos, self._thin_along_x(name))

    def _thin_along_x(self, name: str) -> tuple[float, ...]:
        """An upright orientation with the item's thinnest horizontal side along world x."""
        g = min(self._item_geoms(name))
        sx, sy = self.model.geom_size[g][:2]
        return (1.0, 0.0, 0.0, 0.0) if sx <= sy else (math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))

    def item_on_counter(self, name: str) -> bool:
        """Returns True when `name` rests on the counter top and no weld holds it.

        Judged from geometry (the item's lowest corner within 1.5 cm of the top, inside its
        outline, and nearly still), so it also holds for an item asleep on the counter, whose
        contacts MuJoCo no longer computes.
        """
        return not self.item_welds(name) and self._rests_on(name, self.index.counter_top)

    def _rests_on(self, name: str, top: int, moving_ok: bool = False,
                  kinematics: bool = True) -> bool:
        m, d = self.model, self.data
        if kinematics:
            mujoco.mj_kinematics(m, d)
        v = self.index.item_dof[name]
        if not moving_ok and np.linalg.norm(d.qvel[v:v + 3]) > 0.05:
            return False
        return self._lies_on(name, self._top_frame(top))

    def _top_frame(self, top: int) -> _Frame:
        """A top geom's `_Frame` now (position, rotation, half sizes)."""
        d = self.data
        return _Frame(d.geom_xpos[top].tolist(), d.geom_xmat[top].tolist(),
                      self.model.geom_size[top].tolist())

    def _lies_on(self, name: str, top: _Frame, at: list[float] | None = None) -> bool:
        """The item's frame inside the top's outline and its lowest corner within [-1, 1.5] cm
        of the top's surface (positions as they are; `at`: the item body's position, when the
        caller has it)."""
        d = self.data
        lx, ly, _ = top.local(d.xpos[self.index.item_body[name]].tolist() if at is None else at)
        hx, hy, hz = top.half
        if not (abs(lx) <= hx and abs(ly) <= hy):
            return False
        xpos, xmat = d.geom_xpos, d.geom_xmat
        lowest = math.inf
        for g, (s0, s1, s2) in self._box_sizes(name):
            r = xmat[g].tolist()
            z = float(xpos[g, 2]) - (abs(r[6]) * s0 + abs(r[7]) * s1 + abs(r[8]) * s2)
            lowest = min(lowest, z)
        return -0.01 <= lowest - (top.pos[2] + hz) <= 0.015

    def _box_sizes(self, name: str) -> list[tuple[int, list[float]]]:
        """[(geom, half sizes)] of an item's geoms (looked up once)."""
        cache = self.__dict__.setdefault("_box_sizes_cache", {})
        boxes = cache.get(name)
        if boxes is None:
            boxes = [(g, self.model.geom_size[g].tolist()) for g in sorted(self._item_geoms(name))]
            cache[name] = boxes
        return boxes

    def item_place(self, name: str) -> str:
        """Where an item is now, by physics: ``gripper``, ``worker_hand``, ``clerk_hand``,
        ``satchel``, ``counter``, ``stock`` (the Inventory's shelf), ``desk``, ``floor`` or
        ``elsewhere``."""
        self._item_geoms(name)
        return self._places_now()[name]

    def item_places(self) -> dict[str, str]:
        """{item: `item_place`} for every item: each is somewhere at every instant."""
        return dict(self._places_now())

    def _places_now(self) -> dict[str, str]:
        """Every item's place, remembered for the state it was judged in.

        A place is a function of the positions (qpos, the people's mocap frames), the geom
        pairs in contact and the grasp hysteresis; while none of them changes (between two
        batches of physics steps the skills, the clerk, her hands and the monitors all ask)
        the places are not judged again.
        """
        d = self.data
        key = (d.qpos.tobytes(), d.mocap_pos.tobytes(), d.mocap_quat.tobytes(),
               d.contact.geom[:int(d.ncon)].tobytes(), self._held)
        memo = self.__dict__.get("_places_memo")
        if memo is not None and memo[0] == key:
            return memo[1]
        context = self._place_context()
        places = {name: self._place(name, context) for name in self.index.item_body}
        self.__dict__["_places_memo"] = (key, places)
        return places

    def _place_context(self) -> _PlaceContext:
        """What `item_place` asks of the whole cell, once for any number of items: the
        kinematics, the gripper's item, her pads' and the clerk's pads' contacts, the frames
        of the satchel and of the three tops."""
        d, m = self.data, self.model
        mujoco.mj_kinematics(m, d)
        tray = self.robot.index.tray_body
        tops = self.__dict__.get("_fixed_tops")
        if tops is None:
            tops = tuple((self._top_frame(top), place) for top, place in (
                (self.index.counter_top, "counter"), (self._clerk.stock_top, "stock"),
                (self.index.desk_top, "desk")))
            bodies = [int(m.geom_bodyid[top]) for top in (
                self.index.counter_top, self._clerk.stock_top, self.index.desk_top)]
            if all(int(m.body_weldid[b]) == 0 and int(m.body_mocapid[b]) < 0 for b in bodies):
                # fixed to the world: the kinematics always give them these frames
                self.__dict__["_fixed_tops"] = tops
        return _PlaceContext(self.holding(), self._pad_touches(), self._clerk_touches(),
                             _Frame(d.xpos[tray].tolist(), d.xmat[tray].tolist(), []), tops)

    def _place(self, name: str, context: _PlaceContext) -> str:
        if context.held == name:
            return "gripper"
        d = self.data
        # (a hand pinches only an item its pads touch: the site is looked up only then)
        if name in context.pads and self._worker_pinches(
                name, context.pads, d.site_xpos[self.index.worker_grip_site]):
            return "worker_hand"
        if name in context.clerk_pads and self._clerk_pinches(
                name, context.clerk_pads, d.site_xpos[self._clerk.grip_site]):
            return "clerk_hand"
        if self._in_satchel(name, context.tray):
            return "satchel"
        at = d.xpos[self.index.item_body[name]].tolist()
        for top, place in context.tops:
            if self._lies_on(name, top, at):
                return place
        adr = self.index.item_qpos[name]
        if float(d.qpos[adr + 2]) < 0.2:
            return "floor"
        return "elsewhere"

    def item_at_rest_on_stock(self, name: str) -> bool:
        """Whether `name` rests (still) on the Inventory's stock shelf."""
        return not self.item_welds(name) and self._rests_on(name, self._clerk.stock_top)

    def item_box(self, name: str) -> tuple[np.ndarray, float, float, float, float]:
        """The item's box as a hand sees it: (centre (3,), yaw of its longest horizontal axis
        in [0, pi), half length along it, half width across it, half height along the most
        vertical axis). Items are single boxes (assets/cell/*.xml)."""
        mujoco.mj_kinematics(self.model, self.data)
        g = min(self._item_geoms(name))
        rot = self.data.geom_xmat[g].reshape(3, 3)
        half = self.model.geom_size[g]
        vert = int(np.argmax(np.abs(rot[2])))
        horiz = [k for k in range(3) if k != vert]
        long_k, short_k = sorted(horiz, key=lambda k: -half[k])
        axis = rot[:, long_k]
        yaw = float(np.arctan2(axis[1], axis[0])) % np.pi
        return (self.data.geom_xpos[g].copy(), yaw, float(half[long_k]), float(half[short_k]),
                float(half[vert]))

    def item_upright(self, name: str) -> bool:
        """Whether the item stands on its base (its own z axis within 15 deg of vertical)."""
        mujoco.mj_kinematics(self.model, self.data)
        g = min(self._item_geoms(name))
        return bool(abs(self.data.geom_xmat[g].reshape(3, 3)[2, 2]) > np.cos(np.radians(15)))

    # ---- the Inventory's clerk (its own actuated joints; hri_sim.cell.clerk drives them) ------
    @property
    def _clerk(self) -> _ClerkIndex:
        idx = self.__dict__.get("_clerk_index")
        if idx is None:
            idx = _ClerkIndex.from_model(self.model)
            self.__dict__["_clerk_index"] = idx
        return idx

    def clerk_origin(self) -> np.ndarray:
        """World position (m) of the clerk's frame: hand position = origin + joint slides."""
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.xpos[self._clerk.frame_body].copy()

    def clerk_joint_positions(self) -> dict[str, float]:
        """The clerk's joints now: x, y, z (m), yaw (rad), pad_a, pad_b (m)."""
        c = self._clerk
        return {k: float(self.data.qpos[a]) for k, a in c.qpos.items()}

    def set_clerk_targets(self, targets: Mapping[str, float]) -> None:
        """Sets the clerk's joint servo targets: x, y, z (m), yaw (rad), pad_a (m; pad_b is
        linked to it and mirrors it)."""
        servos = self.__dict__.get("_clerk_servos")
        if servos is None:  # {joint: (actuator, ctrl low, ctrl high)}, looked up once
            rng = self.model.actuator_ctrlrange
            servos = {k: (a, float(rng[a][0]), float(rng[a][1]))
                      for k, a in self._clerk.actuator.items()}
            self.__dict__["_clerk_servos"] = servos
        ctrl = self.data.ctrl
        for k, v in targets.items():
            s = servos.get(k)
            if s is None:
                raise KeyError(f"the clerk has no joint servo {k!r}; known: {sorted(servos)}")
            a, lo, hi = s
            ctrl[a] = min(max(float(v), lo), hi)

    def clerk_grip_position(self) -> np.ndarray:
        """World position (m) of the clerk's grip point (between its pads)."""
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site_xpos[self._clerk.grip_site].copy()

    def _clerk_touches(self) -> dict[str, set[str]]:
        """{item: the clerk's pads touching it} now, by contact."""
        return self._hand_touches()[2]

    def clerk_holds(self, name: str) -> bool:
        """Whether both of the clerk's pads touch `name` near its grip point (a friction grip)."""
        self._item_geoms(name)
        return self._clerk_pinches(name, self._clerk_touches())

    def _clerk_pinches(self, name: str, touches: Mapping[str, set[str]],
                       grip: np.ndarray | None = None) -> bool:
        """`clerk_holds` given the clerk's pad contacts and its grip point (None: now, looked
        up only once both pads touch)."""
        if {"a", "b"} - touches.get(name, set()):
            return False
        if grip is None:
            grip = self.clerk_grip_position()
        return bool(np.linalg.norm(self.item_position(name) - grip) <= 0.2)

    def clerk_touches_robot(self) -> bool:
        """Whether one of the clerk's pads touches a robot geom now."""
        d = self.data
        pads = self._clerk.pads
        robot = self._robot_geoms
        for c in range(d.ncon):
            g1, g2 = int(d.contact.geom1[c]), int(d.contact.geom2[c])
            if (g1 in pads and robot[g2]) or (g2 in pads and robot[g1]):
                return True
        return False

    def stock_position(self) -> np.ndarray:
        """Returns the centre (m) of the stock shelf's top."""
        return self.data.site_xpos[self._clerk.stock_site].copy()

    def stock_half_size(self) -> tuple[float, float]:
        """Half size (m, x and y) of the stock shelf's top."""
        h = self.model.geom_size[self._clerk.stock_top]
        return float(h[0]), float(h[1])

    def satchel_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """The satchel's floor site: (world position (3,), rotation (3, 3))."""
        mujoco.mj_kinematics(self.model, self.data)
        site = self.robot.index.tray_site
        return self.data.site_xpos[site].copy(), self.data.site_xmat[site].reshape(3, 3).copy()

    def counter_front_x(self) -> float:
        """x (m) of the counter top's edge facing the corridor (the counter lies on -x)."""
        mujoco.mj_kinematics(self.model, self.data)
        top = self.index.counter_top
        rot = self.data.geom_xmat[top].reshape(3, 3)
        half = self.model.geom_size[top]
        return float(self.data.geom_xpos[top][0] + np.abs(rot[0]) @ half)

    def counter_drop_position(self) -> np.ndarray:
        """Returns the point (m) on the counter top where completed work is put down."""
        return self.data.site_xpos[self.index.counter_site].copy()

    def desk_drop_position(self) -> np.ndarray:
        """Returns the point (m) on the desk top (in-box) where deliverables are put down."""
        return self.data.site_xpos[self.index.desk_site].copy()
