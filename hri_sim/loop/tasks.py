"""A campaign's unit of work: the pure, picklable call :func:`run_episode_task` ``(EpisodeTask) ->
EpisodeResult`` (and chunks of them), with the per-process context it builds once (scenario,
game, controller, abstract-game caches). :mod:`hri_sim.loop.campaign` maps it over the tasks.
"""

from __future__ import annotations

import math
import traceback
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from hri_sim.errors import CampaignError, ScenarioError
from hri_sim.game.abstract import AbstractGame, Faults, run_abstract_episode
from hri_sim.game.monitors import default_response_bound
from hri_sim.loop import scenario as scenario_mod
from hri_sim.loop.controllers import CONTROLLERS, game_spec, pure_controller
from synthesis import parser

__all__ = [
    "EpisodeError",
    "EpisodeResult",
    "EpisodeTask",
    "derive_seeds",
    "prepare_context",
    "replay_command",
    "run_chunk",
    "run_chunk_safe",
    "run_episode_task",
]

_SPEC_SUFFIXES = (".structuredslugs", ".slugsin")


# --------------------------------------------------------------------------- tasks and results


@dataclass(frozen=True)
class EpisodeTask:
    """One episode to run: everything a worker needs, as plain data.

    Attributes:
        scenario: Path of the scenario TOML (or, abstract mode only, of a spec file).
        seed: The episode's seed.
        index: Position of the episode in its campaign.
        abstract: Play the spec-level game instead of physics.
        controller: ``"synthesized"`` or ``"naive"``.
        duration: Simulated seconds (None: the scenario's ``[episode] duration``).
        faults: Abstract mode: inject faults (None: the scenario's ``[faults] enabled``).
    """

    scenario: str
    seed: int
    index: int = 0
    abstract: bool = True
    controller: str = "synthesized"
    duration: float | None = None
    faults: bool | None = None


@dataclass(frozen=True)
class EpisodeResult:
    """The findings of one episode, physics or abstract (plain data).

    Attributes:
        index: Position in the campaign.
        seed: The episode's seed.
        mode: ``"abstract"`` or ``"physics"``.
        controller: The controller's name.
        steps: Spec steps played.
        sim_seconds: Simulated time (abstract: steps times t_d).
        end: How the episode ended (``"completed"``, ``"environment deadlock"``, ...).
        guarantee_violations: Number of guarantee violations.
        assumption_violations: Number of assumption violations.
        by_clause: ``(clause key, count)`` pairs.
        records: The first violation records (dicts as :meth:`Violation.to_dict`).
        deliveries: Completed delivery cycles (goal hits of GF(RS=0 & HF)).
        backlog_min_percent: Lowest backlog seen, percent (None when unknown).
        backlog_max_percent: Highest backlog seen, percent (None when unknown).
        max_goal_gap: Longest run of steps without the goal (abstract mode; None otherwise).
        scenario: The scenario path the episode came from.
        guarantee_after_assumption: Guarantee violations that followed an assumption
            violation in the same episode (outside the controller's proof).
        duration: The duration asked for (None: the scenario's), for replay commands.
        assumptions: Physics: ``(assumption, checked, held)`` per assumption group
            (``EpisodeSummary.assumptions``); empty in abstract mode.
        perception: Physics: ``(proposition, tp, fp, tn, fn)`` per detector decision.
        robot_person_contacts: Physics: control ticks with a robot-person contact.
        teleports: Physics: item pose writes after reset (must be 0).
        joint_limit_ratio: Physics: max |joint velocity| / limit over the robot's joints.
        max_actuator_force_ratio: Physics: max |actuator force| / force limit.
        dropoff_tries: Physics: (first tries, first tries failed, retries, retries failed),
            counted on the spec steps' inputs (tries = 1 or 2, S).
        items_lost: Physics: items that ended on the floor or nowhere known.
        joint_limit_joint: Physics: where `joint_limit_ratio` was reached.
        first_contact: Physics: the first robot-person contact ``{time, pairs}``, or None.
    """

    index: int
    seed: int
    mode: str
    controller: str
    steps: int
    sim_seconds: float
    end: str
    guarantee_violations: int
    assumption_violations: int
    by_clause: tuple[tuple[str, int], ...] = ()
    records: tuple[dict[str, Any], ...] = ()
    deliveries: int = 0
    backlog_min_percent: float | None = None
    backlog_max_percent: float | None = None
    max_goal_gap: int | None = None
    scenario: str = ""
    guarantee_after_assumption: int = 0
    duration: float | None = None
    assumptions: tuple[tuple[str, int, int], ...] = ()
    perception: tuple[tuple[str, int, int, int, int], ...] = ()
    robot_person_contacts: int = 0
    teleports: int = 0
    joint_limit_ratio: float | None = None
    max_actuator_force_ratio: float | None = None
    dropoff_tries: tuple[int, int, int, int] = (0, 0, 0, 0)
    items_lost: int = 0
    joint_limit_joint: str = ""
    first_contact: dict[str, Any] | None = None
    faults: bool | None = None
    """Abstract mode: the fault setting asked for (None: the scenario's), for replay commands."""

    def first(self, kind: str = "guarantee") -> dict[str, Any] | None:
        """The first violation record of a kind, if any."""
        return next((r for r in self.records if r.get("kind") == kind), None)


