"""Benchmark: whole-process CPU time and peak memory of ``gr1-synth solve`` against Slugs.

Usage::

    python scripts/bench_e2e.py [--slugs PATH] [--slugs-compiler PATH] [--rounds 3]
        [--families slugs work int] [--quick] [--policies] [--strategies]
        [--out docs/bench_e2e.md] [--json FILE] [--workdir DIR] [--from-checkout | --ours CMD]

Every case is a spec file; each round runs every case once with each tool as a separate process
(rounds rotate the case order and alternate which tool goes first), measuring that process's
user + system CPU time and peak resident memory (``os.wait4``). Cases on which some process
needs over ``--heavy-cpu`` seconds (30) get ``--heavy-rounds`` rounds (1). The table shows
medians over rounds and the ratio ours / Slugs of the CPU medians; the summary gives the
geometric mean of the ratios, the worst case, the cases where Slugs needs over 1 s, and the
machine load.

Families:

* ``slugs``: the GR(1) examples Slugs ships (``../shared/benchmarks/slugs-examples``, skipped
  with a note when absent; rows marked ``n/a`` in its ``expected.csv`` are left out).
* ``work``: the work-delivery game written by ``python -m hri_sim spec`` for N = 3..8 stations
  and L = 30..240 backlog levels, every backlog quantity scaled with L as in
  ``scripts/scaling_table.py``, each once with the realizable initial backlogs
  (``--initial-backlog auto``) and once with a free initial backlog (unrealizable).
* ``int``: a generated integer-heavy family, the cinderella-stepmother safety game (Bodlaender,
  Hurkens, Kusters, Staals, Woeginger and Zantema, "Cinderella versus the wicked stepmother",
  2012; one of the benchmark families of Slugs' authors): n buckets of capacity b, each step the
  stepmother pours at most p units in total, then Cinderella empties c adjacent buckets
  (cyclically); no bucket may overflow.

Slugs (https://github.com/VerifiableRobotics/slugs) reads ``.slugsin``; structured specs are
translated once, before any timing, with Slugs' own ``tools/StructuredSlugsParser/compiler.py``
(found next to the binary or given by ``--slugs-compiler``); only the solver process is timed for
Slugs, while ours is timed from its own structured-format parser on. Without a Slugs binary
(``--slugs``, or ``slugs`` on PATH) the Slugs columns come from ``--recorded FILE`` (a JSON file
written by an earlier run's ``--json``), marked as recorded.

Our solver runs as a user runs it: the ``gr1-synth`` console script of an installed copy of
this checkout (:func:`installed_copy`: a wheel built from the checkout, installed into a fresh
venv in the work folder, which sees the current environment's third-party packages). A
development venv's editable install adds a start-up hook to every Python process (about 16 ms
here); ``--from-checkout`` times ``python -m synthesis`` in the current venv with that hook,
``--ours CMD`` any other command. Every process runs in the work folder. An untimed warm-up
run of each case lets Python write its bytecode caches (the benchmark unsets
PYTHONDONTWRITEBYTECODE for its children) and fills the file cache for both tools.

``--policies`` also times our solver under each BDD reordering policy (``--reorder adaptive``,
``always``, ``compile``) in the same rounds and reports adaptive / min(always, compile).
``--strategies`` also times explicit strategy extraction on the largest cases (ours:
``gr1-synth strategy --format slugs-json``; Slugs: ``--explicitStrategy --jsonOutput``).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED_EXAMPLES = ROOT.parent / "shared" / "benchmarks" / "slugs-examples"

EXIT_REALIZABLE, EXIT_UNREALIZABLE = 0, 3

WORK_POSITIONS = (3, 4, 5, 6, 7, 8)
WORK_LEVELS = (30, 60, 120, 240)
QUICK_POSITIONS = (3, 5, 8)
QUICK_LEVELS = (30, 120)

# (buckets n, adjacent buckets emptied c, capacity b, stepmother's pour p)
CINDERELLA = ((5, 2, 6, 4), (5, 2, 7, 4), (6, 1, 14, 5), (6, 1, 15, 5), (6, 2, 13, 6),
              (6, 2, 14, 6), (6, 3, 10, 6), (6, 3, 11, 6))
QUICK_CINDERELLA = ((5, 2, 6, 4), (6, 1, 14, 5))

# realizable cases with the largest explicit strategies that both tools extract in minutes
# (basicEvasion: ours about 2 minutes, Slugs over half an hour of CPU; run it with --cases)
STRATEGY_CASES = ("two_customer_waiter", "cinderella_n5c2_7_by_4", "work_n5_l240_slow_auto",
                  "work_n4_l240_slow_auto", "basicEvasion")


@dataclass
class Case:
    """One spec in the benchmark."""

    name: str
    family: str
    spec: Path
    slugsin: Path | None = None  # Slugs' input (the spec itself when it is .slugsin)
    expected: str | None = None  # Slugs' recorded verdict, when the family has one


@dataclass
class Run:
    """One timed process."""

    cpu: float
    rss_mb: float
    verdict: str
    detail: str = ""  # for strategy runs of ours: "N nodes, M transitions"


@dataclass
class Row:
    """Medians of one tool configuration on one case."""

    tool: str
    case: str
    family: str
    runs: list[Run] = field(default_factory=list)

    @property
    def cpu(self) -> float:
        return statistics.median(r.cpu for r in self.runs)

    @property
    def rss_mb(self) -> float:
        return max(r.rss_mb for r in self.runs)

    @property
    def verdict(self) -> str:
        verdicts = {r.verdict for r in self.runs}
        if len(verdicts) == 1:
            return verdicts.pop()
        return "inconsistent:" + ",".join(sorted(verdicts))


# --------------------------------------------------------------------------- processes


def timed(cmd: Sequence[str], *, env: dict[str, str] | None = None,
          timeout: float = 3600.0, cwd: Path | None = None
          ) -> tuple[float, float, int, str, str]:
    """Runs `cmd` in its own process; returns (CPU s, peak RSS MB, exit code, stdout, stderr).

    The process runs in `cwd` (the benchmark's work folder, so neither tool reads or writes
    the caller's folder) and is reaped with ``os.wait4``, which returns the rusage of exactly
    that child (user + system time, ``ru_maxrss``).
    """
    import tempfile

    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        child = subprocess.Popen(list(cmd), env=env if env is not None else dict(os.environ),
                                 cwd=cwd, stdin=subprocess.DEVNULL, stdout=out, stderr=err)
        pid = child.pid
        child.returncode = 0  # reaped below by os.wait4; keeps Popen from waiting again
        start = time.monotonic()
        while True:
            done, status, usage = os.wait4(pid, os.WNOHANG)
            if done:
                break
            if time.monotonic() - start > timeout:
                os.kill(pid, 9)
                _, status, usage = os.wait4(pid, 0)
                break
            time.sleep(0.002)
        code = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        return (usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, code, out.read(),
                err.read())


def ours_env() -> dict[str, str]:
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *filter(None, [env.get("PYTHONPATH")])])
    return env


def installed_copy(workdir: Path) -> Path:
    """Installs this checkout as a user gets it and returns its ``gr1-synth`` console script.

    A development venv holds the project as an *editable* install, whose start-up hook (a
    ``.pth`` file importing a meta-path finder, with ``importlib.metadata`` and ``pathlib``)
    runs in every Python process of that venv, ``gr1-synth`` or not: about 16 ms CPU here, more
    than Slugs' whole run on a small spec. A user's ``pip install hri-cell`` has no such hook.
    So the benchmark builds a wheel of the checkout (``pip wheel --no-deps``), makes a fresh
    venv in `workdir`, installs the wheel there the normal way (pip writes the console script,
    as for a user) and lets that venv see the current environment's third-party packages (dd,
    numpy, ...) through a plain path line in a ``.pth`` file (no import line, so no hook). The
    copy is rebuilt on every run, so it is always the checkout's current code.
    """
    import sysconfig

    venv, wheels = workdir / "venv", workdir / "wheel"
    shutil.rmtree(venv, ignore_errors=True)
    shutil.rmtree(wheels, ignore_errors=True)

    def run(cmd: list[str]) -> subprocess.CompletedProcess[str]:
        return subprocess.run(cmd, capture_output=True, text=True, check=False)

    steps = [
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
         "--wheel-dir", str(wheels), str(ROOT)],
        [sys.executable, "-m", "venv", str(venv)],
    ]
    for cmd in steps:
        done = run(cmd)
        if done.returncode != 0:
            raise SystemExit(f"bench_e2e: installing the checkout failed: {' '.join(cmd)}\n"
                             f"{done.stderr.strip()[-2000:]}")
    python = venv / "bin" / "python"
    site = run([str(python), "-c", "import sysconfig; "
                "print(sysconfig.get_paths()['purelib'])"]).stdout.strip()
    here = sysconfig.get_paths()
    deps = dict.fromkeys([here["purelib"], here["platlib"]])
    Path(site, "_bench_e2e_deps.pth").write_text("\n".join(deps) + "\n", encoding="utf-8")
    cmd = [str(python), "-m", "pip", "install", "--quiet", "--no-deps", "--no-index",
           *map(str, sorted(wheels.glob("*.whl")))]
    done = run(cmd)
    script = venv / "bin" / "gr1-synth"
    if done.returncode != 0 or not script.exists():
        raise SystemExit(f"bench_e2e: installing the wheel failed: {' '.join(cmd)}\n"
                         f"{done.stderr.strip()[-2000:]}")
    return script


def installed_env() -> dict[str, str]:
    """The environment for the installed copy: nothing of the checkout on PYTHONPATH."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env.pop("PYTHONPATH", None)
    return env


