"""Benchmark: the vectorised verifier (synthesis.check_fast) on a machine of ~10 M transitions.

Usage::

    python scripts/bench_verify.py [--inputs 180] [--counter 325] [--reference-nodes 2000]
        [--file DIR]

The spec: an input ``x:0...X-1`` the environment sets freely and an output counter
``c:0...C-1`` that the system advances by one each step, wrapping to 0, with the goal c = 0.
Its machine (built directly as arrays: node (x, c) has one successor per next x) has X·C nodes
and X·X·C transitions (180 · 180 · 325 = 10.5 M by default). Both verifiers must accept it and
reject a mutant (one successor dropped); the reference verifier (synthesis.check) runs on a cut
of the same family with ``--reference-nodes`` nodes (it is too slow for the full machine), and
the table reports transitions per second of both.

With ``--file DIR`` the machine is also written to ``DIR/bench_verify.json`` in our strategy
format (node by node) and checked from the file by a separate process
(``synthesis.check_fast.verify_fast(spec, path)``: the streaming reader, then the arrays),
whose CPU time and peak RSS are reported: the whole cost of verifying a strategy file. The
in-memory figures are the peak RSS of this process, which builds the arrays (int32) itself.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from synthesis.check import Machine, verify
from synthesis.check_fast import MachineArrays, verify_arrays
from synthesis.parser import parse_structured


def spec_text(x: int, c: int) -> str:
    return (f"[INPUT]\nx:0...{x - 1}\n\n[OUTPUT]\nc:0...{c - 1}\n\n[SYS_INIT]\nc = 0\n\n"
            f"[SYS_TRANS]\nc < {c - 1} -> c' = c + 1\nc = {c - 1} -> c' = 0\n\n"
            "[SYS_LIVENESS]\nc = 0\n")


def machine(x: int, c: int) -> MachineArrays:
    """Nodes id = c_value * x + x_value; successors: all (x', c + 1 mod C)."""
    n = x * c
    ids = np.arange(n, dtype=np.int32)
    values = np.stack([ids % x, ids // x], axis=1)
    nxt_c = (values[:, 1] + 1) % c
    indices = (nxt_c[:, None] * np.int32(x) + np.arange(x, dtype=np.int32)[None, :]).reshape(-1)
    indptr = np.arange(0, n * x + 1, x, dtype=np.int64)
    initial = np.arange(x, dtype=np.int32)  # c = 0, every x
    return MachineArrays(("x", "c"), values, indptr, indices, initial)


def write_json(spec_path: str, a: MachineArrays, path: Path) -> None:
    """Our strategy format (as ``gr1-synth strategy --format json`` writes it), node by node."""
    x_hi, c_hi = int(a.values[:, 0].max()), int(a.values[:, 1].max())
    head = {"format": "hri-cell-strategy", "version": 1, "spec": spec_path,
            "semantics": "default", "inputs": ["x"], "outputs": ["c"],
            "variables": [{"name": "x", "owner": "env", "type": "int", "lo": 0, "hi": x_hi},
                          {"name": "c", "owner": "sys", "type": "int", "lo": 0, "hi": c_hi}],
            "goals": 1, "initial": a.initial.tolist()}
    with path.open("w") as f:
        f.write(json.dumps(head, separators=(",", ":"))[:-1] + ',"nodes":{')
        for i in range(a.n_nodes):
            xv, cv = (int(v) for v in a.values[i])
            succ = ",".join(map(str, a.indices[a.indptr[i]:a.indptr[i + 1]].tolist()))
            f.write(f'{"," if i else ""}"{i}":{{"rank":0,"state":{{"x":{xv},"c":{cv}}},'
                    f'"trans":[{succ}]}}')
        f.write("}}\n")


def own_peak_mb() -> float:
    """This process's own peak RSS (VmHWM: unlike ru_maxrss, not inherited across exec)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def check_file(x: int, c: int, path: str) -> None:
    """Child process: verifies the strategy file; prints CPU s and peak RSS MB as JSON."""
    from synthesis.check_fast import verify_fast

    spec = parse_structured(spec_text(x, c))
    t0 = time.process_time()
    res = verify_fast(spec, path)
    cpu = time.process_time() - t0
    print(json.dumps({"ok": res.ok, "reason": res.reason, "cpu": cpu, "rss_mb": own_peak_mb()}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--file", help="also write the machine to DIR and verify it from there")
    ap.add_argument("--check-file", help=argparse.SUPPRESS)
    ap.add_argument("--inputs", type=int, default=180)
    ap.add_argument("--counter", type=int, default=325)
    ap.add_argument("--reference-nodes", type=int, default=2000)
    args = ap.parse_args()
    x, c = args.inputs, args.counter
    if args.check_file:
        check_file(x, c, args.check_file)
        return
    spec = parse_structured(spec_text(x, c))
    a = machine(x, c)
    t0 = time.process_time()
    res = verify_arrays(spec, a)
    fast_s = time.process_time() - t0
    assert res.ok, res.reason
    cut = a.indices.copy()
    cut[5] = cut[4]  # node 0 loses the successor for x' = 5 (a duplicate instead)
    bad = verify_arrays(spec, MachineArrays(a.names, a.values, a.indptr, cut, a.initial))
    assert not bad.ok and "no successor" in bad.reason, bad.reason
    # the reference verifier on a smaller machine of the same family
    rc = max(2, args.reference_nodes // x)
    small_spec = parse_structured(spec_text(x, rc))
    s = machine(x, rc)
    m = Machine(tuple({"x": int(v[0]), "c": int(v[1])} for v in s.values),
                tuple(0 for _ in range(s.n_nodes)),
                tuple(tuple(int(t) for t in s.indices[s.indptr[i]:s.indptr[i + 1]])
                      for i in range(s.n_nodes)),
                tuple(int(i) for i in s.initial))
    t0 = time.process_time()
    ref = verify(small_spec, m)
    ref_s = time.process_time() - t0
    assert ref.ok, ref.reason
    t0 = time.process_time()
    assert verify_arrays(small_spec, s).ok
    fast_small = time.process_time() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    file_row = ""
    if args.file:
        path = Path(args.file) / "bench_verify.json"
        t0 = time.perf_counter()
        write_json("bench_verify", a, path)
        write_s = time.perf_counter() - t0
        size_mb = path.stat().st_size / 2**20
        done = subprocess.run([sys.executable, __file__, "--inputs", str(x), "--counter", str(c),
                               "--check-file", str(path)], capture_output=True, text=True,
                              check=True, env={**os.environ})
        got = json.loads(done.stdout)
        assert got["ok"], got["reason"]
        path.unlink()
        file_row = (f"| x<{x}, c<{c}, from a {size_mb:.0f} MB JSON file (written in "
                    f"{write_s:.1f} s) | {a.n_nodes:,} | {a.n_edges:,} | check_fast "
                    f"(streaming read + check, own process: peak RSS {got['rss_mb']:.0f} MB) | "
                    f"{got['cpu']:.2f} | {a.n_edges / got['cpu']:,.0f} |\n")
    print("| machine | nodes | transitions | verifier | CPU s | transitions/s |\n"
          "|---|---:|---:|---|---:|---:|\n"
          f"| x<{x}, c<{c} | {a.n_nodes:,} | {a.n_edges:,} | check_fast | {fast_s:.2f} | "
          f"{a.n_edges / fast_s:,.0f} |\n"
          f"| x<{x}, c<{rc} | {s.n_nodes:,} | {s.n_edges:,} | check (reference) | {ref_s:.2f} | "
          f"{s.n_edges / ref_s:,.0f} |\n"
          f"| x<{x}, c<{rc} | {s.n_nodes:,} | {s.n_edges:,} | check_fast | {fast_small:.2f} | "
          f"{s.n_edges / max(fast_small, 1e-9):,.0f} |\n{file_row}\npeak RSS of the "
          f"in-memory runs {peak:.0f} MB; mutant "
          f"rejected: {bad.reason}")


if __name__ == "__main__":
    main()
