"""Campaigns: many seeded episodes (abstract or physics), in parallel, with a table of findings.

The unit of work is the pure, picklable call :func:`run_episode_task` ``(EpisodeTask) ->
EpisodeResult`` of :mod:`hri_sim.loop.tasks`: a task names the scenario file, the seed, the mode
and the controller, and the result carries only plain data. Each worker process builds what the
tasks need once (scenario, game, synthesized strategy, abstract-game caches) and keeps it for the
tasks that follow, so the same function runs unchanged on a local process pool (here,
``engine="local"``), on Ray (:mod:`hri_sim.loop.ray_engine`, ``engine="ray"``) or on Dask
(``client.map``). Seeds come from one ``numpy.random.SeedSequence``; results are gathered in
seed order, so the same campaign gives the same summary whatever the engine and the number of
workers (only the timing fields differ). Every engine runs :func:`run_chunk_safe`: an episode
that raises comes back as an :class:`EpisodeError` (seed, traceback) and the others go on.
"""

from __future__ import annotations

import gc
import multiprocessing
import os
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

from hri_sim.cell.perception import confusion_dict, gl_used
from hri_sim.errors import CampaignError
from hri_sim.game.monitors import merge_assumption_stats
from hri_sim.loop.controllers import CONTROLLERS
from hri_sim.loop.tasks import (
    EpisodeError,
    EpisodeResult,
    EpisodeTask,
    derive_seeds,
    prepare_context,
    replay_command,
    run_chunk,
    run_chunk_safe,
    run_episode_task,
)

__all__ = [
    "CONTROLLERS",
    "ENGINES",
    "CampaignError",
    "CampaignInterrupted",
    "CampaignSummary",
    "EpisodeError",
    "EpisodeResult",
    "EpisodeTask",
    "derive_seeds",
    "replay_command",
    "run_campaign",
    "run_chunk",
    "run_chunk_safe",
    "run_episode_task",
    "summarize",
]

ENGINES = ("local", "ray")
"""Where a campaign's episodes run: this machine's process pool, or Ray (local or a cluster)."""
_MAX_FAILURES = 20
TIMING_FIELDS = ("wall_seconds", "episodes_per_second", "workers", "engine")
"""Summary fields that depend on the machine, not on the campaign (left out of comparisons)."""


class CampaignInterrupted(KeyboardInterrupt):
    """Ctrl-C during a campaign: the unfinished episodes were cancelled.

    Attributes:
        summary: The summary of the episodes that finished (``interrupted`` set).
        results: Their results, in campaign order.
    """

    def __init__(self, summary: CampaignSummary, results: list[EpisodeResult]) -> None:
        super().__init__(f"campaign interrupted: {summary.episodes} of "
                         f"{summary.episodes_planned} episodes finished")
        self.summary = summary
        self.results = results


# --------------------------------------------------------------------------- the campaign


