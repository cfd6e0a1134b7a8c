#!/usr/bin/env python3
"""Time to solution of two qsplan binaries, side by side on the same seeds.

For every robot file and sequence given, runs `A FILE --sequence SEQ --seed S --time T` and the
same with B, alternating which goes first per seed (so a change of machine load hits both), and
prints per (file, sequence): solved counts, median time of each (an unsolved run counts as T),
the median of the paired ratios B / A, and the median re-check and shortcut times of each
(`recheck_time_s`, `simplify_time_s` of the result file).

A and B are commands: a binary, or a binary with options split as a shell would (for one binary
in two modes: "build/tools/qsplan --motion resolution" against "build/tools/qsplan").

usage: tts_ab.py A B [--seeds N] [--time T] ROBOT.qs:SEQ [ROBOT.qs:SEQ ...]
       tts_ab.py --self-test
"""
import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import tempfile


def run(binary, file, seq, seed, limit, out):
    cmd = shlex.split(binary) + [file, "--sequence", seq, "--seed", str(seed), "--time", str(limit), "--out", out]
    status = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    if status not in (0, 1):
        raise SystemExit(f"{' '.join(cmd)}: exit status {status}")
    with open(out) as f:
        r = json.load(f)
    solved = bool(r["solved"])
    return {"solved": solved, "time": r["time_s"] if solved else limit,
            "recheck": r.get("recheck_time_s", 0.0), "simplify": r.get("simplify_time_s", 0.0)}


def summarise(a_runs, b_runs):
    ratios = [b["time"] / a["time"] for a, b in zip(a_runs, b_runs) if a["time"] > 0]
    med = lambda runs, k: statistics.median(r[k] for r in runs)
    return {"a_solved": sum(r["solved"] for r in a_runs), "b_solved": sum(r["solved"] for r in b_runs),
            "a_median": med(a_runs, "time"), "b_median": med(b_runs, "time"),
            "ratio": statistics.median(ratios) if ratios else float("nan"),
            "a_recheck": med(a_runs, "recheck"), "b_recheck": med(b_runs, "recheck"),
            "a_simplify": med(a_runs, "simplify"), "b_simplify": med(b_runs, "simplify"), "runs": len(a_runs)}


def self_test():
    a = [{"solved": True, "time": 1.0, "recheck": 0.1, "simplify": 0.2},
         {"solved": False, "time": 5.0, "recheck": 0.0, "simplify": 0.0},
         {"solved": True, "time": 2.0, "recheck": 0.3, "simplify": 0.1}]
    b = [{"solved": True, "time": 2.0, "recheck": 0.2, "simplify": 0.2},
         {"solved": True, "time": 5.0, "recheck": 0.1, "simplify": 0.0},
         {"solved": True, "time": 1.0, "recheck": 0.3, "simplify": 0.3}]
    s = summarise(a, b)
    assert s["a_solved"] == 2 and s["b_solved"] == 3, s
    assert s["a_median"] == 2.0 and s["b_median"] == 2.0, s
    assert s["ratio"] == 1.0, s  # ratios 2, 1, 0.5
    assert s["a_recheck"] == 0.1 and s["b_simplify"] == 0.2, s
    print("tts_ab self-test: ok")


def main():
    if "--self-test" in sys.argv:
        self_test()
        return
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--time", type=float, default=10.0)
    p.add_argument("cases", nargs="+", help="ROBOT.qs:SEQUENCE")
    o = p.parse_args()
    print("| file | sequence | solved A | solved B | median A | median B | paired B/A | re-check A | re-check B | shortcut A | shortcut B |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "r.json")
        for case in o.cases:
            file, seq = case.rsplit(":", 1)
            a_runs, b_runs = [], []
            for seed in range(1, o.seeds + 1):
                order = [("a", o.a), ("b", o.b)] if seed % 2 else [("b", o.b), ("a", o.a)]
                for name, binary in order:
                    (a_runs if name == "a" else b_runs).append(run(binary, file, seq, seed, o.time, out))
            s = summarise(a_runs, b_runs)
            print(f"| {os.path.basename(file)} | {seq} | {s['a_solved']}/{s['runs']} | {s['b_solved']}/{s['runs']} "
                  f"| {s['a_median']:.4g} s | {s['b_median']:.4g} s | {s['ratio']:.3g} | {s['a_recheck']:.3g} s "
                  f"| {s['b_recheck']:.3g} s | {s['a_simplify']:.3g} s | {s['b_simplify']:.3g} s |", flush=True)


if __name__ == "__main__":
    main()
