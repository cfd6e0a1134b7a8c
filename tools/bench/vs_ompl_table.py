#!/usr/bin/env python3
"""The ratio table of tools/bench/vs_ompl.sh, from the bench directories it leaves.

usage: vs_ompl_table.py OUT SCENE...   (reads OUT/SCENE-qrrt and OUT/SCENE-rrt)
"""
import json
import sys


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return (xs[n // 2] + xs[(n - 1) // 2]) / 2 if n else float("nan")


def main():
    out, scenes = sys.argv[1], sys.argv[2:]
    print("\nus/node: solve time per tree node (all levels), median over the runs; us/check: solve time per")
    print("collision check (qsplan's checker calls per configuration, OMPL's state validity calls), median")
    print("over the runs: the per-iteration speed, apart from how many iterations a seed happens to need.")
    print("growth only: qsplan's times less its fine re-check of connected paths (recheck_time_s, FCL at a")
    print("tenth of the resolution: a guarantee OMPL's planners do not give; the bench re-checks OMPL's")
    print("paths untimed), median over the runs, and OMPL's median over that.")
    print("A ratio marked >= (<=) has OMPL's (qsplan's) median run unsolved at the limit; n/a: both.")
    print("\n| scene | comparison | sequence | limit (s) | qsplan median (s) | OMPL median (s) | OMPL / qsplan "
          "| qsplan solved | OMPL solved | qsplan us/node | OMPL us/node | qsplan us/check | OMPL us/check "
          "| qsplan growth only (s) | OMPL / growth only |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for scene in scenes:
        for kind in ("qrrt", "rrt"):
            d = f"{out}/{scene}-{kind}"
            group = json.load(open(d + "/summary.json"))["groups"][0]
            runs = [json.loads(line) for line in open(d + "/runs.jsonl")]
            for v in group["vs_ompl"]:
                mine = [r for r in runs if r["sequence"] == v["sequence"]]
                limit = mine[0]["time_limit_s"]

                def tally(tool):
                    done = [r for r in mine if r["tool"] == tool and "error" not in r]
                    return f"{sum(r['solved'] for r in done)}/{len(done)}"

                def median_per(tool, count):
                    # Solve time over a run's count (tree nodes of all levels, or collision
                    # checks), median over the runs: the planners' throughput, apart from how
                    # many nodes or iterations a seed happens to need.
                    return median(r["time_s"] / max(1, count(r)) * 1e6 for r in mine
                                  if r["tool"] == tool and "error" not in r)

                def us_per_node(tool):
                    return median_per(tool, lambda r: sum(r["nodes"]))

                def us_per_check(tool):
                    return median_per(tool, lambda r: r.get("collision_checks", 0))

                g = median(r["time_s"] - r.get("recheck_time_s", 0.0) for r in mine
                           if r["tool"] == "qsplan" and "error" not in r)
                errors = sum(1 for r in mine if "error" in r)
                # A median at the time limit is an unsolved run: the ratio is then a bound.
                q_out, o_out = v["qsplan_median"] >= limit, v["ompl_median"] >= limit
                bound = "n/a " if q_out and o_out else ">=" if o_out else "<=" if q_out else ""
                name = "QRRT vs OMPL QRRT" if kind == "qrrt" else "RRT vs OMPL RRT"
                note = f" ({errors} errors)" if errors else ""
                print(f"| {scene} | {name} | {v['sequence']} | {limit:g} | {v['qsplan_median']:.4f} | "
                      f"{v['ompl_median']:.4f} | {bound}{v['median_ratio']:.1f} | {tally('qsplan')} | "
                      f"{tally('ompl')}{note} | {us_per_node('qsplan'):.1f} | {us_per_node('ompl'):.1f} | "
                      f"{us_per_check('qsplan'):.2f} | {us_per_check('ompl'):.2f} | {g:.4f} | "
                      f"{bound}{v['ompl_median'] / max(g, 1e-9):.1f} |")


if __name__ == "__main__":
    main()