@dataclass(frozen=True)
class CampaignSummary:
    """Aggregated findings of a campaign (``to_dict`` is the ``--summary`` JSON).

    Attributes:
        scenario, mode, controller, seed: What ran.
        episodes: Number of episodes.
        workers: Worker processes used.
        wall_seconds: Wall time of the whole campaign, s.
        episodes_per_second: ``episodes / wall_seconds``.
        guarantee_violations: Total over all episodes.
        guarantee_violations_after_assumption: How many of them followed an assumption
            violation in their episode (the controller's proof did not cover them).
        assumption_violations: Total over all episodes.
        episodes_with_guarantee_violation: Episodes with at least one.
        episodes_with_assumption_violation: Episodes with at least one.
        failing_seeds: Seeds of the episodes with a guarantee violation, in campaign order.
        assumption_seeds: Seeds of the episodes with an assumption violation.
        by_formula: ``{clause key: {"count": n, "episodes": m, "seed": s, "replay": cmd}}``:
            ``seed`` is the first episode (in campaign order) with that finding, ``replay`` the
            command that replays it.
        first_failures: For the first failing episodes: seed, first violation, replay command.
        first_assumption_failures: The same for the first episodes with a broken assumption.
        backlog_min_percent, backlog_max_percent: Worst backlog over all episodes.
        deliveries: Completed delivery cycles over all episodes.
        deliveries_per_hour: Per simulated hour.
        spec_steps: Spec steps over all episodes.
        sim_seconds: Simulated time over all episodes.
        ends: ``{end reason: episodes}``.
        max_goal_gap: Abstract mode: longest run of steps without the goal in any episode.
        seeds: All episode seeds, in order.
        engine: Where the episodes ran (``"local"`` or ``"ray"``; a timing field).
        episodes_planned: Episodes the campaign was asked for (``episodes`` counts those
            that finished).
        errors: Episodes that raised, in campaign order: seed, index, error, replay
            command, traceback (``detail``).
        interrupted: Ctrl-C stopped the campaign before every episode finished.
        guarantee_violations_all_assumptions_held: Guarantee violations in episodes where no
            assumption had broken yet (the controller's proof covers them: must be 0).
        assumptions: Physics: per assumption ``{checked, held, rate, episodes_broken}`` summed
            over the episodes (rate = held / checked spec steps).
        perception: Physics: per detector decision ``{tp, fp, tn, fn, precision, recall}``.
        robot_person_contacts: Physics: control ticks with a robot-person contact, summed.
        physics: Physics: the robot and item flow (issue 12): ``teleports`` (summed) and
            ``teleports_max`` (per episode; both must be 0), ``joint_limit_ratio`` and
            ``max_actuator_force_ratio`` (max over the episodes; must be <= 1), drop-off
            ``first_tries``/``first_failed``/``retries``/``retries_failed`` with
            ``p_not_s_first``/``p_not_s_retry``, ``at_most_two_tries_held`` (the share of
            failed first tries whose retry succeeded, as the spec assumes), ``items_lost``.
            Empty in abstract mode.
    """

    scenario: str
    mode: str
    controller: str
    seed: int
    episodes: int
    workers: int
    wall_seconds: float
    episodes_per_second: float
    guarantee_violations: int
    guarantee_violations_after_assumption: int
    assumption_violations: int
    episodes_with_guarantee_violation: int
    episodes_with_assumption_violation: int
    failing_seeds: tuple[int, ...]
    assumption_seeds: tuple[int, ...]
    by_formula: dict[str, dict[str, int]]
    first_failures: tuple[dict[str, Any], ...]
    backlog_min_percent: float | None
    backlog_max_percent: float | None
    deliveries: int
    deliveries_per_hour: float
    spec_steps: int
    sim_seconds: float
    ends: dict[str, int]
    max_goal_gap: int | None
    seeds: tuple[int, ...] = field(repr=False, default=())
    engine: str = "local"
    episodes_planned: int | None = None
    errors: tuple[dict[str, Any], ...] = ()
    interrupted: bool = False
    guarantee_violations_all_assumptions_held: int = 0
    assumptions: dict[str, dict[str, Any]] = field(default_factory=dict)
    perception: dict[str, dict[str, Any]] = field(default_factory=dict)
    robot_person_contacts: int = 0
    first_assumption_failures: tuple[dict[str, Any], ...] = ()
    physics: dict[str, Any] = field(default_factory=dict)

    def to_dict(self, timing: bool = True) -> dict[str, Any]:
        """JSON-ready dictionary; ``timing=False`` drops the machine-dependent fields."""
        d = asdict(self)
        d["failing_seeds"] = list(self.failing_seeds)
        d["assumption_seeds"] = list(self.assumption_seeds)
        d["seeds"] = list(self.seeds)
        d["first_failures"] = list(self.first_failures)
        d["errors"] = list(self.errors)
        d["first_assumption_failures"] = list(self.first_assumption_failures)
        if not timing:
            for k in TIMING_FIELDS:
                d.pop(k, None)
        return d


