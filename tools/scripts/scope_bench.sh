#!/usr/bin/env bash
# EXPERIMENTS.md, "Range and resolution per level or of the full space": the file's sequences
# of every bundled robot with Connect's range and the checking step taken of the full space's
# extent on every level (--range-scope full --resolution-scope full); the per-level figures are
# auto_vs_fixed.sh's benches (the same seeds and limits). Plain RRT is the same either way.
# usage: scope_bench.sh QSPLAN OUT_DIR [RUNS] [TIME_S] [JOBS]
set -euo pipefail
qsplan=$1 out=$2 runs=${3:-10} time=${4:-10} jobs=${5:-2}
cd "$(dirname "$0")/../.."
mkdir -p "$out"
for f in robots/*.qs; do
    stem=$(basename "$f" .qs)
    seqs=$(sed -nE 's/^\s*sequence\s+([A-Za-z0-9_]+)\s*=.*/\1/p' "$f" | { grep -vx -e trivial -e QRRT_4 || true; } | paste -sd, -)
    if [[ $stem == planar_arm ]]; then seqs="QRRT_(1,3,5,7,8),QRRT_(2,4,6,8),QRRT_(3,8)"; fi
    "$qsplan" bench "$f" --sequences "$seqs" --range-scope full --resolution-scope full --runs "$runs" --time "$time" \
        --jobs "$jobs" --no-progress --out "$out/$stem" --force > "$out/$stem.log" 2>&1
done
