"""What an episode reports: one record per spec step and the episode's summary (plain data)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

__all__ = ["EpisodeSummary", "SpecStepRecord"]


@dataclass(frozen=True)
class SpecStepRecord:
    """One spec step as the observers and the trace see it.

    Attributes:
        step: Index (0 = initial state).
        time: Simulated time at the boundary, s.
        inputs: The spec inputs observed.
        outputs: The controller's outputs (``{"Go": cell}``).
        backlog_percent: The quantized backlog in percent.
        action: The plan of the step now starting.
        duration: Active duration of the step that just ended, s (0 at step 0).
        paused: Seconds that step was held because the worker was away.
        violations: Monitor findings on this transition (``Violation.to_dict()``).
        mode: Which controller chose the outputs.
    """

    step: int
    time: float
    inputs: dict[str, int | bool]
    outputs: dict[str, int | bool]
    backlog_percent: float
    action: str = ""
    duration: float = 0.0
    paused: float = 0.0
    violations: tuple[dict[str, Any], ...] = ()
    mode: str = "strategy"

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return asdict(self)


@dataclass(frozen=True)
class EpisodeSummary:
    """The outcome of one episode (picklable, JSON-ready via :meth:`to_dict`).

    Attributes:
        scenario: Scenario name.
        seed: Episode seed.
        controller: ``"synthesized"`` or ``"naive"``.
        sim_seconds: Simulated time, s.
        wall_seconds: Wall-clock time of the loop, s (the only non-deterministic field).
        physics_steps: MuJoCo steps taken.
        spec_steps: Completed spec steps (transitions).
        deliveries: Deliverables handed over.
        pickups: Completed work taken from the worker.
        dropoffs: Completed work released on the counter.
        dropoff_tries: Drop-off tries made.
        failed_tries: Tries that failed (no counter contact within the timeout).
        backlog_min_percent: Lowest quantized backlog seen, percent.
        backlog_max_percent: Highest quantized backlog seen, percent.
        guarantee_violations: Monitor records of broken guarantees.
        assumption_violations: Monitor records of broken assumptions.
        recovered_steps: Steps where the strategy answered a broken assumption by moving back
            into its winning region (``Strategy.recover``).
        fallback_steps: Steps chosen by the fallback after the play left the winning region.
        worker_away_seconds: Time the worker was away.
        backlog_bounds_percent: The guarantee's bounds (BL > lower, BL <= upper), percent.
        perception: Per detector decision (``O1``.. at every boundary, ``worker`` at every
            head check) the counts against ground truth: ``{tp, fp, tn, fn, precision,
            recall}``.
        assumptions: Per assumption (grouped by label: Φd1..Φd8, RS'=Go, v3, v4, ...)
            ``{checked, held, rate}``: on how many checks (spec steps; step 0 for ENV_INIT)
            it held.
        robot_person_contacts: Control ticks at which a robot geom touched a person's or the
            worker's (must be 0).
        camera_frames: Head-camera frames the detector rendered.
        joint_limit_ratio: Max over the episode of |joint velocity| / its limit, over the
            robot's actuated joints (hsrb_description limits; the base against 0.22 m/s and
            its yaw rate), sampled at the control rate. At most 1.0.
        joint_limit_joint: The joint (or ``base (planar)``) where that maximum was reached.
        first_robot_person_contact: ``{time, pairs}`` of the first robot-person contact
            (robot geom, person geom names), or None.
        max_actuator_force_ratio: Max of |actuator force| / its force limit. At most 1.0.
        teleports: Item pose writes after reset (nothing but physics should move an item).
        items: Where each item ended (``World.item_places``: gripper, worker_hand,
            clerk_hand, satchel, counter, stock, desk, floor, elsewhere).
        item_drops: Every time an item came to the floor: ``{time, item, from}`` (from: its
            last place before, e.g. ``gripper`` for a slip while carrying).
        dropoff_disturbances: Every disturbed drop-off try: ``{time, kind}`` (kind from the
            scenario's ``[dropoff] disturbances``: mislocalize, clutter, slip).
        trace: Every spec step (``SpecStepRecord.to_dict()``).
    """

    scenario: str
    seed: int
    controller: str
    sim_seconds: float
    wall_seconds: float
    physics_steps: int
    spec_steps: int
    deliveries: int
    pickups: int
    dropoffs: int
    dropoff_tries: int
    failed_tries: int
    backlog_min_percent: float
    backlog_max_percent: float
    guarantee_violations: tuple[dict[str, Any], ...] = ()
    assumption_violations: tuple[dict[str, Any], ...] = ()
    fallback_steps: int = 0
    recovered_steps: int = 0
    worker_away_seconds: float = 0.0
    backlog_bounds_percent: tuple[float, float] = (0.0, 100.0)
    perception: dict[str, dict[str, Any]] = field(default_factory=dict)
    assumptions: dict[str, dict[str, Any]] = field(default_factory=dict)
    robot_person_contacts: int = 0
    camera_frames: int = 0
    joint_limit_ratio: float = 0.0
    joint_limit_joint: str = ""
    first_robot_person_contact: dict[str, Any] | None = None
    max_actuator_force_ratio: float = 0.0
    teleports: int = 0
    items: dict[str, str] = field(default_factory=dict)
    item_drops: tuple[dict[str, Any], ...] = ()
    dropoff_disturbances: tuple[dict[str, Any], ...] = ()
    trace: tuple[dict[str, Any], ...] = field(default=(), repr=False)

    def to_dict(self, *, trace: bool = True) -> dict[str, Any]:
        """A JSON-ready dict (optionally without the per-step trace)."""
        out = asdict(self)
        out["guarantee_violations"] = list(self.guarantee_violations)
        out["assumption_violations"] = list(self.assumption_violations)
        out["item_drops"] = list(self.item_drops)
        out["dropoff_disturbances"] = list(self.dropoff_disturbances)
        out["trace"] = list(self.trace) if trace else []
        return out

    def deterministic(self) -> dict[str, Any]:
        """Everything except the wall time (for determinism checks)."""
        out = self.to_dict()
        del out["wall_seconds"]
        return out
