#!/usr/bin/env bash
# The "Versus OMPL" measurement of BENCHMARKS.md as one command: per bundled scene, qsplan's QRRT
# against OMPL 1.5's QRRT on the scene's best sequence, and qsplan's trivial sequence (plain RRT)
# against OMPL's RRT, alternating run by run on the same seeds and limits (qsplan bench
# --vs-ompl, one bench per comparison); then the memory per tree node of both, as the slope of
# peak resident size (/usr/bin/time's maximum RSS) between two tree sizes on problems that cannot
# be solved, so that the trees only grow. Prints one markdown table per part and keeps every bench
# directory under OUT.
#
# usage: tools/bench/vs_ompl.sh [--build DIR] [--out DIR] [--runs N] [--time-scale F] [--skip-memory]
#                               [--skip-ratios] [--report-only] [SCENE...]
#   SCENE: a file stem of robots/ (default: all eight bundled scenes). --time-scale multiplies
#   every scene's time limit (the table below). --report-only prints the ratio table of the
#   benches already in OUT. Run from the repository's root.
set -euo pipefail
build=build
out=out/vs-ompl
runs=5
scale=1
memory=1
ratios=1
report_only=0
scenes=()
while (($#)); do
  case $1 in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --time-scale) scale=$2; shift 2 ;;
    --skip-memory) memory=0; shift ;;
    --skip-ratios) ratios=0; shift ;;
    --report-only) report_only=1; memory=0; shift ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    -*) echo "vs_ompl.sh: unknown option $1" >&2; exit 2 ;;
    *) scenes+=("$1"); shift ;;
  esac
done
qsplan=$build/tools/qsplan
ompl=$build/tools/qsplan_ompl
for b in "$qsplan" "$ompl"; do
  [[ -x $b ]] || { echo "vs_ompl.sh: $b is missing: cmake --build $build --target qsplan qsplan_ompl" >&2; exit 2; }
done

# scene  best sequence (the file's best measured, more than one level)  time limit (s)
table="narrow_passage QRRT_24 10
planar_arm_5 even 5
planar_arm_6 even 5
planar_arm_7 even 5
planar_arm_8 odd 10
planar_snake QRRT_2_7 10
kuka_iiwa QRRT_3_4_5_7 10
spatial_snake QRRT_6_10 10"
((${#scenes[@]})) || mapfile -t scenes < <(cut -d' ' -f1 <<< "$table")

mkdir -p "$out"
((report_only)) || {
  echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, $(g++ --version | head -1)"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "command: $0 --runs $runs --time-scale $scale ${scenes[*]}"
} | tee "$out/machine.txt"

if ((ratios)); then
  ((report_only)) || for scene in "${scenes[@]}"; do
    row=$(grep "^$scene " <<< "$table") || { echo "vs_ompl.sh: unknown scene $scene" >&2; exit 2; }
    read -r _ best limit <<< "$row"
    limit=$(python3 -c "print($limit * $scale)")
    common=(--runs "$runs" --time "$limit" --jobs 1 --no-progress --vs-ompl --ompl-bin "$ompl" --force)
    "$qsplan" bench "robots/$scene.qs" --sequences "$best" "${common[@]}" --out "$out/$scene-qrrt" > /dev/null
    "$qsplan" bench "robots/$scene.qs" --sequences trivial --ompl-planner rrt "${common[@]}" --out "$out/$scene-rrt" > /dev/null
    echo "$scene done, load $(cut -d' ' -f1 /proc/loadavg)" >&2
  done
  python3 "$(dirname "$0")/vs_ompl_table.py" "$out" "${scenes[@]}"
fi

if ((memory)); then
  # Peak RSS (KiB) and nodes of one run: qsplan grows its trivial sequence for N iterations, OMPL
  # grows one tree to N nodes (qsplan_ompl --memory-probe: goal bias 0, the native checker, whose
  # memory is not the tree's). Both on problems that cannot be solved, so the trees only grow: the
  # narrow passage with its opening closed (alpha 0.05 < the disk's radius 0.1; SE(2) x R^1) and
  # tools/bench/memory_arm8.qs (R^8). qsplan's arrays double: peak RSS is about their capacity,
  # so the iteration counts put both of its sizes near 90% of a capacity (4096 x 2^k nodes).
  # OMPL's trees stay smaller: its nearest-neighbour queries slow down as they grow (an OMPL
  # tree of 250000 SE(2) x R^1 nodes took over 7 minutes here).
  measure() {  # tool args... -> "rss_kib nodes"
    local json=$out/mem.json rss
    rm -f "$json"
    # Exit status 1 (not solved) is what these runs are for.
    rss=$( { /usr/bin/time -f '%M' "$@" --out "$json" > /dev/null || true; } 2>&1 | tail -1 )
    python3 - "$json" "$rss" << 'PY'
import json, sys
j = json.load(open(sys.argv[1]))
if "memory_probe" in j:
    nodes = j["memory_probe"]["nodes"]
else:
    assert not j["solved"], "the memory problem was solved: it must only grow"
    nodes = sum(l["nodes"] for l in j["levels"])
print(sys.argv[2], nodes)
PY
  }
  slope() {  # label small-command... -- large-command...
    local label=$1; shift
    local small=()
    while [[ $1 != -- ]]; do small+=("$1"); shift; done; shift
    read -r r1 n1 < <(measure "${small[@]}")
    read -r r2 n2 < <(measure "$@")
    python3 -c "print(f'| $label | {$n1} | {$r1} | {$n2} | {$r2} | {($r2 - $r1) * 1024 / ($n2 - $n1):.0f} |')"
  }
  np=(robots/narrow_passage.qs --set alpha=0.05)
  arm=(tools/bench/memory_arm8.qs)
  echo
  echo "| planner, space | nodes (small) | peak RSS KiB | nodes (large) | peak RSS KiB | bytes / node (slope) |"
  echo "|---|---:|---:|---:|---:|---:|"
  slope "qsplan RRT = QRRT trivial, SE(2) x R^1" "$qsplan" "${np[@]}" --sequence QRRT_4 --iterations 75000 --time 600 --no-simplify \
    -- "$qsplan" "${np[@]}" --sequence QRRT_4 --iterations 600000 --time 600 --no-simplify
  for p in rrt qrrt; do
    slope "OMPL ${p^^}, SE(2) x R^1" "$ompl" "${np[@]}" --planner $p --checker native --memory-probe 6000 --time 600 \
      -- "$ompl" "${np[@]}" --planner $p --checker native --memory-probe 60000 --time 600
  done
  slope "qsplan RRT = QRRT trivial, R^8" "$qsplan" "${arm[@]}" --iterations 30000 --time 600 --no-simplify \
    -- "$qsplan" "${arm[@]}" --iterations 260000 --time 600 --no-simplify
  for p in rrt qrrt; do
    slope "OMPL ${p^^}, R^8" "$ompl" "${arm[@]}" --planner $p --checker native --memory-probe 3000 --time 600 \
      -- "$ompl" "${arm[@]}" --planner $p --checker native --memory-probe 24000 --time 600
  done
  rm -f "$out/mem.json"
fi
((report_only)) || echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt"
