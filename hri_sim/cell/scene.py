"""Composition of the cell's MJCF (arena, counter, desk, robot, people, items) and its index."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from hri_sim.cell import robot as robot_mod
from hri_sim.cell.layout import CellLayout

if TYPE_CHECKING:  # pragma: no cover
    from dm_control import mjcf

__all__ = ["CELL_ASSETS", "WELD_KINDS", "CellIndex", "build_cell"]

CELL_ASSETS = robot_mod.ASSETS / "cell"
WELD_KINDS: tuple[str, ...] = ()
"""Welds on items: none. The robot carries by contact (gripper friction, satchel walls) and
the worker pinches items between her finger pads (contact and friction)."""


def _load_part(file: str, name: str) -> mjcf.RootElement:
    from dm_control import mjcf

    part = mjcf.from_path(str(CELL_ASSETS / file))
    part.model = name
    return part


def build_cell(layout: CellLayout) -> mjcf.RootElement:
    """Composes the cell's MJCF with dm_control: arena, counter, desk, robot, people, items.

    Every part is attached with its own namespace (``hsrb/``, ``counter/``, ``person_1/``, ...);
    people and the worker hang from mocap frames, items from free-joint frames. The robot
    carries items by contact only: in its gripper by friction, in its satchel (a walled tray)
    standing on the tray floor; the worker between the two finger pads of her right hand. No
    weld holds any item.
    """
    root = _load_part("arena.xml", "hri_cell")
    root.option.timestep = 0.002
    root.option.integrator = "implicitfast"
    root.option.iterations = 20
    root.option.ls_iterations = 8
    root.option.cone = "pyramidal"
    # Friction grasps: MuJoCo's soft contacts let a pinched item creep out of the fingers
    # (measured: 6 cm in 20 s under its own weight); two no-slip iterations stop the creep
    # (0.4 mm in 20 s) and leave real slip (load beyond the friction cone) possible.
    root.option.noslip_iterations = 2
    # Sleeping islands: items resting on the counter or desk stop costing solver time; a
    # teleport, a touch or a weld wakes them (the robot itself never sleeps: it is actuated).
    root.option.flag.sleep = "enable"

    counter = root.attach(_load_part("counter.xml", "counter"))
    counter.pos = [*layout.counter_xy, 0.0]
    counter.euler = [0, 0, math.pi]  # counter.xml's +x points away from the corridor
    # The Inventory's clerk (issue 12): stock shelf and gantry hand beside the counter, world
    # axes (hri_sim.cell.clerk drives it; its own joints are the only thing that move items
    # between the counter, the stock and the satchel).
    clerk = root.attach(_load_part("clerk.xml", "clerk"))
    clerk.pos = [*layout.counter_xy, 0.0]
    desk = root.attach(_load_part("desk.xml", "desk"))
    desk.pos = [*layout.desk_xy, 0.0]

    hsr = robot_mod.load_mjcf()
    hsr.model = robot_mod.PREFIX
    root.attach(hsr)

    for name in layout.people or ():
        frame = root.attach(_load_part("person.xml", name))
        frame.mocap = "true"
        frame.pos = [*layout.home_park_xy(name), 0.0]
    worker_part = _load_part("worker.xml", layout.worker)
    worker = root.attach(worker_part)
    worker.mocap = "true"
    worker.pos = [*layout.worker_xy, 0.0]

    items = [(n, "work_item.xml") for n in layout.work_items]
    items += [(n, "deliverable.xml") for n in layout.deliverables]
    for k, (name, file) in enumerate(items):
        frame = root.attach(_load_part(file, name))
        frame.add("freejoint", name="free")
        frame.pos = [0.0, 3.0 + 0.3 * k, 0.1]
    return root


@dataclass(frozen=True)
class CellIndex:
    """Name -> id maps of the composed cell, looked up once after compiling.

    Attributes:
        person_mocap: {person or worker name: mocap index}.
        person_body: {person or worker name: body id of its mocap frame}.
        item_body: {item name: body id}.
        item_qpos: {item name: qpos address of its free joint (7 values)}.
        item_dof: {item name: dof address (6 values)}.
        item_geoms: {item name: geom ids}.
        weld: {(kind, item): equality id} for `WELD_KINDS` (empty: no item is welded).
        worker_hand_site: Site id of the worker's right palm.
        worker_grip_site: Site id between her finger pads (where she pinches an item).
        worker_pads: Geom ids of her two finger pads (``pad_a``, ``pad_b``).
        counter_site: Site id on the counter top where completed work goes.
        desk_site: Site id on the desk top (the in-box for deliverables).
        counter_geoms: Geom ids of the counter.
        counter_top: Geom id of the counter's top slab.
        desk_top: Geom id of the desk's top.
        body_names: Names of bodies 1..nbody-1, for the recorder.
    """

    person_mocap: dict[str, int]
    person_body: dict[str, int]
    item_body: dict[str, int]
    item_qpos: dict[str, int]
    item_dof: dict[str, int]
    item_geoms: dict[str, frozenset[int]]
    weld: dict[tuple[str, str], int]
    worker_hand_site: int
    worker_grip_site: int
    worker_pads: tuple[int, int]
    counter_site: int
    desk_site: int
    counter_geoms: frozenset[int]
    counter_top: int
    desk_top: int
    body_names: tuple[str, ...]

    @classmethod
    def from_model(cls, model: mujoco.MjModel, layout: CellLayout) -> CellIndex:
        """Looks up every cell name in `model` (compiled from `build_cell(layout)`)."""
        def body(name: str) -> int:
            return robot_mod._id(model, "body", name)

        people = (*(layout.people or ()), layout.worker)
        items = (*layout.work_items, *layout.deliverables)
        person_body = {p: body(f"{p}/") for p in people}
        item_body = {i: body(f"{i}/") for i in items}
        item_jnt = {i: int(model.body_jntadr[b]) for i, b in item_body.items()}
        geoms_of = {b: frozenset(int(g) for g in np.flatnonzero(model.geom_bodyid == b))
                    for b in range(model.nbody)}
        weld = {(k, i): int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_EQUALITY, f"{k}_{i}"))
                for k in WELD_KINDS for i in items}
        counter = frozenset(g for g in range(model.ngeom)
                            if (model.geom(g).name or "").startswith("counter/"))
        return cls(
            person_mocap={p: int(model.body_mocapid[b]) for p, b in person_body.items()},
            person_body=person_body,
            item_body=item_body,
            item_qpos={i: int(model.jnt_qposadr[j]) for i, j in item_jnt.items()},
            item_dof={i: int(model.jnt_dofadr[j]) for i, j in item_jnt.items()},
            item_geoms={i: geoms_of[b] for i, b in item_body.items()},
            weld=weld,
            worker_hand_site=robot_mod._id(model, "site", f"{layout.worker}/hand_site"),
            worker_grip_site=robot_mod._id(model, "site", f"{layout.worker}/grip_site"),
            worker_pads=(robot_mod._id(model, "geom", f"{layout.worker}/pad_a"),
                         robot_mod._id(model, "geom", f"{layout.worker}/pad_b")),
            counter_site=robot_mod._id(model, "site", "counter/drop_site"),
            desk_site=robot_mod._id(model, "site", "desk/inbox_site"),
            counter_geoms=counter,
            counter_top=robot_mod._id(model, "geom", "counter/top"),
            desk_top=robot_mod._id(model, "geom", "desk/top"),
            body_names=tuple(model.body(b).name for b in range(1, model.nbody)),
        )