def summarize(results: Sequence[EpisodeResult], *, scenario: str, seed: int, workers: int,
              wall_seconds: float, abstract: bool, controller: str, engine: str = "local",
              planned: int | None = None, errors: Sequence[EpisodeError] = (),
              interrupted: bool = False) -> CampaignSummary:
    """Aggregates episode results (in campaign order) into a :class:`CampaignSummary`.

    `planned` is the number of episodes asked for (default: as many as there are results and
    errors); `errors` the episodes that raised (reported with their replay commands)."""
    by: dict[str, dict[str, int]] = {}
    ends: dict[str, int] = {}
    for r in results:
        for key, n in r.by_clause:
            entry = by.setdefault(key, {"count": 0, "episodes": 0, "seed": r.seed, "replay":
                                        replay_command(scenario, r.seed, r.controller, abstract,
                                                       r.duration, r.faults)})
            entry["count"] += n
            entry["episodes"] += 1
        reason = r.end.split(":")[0]
        ends[reason] = ends.get(reason, 0) + 1
    failing = [r for r in results if r.guarantee_violations]
    mins = [r.backlog_min_percent for r in results if r.backlog_min_percent is not None]
    maxs = [r.backlog_max_percent for r in results if r.backlog_max_percent is not None]
    gaps = [r.max_goal_gap for r in results if r.max_goal_gap is not None]
    sim = sum(r.sim_seconds for r in results)
    deliveries = sum(r.deliveries for r in results)
    return CampaignSummary(
        scenario=scenario, mode="abstract" if abstract else "physics", controller=controller,
        seed=seed, episodes=len(results), workers=workers, wall_seconds=wall_seconds,
        episodes_per_second=len(results) / wall_seconds if wall_seconds > 0 else 0.0,
        guarantee_violations=sum(r.guarantee_violations for r in results),
        guarantee_violations_after_assumption=sum(r.guarantee_after_assumption for r in results),
        assumption_violations=sum(r.assumption_violations for r in results),
        episodes_with_guarantee_violation=len(failing),
        episodes_with_assumption_violation=sum(1 for r in results if r.assumption_violations),
        failing_seeds=tuple(r.seed for r in failing),
        assumption_seeds=tuple(r.seed for r in results if r.assumption_violations),
        by_formula=dict(sorted(by.items())),
        first_failures=tuple(_failure_entry(r, scenario, abstract)
                             for r in failing[:_MAX_FAILURES]),
        first_assumption_failures=tuple(
            _failure_entry(r, scenario, abstract, "assumption")
            for r in [r for r in results if r.assumption_violations][:_MAX_FAILURES]),
        backlog_min_percent=min(mins) if mins else None,
        backlog_max_percent=max(maxs) if maxs else None,
        deliveries=deliveries, deliveries_per_hour=3600.0 * deliveries / sim if sim else 0.0,
        spec_steps=sum(r.steps for r in results), sim_seconds=sim, ends=dict(sorted(ends.items())),
        max_goal_gap=max(gaps) if gaps else None, seeds=tuple(r.seed for r in results),
        engine=engine,
        episodes_planned=len(results) + len(errors) if planned is None else planned,
        errors=tuple(_error_entry(e, scenario, abstract, controller)
                     for e in sorted(errors, key=lambda e: e.index)),
        interrupted=interrupted,
        guarantee_violations_all_assumptions_held=sum(
            r.guarantee_violations - r.guarantee_after_assumption for r in results),
        assumptions=_merge_assumptions(results),
        perception=_merge_perception(results),
        robot_person_contacts=sum(r.robot_person_contacts for r in results),
        physics={} if abstract else _merge_physics(results))


