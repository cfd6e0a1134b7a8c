#!/usr/bin/env python3
"""Tables for EXPERIMENTS.md, "auto against the best, the mean and the trivial sequence".

usage: auto_table.py OUT_DIR          (the output of tools/scripts/auto_vs_fixed.sh)
       auto_table.py --scope LEVEL_DIR FULL_DIR   (range/resolution per level vs of full)

A run that did not solve counts as the time limit in a median (as in robots/README.md), so a
median at the limit means that half the seeds or more did not solve. "best" is the fixed
sequence with the most seeds solved, then the lowest median; "mean" is the mean over the fixed
sequences of their medians (what a sequence picked blindly costs); "trivial" is plain RRT.
"""
import json
import statistics
import sys
from pathlib import Path


def load(path):
    runs = {}
    if not path.exists():
        return runs
    for line in path.read_text().splitlines():
        r = json.loads(line)
        runs.setdefault(r["sequence"], []).append(r)
    return runs


def figures(rs):
    limit = rs[0]["time_limit_s"]
    times = [r["time_s"] if r["solved"] else limit for r in rs]
    return sum(r["solved"] for r in rs), len(rs), statistics.median(times), limit


def fmt(solved, n, median, limit):
    m = "limit" if median >= limit else f"{median:.3g} s"
    return f"{solved}/{n}, {m}"


def is_trivial(name, rs):
    return name == "trivial" or len(rs[0]["levels"]) == 1


def auto_table(out):
    rows = []
    for d in sorted(p for p in out.iterdir() if p.is_dir() and not p.name.endswith("-threads2")):
        runs = load(d / "runs.jsonl")
        if "auto" not in runs:
            continue
        fixed = {k: figures(v) for k, v in runs.items() if k != "auto"}
        best = min(fixed, key=lambda k: (-fixed[k][0], fixed[k][2]))
        trivial = next(k for k in fixed if is_trivial(k, runs[k]))
        mean = statistics.mean(f[2] for f in fixed.values())
        a = figures(runs["auto"])
        t2 = load(Path(str(d) + "-threads2") / "runs.jsonl").get("auto")
        t = figures(t2) if t2 else None
        b = fixed[best]
        by = {}
        for r in runs["auto"]:
            if r["solved"]:
                by[r["solved_by"]] = by.get(r["solved_by"], 0) + 1
        ok = a[0] >= b[0] and a[2] <= 3 * b[2] and a[2] < fixed[trivial][2] and a[2] < mean
        ok2 = t is not None and t[0] >= b[0] and t[2] <= 1.5 * b[2]
        rows.append(
            f"| {d.name} | {len(fixed)} | {best}: {fmt(*b)} | {mean:.3g} s | {fmt(*fixed[trivial])} | {fmt(*a)} | "
            f"{a[2] / b[2]:.2f} | {fmt(*t) if t else '-'} | {f'{t[2] / b[2]:.2f}' if t else '-'} | "
            f"{'yes' if ok else 'no'} / {'yes' if ok2 else 'no'} | "
            + ", ".join(f"{k} {v}" for k, v in sorted(by.items(), key=lambda kv: -kv[1]))
            + " |"
        )
    print("| robot | fixed | best fixed: solved, median | mean of medians | trivial | auto | auto / best | "
          "auto, 2 threads | 2 threads / best | targets (1 thread / 2) | solved by |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))


def scope_table(level_dir, full_dir):
    print("| robot | sequence | per level: solved, median | of full: solved, median | full / level |")
    print("|---|---|---|---|---|")
    for d in sorted(p for p in level_dir.iterdir() if p.is_dir() and not p.name.endswith("-threads2")):
        lv, fu = load(d / "runs.jsonl"), load(full_dir / d.name / "runs.jsonl")
        for name in lv:
            if name == "auto" or name not in fu or is_trivial(name, lv[name]):
                continue
            a, b = figures(lv[name]), figures(fu[name])
            print(f"| {d.name} | {name} | {fmt(*a)} | {fmt(*b)} | {b[2] / a[2]:.2f} |")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--scope":
        scope_table(Path(sys.argv[2]), Path(sys.argv[3]))
    elif len(sys.argv) == 2:
        auto_table(Path(sys.argv[1]))
    else:
        sys.exit(__doc__)
