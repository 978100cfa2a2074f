"""The closed loop: one seeded episode of a scenario, physics and strategy in step.

Rates (``[timing]``): the physics steps every ``physics_dt`` (MuJoCo, ``World.step``), the
control tick every ``control_dt`` (an integer number of physics steps, run in one
``mj_step(nstep=k)`` batch), and a spec step whenever the executive completes the commanded
action (at least t_d, an integer number of control ticks). At each spec-step boundary the
percepts become the spec inputs (``hri_sim.cell.propositions``), the controller picks the next
``Go``, the monitors check the transition, and the executive starts the next action.

Randomness: one ``numpy.random.Generator`` seeded with the episode seed; its children (``spawn``)
drive, in this order, the episode's initial draws (initial backlog, worker rate, the worker's
walking speed), the obstacle people (spawned again: one child per person), the worker's breaks,
the backlog noise, the drop-off failures and the sensors' noise and detector errors
(``[perception]``). Same scenario and seed -> the same episode, bit for bit (only
``wall_seconds`` differs), with the head camera on.

People (:mod:`hri_sim.cell.humans`, glued in :mod:`hri_sim.loop.people`) are agents in
continuous time: each control tick they take a step along their own seeded routes, seeing only
the robot's body (to keep out of its way); they know nothing of spec steps. The worker's break
schedule drives her body (:class:`~hri_sim.cell.humans.WorkerFigure`): she stands up, walks
away and back, and holds her arm out while the robot is at her workstation. The robot perceives
them only through :class:`~hri_sim.cell.perception.Sensors` (laser, head-camera segmentation):
O_j at each boundary (:mod:`hri_sim.cell.propositions`) and the worker check every
``head_check_period``. The loop, which knows the truth, counts each detector decision against it
(the summary's ``perception``) and robot-person contacts each tick.

Observers (the recorder is one; every callback is optional):

* ``on_start(world)``: once, after the world is reset, before the first spec step.
* ``on_physics(world, t)``: every ``observer_dt`` seconds of simulated time ``t`` (float, s),
  after the physics steps of that control tick.
* ``on_backlog(t, percent)``: the continuous backlog process (``BacklogState.level``, float
  percent of the workstation's capacity, not quantized) at simulated time ``t`` (float, s):
  once at ``t`` = 0 right after ``on_start``, every ``observer_dt`` right after ``on_physics``,
  and at each delivery (the refill of ``deliver``) twice at the same ``t``: the level just before
  the refill (left out when the last sample was already that value at that time) and right
  after it, so the jump is exact. Between deliveries the samples never rise.
* ``on_spec_step(record)``: at each spec step, with a :class:`SpecStepRecord` (step 0 is the
  initial state): ``step``, ``time``, ``inputs`` (dict), ``outputs`` (``{"Go": int}``),
  ``backlog_percent``, ``action`` (the plan of the step now starting), ``duration`` (of the step
  that just ended), ``violations`` (tuple of monitor records as dicts), ``mode``
  (``"strategy"``, ``"naive"``, ``"recovered"`` (the strategy's answer to a broken assumption,
  back into its winning region), ``"fallback"`` or ``"agent"`` for dm_env agents).
* ``on_event(kind, text, level)``: ``kind`` in ``action``, ``skill``, ``dropoff``, ``pickup``,
  ``delivery``, ``restock``, ``items``, ``worker``, ``people``, ``executive``, ``monitor``,
  ``controller``; ``level`` in
  ``debug``, ``info``, ``warn``, ``error``.
* ``on_perception(t, name, frame)``: every head-camera frame the detector used (``name``
  ``"cells"`` or ``"worker"``; ``frame`` a :class:`~hri_sim.cell.perception.CameraFrame`).
* ``on_end(summary)``: once, with the :class:`EpisodeSummary`.

Controllers come from :mod:`hri_sim.loop.controllers`: the synthesized one is
``synthesis.strategy.synthesize(game_spec(params))``, generated and solved once per parameters
in a process and shared (each episode gets its own strategy memory); ``naive`` is
:class:`hri_sim.game.naive.NaiveController`; any other ``Controller`` object can be passed.
After an assumption violation the synthesized strategy first tries ``Strategy.recover``: a move
that satisfies SYS_TRANS and returns the play to the winning region, after which the guarantee
holds again while the assumptions do. Only when the play has left the winning region does the
episode drive a fallback (return to the Inventory, keep the worker supplied) and restart the
strategy as soon as the inputs satisfy ENV_INIT again (``controllers.Recovering``). The monitors
keep reporting throughout. The observers' hooks are resolved once (``hri_sim.loop.observers``).
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hri_sim.cell import propositions
from hri_sim.cell.backlog import BacklogParams, BacklogState
from hri_sim.cell.clerk import Clerk
from hri_sim.cell.executive import Executive, StepPlan
from hri_sim.cell.humans import (
    GAIT_SPEED,
    WorkerFigure,
    WorkerHands,
    WorkerSchedule,
    WorkerState,
)
from hri_sim.cell.perception import PerceptionStats, Sensors, WorkerZone
from hri_sim.cell.skills import Skills
from hri_sim.cell.world import World
from hri_sim.loop.controllers import (
    Controller,
    Recovering,
    check_controller,
    controller_for,
    game_spec,
    monitor_for,
)
from hri_sim.loop.observers import EpisodeObserver, Hooks
from hri_sim.loop.people import WORKER_SEES_ROBOT, People, person_params, worker_params
from hri_sim.loop.records import EpisodeSummary, SpecStepRecord
from hri_sim.loop.scenario import Scenario

__all__ = [
    "Episode",
    "EpisodeSummary",
    "SpecStepRecord",
    "controller_for",
    "person_params",
    "run_episode",
    "worker_params",
]

# --------------------------------------------------------------------------- the episode

ITEM_CHECK_TICKS = 5
"""Control ticks between two looks at where every item is (the drop ledger)."""


class Episode:
    """One episode, steppable one spec step at a time.

    :func:`run_episode` and the ``dm_env`` adapter drive it. Call :meth:`start` (returns the
    initial inputs), then alternately :meth:`commit` (the outputs chosen for the current
    inputs) and :meth:`advance` (runs physics until the next boundary; returns its inputs, or
    None when the duration is over).

    Args:
        scenario: The scenario.
        seed: Episode seed.
        duration: Simulated seconds (None: the scenario's).
        observers: Observer objects (see the module docstring).
    """

    def __init__(self, scenario: Scenario, *, seed: int, duration: float | None = None,
                 observers: Sequence[EpisodeObserver | object] = ()) -> None:
        self.scenario = scenario
        self.seed = int(seed)
        self.duration = float(scenario.episode.duration if duration is None else duration)
        self.observers = tuple(observers)
        self.hooks = Hooks.resolve(self.observers)
        self.spec = game_spec(scenario.game)
        timing = scenario.timing
        self.timing = timing
        self.params = scenario.game
        rng = np.random.default_rng(self.seed)
        r_init, r_people, r_breaks, r_backlog, r_dropoff, r_perception, r_clerk = rng.spawn(7)
        self.world = World(scenario.cell, timestep=timing.physics_dt)
        self.substeps = timing.substeps
        self.observer_every = max(1, round(timing.observer_dt / timing.control_dt))
        self._backlog_sent: tuple[float, float] | None = None  # last (t, percent) sent
        lo, hi = scenario.worker.initial_backlog_percent
        init_percent = float(r_init.uniform(lo, hi)) if hi > lo else lo
        init_units = self.params.percent_to_units(init_percent)
        rlo, rhi = scenario.worker.rate
        rate = float(r_init.uniform(rlo, rhi)) if rhi > rlo else rlo
        self.backlog_params = BacklogParams(
            initial_percent=100.0 * init_units / self.params.levels,
            gamma_percent=rate * scenario.faults.active("worker_speedup") * 100.0
            / self.params.levels,
            t_d=timing.t_d,
            delta_percent=min(100.0, 100.0 * self.params.delta / self.params.levels),
            noise=scenario.worker.noise,
            levels=self.params.levels,
        )
        self.r_backlog, self.r_dropoff = r_backlog, r_dropoff
        self.backlog: BacklogState = self.backlog_params.initial(r_backlog)
        self.worker_schedule = WorkerSchedule(worker_params(scenario, self.duration))
        self.r_breaks = r_breaks
        self.worker_state: WorkerState = self.worker_schedule.initial(r_breaks)
        glo, ghi = GAIT_SPEED
        self.worker_figure = WorkerFigure(scenario.cell.worker_xy,
                                          speed=float(r_init.uniform(glo, ghi)))
        self.worker_figure.hands = WorkerHands(self.world, self._emit)
        self.people = People(scenario, self.world, r_people, self._emit)
        self.clerk = Clerk(self.world, r_clerk, scenario.clerk)
        self.boxes = propositions.CellBoxes.from_stations(
            [self.world.station_xy(j) for j in range(self.params.positions + 1)],
            half_width=scenario.cell.corridor_half_width)
        self.sensors = Sensors(
            self.world, scenario.perception, r_perception, boxes=self.boxes,
            worker_zone=WorkerZone(scenario.cell.worker_xy),
            figures=(*self.people.names, scenario.cell.worker),
            on_frame=self._frame if self.hooks.on_perception else None)
        self.perception = PerceptionStats(
            tuple(f"O{j}" for j in range(1, self.params.positions)))
        self.skills = Skills(self.world, self.sensors.laser_xy, scenario.cell.work_items,
                             scenario.cell.deliverables, self._emit, on_deliver=self.deliver,
                             rng=r_dropoff, disturbances=scenario.dropoff.disturbances,
                             on_clutter=self.clerk.request_clutter)
        self.executive = Executive(
            self.skills, positions=self.params.positions, t_d=timing.t_d,
            move_decrease=self.params.move_decrease, dropoff_timeout=timing.dropoff_timeout,
            head_check_period=timing.head_check_period, fail_try=self._fail_try,
            emit=self._emit, worker_check=self._worker_check)
        self.contacts = 0
        self.first_contact: dict[str, Any] | None = None
        self.monitor = monitor_for(self.params)
        self.state: dict[str, int | bool] | None = None
        self.step_index = 0
        self.records: list[SpecStepRecord] = []
        self.physics_steps = 0
        self.ticks = 0
        self.bl_seen: list[int] = []
        self.tries = 0
        self.failed = 0
        self.worker_away = 0.0
        self._worker_present = True
        self.item_drops: list[dict[str, Any]] = []
        self._item_places: dict[str, str] = {}
        self._item_seen: dict[str, str] = {}  # last place other than floor/elsewhere
        self._pending_inputs: dict[str, int | bool] | None = None
        self._pending_result: Any = None

    # ---- helpers ----------------------------------------------------------------------

    def _emit(self, kind: str, text: str, level: str = "info") -> None:
        self.hooks.event(kind, text, level)

    def _frame(self, name: str, frame: Any) -> None:
        self.hooks.perception(self.world.time, name, frame)

    def _worker_check(self) -> bool:
        """The head camera's worker check (its verdict is the robot's; the truth is counted)."""
        seen = self.sensors.worker_present()
        self.perception.add("worker", seen, self.worker_figure.seated)
        return seen

    def _fail_try(self, first_index: int, try_number: int) -> bool:
        """Whether this drop-off try misses (scripted, random, or a fault on later tries)."""
        if try_number == 1:
            draw = self.r_dropoff.random()
            return first_index in self.scenario.dropoff.fail_tries or (
                draw < self.scenario.dropoff.failure_prob)
        p = self.scenario.faults.active("double_failure_prob")
        return p > 0 and self.r_dropoff.random() < p

    def _observe(self, result: Any) -> dict[str, int | bool]:
        """The spec inputs now (percepts -> propositions)."""
        p = propositions.percepts(
            self.sensors,
            self.boxes,
            completed_items=frozenset(self.world.items()),  # one circulating kind (ITEMS.md)
            backlog_units=self.backlog_params.quantize(self.backlog),
            dropoff_success=None if result is None else result.dropoff_success,
            try_number=0 if result is None else result.try_number,
            previous_backlog=None if self.state is None else int(self.state["BL"]),
        )
        inputs = propositions.spec_inputs(p, self.boxes, self.params.dropoff_tries)
        truth = self.boxes.occupied(self.people.positions())
        for j, actual in enumerate(truth, start=1):
            self.perception.add(f"O{j}", bool(inputs[f"O{j}"]), actual)
        return inputs

    # ---- the step protocol ------------------------------------------------------------

    def start(self) -> dict[str, int | bool]:
        """Resets bookkeeping, calls ``on_start``, and returns the initial inputs."""
        self.hooks.start(self.world)
        self._send_backlog()
        self._wall0 = _time.perf_counter()
        self._pending_inputs = self._observe(None)
        self._pending_result = None
        return dict(self._pending_inputs)

    def commit(self, outputs: Mapping[str, int | bool], mode: str = "strategy") -> StepPlan:
        """Records the current step (inputs + outputs), runs the monitors, starts the action."""
        inputs = self._pending_inputs
        if inputs is None:
            raise RuntimeError("commit() without pending inputs: call start() or advance()")
        state = {**inputs, **{k: int(v) for k, v in outputs.items()}}
        t = self.world.time
        if self.state is None:
            found = self.monitor.check_init(state, t)
        else:
            found = self.monitor.check_step(self.state, state, self.step_index, t)
        for v in found:
            level = "warn" if v.kind == "assumption" else "error"
            self._emit("monitor", v.describe(), level)
        result = self._pending_result
        plan = self.executive.begin(state, int(state["Go"]))
        if plan.try_number:
            self.tries += 1
        record = SpecStepRecord(
            step=self.step_index, time=t, inputs=dict(inputs),
            outputs={k: int(v) for k, v in outputs.items()},
            backlog_percent=100.0 * int(inputs["BL"]) / self.params.levels,
            action=plan.describe(),
            duration=0.0 if result is None else result.active_time,
            paused=0.0 if result is None else result.paused_time,
            violations=tuple(v.to_dict() for v in found), mode=mode)
        self.records.append(record)
        self.bl_seen.append(int(inputs["BL"]))
        self.hooks.spec_step(record)
        self.state = state
        self._pending_inputs = None
        return plan

    def advance(self) -> dict[str, int | bool] | None:
        """Runs ticks and physics until the next boundary; returns its inputs (None at the end)."""
        dt = self.timing.control_dt
        ex = self.executive
        while True:
            if self.world.time >= self.duration - 1e-9:
                return None
            if ex.done:
                if ex.check_worker(dt):
                    result = ex.result
                    if result is not None and result.try_number and not result.dropoff_success:
                        self.failed += 1
                    self._pending_result = result
                    self._pending_inputs = self._observe(result)
                    self.step_index += 1
                    return dict(self._pending_inputs)
                self._tick_world(dt, stepping=False)
            else:
                ex.tick(dt)
                self._tick_world(dt, stepping=True)

    def _tick_world(self, dt: float, stepping: bool = False) -> None:
        """Humans, backlog and physics for one control tick (`stepping`: of an active step,
        including the tick in which it completes: a step toward N freezes the backlog to its
        end, not to one tick before)."""
        wants = self.worker_state.present
        self.worker_state = self.worker_schedule.step(self.worker_state, dt, self.r_breaks)
        fig = self.worker_figure
        if fig.step(dt, wants):
            self.world.set_person_pose(self.scenario.cell.worker, fig.x, fig.y, fig.yaw)
        bx, by, _ = self.world.robot.base_pose()
        near = math.hypot(bx - fig.seat[0], by - fig.seat[1]) < WORKER_SEES_ROBOT
        self.world.set_worker_joint_targets(fig.joint_targets(dt, near))
        present = fig.seated
        if present != self._worker_present:
            self._worker_present = present
            self._worker_leaves_or_returns(present)
        if not present:
            self.worker_away += dt
        self.people.tick(dt)
        self.clerk.tick(dt)
        if self.ticks % ITEM_CHECK_TICKS == 0:
            self._check_items()
        result = self.executive.result
        frozen = result is not None and result.plan.backlog_frozen and stepping
        self.backlog = self.backlog_params.step(
            self.backlog, dt, self.r_backlog, robot_present=frozen, worker_present=present)
        self.world.step(self.substeps)
        self.physics_steps += self.substeps
        self.ticks += 1
        if self.world.robot_touches_people():
            self.contacts += 1
            if self.first_contact is None:
                self.first_contact = {"time": round(self.world.time, 3),
                                      "pairs": sorted(set(self.world.robot_person_contact_pairs()))}
        hooks = self.hooks
        if (hooks.on_physics or hooks.on_backlog) and self.ticks % self.observer_every == 0:
            hooks.physics(self.world, self.world.time)
            self._send_backlog()

    def _check_items(self) -> None:
        """Where every item is (a ledger): an item that reaches the floor is reported."""
        places = self.world.item_places()
        for name, place in places.items():
            before = self._item_places.get(name)
            if place == "floor" and before not in (None, "floor"):
                drop = {"time": round(self.world.time, 3), "item": name,
                        "from": self._item_seen.get(name, before)}
                self.item_drops.append(drop)
                self._emit("items", f"{name} fell to the floor (last {drop['from']})", "warn")
            if place not in ("floor", "elsewhere"):
                self._item_seen[name] = place
        self._item_places = places

    def _worker_leaves_or_returns(self, present: bool) -> None:
        """The worker leaves (her hand has put down what it held: she goes empty-handed) or
        returns; nothing is moved for her."""
        if not present:
            self._emit("worker", "the worker leaves for a break", "info")
            return
        self._emit("worker", "the worker is back at her desk", "info")

    def deliver(self) -> None:
        """The backlog refill when a deliverable is handed over (called by the skill hook).

        ``on_backlog`` observers get the level just before and right after the refill, both at
        the current time (see the module docstring).
        """
        self._send_backlog()
        self.backlog = self.backlog_params.deliver(self.backlog)
        self._send_backlog()

    def _send_backlog(self) -> None:
        """Calls ``on_backlog(t, percent)`` with the continuous level now, unless just sent."""
        if not self.hooks.on_backlog:
            return
        sample = (self.world.time, self.backlog.level)
        if sample == self._backlog_sent:
            return
        self._backlog_sent = sample
        self.hooks.backlog(*sample)

    def summary(self, controller: str) -> EpisodeSummary:
        """The summary so far (calls no observer)."""
        violations = self.monitor.violations
        bl = self.bl_seen or [0]
        counts = self.skills.counts
        return EpisodeSummary(
            scenario=self.scenario.name, seed=self.seed, controller=controller,
            sim_seconds=round(self.world.time, 6),  # MuJoCo accumulates float error
            wall_seconds=_time.perf_counter() - getattr(self, "_wall0", _time.perf_counter()),
            physics_steps=self.physics_steps, spec_steps=max(0, len(self.records) - 1),
            deliveries=counts["deliveries"], pickups=counts["pickups"],
            dropoffs=counts["dropoffs"], dropoff_tries=self.tries, failed_tries=self.failed,
            backlog_min_percent=100.0 * min(bl) / self.params.levels,
            backlog_max_percent=100.0 * max(bl) / self.params.levels,
            guarantee_violations=tuple(v.to_dict() for v in violations
                                       if v.kind == "guarantee"),
            assumption_violations=tuple(v.to_dict() for v in violations
                                        if v.kind == "assumption"),
            fallback_steps=sum(1 for r in self.records if r.mode == "fallback"),
            recovered_steps=sum(1 for r in self.records if r.mode == "recovered"),
            worker_away_seconds=round(self.worker_away, 6),
            backlog_bounds_percent=(100.0 * self.params.bl_min_exclusive / self.params.levels,
                                    100.0 * self.params.bl_max / self.params.levels),
            perception=self.perception.to_dict(),
            assumptions=self.monitor.assumption_stats(),
            robot_person_contacts=self.contacts,
            first_robot_person_contact=self.first_contact,
            camera_frames=self.sensors.frames,
            joint_limit_ratio=round(self.world.robot.max_velocity_ratio, 6),
            joint_limit_joint=self.world.robot.max_velocity_ratio_joint,
            max_actuator_force_ratio=round(self.world.robot.max_force_ratio, 6),
            teleports=self.world.teleports,
            items=self.world.item_places(),
            item_drops=tuple(self.item_drops),
            dropoff_disturbances=tuple({"time": t, "kind": k}
                                       for t, k in self.skills.disturbance_log),
            trace=tuple(r.to_dict() for r in self.records),
        )

    def end(self, summary: EpisodeSummary) -> None:
        """Calls ``on_end`` on the observers and frees the world's renderers."""
        self.hooks.end(summary)
        self.sensors.close()
        self.world.close()