def ours_verdict(code: int, err: str) -> str:
    if code == EXIT_REALIZABLE:
        return "realizable"
    if code == EXIT_UNREALIZABLE:
        return "unrealizable"
    return f"error {code}: {err.strip().splitlines()[-1] if err.strip() else ''}"


def slugs_verdict(code: int, out: str, err: str) -> str:
    text = out + err
    if "Specification is realizable" in text:
        return "realizable"
    if "Specification is unrealizable" in text:
        return "unrealizable"
    tail = text.strip().splitlines()[-1] if text.strip() else ""
    return f"error {code}: {tail}"


# --------------------------------------------------------------------------- cases


def slugs_cases(examples: Path) -> list[Case]:
    cases = []
    with (examples / "expected.csv").open() as f:
        for row in csv.DictReader(f):
            if row["realizable"] not in ("realizable", "unrealizable"):
                continue
            path = examples / row["file"]
            cases.append(Case(Path(row["file"]).stem, "slugs", path, expected=row["realizable"]))
    return cases


def work_params(n: int, levels: int, move_per_30: int = 2) -> list[str]:
    s = levels // 30
    return ["--positions", str(n), "--levels", str(levels), "--delta", str(levels // 2),
            "--move-decrease", str(move_per_30 * s), "--dropoff-decrease", str(5 * s),
            "--bl-max", str(round(26 * levels / 30))]


def work_cases(workdir: Path, positions: Sequence[int], levels: Sequence[int]) -> list[Case]:
    """Two games per (N, L): realizable initial backlogs ('auto', with the paper's rates, or
    with the worker half as fast while the robot travels when the paper's rates leave none, as
    in scripts/scaling_table.py's 'slow-travel' family) and a free initial backlog."""
    cases = []
    env = ours_env()
    for lv in levels:
        for n in positions:
            for init in ("auto", "free"):
                for move, tag in ((2, ""), (1, "_slow")):
                    name = f"work_n{n}_l{lv}{tag}_{init}"
                    path = workdir / f"{name}.structuredslugs"
                    if not path.exists():
                        cmd = [sys.executable, "-m", "hri_sim", "spec",
                               *work_params(n, lv, move), "--initial-backlog", init,
                               "--out", str(path)]
                        done = subprocess.run(cmd, env=env, capture_output=True, text=True,
                                              check=False)
                        if done.returncode != 0 or not path.exists():
                            continue
                    cases.append(Case(name, "work", path))
                    break
                else:
                    print(f"  work N={n} L={lv} {init}: no game written", file=sys.stderr)
    return cases


def cinderella_text(n: int, c: int, b: int, p: int) -> str:
    """The cinderella-stepmother game as a structured Slugs spec (see the module docstring).

    Inputs ``x_i`` (0..p) are the stepmother's pours, outputs ``y_i`` (0..b) the bucket levels
    and ``e`` (0..n-1) the first bucket Cinderella empties; the range of ``y_i`` is the
    no-overflow guarantee.
    """
    lines = ["[INPUT]"] + [f"x{i}:0...{p}" for i in range(n)]
    lines += ["", "[OUTPUT]"] + [f"y{i}:0...{b}" for i in range(n)] + [f"e:0...{n - 1}"]
    lines += ["", "[ENV_INIT]"] + [f"x{i} = 0" for i in range(n)]
    lines += ["", "[ENV_TRANS]", " + ".join(f"x{i}'" for i in range(n)) + f" <= {p}"]
    lines += ["", "[SYS_INIT]"] + [f"y{i} = 0" for i in range(n)]
    lines += ["", "[SYS_TRANS]"]
    for i in range(n):
        # bucket i is emptied when e <= i < e + c, or (wrapping around) i + n < e + c
        emptied = f"((e <= {i} & e + {c} > {i}) | (e + {c} > {i + n}))"
        lines.append(f"{emptied} -> y{i}' = x{i}'")
        lines.append(f"!{emptied} -> y{i}' = y{i} + x{i}'")
    return "\n".join(lines) + "\n"


def int_cases(workdir: Path, configs: Sequence[tuple[int, int, int, int]]) -> list[Case]:
    cases = []
    for n, c, b, p in configs:
        name = f"cinderella_n{n}c{c}_{b}_by_{p}"
        path = workdir / f"{name}.structuredslugs"
        text = cinderella_text(n, c, b, p)
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
        cases.append(Case(name, "int", path))
    return cases


def find_compiler(slugs: str | None, given: str | None) -> Path | None:
    if given:
        return Path(given)
    if slugs is None:
        return None
    exe = Path(shutil.which(slugs) or slugs).resolve()
    candidate = exe.parent.parent / "tools" / "StructuredSlugsParser" / "compiler.py"
    return candidate if candidate.exists() else None


def slugsin_of(case: Case, compiler: Path | None, workdir: Path) -> Path | None:
    """Slugs' input for a case (translated once with Slugs' compiler for structured specs)."""
    from synthesis.parser import detect_format

    text = case.spec.read_text(encoding="utf-8", errors="replace")
    if detect_format(text, case.spec) == "slugsin":
        return case.spec
    if compiler is None:
        return None
    out = workdir / f"{case.family}_{case.name}.slugsin"
    if not out.exists() or out.stat().st_mtime < case.spec.stat().st_mtime:
        done = subprocess.run(["python3", str(compiler), str(case.spec)], capture_output=True,
                              text=True, check=False)
        if done.returncode != 0:
            print(f"  {case.name}: Slugs' compiler failed: {done.stderr.strip()[-200:]}",
                  file=sys.stderr)
            return None
        out.write_text(done.stdout)
    return out


# --------------------------------------------------------------------------- running


def load_average() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


@dataclass
class Tool:
    """One command line to time on every case."""

    name: str
    argv: list[str]
    slugs: bool = False
    env: dict[str, str] | None = None
    solve_args: list[str] = field(default_factory=list)

    def command(self, case: Case, strategy_out: Path | None = None) -> list[str] | None:
        if self.slugs:
            if case.slugsin is None:
                return None
            if strategy_out is not None:
                return [*self.argv, "--explicitStrategy", "--jsonOutput", str(case.slugsin),
                        str(strategy_out)]
            return [*self.argv, str(case.slugsin)]
        if strategy_out is not None:
            return [*self.argv, "strategy", str(case.spec), "--format", "slugs-json", "--out",
                    str(strategy_out)]
        return [*self.argv, "solve", *self.solve_args, str(case.spec)]

    def verdict(self, code: int, out: str, err: str) -> str:
        return slugs_verdict(code, out, err) if self.slugs else ours_verdict(code, err)


def run_rounds(cases: Sequence[Case], tools: Sequence[Tool], rounds: int, timeout: float,
               workdir: Path, strategies: bool = False, heavy_cpu: float = float("inf"),
               heavy_rounds: int = 1) -> dict[tuple[str, str], Row]:
    """Times every tool on every case, `rounds` times (rotated order, alternating tool order).

    A case on which some process needed more than `heavy_cpu` CPU seconds gets only
    `heavy_rounds` rounds (the heavy cases' noise is small relative to their time).
    """
    rows: dict[tuple[str, str], Row] = {}
    out_file = workdir / "strategy.json" if strategies else None
    for case in cases[:1]:  # warm-up: bytecode caches (written on the first run), file cache
        for tool in tools:
            cmd = tool.command(case, out_file)
            if cmd is not None:
                timed(cmd, env=tool.env, timeout=timeout, cwd=workdir)
    heavy: set[str] = set()
    for r in range(rounds):
        order = list(cases[r % len(cases):]) + list(cases[:r % len(cases)]) if cases else []
        for k, case in enumerate(order):
            if r > 0 and case.name in heavy and r >= heavy_rounds:
                continue
            seq = list(tools) if (r + k) % 2 == 0 else list(reversed(tools))
            for tool in seq:
                cmd = tool.command(case, out_file)
                if cmd is None:
                    continue
                cpu, rss, code, out, err = timed(cmd, env=tool.env, timeout=timeout,
                                                 cwd=workdir)
                verdict = "timeout" if code == -9 else tool.verdict(code, out, err)
                row = rows.setdefault((tool.name, case.name), Row(tool.name, case.name,
                                                                   case.family))
                found = re.search(r"strategy with (\d+) nodes, (\d+) transitions", err)
                detail = f"{int(found[1]):,} nodes, {int(found[2]):,} transitions" if found else ""
                row.runs.append(Run(cpu, rss, verdict, detail))
                if cpu > heavy_cpu:
                    heavy.add(case.name)
        print(f"  round {r + 1}/{rounds} done (load {load_average()})", file=sys.stderr,
              flush=True)
    return rows


def geomean(xs: Sequence[float]) -> float:
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else float("nan")


# --------------------------------------------------------------------------- report


def _fmt_ratio(x: float | None) -> str:
    return "—" if x is None else f"{x:.2f}"


def report(cases: Sequence[Case], rows: dict[tuple[str, str], Row], recorded: dict[str, dict],
           meta: dict[str, str], policies: bool, strat_rows: dict[tuple[str, str], Row]
           ) -> tuple[str, dict]:
    lines = ["| case | family | verdict | ours CPU s | Slugs CPU s | ours/Slugs | ours MB "
             "| Slugs MB |", "|---|---|---|---:|---:|---:|---:|---:|"]
    ratios: list[tuple[str, float, float]] = []  # (case, ratio, slugs cpu)
    problems: list[str] = []
    data: dict = {"meta": meta, "cases": {}}
    for case in cases:
        ours = rows.get(("ours", case.name))
        if ours is None:
            continue
        theirs = rows.get(("slugs", case.name))
        s_cpu = s_rss = None
        s_verdict = None
        src = ""
        if theirs is not None:
            s_cpu, s_rss, s_verdict = theirs.cpu, theirs.rss_mb, theirs.verdict
        elif case.name in recorded:
            rec = recorded[case.name]
            s_cpu, s_rss, s_verdict = rec.get("slugs_cpu"), rec.get("slugs_rss_mb"), rec.get(
                "slugs_verdict")
            src = " (rec.)"
        verdict = ours.verdict
        if s_verdict is not None and s_verdict != verdict:
            problems.append(f"{case.name}: ours {verdict}, Slugs {s_verdict}")
        if case.expected is not None and case.expected != verdict:
            problems.append(f"{case.name}: ours {verdict}, expected.csv {case.expected}")
        ratio = ours.cpu / s_cpu if s_cpu else None
        if ratio is not None:
            ratios.append((case.name, ratio, s_cpu))
        lines.append(
            f"| {case.name} | {case.family} | {verdict} | {ours.cpu:.3f} | "
            f"{'—' if s_cpu is None else f'{s_cpu:.3f}'}{src} | {_fmt_ratio(ratio)} | "
            f"{ours.rss_mb:.0f} | {'—' if s_rss is None else f'{s_rss:.0f}'} |")
        entry = {"family": case.family, "verdict": verdict, "ours_cpu": ours.cpu,
                 "ours_rss_mb": ours.rss_mb, "ours_runs": [asdict(r) for r in ours.runs]}
        if s_cpu is not None:
            entry.update(slugs_cpu=s_cpu, slugs_rss_mb=s_rss, slugs_verdict=s_verdict,
                         ratio=ratio)
        data["cases"][case.name] = entry
    summary = []
    if ratios:
        g = geomean([r for _, r, _ in ratios])
        worst = max(ratios, key=lambda t: t[1])
        heavy = [(n, r) for n, r, s in ratios if s > 1.0]
        summary.append(f"- geometric mean ours/Slugs over {len(ratios)} cases: **{g:.2f}** "
                       f"(acceptance ≤ 0.8)")
        summary.append(f"- worst case: {worst[0]} at {worst[1]:.2f}× (acceptance ≤ 1.5×); "
                       f"cases above 1.5×: {sum(r > 1.5 for _, r, _ in ratios)}")
        for fam in ("slugs", "work", "int"):
            fr = [r for n, r, _ in ratios
                  if data["cases"][n]["family"] == fam]
            if fr:
                summary.append(f"- {fam}: geometric mean {geomean(fr):.2f}, "
                               f"range {min(fr):.2f}–{max(fr):.2f} over {len(fr)} cases")
        if heavy:
            summary.append("- where Slugs needs > 1 s CPU (acceptance ≤ 0.5×): " + ", ".join(
                f"{n} {r:.2f}×" for n, r in heavy))
        data["geomean"] = g
    summary.append("- verdicts: " + ("all agree (ours = Slugs = expected.csv where given)"
                                     if not problems else "DIFFER: " + "; ".join(problems)))
    data["problems"] = problems
    text = "\n".join(summary) + "\n\n" + "\n".join(lines) + "\n"
    if policies:
        text += "\n" + policy_table(cases, rows, data)
    if strat_rows:
        text += "\n" + strategy_table(cases, strat_rows, data)
    return text, data


def policy_table(cases: Sequence[Case], rows: dict[tuple[str, str], Row], data: dict) -> str:
    lines = ["### BDD reordering policies (ours, whole process, CPU s)", "",
             "| case | adaptive | always | compile | adaptive / min(always, compile) |",
             "|---|---:|---:|---:|---:|"]
    worst = 0.0
    wins = 0
    for case in cases:
        got = {p: rows.get((f"ours-{p}", case.name)) for p in ("adaptive", "always", "compile")}
        if any(v is None for v in got.values()):
            continue
        a, on, off = (got[p].cpu for p in ("adaptive", "always", "compile"))  # type: ignore[union-attr]
        ratio = a / min(on, off)
        worst = max(worst, ratio)
        wins += a < min(on, off)
        lines.append(f"| {case.name} | {a:.3f} | {on:.3f} | {off:.3f} | {ratio:.2f} |")
        data["cases"].setdefault(case.name, {})["policies"] = {"adaptive": a, "always": on,
                                                               "compile": off}
    lines.insert(1, f"worst adaptive / min(always, compile): {worst:.2f} (acceptance ≤ 1.1); "
                    f"adaptive faster than both on {wins} cases")
    return "\n".join(lines) + "\n"


def strategy_table(cases: Sequence[Case], rows: dict[tuple[str, str], Row], data: dict) -> str:
    lines = ["### Explicit strategies (ours `strategy --format slugs-json` vs Slugs "
             "`--explicitStrategy --jsonOutput`)", "",
             "| case | machine (ours) | ours CPU s | Slugs CPU s | ours/Slugs | ours MB "
             "| Slugs MB |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for case in cases:
        ours, theirs = rows.get(("ours", case.name)), rows.get(("slugs", case.name))
        if ours is None:
            continue
        s = (f"{theirs.cpu:.3f} | {ours.cpu / theirs.cpu:.2f} | " if theirs else "— | — | ")
        detail = next((r.detail for r in ours.runs if r.detail), "")
        lines.append(f"| {case.name} | {detail} | {ours.cpu:.3f} | {s}{ours.rss_mb:.0f} | "
                     f"{theirs.rss_mb if theirs else float('nan'):.0f} |")
        data.setdefault("strategies", {})[case.name] = {
            "ours_cpu": ours.cpu, "ours_rss_mb": ours.rss_mb,
            **({"slugs_cpu": theirs.cpu, "slugs_rss_mb": theirs.rss_mb} if theirs else {})}
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--slugs", help="Slugs binary (default: `slugs` on PATH)")
    ap.add_argument("--slugs-compiler", help="Slugs' StructuredSlugsParser/compiler.py")
    ap.add_argument("--recorded", help="JSON of an earlier run: Slugs figures when no binary")
    ap.add_argument("--ours", nargs="+",
                    help="our command (default: the gr1-synth script of an installed copy)")
    ap.add_argument("--from-checkout", action="store_true",
                    help="time `python -m synthesis` from this checkout in the current venv "
                         "(pays a development venv's editable-install start-up hook)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--families", nargs="+", default=["slugs", "work", "int"],
                    choices=["slugs", "work", "int"])
    ap.add_argument("--quick", action="store_true", help="a few cases per family")
    ap.add_argument("--cases", nargs="+", help="only cases whose name contains one of these")
    ap.add_argument("--skip", nargs="+", help="leave out cases whose name contains one of these")
    ap.add_argument("--policies", action="store_true",
                    help="also time our reordering policies (adaptive, always, compile)")
    ap.add_argument("--strategies", action="store_true",
                    help="also time explicit strategy extraction on the largest cases")
    ap.add_argument("--examples", default=str(SHARED_EXAMPLES))
    ap.add_argument("--workdir", default="/tmp/bench_e2e")
    ap.add_argument("--timeout", type=float, default=3600.0,
                    help="seconds per process (killed after; verdict 'timeout')")
    ap.add_argument("--heavy-cpu", type=float, default=30.0,
                    help="cases where a process needs more CPU seconds than this ...")
    ap.add_argument("--heavy-rounds", type=int, default=1, help="... get this many rounds")
    ap.add_argument("--out", help="write the markdown table here")
    ap.add_argument("--json", help="write all figures here")
    args = ap.parse_args(argv)

    workdir = Path(args.workdir).resolve()  # children run there: every path made absolute
    workdir.mkdir(parents=True, exist_ok=True)
    slugs = args.slugs or shutil.which("slugs")
    if slugs:
        found = shutil.which(slugs)
        if found is None:
            ap.error(f"--slugs {slugs}: no such executable")
        slugs = str(Path(found).resolve())
    compiler = find_compiler(slugs, args.slugs_compiler)
    cases: list[Case] = []
    notes: list[str] = []
    if "slugs" in args.families:
        examples = Path(args.examples).resolve()
        if (examples / "expected.csv").exists():
            cases += slugs_cases(examples)
        else:
            notes.append(f"Slugs' examples not found at {examples}: family skipped")
    if "work" in args.families:
        cases += work_cases(workdir, QUICK_POSITIONS if args.quick else WORK_POSITIONS,
                            QUICK_LEVELS if args.quick else WORK_LEVELS)
    if "int" in args.families:
        cases += int_cases(workdir, QUICK_CINDERELLA if args.quick else CINDERELLA)
    if args.cases:
        cases = [c for c in cases if any(s in c.name for s in args.cases)]
    if args.skip:
        cases = [c for c in cases if not any(s in c.name for s in args.skip)]
    if args.quick and "slugs" in args.families:
        keep = {"two_customer_waiter", "unrealizable_waiter", "water_reservoir", "networks"}
        cases = [c for c in cases if c.family != "slugs" or c.name in keep]

    if args.ours:
        ours_argv, env = list(args.ours), ours_env()
    elif args.from_checkout:
        ours_argv, env = [sys.executable, "-m", "synthesis"], ours_env()
    else:
        print("installing the checkout into a venv of its own ...", file=sys.stderr, flush=True)
        ours_argv, env = [str(installed_copy(workdir))], installed_env()
    tools = [Tool("ours", ours_argv, env=env)]
    if slugs:
        for case in cases:
            case.slugsin = slugsin_of(case, compiler, workdir)
        tools.append(Tool("slugs", [slugs], slugs=True))
    if args.policies:
        tools += [Tool(f"ours-{p}", ours_argv, env=env, solve_args=["--reorder", p])
                  for p in ("adaptive", "always", "compile")]
    recorded: dict[str, dict] = {}
    if not slugs:
        if args.recorded:
            recorded = json.loads(Path(args.recorded).read_text())["cases"]
            notes.append(f"Slugs figures recorded in {args.recorded}")
        else:
            notes.append("no Slugs binary and no --recorded file: Slugs columns empty")

    load0 = load_average()
    t0 = time.time()
    print(f"{len(cases)} cases, {len(tools)} tools, {args.rounds} rounds", file=sys.stderr)
    rows = run_rounds(cases, tools, args.rounds, args.timeout, workdir,
                      heavy_cpu=args.heavy_cpu, heavy_rounds=args.heavy_rounds)
    strat_rows: dict[tuple[str, str], Row] = {}
    if args.strategies:
        big = [c for c in cases if any(c.name.startswith(s) for s in STRATEGY_CASES)]
        st_tools = [t for t in tools if t.name in ("ours", "slugs")]
        strat_rows = run_rounds(big, st_tools, args.rounds, args.timeout, workdir,
                                strategies=True, heavy_cpu=args.heavy_cpu,
                                heavy_rounds=args.heavy_rounds)
    meta = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(t0)),
        "rounds": str(args.rounds),
        "load_before": load0,
        "load_after": load_average(),
        "wall_minutes": f"{(time.time() - t0) / 60:.1f}",
        "ours": " ".join(ours_argv),
        "slugs": slugs or "recorded",
        "python": sys.version.split()[0],
        "cpus": str(os.cpu_count()),
        "notes": "; ".join(notes),
    }
    text, data = report(cases, rows, recorded, meta, args.policies, strat_rows)
    header = (f"Run {meta['date']}, {meta['rounds']} rotated rounds, {meta['cpus']} CPUs, load "
              f"average {meta['load_before']} before / {meta['load_after']} after, "
              f"{meta['wall_minutes']} min; ours = `{meta['ours']}`, Slugs = `{meta['slugs']}`."
              + (f" Notes: {meta['notes']}." if meta["notes"] else "") + "\n\n")
    print(header + text)
    if args.out:
        Path(args.out).write_text(header + text)
    if args.json:
        Path(args.json).write_text(json.dumps(data, indent=1))
    return 1 if data["problems"] else 0


if __name__ == "__main__":
    sys.exit(main())
