"""Geometry of the work cell: stations along a corridor, counter, desk, people and items."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from hri_sim.errors import LayoutError

_NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
COUNTER_TOP_Z = 0.72
"""Height of the inventory counter's top surface above the floor (m), fixed by counter.xml."""
DESK_TOP_Z = 0.72
"""Height of the workstation desk's top surface above the floor (m), fixed by desk.xml."""
WORKER_SEAT_OFFSET = 0.55
"""Distance (m) from the desk centre to the worker's seat, away from the corridor (desk.xml)."""


def _default_people(positions: int) -> tuple[str, ...]:
    return tuple(f"person_{j}" for j in range(1, positions))


@dataclass(frozen=True)
class CellLayout:
    """Layout of the work-delivery cell (frozen, validated).

    Stations 0..N lie on a straight corridor along +x: station 0 is the Inventory Station (the
    counter lies beyond it, on -x), stations 1..N-1 are corridor positions where people may
    stand, station N is the Human Workstation (the desk and the seated worker lie beyond it, on
    +x). All lengths are in metres.

    Attributes:
        positions: N, the index of the workstation; there are N + 1 stations (N >= 1).
        spacing: Distance between neighbouring stations. The default 1.2 m takes about 6 s at
            the HSR's 0.22 m/s, well under the spec step t_d = 10 s.
        origin: (x, y) of station 0.
        counter_offset: Distance from station 0 to the counter's centre (along -x).
        desk_offset: Distance from station N to the desk's centre (along +x).
        corridor_half_width: Half width of a corridor cell (used by `cell_of`).
        people: Names of the obstacle people (default: one per corridor position,
            ``person_1`` .. ``person_{N-1}``).
        park_distance: Lateral distance from the corridor axis where people wait when they are
            not crossing.
        worker: Name of the seated worker.
        work_items: Names of the completed-work items (carried in the gripper).
        deliverables: Names of the deliverables: the first two start in the robot's satchel,
            the others on the Inventory's stock shelf (the clerk's slack: it can load the
            satchel while the item just dropped off still lies on the counter). Names are
            initial placements only: an item's role is where it is.
    """

    positions: int = 3
    spacing: float = 1.2
    origin: tuple[float, float] = (0.0, 0.0)
    counter_offset: float = 0.7
    desk_offset: float = 0.75
    corridor_half_width: float = 0.6
    people: tuple[str, ...] | None = None
    park_distance: float = 3.0
    worker: str = "worker"
    work_items: tuple[str, ...] = ("work_0", "work_1")
    deliverables: tuple[str, ...] = ("deliverable_0", "deliverable_1", "deliverable_2")
    _where: str = field(default="CellLayout", repr=False, compare=False)

    def __post_init__(self) -> None:
        w = self._where
        if isinstance(self.positions, bool) or not isinstance(self.positions, int):
            raise LayoutError(f"{w}: key 'positions': must be an integer, got {self.positions!r}")
        if not 1 <= self.positions <= 50:
            raise LayoutError(f"{w}: key 'positions': must be in 1..50, got {self.positions}")
        for key in ("spacing", "counter_offset", "desk_offset", "corridor_half_width",
                    "park_distance"):
            _check_positive(w, key, getattr(self, key))
        if self.spacing < 0.7:
            raise LayoutError(
                f"{w}: key 'spacing': stations closer than 0.7 m leave no room for the 0.43 m "
                f"robot and a person, got {self.spacing}")
        if self.counter_offset < 0.45 or self.desk_offset < 0.5:
            raise LayoutError(
                f"{w}: keys 'counter_offset'/'desk_offset': the robot (radius 0.215 m) must fit "
                f"in front of the counter (>= 0.45) and the desk (>= 0.5)")
        if len(self.origin) != 2 or not all(_is_number(v) for v in self.origin):
            raise LayoutError(f"{w}: key 'origin': must be [x, y] numbers, got {self.origin!r}")
        object.__setattr__(self, "origin", (float(self.origin[0]), float(self.origin[1])))
        people = _default_people(self.positions) if self.people is None else tuple(self.people)
        object.__setattr__(self, "people", people)
        object.__setattr__(self, "work_items", tuple(self.work_items))
        object.__setattr__(self, "deliverables", tuple(self.deliverables))
        names = [*people, self.worker, *self.work_items, *self.deliverables]
        for key, group in (("people", people), ("worker", (self.worker,)),
                           ("work_items", self.work_items), ("deliverables", self.deliverables)):
            for name in group:
                if not isinstance(name, str) or not _NAME_RE.match(name):
                    raise LayoutError(
                        f"{w}: key '{key}': names must be identifiers (letters, digits, _), "
                        f"got {name!r}")
        if len(set(names)) != len(names):
            raise LayoutError(f"{w}: keys 'people'/'worker'/'work_items'/'deliverables': "
                              f"names must be unique, got {names}")
        if not self.work_items:
            raise LayoutError(f"{w}: key 'work_items': at least one item is needed")

    @classmethod
    def paper(cls) -> CellLayout:
        """Returns the paper's cell: N = 3 (Inventory 0, corridor 1 and 2, Workstation 3)."""
        return cls()

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "[cell]") -> CellLayout:
        """Builds a layout from a TOML table, rejecting unknown keys.

        Args:
            d: The table, e.g. ``{"positions": 3, "spacing": 1.2}``.
            where: Location for error messages, e.g. ``"scenarios/x.toml [cell]"``.

        Raises:
            LayoutError: naming ``where`` and the offending key.
        """
        if not isinstance(d, Mapping):
            raise LayoutError(f"{where}: must be a table, got {type(d).__name__}")
        known = {f.name for f in fields(cls) if not f.name.startswith("_")}
        unknown = sorted(set(d) - known)
        if unknown:
            raise LayoutError(f"{where}: unknown key '{unknown[0]}' (known: {sorted(known)})")
        kwargs: dict[str, Any] = {}
        for key, value in d.items():
            if key in ("people", "work_items", "deliverables", "origin"):
                if not isinstance(value, list | tuple):
                    raise LayoutError(f"{where}: key '{key}': must be an array, got {value!r}")
                kwargs[key] = tuple(value)
                continue
            if key == "worker" and not isinstance(value, str):
                raise LayoutError(f"{where}: key 'worker': must be a string, got {value!r}")
            kwargs[key] = value
        return cls(**kwargs, _where=where)

    # ---- derived geometry -------------------------------------------------------------------
    def station_xy(self, j: int) -> tuple[float, float]:
        """Returns the floor position (x, y) of station j in 0..N (m)."""
        if not 0 <= j <= self.positions:
            raise ValueError(f"station {j} out of range 0..{self.positions}")
        return (self.origin[0] + j * self.spacing, self.origin[1])

    @property
    def counter_xy(self) -> tuple[float, float]:
        """Centre (x, y) of the inventory counter, beyond station 0."""
        x0, y0 = self.station_xy(0)
        return (x0 - self.counter_offset, y0)

    @property
    def desk_xy(self) -> tuple[float, float]:
        """Centre (x, y) of the workstation desk, beyond station N."""
        xn, yn = self.station_xy(self.positions)
        return (xn + self.desk_offset, yn)

    @property
    def worker_xy(self) -> tuple[float, float]:
        """Floor position (x, y) of the worker's seat (she faces -x, toward the corridor)."""
        xd, yd = self.desk_xy
        return (xd + WORKER_SEAT_OFFSET, yd)

    @property
    def corridor_cells(self) -> tuple[int, ...]:
        """Indices 1..N-1 of the corridor positions where obstacle people may stand."""
        return tuple(range(1, self.positions))

    def cell_of(self, x: float, y: float) -> int | None:
        """Returns the station whose cell contains floor point (x, y), or None.

        A cell is the rectangle within spacing/2 of the station along the corridor and within
        `corridor_half_width` across it.
        """
        if abs(y - self.origin[1]) > self.corridor_half_width:
            return None
        j = round((x - self.origin[0]) / self.spacing)
        if not 0 <= j <= self.positions:
            return None
        return int(j)

    def home_park_xy(self, person: str) -> tuple[float, float]:
        """Returns where `person` waits off the corridor (beside their own corridor cell)."""
        people = self.people or ()
        if person not in people:
            raise KeyError(f"unknown person {person!r}; known: {people}")
        k = people.index(person)
        cells = self.corridor_cells or (0,)
        j = cells[k % len(cells)]
        side = 1.0 if k % 2 == 0 else -1.0
        x, y = self.station_xy(j)
        return (x, y + side * self.park_distance)


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _check_positive(where: str, key: str, value: Any) -> None:
    if not _is_number(value) or value <= 0:
        raise LayoutError(f"{where}: key '{key}': must be a positive number, got {value!r}")