def run_episode(scenario: Scenario, *, seed: int = 0, duration: float | None = None,
                controller: str | Controller = "synthesized",
                observers: Sequence[EpisodeObserver | object] = ()) -> EpisodeSummary:
    """Runs one episode in physics and returns its summary.

    A pure function of (scenario, seed, duration, controller) apart from ``wall_seconds`` and
    the observers' side effects; picklable arguments and result, so it maps directly onto
    process pools or Ray/Dask tasks.

    Args:
        scenario: The scenario (``hri_sim.load_scenario``).
        seed: Episode seed (default 0).
        duration: Simulated seconds (None: the scenario's ``[episode] duration``).
        controller: ``"synthesized"`` (the GR(1) strategy) or ``"naive"``, or any
            :class:`~hri_sim.loop.controllers.Controller` object (its summary names it by its
            ``name`` attribute or its class).
        observers: Objects with any of the :class:`~hri_sim.loop.observers.EpisodeObserver`
            hooks (see the module docstring).

    Returns:
        The :class:`EpisodeSummary`.

    Raises:
        ValueError: Unknown controller.
        synthesis.strategy.Unrealizable: The scenario's game has no winning strategy.
    """
    if isinstance(controller, str):
        check_controller(controller)
        name, mode = controller, "strategy" if controller == "synthesized" else "naive"
        inner = controller_for(scenario.game, controller, scenario.episode.strategy)
    else:
        name = str(getattr(controller, "name", type(controller).__name__))
        mode, inner = "agent", controller
    episode = Episode(scenario, seed=seed, duration=duration, observers=observers)
    driver = Recovering(inner, episode.params, mode=mode, emit=episode._emit)
    inputs: dict[str, int | bool] | None = episode.start()
    episode.commit(driver.initial(inputs), driver.mode)
    while (inputs := episode.advance()) is not None:
        episode.commit(driver.move(inputs), driver.mode)
    summary = episode.summary(name)
    episode.end(summary)
    return summary