@dataclass(frozen=True)
class EpisodeError:
    """An episode that raised instead of returning findings (plain data, picklable).

    Attributes:
        index: Position in the campaign.
        seed: The episode's seed.
        error: ``"ExceptionType: message"``.
        detail: The traceback as text (or the engine's account of a lost worker).
        duration: The duration asked for (None: the scenario's), for the replay command.
    """

    index: int
    seed: int
    error: str
    detail: str = ""
    duration: float | None = None


def derive_seeds(seed: int, n: int) -> list[int]:
    """`n` episode seeds from one campaign seed (``SeedSequence(seed).spawn(n)``, 32 bits each).

    Raises:
        CampaignError: A negative seed or count.
    """
    if seed < 0 or n < 0:
        raise CampaignError(f"seed and episode count must be >= 0, got {seed} and {n}")
    return [int(c.generate_state(1)[0]) for c in np.random.SeedSequence(seed).spawn(n)]


def replay_command(scenario: str, seed: int, controller: str = "synthesized",
                   abstract: bool = False, duration: float | None = None,
                   faults: bool | None = None) -> str:
    """The command that replays one episode (same scenario, seed, controller, duration and,
    abstract mode, fault setting)."""
    ctl = "" if controller == "synthesized" else f" --controller {controller}"
    dur = "" if duration is None else f" --duration {duration:g}"
    if abstract:
        flt = "" if faults is None else f" --faults {'on' if faults else 'off'}"
        return f"hri-sim campaign {scenario} --abstract --episode-seed {seed}{ctl}{dur}{flt}"
    return f"hri-sim run {scenario} --seed {seed}{ctl}{dur}"


# --------------------------------------------------------------------------- per-process context


@dataclass
class _Context:
    """What a worker builds once per (scenario, mode, controller)."""

    scenario: Any
    spec: Any
    t_d: float
    levels: int | None
    duration: float
    game: Any = None
    faults: Any = None
    forced_faults: Any = None


_CONTEXTS: dict[tuple[str, bool, str], _Context] = {}


def _load_scenario(path: str) -> Any:
    try:
        return scenario_mod.load(path)
    except ScenarioError as e:
        raise CampaignError(str(e)) from None


def _load_spec_file(path: str) -> Any:
    try:
        return parser.parse_file(path)
    except parser.SpecSyntaxError as e:
        raise CampaignError(str(e)) from None
    except OSError as e:
        raise CampaignError(f"{path}: cannot read spec: {e.strerror or e}") from None


def _fault_rules(scenario: Any, force: bool) -> Any:
    """Abstract-game fault rules from a scenario's ``[faults]`` table.

    Mapping: ``long_block_prob`` -> Φd2 (a person stays a second step), ``intrude_target_prob``
    -> Φd1 (a person steps into the robot's target cell), ``double_failure_prob`` -> Φd4's S
    part (the second drop-off try fails too), ``worker_speedup`` s > 1 -> Φd6/Φd7/Φd8 broken
    with probability 1 - 1/s per step (the backlog drops faster than assumed). Returns None
    when faults are off (``enabled = false`` and not `force`); with `force` and no rates set,
    any assumption is broken with probability 0.05 per step.
    """
    f = getattr(scenario, "faults", None)
    if not force and (f is None or not f.enabled):
        return None
    rules: tuple[tuple[str, float], ...] = ()
    if f is not None:
        speed = float(f.worker_speedup)
        rules = tuple(r for r in (
            (r"d2\b", float(f.long_block_prob)),
            (r"d1\b", float(f.intrude_target_prob)),
            (r"d4\b.*S part", float(f.double_failure_prob)),
            (r"d6\b|d7\b|d8\b", 1.0 - 1.0 / speed if speed > 1.0 else 0.0),
        ) if r[1] > 0)
    if rules:
        return Faults(rules)
    return Faults() if force else None