def _merge_physics(results: Sequence[EpisodeResult]) -> dict[str, Any]:
    t1, f1, t2, f2 = (sum(r.dropoff_tries[k] for r in results) for k in range(4))
    limits = [r.joint_limit_ratio for r in results if r.joint_limit_ratio is not None]
    forces = [r.max_actuator_force_ratio for r in results
              if r.max_actuator_force_ratio is not None]
    return {
        "teleports": sum(r.teleports for r in results),
        "teleports_max": max((r.teleports for r in results), default=0),
        "joint_limit_ratio": max(limits) if limits else None,
        "max_actuator_force_ratio": max(forces) if forces else None,
        "first_tries": t1, "first_failed": f1, "retries": t2, "retries_failed": f2,
        "p_not_s_first": f1 / t1 if t1 else None,
        "p_not_s_retry": f2 / t2 if t2 else None,
        "at_most_two_tries_held": (f1 - f2) / f1 if f1 else None,
        "items_lost": sum(r.items_lost for r in results),
        # the episodes that broke a physical rule, each with its replay command
        "episodes_out_of_bounds": [
            {"seed": r.seed, "joint_limit_ratio": r.joint_limit_ratio,
             "joint_limit_joint": r.joint_limit_joint,
             "robot_person_contacts": r.robot_person_contacts, "first_contact": r.first_contact,
             "teleports": r.teleports, "items_lost": r.items_lost,
             "replay": replay_command(r.scenario, r.seed, r.controller, False, r.duration)}
            for r in results
            if (r.joint_limit_ratio or 0.0) > 1.0 or r.robot_person_contacts or r.teleports
            or r.items_lost],
    }


def _merge_assumptions(results: Sequence[EpisodeResult]) -> dict[str, dict[str, Any]]:
    return merge_assumption_stats(
        [{k: {"checked": c, "held": h} for k, c, h in r.assumptions} for r in results])


def _merge_perception(results: Sequence[EpisodeResult]) -> dict[str, dict[str, Any]]:
    totals: dict[str, list[int]] = {}
    for r in results:
        for name, *counts in r.perception:
            t = totals.setdefault(name, [0, 0, 0, 0])
            for k, n in enumerate(counts):
                t[k] += n
    return {name: confusion_dict(*t) for name, t in totals.items()}


def _error_entry(e: EpisodeError, scenario: str, abstract: bool,
                 controller: str) -> dict[str, Any]:
    return {"seed": e.seed, "index": e.index, "error": e.error,
            "replay": replay_command(scenario, e.seed, controller, abstract, e.duration),
            "detail": e.detail}


def _failure_entry(r: EpisodeResult, scenario: str, abstract: bool,
                   kind: str = "guarantee") -> dict[str, Any]:
    first = r.first(kind) or {}
    return {"seed": r.seed, "index": r.index, "step": first.get("step"),
            "time": first.get("time"), "label": first.get("label"),
            "formula": first.get("formula"), "line": first.get("line"),
            "values": first.get("values"),
            "replay": replay_command(scenario, r.seed, r.controller, abstract, r.duration,
                                     r.faults)}


def _chunks(tasks: Sequence[EpisodeTask], size: int) -> list[list[EpisodeTask]]:
    return [list(tasks[i:i + size]) for i in range(0, len(tasks), size)]


def _mp_context() -> Any:
    """fork (workers inherit the parent's built context) where safe, else forkserver/spawn."""
    if _forks():
        return multiprocessing.get_context("fork")
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


def _progress(total: int, enabled: bool) -> Any:
    return tqdm(total=total, file=sys.stderr, disable=not enabled, unit="ep",
                dynamic_ncols=True, leave=False)


