#!/bin/bash
# Time to solution (BENCHMARKS.md): per bundled robot, `qsplan bench` of its best QRRT sequence and
# of plain RRT (the trivial sequence) on the same seeds, then one markdown row per robot from the
# summaries. Usage: tools/scripts/time_to_solution.sh [QSPLAN] [RUNS] [TIME] [JOBS] [ROBOT...]
# (defaults: build/tools/qsplan 20 30 1, every robot below). Outputs: out/tts-<stem>/.
set -euo pipefail
qsplan=${1:-build/tools/qsplan}; runs=${2:-20}; limit=${3:-30}; jobs=${4:-1}
shift $(( $# < 4 ? $# : 4 ))
# robot file and its best sequence, as measured (EXPERIMENTS.md, Scene calibration)
declare -A best=(
  [planar_arm_5]=even [planar_arm_6]=even [planar_arm_7]=even [planar_arm_8]=odd
  [planar_snake]=QRRT_2_7 [kuka_iiwa]=QRRT_3_4_5_7 [spatial_snake]=QRRT_6_10
  [narrow_passage]=QRRT_24 )
declare -A rrt=( [narrow_passage]=QRRT_4 )
robots=("$@")
[ ${#robots[@]} -gt 0 ] || robots=(planar_arm_5 planar_arm_6 planar_arm_7 planar_arm_8 planar_snake kuka_iiwa spatial_snake narrow_passage)
for r in "${robots[@]}"; do
  seqs="${best[$r]},${rrt[$r]:-trivial}"
  out=out/tts-$r
  if [ -f "$out/summary.json" ]; then echo "$r: $out/summary.json exists, kept" >&2
  else "$qsplan" bench "robots/$r.qs" --sequences "$seqs" --runs "$runs" --time "$limit" --jobs "$jobs" \
         --no-progress --force --out "$out" >&2
  fi
  python3 - "$out/summary.json" "$r" "${best[$r]}" "${rrt[$r]:-trivial}" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); robot, best, rrt = sys.argv[2:5]
rows = {q["sequence"]: q for g in s["groups"] for q in g["sequences"] if q.get("tool", "qsplan") == "qsplan"}
b, t = rows[best], rows[rrt]
f = lambda q: "%.3g s | %.3g s | %d/%d" % (q["time"]["median"], q["time"]["mean"], q["solved"], q["runs"])
print("| %s | %s | %s | %s | %.1fx |" % (robot, best, f(b), f(t), t["time"]["median"] / b["time"]["median"]))
PY
done