def _abstract_context(path: str, controller: str) -> _Context:
    if path.endswith(_SPEC_SUFFIXES):
        spec, scenario, t_d, levels, duration = _load_spec_file(path), None, 10.0, None, 2000.0
    else:
        scenario = _load_scenario(path)
        spec = game_spec(scenario.game)
        t_d, levels = scenario.timing.t_d, scenario.game.levels
        duration = scenario.episode.duration
    if levels is None and "BL" in spec.input_names:
        levels = spec.var("BL").hi
    try:
        pure, solution = pure_controller(spec, controller)
    except ValueError as e:
        raise CampaignError(str(e)) from None
    bound = default_response_bound(spec, solution)
    game = AbstractGame(spec, pure, response_bound=bound)
    return _Context(scenario, spec, t_d, levels, duration, game, _fault_rules(scenario, False),
                    _fault_rules(scenario, True))


def prepare_context(task: EpisodeTask) -> _Context:
    """What the task's episodes need (scenario, game, controller), built once per process.

    Raises:
        CampaignError: The scenario, spec or controller cannot be used.
    """
    key = (task.scenario, task.abstract, task.controller)
    ctx = _CONTEXTS.get(key)
    if ctx is None:
        if task.controller not in CONTROLLERS:
            raise CampaignError(f"unknown controller {task.controller!r} "
                                f"(choose {', '.join(CONTROLLERS)})")
        if task.abstract:
            ctx = _abstract_context(task.scenario, task.controller)
        else:
            if task.scenario.endswith(_SPEC_SUFFIXES):
                raise CampaignError(f"{task.scenario}: physics episodes need a scenario .toml "
                                    "(use --abstract to play a spec file)")
            sc = _load_scenario(task.scenario)
            ctx = _Context(sc, None, sc.timing.t_d, sc.game.levels, sc.episode.duration)
        _CONTEXTS[key] = ctx
    return ctx


# --------------------------------------------------------------------------- one episode


def run_episode_task(task: EpisodeTask) -> EpisodeResult:
    """Runs one episode: the pure, picklable unit of a campaign.

    Args:
        task: What to run.

    Returns:
        Its findings. The same task always gives the same result.

    Raises:
        CampaignError: The scenario or controller cannot be used.
    """
    ctx = prepare_context(task)
    duration = ctx.duration if task.duration is None else task.duration
    if task.abstract:
        return _abstract_result(task, ctx, duration)
    return _physics_result(task, ctx, duration)


def _percent(units: int | None, levels: int | None) -> float | None:
    if units is None or not levels:
        return None
    return 100.0 * units / levels


def _abstract_result(task: EpisodeTask, ctx: _Context, duration: float) -> EpisodeResult:
    steps = max(1, math.ceil(duration / ctx.t_d - 1e-9))
    faults = {None: ctx.faults, True: ctx.forced_faults, False: None}[task.faults]
    ep = run_abstract_episode(ctx.game, seed=task.seed, steps=steps, faults=faults)
    return EpisodeResult(
        index=task.index, seed=task.seed, mode="abstract", controller=task.controller,
        steps=ep.steps, sim_seconds=ep.steps * ctx.t_d, end=ep.end,
        guarantee_violations=ep.guarantee_violations,
        assumption_violations=ep.assumption_violations, by_clause=ep.by_clause,
        records=tuple(_scale_time(v.to_dict(), ctx.t_d) for v in ep.records),
        deliveries=ep.goal_hits, backlog_min_percent=_percent(ep.track_min, ctx.levels),
        backlog_max_percent=_percent(ep.track_max, ctx.levels), max_goal_gap=ep.max_goal_gap,
        scenario=task.scenario, guarantee_after_assumption=ep.guarantee_after_assumption,
        duration=task.duration, faults=task.faults)


def _scale_time(record: dict[str, Any], t_d: float) -> dict[str, Any]:
    return {**record, "time": record["step"] * t_d}