def run_campaign(scenario: str | Path, episodes: int, *, seed: int = 0, workers: int | None = None,
                 abstract: bool = False, controller: str = "synthesized",
                 duration: float | None = None, faults: bool | None = None,
                 progress: bool = False, chunk_size: int | None = None,
                 seeds: Iterable[int] | None = None,
                 on_result: Callable[[EpisodeResult], None] | None = None,
                 engine: str = "local", address: str | None = None) -> tuple[
                     CampaignSummary, list[EpisodeResult]]:
    """Runs a campaign of seeded episodes.

    Args:
        scenario: Scenario TOML (or a spec file, abstract mode only).
        episodes: Number of episodes (ignored when `seeds` is given).
        seed: Campaign seed; episode seeds are :func:`derive_seeds` ``(seed, episodes)``.
        workers: Worker processes (default: the CPU count; on a Ray cluster, its CPUs);
            1 runs in this process (local engine).
        abstract: Play the spec-level game instead of physics.
        controller: ``"synthesized"`` or ``"naive"``.
        duration: Simulated seconds per episode (default: the scenario's).
        faults: Abstract mode: force fault injection on/off (default: the scenario's).
        progress: Show a progress bar on stderr.
        chunk_size: Episodes per task sent to a worker (default: about 8 chunks per worker
            in abstract mode, 1 in physics).
        seeds: Explicit episode seeds instead of derived ones.
        on_result: Called with each result as it arrives (any order).
        engine: ``"local"`` (a process pool on this machine) or ``"ray"``
            (:mod:`hri_sim.loop.ray_engine`; Ray is imported only then).
        address: Ray engine: the cluster to join (``ray.init(address=...)``; default: the
            ``RAY_ADDRESS`` variable, else a fresh local Ray instance).

    Returns:
        The summary and the per-episode results in campaign order. Episodes that raised are
        left out of the results and listed in ``summary.errors`` (seed, error, replay command);
        the others still run.

    Raises:
        CampaignError: Bad arguments, scenario or controller.
        CampaignInterrupted: Ctrl-C; it carries the summary of the episodes that finished.
    """
    path = str(scenario)
    if controller not in CONTROLLERS:
        raise CampaignError(f"unknown controller {controller!r} (choose {', '.join(CONTROLLERS)})")
    if engine not in ENGINES:
        raise CampaignError(f"unknown engine {engine!r} (choose {', '.join(ENGINES)})")
    if duration is not None and duration <= 0:
        raise CampaignError(f"duration must be > 0 seconds, got {duration}")
    if chunk_size is not None and chunk_size < 1:
        raise CampaignError(f"chunk size must be >= 1 episode, got {chunk_size}")
    if address is not None and engine != "ray":
        raise CampaignError("an address needs --engine ray")
    seed_list = list(seeds) if seeds is not None else derive_seeds(seed, episodes)
    tasks = [EpisodeTask(path, s, i, abstract, controller, duration, faults)
             for i, s in enumerate(seed_list)]
    if tasks:
        prepare_context(tasks[0])  # fail early in this process; forked workers inherit it
    runner = (_LocalEngine(workers) if engine == "local" or not tasks  # nothing: no Ray
              else _ray_engine(workers, address))
    results: list[EpisodeResult | None] = [None] * len(tasks)
    errors: list[EpisodeError] = []
    bar = _progress(len(tasks), progress)
    start = time.perf_counter()
    interrupted, n_workers = False, 1
    try:
        with runner:
            n_workers = max(1, min(runner.workers, max(1, len(tasks))))
            size = chunk_size or (max(1, len(tasks) // (8 * n_workers)) if abstract else 1)
            runner.map(_chunks(tasks, size), n_workers, abstract,
                       lambda batch: _collect(batch, results, errors, on_result, bar))
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    wall = time.perf_counter() - start
    done = [r for r in results if r is not None]
    summary = summarize(done, scenario=path, seed=seed, workers=n_workers,
                        wall_seconds=wall, abstract=abstract, controller=controller,
                        engine=engine, planned=len(tasks), errors=errors,
                        interrupted=interrupted)
    if interrupted:
        raise CampaignInterrupted(summary, done)
    return summary, done


def _ray_engine(workers: int | None, address: str | None) -> Any:
    try:
        from hri_sim.loop.ray_engine import RayEngine
    except ImportError as e:
        raise CampaignError(f"--engine ray needs Ray: pip install 'hri-cell[ray]' ({e})") from None
    return RayEngine(workers, address)


class _LocalEngine:
    """This machine: a process pool (forked where safe), or this process for one worker."""

    def __init__(self, workers: int | None) -> None:
        self.workers = workers or os.cpu_count() or 1

    def __enter__(self) -> _LocalEngine:
        return self

    def __exit__(self, *exc: object) -> None:
        gc.unfreeze()

    def map(self, chunks: list[list[EpisodeTask]], workers: int, abstract: bool,
            on_batch: Callable[[list[EpisodeResult | EpisodeError]], None]) -> None:
        """Runs every chunk, calling `on_batch` with each chunk's outcomes as it finishes."""
        if abstract and workers > 1 and len(chunks) > workers and _forks():
            # Warm this process's caches with the first chunk: forked workers inherit them.
            on_batch(run_chunk_safe(chunks.pop(0)))
            gc.freeze()  # keep the inherited objects out of the children's collections
        for batch in _execute(chunks, workers):
            on_batch(batch)


def _collect(batch: list[EpisodeResult | EpisodeError], results: list[EpisodeResult | None],
             errors: list[EpisodeError], on_result: Callable[[EpisodeResult], None] | None,
             bar: Any) -> None:
    for r in batch:
        if results[r.index] is not None or any(e.index == r.index for e in errors):
            raise RuntimeError(f"episode {r.index} (seed {r.seed}) came back twice")
        if isinstance(r, EpisodeError):
            errors.append(r)
            continue
        results[r.index] = r
        if on_result is not None:
            on_result(r)
    bar.update(len(batch))


def _forks() -> bool:
    """Whether workers are forked (Python 3.11 on POSIX); later Pythons warn about forking
    threaded processes, so they get spawn-safe tasks in fresh interpreters instead. Nor once
    this process has rendered the head camera: EGL does not survive a fork (the forked
    workers hang in their first render)."""
    if gl_used():
        return False
    return sys.version_info < (3, 12) and "fork" in multiprocessing.get_all_start_methods()


POOL_RESTARTS = 3
"""Times the local engine replaces a process pool whose worker died (killed, out of memory)."""


def _execute(chunks: list[list[EpisodeTask]],
             workers: int) -> Iterable[list[EpisodeResult | EpisodeError]]:
    """Runs the chunks, yielding each one's outcomes as it finishes.

    A worker process that dies (SIGKILL, the out-of-memory killer) breaks the whole pool: every
    chunk not yet finished fails with ``BrokenProcessPool``. Those chunks are resubmitted to a
    fresh pool (up to `POOL_RESTARTS` times); a finished chunk is never run again, so nothing is
    lost or counted twice. Past the last restart each unfinished episode becomes an
    :class:`EpisodeError` that says so, and the campaign reports the rest.
    """
    if workers == 1:
        for c in chunks:
            yield run_chunk_safe(c)
        return
    pending = dict(enumerate(chunks))
    restarts = 0
    while pending:
        pool = ProcessPoolExecutor(max_workers=min(workers, len(pending)),
                                   mp_context=_mp_context())
        broken: BaseException | None = None
        try:
            futures = {pool.submit(run_chunk_safe, c): i for i, c in pending.items()}
            for f in as_completed(futures):
                try:
                    batch = f.result()
                except BrokenProcessPool as e:
                    broken = e
                    continue
                del pending[futures[f]]
                yield batch
        except BaseException:  # an error or Ctrl-C: do not wait for the remaining episodes
            pool.shutdown(wait=False, cancel_futures=True)
            raise
        pool.shutdown(wait=True)
        if broken is None:
            return
        restarts += 1
        if restarts > POOL_RESTARTS:
            why = (f"WorkerLost: a worker process died (killed or out of memory) "
                   f"{restarts} times; the episode was not finished")
            for c in pending.values():
                yield [EpisodeError(t.index, t.seed, why, repr(broken), t.duration) for t in c]
            return


# --------------------------------------------------------------------------- printing


def _rate(x: float | None) -> str:
    return "n/a" if x is None else f"{100.0 * x:.1f} %"


def _ratio(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.3f}"


def format_table(summary: CampaignSummary) -> str:
    """The human report: findings by formula, worst backlog, throughput."""
    s = summary
    lines = [
        f"campaign {s.scenario}: {s.episodes} {s.mode} episodes, controller {s.controller}, "
        f"seed {s.seed}, {s.workers} worker(s)",
        f"  {s.wall_seconds:.2f} s wall, {s.episodes_per_second:.1f} episodes/s, "
        f"{s.spec_steps} spec steps, {s.sim_seconds / 3600.0:.1f} simulated hours",
        f"  guarantee violations: {s.guarantee_violations} in "
        f"{s.episodes_with_guarantee_violation} episode(s) "
        f"({s.guarantee_violations_after_assumption} after an assumption violation); "
        f"assumption violations: "
        f"{s.assumption_violations} in {s.episodes_with_assumption_violation} episode(s)",
    ]
    if s.by_formula:
        width = max(len(k) for k in s.by_formula)
        lines.append(f"  {'violated formula'.ljust(width)}  {'count':>8}  {'episodes':>8}  "
                     f"first seed")
        for key, e in s.by_formula.items():
            lines.append(f"  {key.ljust(width)}  {e['count']:>8}  {e['episodes']:>8}  "
                         f"{e.get('seed', '')}")
            if e.get("replay"):
                lines.append(f"      replay: {e['replay']}")
    else:
        lines.append("  no violations found")
    lo, hi = s.backlog_min_percent, s.backlog_max_percent
    if lo is not None and hi is not None:
        lines.append(f"  backlog: min {lo:.1f} %, max {hi:.1f} %")
    lines.append(f"  throughput: {s.deliveries} deliveries, "
                 f"{s.deliveries / max(1, s.episodes):.2f} per episode, "
                 f"{s.deliveries_per_hour:.1f} per simulated hour")
    if s.max_goal_gap is not None:
        lines.append(f"  longest wait for the goal: {s.max_goal_gap} steps")
    lines.append("  episode ends: " + ", ".join(f"{k} {v}" for k, v in s.ends.items()))
    if s.assumptions:
        lines.append(f"  guarantee violations while every assumption held: "
                     f"{s.guarantee_violations_all_assumptions_held}; robot-person contacts: "
                     f"{s.robot_person_contacts}")
        lines.append("  assumption held on (spec steps):  " + ", ".join(
            f"{k} {_rate(v['rate'])}" for k, v in s.assumptions.items()))
    if s.physics:
        ph = s.physics
        lines.append(
            f"  teleports: {ph['teleports']} (at most {ph['teleports_max']} in an episode); "
            f"joint limit ratio {_ratio(ph['joint_limit_ratio'])}, actuator force ratio "
            f"{_ratio(ph['max_actuator_force_ratio'])}; items lost {ph['items_lost']}")
        for e in ph.get("episodes_out_of_bounds", [])[:_MAX_FAILURES]:
            contact = e["first_contact"]
            first = (f" (first at {contact['time']} s: {contact['pairs']})" if contact else "")
            lines.append(
                f"  OUT OF BOUNDS seed {e['seed']}: joint limit ratio "
                f"{_ratio(e['joint_limit_ratio'])} ({e['joint_limit_joint']}), "
                f"{e['robot_person_contacts']} contact ticks{first}, {e['teleports']} teleports, "
                f"{e['items_lost']} items lost  -> replay: {e['replay']}")
        lines.append(
            f"  drop-off: P(not S) {_rate(ph['p_not_s_first'])} of {ph['first_tries']} first "
            f"tries, {_rate(ph['p_not_s_retry'])} of {ph['retries']} retries; at most two "
            f"tries held for {_rate(ph['at_most_two_tries_held'])} of the failed first tries")
    if s.perception:
        lines.append("  perception (precision / recall):  " + ", ".join(
            f"{k} {_rate(v['precision'])} / {_rate(v['recall'])}"
            for k, v in s.perception.items()))
    for f in s.first_failures[:5]:
        lines.append(f"  FAIL seed {f['seed']} step {f['step']}: {f['label']}: {f['formula']}"
                     f"  -> replay: {f['replay']}")
    if s.errors:
        lines.append(f"  {len(s.errors)} episode(s) raised and are left out of the figures above:")
    for e in s.errors[:_MAX_FAILURES]:
        lines.append(f"  ERROR seed {e['seed']} (episode {e['index']}): {e['error']}"
                     f"  -> replay: {e['replay']}")
    if s.interrupted:
        lines.append(f"  INTERRUPTED: {s.episodes} of {s.episodes_planned} episodes finished "
                     "(the rest were cancelled); the figures cover those that finished")
    for f in s.first_assumption_failures[:5]:
        lines.append(f"  ASSUMPTION BROKEN seed {f['seed']} step {f['step']}: {f['label']}: "
                     f"{f['formula']}  -> replay: {f['replay']}")
    return "\n".join(lines)
