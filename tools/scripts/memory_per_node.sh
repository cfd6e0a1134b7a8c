#!/bin/bash
# Memory per node (BENCHMARKS.md): plain RRT (the trivial sequence, the full robot's tree alone)
# on each bundled robot under an iteration cap; prints the tree's node count, the engine's own
# counter (`bytes_per_node`: configuration, parent, flag and nearest-neighbour index, capacity
# included) and the process's peak RSS from /usr/bin/time -v.
# Usage: tools/scripts/memory_per_node.sh [QSPLAN] [ITERATIONS] [SEED]
set -euo pipefail
qsplan=${1:-build/tools/qsplan}; iterations=${2:-100000}; seed=${3:-3}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for r in planar_arm_5 planar_arm_6 planar_arm_7 planar_arm_8 planar_snake kuka_iiwa spatial_snake narrow_passage; do
  seq=trivial; [ $r = narrow_passage ] && seq=QRRT_4
  /usr/bin/time -v "$qsplan" "robots/$r.qs" --sequence $seq --seed "$seed" --iterations "$iterations" --time 300 \
    --out "$tmp/p.json" > /dev/null 2> "$tmp/time.txt" || true
  rss=$(awk '/Maximum resident/ {print $NF}' "$tmp/time.txt")
  python3 - "$tmp/p.json" "$r" "$rss" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); lv = d["levels"][-1]
print("| %s | %d | %s | %d | %.1f | %s |" % (sys.argv[2], lv["dimension"], d["stop"], lv["nodes"], d["bytes_per_node"], sys.argv[3]))
PY
done
