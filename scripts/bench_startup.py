"""Benchmark: whole-process CPU time of ``gr1-synth solve`` on a tiny spec (start-up cost).

Usage::

    python scripts/bench_startup.py [--rounds 15] [--spec FILE] [--slugs PATH]
        [--slugs-compiler PATH] [--workdir DIR] [--no-install]

In one run, every round times each of these commands once as a separate process, the order
rotated from round to round:

* ``bare``: ``python -c pass`` (the interpreter's own start-up, the floor for any Python CLI);
* ``module``: ``python -m synthesis solve SPEC``;
* ``script``: the ``gr1-synth`` console script, as pip would install it: the wrapper is
  written by pip's own script maker (``pip._vendor.distlib``, the code that writes the
  ``[project.scripts]`` entry points of pyproject.toml at install time) into the work folder
  and run with this checkout first on PYTHONPATH;
* ``installed``: the ``gr1-synth`` script of an installed copy of the checkout (a wheel in a
  venv of its own, made by ``scripts/bench_e2e.py``'s ``installed_copy``), as a user runs it,
  and ``bare-installed``, that venv's ``python -c pass``: a development venv's editable
  install adds a start-up hook to every process of that venv, which a user's install has not
  (``--no-install`` skips these two);
* ``slugs``: Slugs on the same spec (``--slugs PATH``, default ``slugs`` on PATH; skipped with a
  note when absent). Slugs reads ``.slugsin``: the spec is translated once, before any timing,
  with Slugs' own compiler, by ``scripts/bench_e2e.py``'s code (imported, not copied).

CPU time = user + system of the child, from ``resource.getrusage(RUSAGE_CHILDREN)`` deltas
around each process. The table gives best and median over rounds and the ratios of the medians
(and of the bests) ours / Slugs and ours / bare Python. An untimed warm-up run of each command
writes Python's bytecode caches and fills the file cache. Every run's exit code and verdict
are checked: a wrong verdict or a failing command stops the benchmark.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parent
ROOT = SCRIPTS.parent
sys.path.insert(0, str(SCRIPTS))
sys.path.insert(0, str(ROOT))

import bench_e2e  # noqa: E402  (scripts/ is not a package)

TINY = """[INPUT]
a

[OUTPUT]
b

[SYS_TRANS]
b' <-> a'

[SYS_LIVENESS]
b

[ENV_LIVENESS]
a
"""
"""The default spec: one input, one output, realizable (as /tmp/tiny.structuredslugs)."""

CONSOLE_SCRIPT = "gr1-synth"


def entry_point(name: str = CONSOLE_SCRIPT) -> str:
    """``name = module:function`` from pyproject.toml's ``[project.scripts]``."""
    import tomllib

    data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    return f"{name} = {data['project']['scripts'][name]}"


def write_console_script(workdir: Path) -> Path | None:
    """The console-script wrapper pip writes at install time, written by pip's own code."""
    try:
        from pip._vendor.distlib.scripts import ScriptMaker
    except ImportError:
        return None
    maker = ScriptMaker(source_dir=None, target_dir=str(workdir), add_launchers=False)
    maker.executable = sys.executable
    maker.clobber = True
    maker.variants = {""}
    written = maker.make(entry_point())
    return Path(written[0]) if written else None


def cpu_of(cmd: Sequence[str], env: dict[str, str]) -> tuple[float, int, str, str]:
    """Runs `cmd` to completion; returns (user + system CPU s of the child, code, out, err).

    The child runs in this checkout's root: ``python -m`` puts the working directory first on
    ``sys.path``, so another checkout there would shadow this one.
    """
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(list(cmd), env=env, cwd=ROOT, capture_output=True, text=True,
                          check=False)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, done.returncode, done.stdout, done.stderr


