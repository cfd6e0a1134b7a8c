#!/usr/bin/env python3
"""Checks that bench directory B holds the same runs as reference A, each once, and the same
summary up to what measured times decide (qs::bench::deterministic_view in tools/bench/stats.hpp).

usage: compare.py REFERENCE_DIR OTHER_DIR"""
import json
import sys

# Fields of a run that a deterministic (iteration-limited) run repeats bit for bit.
DETERMINISTIC = ["index", "tool", "planner", "assignment", "sweep", "sequence", "levels", "dims", "dof", "run",
                 "seed", "time_limit_s", "iteration_limit", "solved", "stop", "iterations", "collision_checks",
                 "nodes", "path_length", "waypoints"]


def runs(d):
    out = {}
    with open(d + "/runs.jsonl", "rb") as f:
        data = f.read()
    lines = data.split(b"\n")
    if lines and lines[-1] != b"":
        sys.exit(f"{d}/runs.jsonl ends in a torn line")
    for line in lines[:-1]:
        r = json.loads(line)
        key = (r["assignment"], r["tool"], r["sequence"], r["run"])
        if key in out:
            sys.exit(f"{d}: run {key} appears twice")
        out[key] = {k: r.get(k) for k in DETERMINISTIC}
    return out


def view(d):
    with open(d + "/summary.json") as f:
        s = json.load(f)
    for g in s["groups"]:
        for k in ("paper", "histogram", "vs_ompl"):
            g.pop(k, None)
        for q in g["sequences"]:
            q.pop("time", None)
    return s


def main():
    a, b = sys.argv[1], sys.argv[2]
    ra, rb = runs(a), runs(b)
    missing = sorted(set(ra) - set(rb))
    extra = sorted(set(rb) - set(ra))
    if missing:
        sys.exit(f"{b}: {len(missing)} runs lost, e.g. {missing[0]}")
    if extra:
        sys.exit(f"{b}: {len(extra)} runs the reference does not have, e.g. {extra[0]}")
    for k in ra:
        if ra[k] != rb[k]:
            diff = [f for f in DETERMINISTIC if ra[k][f] != rb[k][f]]
            sys.exit(f"run {k} differs in {diff}: {[ra[k][f] for f in diff]} vs {[rb[k][f] for f in diff]}")
    va, vb = view(a), view(b)
    if va != vb:
        sys.exit(f"summaries differ:\n{json.dumps(va, sort_keys=True)}\n{json.dumps(vb, sort_keys=True)}")
    if not va["complete"]:
        sys.exit(f"{a}: the reference summary is incomplete")
    print(f"{b}: {len(rb)} runs, each once, equal to {a}; summaries equal")


main()
