"""Benchmark: in-process solve CPU time of the BDD reordering policies, per case.

Usage::

    python scripts/bench_reorder.py [--rounds 7] [--families slugs work int] [--quick]
        [--cases NAME ...] [--skip NAME ...] [--out FILE.md] [--json FILE]

Whole-process times (``scripts/bench_e2e.py --policies``) of 0.2-0.5 s processes are dominated
by interpreter start-up and scattered by the machine's load; this benchmark measures what the
reordering policy changes: ``time.process_time`` around ``compile_spec`` (which ends with the
policy's sift of the compiled game) and around ``solve`` + ``realizable``. Every case runs in
one child process (``--child``) that parses the spec once and then, for each of ``--rounds``
rounds (more, up to 201, until every policy has used ``--min-time`` CPU seconds, so that
millisecond solves are not lost in the clock's resolution), compiles and solves it once under
each policy (a fresh BDD manager each time; the policy order rotates every round). The table
gives medians over the rounds and the ratio adaptive / min(always, compile) of the compile +
solve medians, the acceptance figure of issue 18 (at most 1.1 on every case, below 1 on some).
Cases come from ``scripts/bench_e2e.py``'s families. Every run must give the same verdict
under every policy.
"""

from __future__ import annotations

import argparse
import gc
import json
import statistics
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

POLICIES = ("adaptive", "always", "compile")


def child(path: str, rounds: int, policies: Sequence[str], budget: float, min_time: float,
          max_rounds: int = 201) -> dict:
    """Runs in the child process: times every policy `rounds` times on one spec."""
    from synthesis.fixpoint import realizable, solve
    from synthesis.game import compile_spec
    from synthesis.parser import parse_file

    spec = parse_file(path)
    runs: dict[str, list[dict]] = {p: [] for p in policies}
    spent = 0.0
    per: dict[str, float] = dict.fromkeys(policies, 0.0)
    r = 0
    while r < max_rounds and (r < rounds or min(per.values()) < min_time):
        order = list(policies[r % len(policies):]) + list(policies[:r % len(policies)])
        for p in order:
            gc.collect()
            t0 = time.process_time()
            game = compile_spec(spec, reorder=p)
            t1 = time.process_time()
            ok = realizable(solve(game))
            t2 = time.process_time()
            stats = game.bdd.statistics() if hasattr(game.bdd, "statistics") else {}
            pol = game.reordering
            runs[p].append({"compile": t1 - t0, "solve": t2 - t1, "ok": ok,
                            "reorderings": stats.get("n_reorderings"),
                            "reorder_s": stats.get("reordering_time"),
                            "peak": stats.get("peak_live_nodes"),
                            "enabled_at": getattr(pol, "enabled_at", None)})
            spent += t2 - t0
            per[p] += t2 - t0
            del game
        r += 1
        if spent > budget and r >= 3:
            break
    return runs


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--budget", type=float, default=60.0,
                    help="CPU s per case after which no further round starts (at least 3)")
    ap.add_argument("--min-time", type=float, default=1.0,
                    help="more rounds (up to 201) until every policy has used this much CPU")
    ap.add_argument("--policies", nargs="+", default=list(POLICIES))
    ap.add_argument("--families", nargs="+", default=["slugs", "work", "int"],
                    choices=["slugs", "work", "int"])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cases", nargs="+")
    ap.add_argument("--skip", nargs="+")
    ap.add_argument("--examples", default=None)
    ap.add_argument("--workdir", default="/tmp/bench_e2e")
    ap.add_argument("--out")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(args.child, args.rounds, args.policies, args.budget,
                               args.min_time)))
        return 0

    import bench_e2e as e2e

    workdir = Path(args.workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    cases = []
    if "slugs" in args.families:
        examples = Path(args.examples) if args.examples else e2e.SHARED_EXAMPLES
        if (examples / "expected.csv").exists():
            cases += e2e.slugs_cases(examples)
    if "work" in args.families:
        cases += e2e.work_cases(workdir, e2e.QUICK_POSITIONS if args.quick else e2e.WORK_POSITIONS,
                                e2e.QUICK_LEVELS if args.quick else e2e.WORK_LEVELS)
    if "int" in args.families:
        cases += e2e.int_cases(workdir, e2e.QUICK_CINDERELLA if args.quick else e2e.CINDERELLA)
    if args.cases:
        cases = [c for c in cases if any(s in c.name for s in args.cases)]
    if args.skip:
        cases = [c for c in cases if not any(s in c.name for s in args.skip)]

    t_start = time.time()
    load0 = e2e.load_average()
    results: dict[str, dict] = {}
    lines = ["| case | adaptive s | always s | compile s | adaptive / min | "
             "solve only: adaptive / min | reorderings (adaptive) |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    worst, wins, problems = 0.0, 0, []
    for case in cases:
        done = subprocess.run([sys.executable, __file__, "--child", str(case.spec), "--rounds",
                               str(args.rounds), "--budget", str(args.budget), "--min-time",
                               str(args.min_time), "--policies",
                               *args.policies], env=e2e.ours_env(), capture_output=True,
                              text=True, check=False)
        if done.returncode != 0:
            problems.append(f"{case.name}: {done.stderr.strip()[-300:]}")
            print(f"  {case.name}: failed", file=sys.stderr)
            continue
        runs = json.loads(done.stdout)
        verdicts = {r["ok"] for rs in runs.values() for r in rs}
        if len(verdicts) != 1:
            problems.append(f"{case.name}: verdicts differ between policies")
        total = {p: statistics.median(r["compile"] + r["solve"] for r in rs)
                 for p, rs in runs.items()}
        solve_only = {p: statistics.median(r["solve"] for r in rs) for p, rs in runs.items()}
        fixed = [p for p in args.policies if p != "adaptive"]
        ratio = total["adaptive"] / min(total[p] for p in fixed)
        sratio = solve_only["adaptive"] / max(min(solve_only[p] for p in fixed), 1e-9)
        worst = max(worst, ratio)
        wins += total["adaptive"] < min(total[p] for p in fixed)
        nre = runs["adaptive"][0]["reorderings"]
        results[case.name] = {"family": case.family, "runs": runs, "total": total,
                              "solve": solve_only, "ratio": ratio,
                              "realizable": verdicts.pop() if len(verdicts) == 1 else None}
        cells = " | ".join(f"{total.get(p, float('nan')):.4f}" for p in POLICIES)
        lines.append(f"| {case.name} | {cells} | {ratio:.2f} | {sratio:.2f} | {nre} |")
        print(lines[-1], file=sys.stderr, flush=True)
    header = (f"Run {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime(t_start))}, "
              f"{args.rounds}+ rounds per case (rotated policy order; more until each policy "
              f"used {args.min_time} s), in-process CPU s "
              f"(compile + solve, median), load average {load0} before / "
              f"{e2e.load_average()} after, {(time.time() - t_start) / 60:.1f} min.\n\n"
              f"- worst adaptive / min(always, compile): **{worst:.2f}** over {len(results)} "
              f"cases (acceptance ≤ 1.1); adaptive faster than both on {wins}\n"
              f"- verdicts: {'same under every policy' if not problems else '; '.join(problems)}"
              "\n\n")
    text = header + "\n".join(lines) + "\n"
    print(text)
    if args.out:
        Path(args.out).write_text(text)
    if args.json:
        Path(args.json).write_text(json.dumps({"worst": worst, "wins": wins,
                                               "problems": problems, "cases": results},
                                              indent=1))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