def _record_dict(r: Any) -> dict[str, Any]:
    if hasattr(r, "to_dict"):
        return dict(r.to_dict())
    if isinstance(r, Mapping):
        return dict(r)
    return asdict(r) if hasattr(r, "__dataclass_fields__") else {"text": str(r)}


def _key_of(r: Mapping[str, Any]) -> str:
    kind, label, line = r.get("kind", "?"), r.get("label") or r.get("formula", "?"), r.get("line")
    return f"{kind}: {label} (line {line})" if line else f"{kind}: {label}"


def _physics_result(task: EpisodeTask, ctx: _Context, duration: float) -> EpisodeResult:
    # MuJoCo is loaded only by physics episodes: abstract campaigns (and their worker
    # processes) start without it.
    from hri_sim.loop.episode import run_episode

    s = run_episode(ctx.scenario, seed=task.seed, duration=duration, controller=task.controller)
    g = [_record_dict(r) for r in getattr(s, "guarantee_violations", ())]
    a = [_record_dict(r) for r in getattr(s, "assumption_violations", ())]
    counts: dict[str, int] = {}
    for r in (*g, *a):
        counts[_key_of(r)] = counts.get(_key_of(r), 0) + 1
    return EpisodeResult(
        index=task.index, seed=task.seed, mode="physics", controller=task.controller,
        steps=int(getattr(s, "spec_steps", 0)), sim_seconds=float(getattr(s, "sim_seconds", 0.0)),
        end=str(getattr(s, "end", "completed")), guarantee_violations=len(g),
        assumption_violations=len(a), by_clause=tuple(sorted(counts.items())),
        records=tuple(g[:10] + a[:10]), deliveries=int(getattr(s, "deliveries", 0)),
        backlog_min_percent=getattr(s, "backlog_min_percent", None),
        backlog_max_percent=getattr(s, "backlog_max_percent", None), scenario=task.scenario,
        guarantee_after_assumption=sum(1 for r in g if r.get("after_assumption_violation")),
        duration=task.duration,
        assumptions=tuple((k, int(v["checked"]), int(v["held"]))
                          for k, v in getattr(s, "assumptions", {}).items()),
        perception=tuple((k, int(v["tp"]), int(v["fp"]), int(v["tn"]), int(v["fn"]))
                         for k, v in getattr(s, "perception", {}).items()),
        robot_person_contacts=int(getattr(s, "robot_person_contacts", 0)),
        teleports=int(getattr(s, "teleports", 0)),
        joint_limit_ratio=getattr(s, "joint_limit_ratio", None),
        max_actuator_force_ratio=getattr(s, "max_actuator_force_ratio", None),
        dropoff_tries=_dropoff_tries(getattr(s, "trace", ())),
        items_lost=sum(1 for place in (getattr(s, "items", None) or {}).values()
                       if place in ("floor", "unknown")),
        joint_limit_joint=str(getattr(s, "joint_limit_joint", "")),
        first_contact=getattr(s, "first_robot_person_contact", None))


def _dropoff_tries(trace: Sequence[Mapping[str, Any]]) -> tuple[int, int, int, int]:
    """(first tries, failed, retries, failed) from an episode's per-step trace."""
    counts = [0, 0, 0, 0]
    for r in trace:
        inputs = r.get("inputs", {})
        tries = inputs.get("tries")
        if tries in (1, 2):
            k = 0 if tries == 1 else 2
            counts[k] += 1
            counts[k + 1] += 0 if inputs.get("S") else 1
    return (counts[0], counts[1], counts[2], counts[3])


def run_chunk(tasks: Sequence[EpisodeTask]) -> list[EpisodeResult]:
    """Runs several tasks in one call (fewer round trips to a worker process)."""
    return [run_episode_task(t) for t in tasks]


def run_chunk_safe(tasks: Sequence[EpisodeTask]) -> list[EpisodeResult | EpisodeError]:
    """Like :func:`run_chunk`, but an episode that raises becomes an :class:`EpisodeError`
    (seed, error, traceback) and the chunk goes on with the next one. What every engine runs."""
    out: list[EpisodeResult | EpisodeError] = []
    for t in tasks:
        try:
            out.append(run_episode_task(t))
        except Exception as e:  # noqa: BLE001 - reported per seed, the campaign goes on
            out.append(EpisodeError(t.index, t.seed, f"{type(e).__name__}: {e}",
                                    traceback.format_exc(), t.duration))
    return out
