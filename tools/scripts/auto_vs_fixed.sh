#!/usr/bin/env bash
# EXPERIMENTS.md, "auto against the best, the mean and the trivial sequence": on every bundled
# robot, one bench of the file's sequences and `auto` (the same seeds, the same limits), then
# `auto` again with --threads 2 (one run at a time, so that its two threads have the two cores).
# usage: auto_vs_fixed.sh QSPLAN OUT_DIR [RUNS] [TIME_S] [JOBS] [EXTRA BENCH OPTIONS...]
# tools/scripts/auto_table.py OUT_DIR prints the tables.
set -euo pipefail
qsplan=$1 out=$2 runs=${3:-10} time=${4:-10} jobs=${5:-2}
shift $(( $# < 5 ? $# : 5 ))
cd "$(dirname "$0")/../.."
mkdir -p "$out"
for f in robots/*.qs; do
    stem=$(basename "$f" .qs)
    # The file's sequence names; planar_arm.qs names only `trivial`, so its candidates (and the
    # fixed sequences benched beside them) are auto's pruned enumeration for n = 8.
    seqs=$(sed -nE 's/^\s*sequence\s+([A-Za-z0-9_]+)\s*=.*/\1/p' "$f" | paste -sd, -)
    if [[ $stem == planar_arm ]]; then
        seqs="trivial,QRRT_(1,8),QRRT_(2,8),QRRT_(3,8),QRRT_(4,8),QRRT_(5,8),QRRT_(6,8),QRRT_(7,8),QRRT_(1,3,5,7,8),QRRT_(2,4,6,8),QRRT_(1,2,3,4,5,6,7,8)"
    fi
    "$qsplan" bench "$f" --sequences "$seqs,auto" --runs "$runs" --time "$time" --jobs "$jobs" --no-progress \
        --out "$out/$stem" --force "$@" > "$out/$stem.log" 2>&1
    "$qsplan" bench "$f" --sequences auto --threads 2 --runs "$runs" --time "$time" --jobs 1 --no-progress \
        --out "$out/$stem-threads2" --force "$@" > "$out/$stem-threads2.log" 2>&1
done