def check(name: str, code: int, out: str, err: str) -> None:
    """Stops the benchmark when a command fails or gives another verdict than realizable."""
    if name in ("bare", "bare-installed"):
        ok = code == 0
    elif name == "slugs":
        ok = bench_e2e.slugs_verdict(code, out, err) == "realizable"
    else:
        ok = bench_e2e.ours_verdict(code, err) == "realizable" and ": realizable" in out
    if not ok:
        raise SystemExit(f"{name}: unexpected result (exit {code}):\n{out}{err}")


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=15, help="timed rounds (at least 10)")
    ap.add_argument("--spec", help="spec to solve (default: a built-in tiny realizable spec)")
    ap.add_argument("--slugs", help="Slugs binary (default: `slugs` on PATH)")
    ap.add_argument("--slugs-compiler", help="Slugs' StructuredSlugsParser/compiler.py")
    ap.add_argument("--workdir", default="/tmp/bench_startup")
    ap.add_argument("--no-install", action="store_true",
                    help="skip the installed copy (its venv takes a few seconds to make)")
    args = ap.parse_args(argv)
    if args.rounds < 10:
        ap.error("--rounds must be at least 10")

    workdir = Path(args.workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    if args.spec:
        spec = Path(args.spec)
    else:
        spec = workdir / "tiny.structuredslugs"
        spec.write_text(TINY, encoding="utf-8")
    env = bench_e2e.ours_env()
    python = sys.executable
    commands: dict[str, list[str]] = {
        "bare": [python, "-c", "pass"],
        "module": [python, "-m", "synthesis", "solve", str(spec)],
    }
    notes: list[str] = []
    envs: dict[str, dict[str, str]] = {}
    script = write_console_script(workdir)
    if script is None:
        notes.append("pip's script maker not importable: console-script path skipped")
    else:
        commands["script"] = [python, str(script), "solve", str(spec)]
        head = [line for line in script.read_text().splitlines() if "import" in line]
        notes.append(f"console script {script} (pip's wrapper; imports: {'; '.join(head)})")
    if not args.no_install:
        print("installing the checkout into a venv of its own ...", file=sys.stderr, flush=True)
        installed = bench_e2e.installed_copy(workdir)
        commands["bare-installed"] = [str(installed.parent / "python"), "-c", "pass"]
        commands["installed"] = [str(installed), "solve", str(spec)]
        envs["bare-installed"] = envs["installed"] = bench_e2e.installed_env()
        notes.append(f"installed: {installed} (a wheel of the checkout in a venv of its own, "
                     "no editable-install hook; see bench_e2e.installed_copy)")
    slugs = args.slugs or shutil.which("slugs")
    if slugs:
        compiler = bench_e2e.find_compiler(slugs, args.slugs_compiler)
        case = bench_e2e.Case(spec.stem, "startup", spec)
        slugsin = bench_e2e.slugsin_of(case, compiler, workdir)
        if slugsin is None:
            notes.append(f"Slugs at {slugs} but no .slugsin for {spec} (no compiler found)")
        else:
            commands["slugs"] = [slugs, str(slugsin)]
    else:
        notes.append("no Slugs binary (--slugs or `slugs` on PATH): Slugs column skipped")

    names = list(commands)
    for name in names:  # warm-up: bytecode caches, file cache; also checks every verdict once
        _, code, out, err = cpu_of(commands[name], envs.get(name, env))
        check(name, code, out, err)
    times: dict[str, list[float]] = {name: [] for name in names}
    for r in range(args.rounds):
        k = r % len(names)
        for name in names[k:] + names[:k]:
            cpu, code, out, err = cpu_of(commands[name], envs.get(name, env))
            check(name, code, out, err)
            times[name].append(cpu)

    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"# start-up benchmark: {args.rounds} rotated rounds, spec {spec}, "
          f"python {sys.version.split()[0]}, load {load}")
    for note in notes:
        print(f"# {note}")
    best = {n: min(ts) for n, ts in times.items()}
    median = {n: statistics.median(ts) for n, ts in times.items()}
    print(f"{'command':<14} {'best s':>8} {'median s':>9}  {'/bare':>6}  {'/slugs':>7}  argv")
    for name in names:
        vs_bare = median[name] / median["bare"] if median["bare"] > 0 else float("nan")
        vs_slugs = (f"{median[name] / median['slugs']:7.2f}"
                    if "slugs" in median and median["slugs"] > 0 else f"{'-':>7}")
        print(f"{name:<14} {best[name]:8.4f} {median[name]:9.4f}  {vs_bare:6.2f}  {vs_slugs}  "
              f"{' '.join(commands[name])}")
    print()
    for ours in ("module", "script", "installed"):
        if ours not in median:
            continue
        bare = "bare-installed" if ours == "installed" else "bare"
        parts = [f"{ours}: median {median[ours]:.4f} s, "
                 f"{median[ours] - median[bare]:.4f} s over bare python "
                 f"(x{median[ours] / median[bare]:.2f})"]
        if "slugs" in median:
            parts.append(f"x{median[ours] / median['slugs']:.2f} Slugs' median "
                         f"(best/best x{best[ours] / best['slugs']:.2f})")
        print("; ".join(parts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
