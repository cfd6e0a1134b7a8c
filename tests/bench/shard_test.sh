#!/usr/bin/env bash
# Sharding with GNU parallel: three shards run as separate processes (as a cluster would run
# them), `qsplan bench --merge` joins them, and the result equals an unsharded bench's.
# usage: shard_test.sh PATH/TO/qsplan
set -euo pipefail
qsplan=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
command -v parallel > /dev/null || { echo "GNU parallel is missing: bash tools/install-deps.sh"; exit 1; }
args=(bench "$here/tiny.qs" --runs 10 --sweep post_r=0.1,0.15 --no-progress --jobs 1)

"$qsplan" "${args[@]}" --out "$work/ref" > /dev/null
parallel --will-cite --halt now,fail=1 -j 3 "$qsplan" "${args[@]}" --shard {}/3 --out "$work/shard{}" '>' /dev/null ::: 1 2 3

# The shards are disjoint and together complete.
total=$(cat "$work"/shard*/runs.jsonl | wc -l)
ref=$(wc -l < "$work/ref/runs.jsonl")
[[ $total -eq $ref ]] || { echo "shards hold $total runs, the bench has $ref"; exit 1; }

"$qsplan" bench --merge --out "$work/merged" "$work/shard1" "$work/shard2" "$work/shard3"
python3 "$here/compare.py" "$work/ref" "$work/merged"
for f in ompl_post_r=0.1.log ompl_post_r=0.15.log runtime_vs_dof.svg histogram.svg runtime_vs_post_r.svg summary.md report.html; do
  [[ -s "$work/merged/$f" ]] || { echo "merge wrote no $f"; exit 1; }
done

# A missing shard is reported, and shards of another bench are refused.
# (Read whole, not piped into `grep -q`: grep quits at the match on stderr, and the flush of
# stdout at exit would then die of SIGPIPE, which pipefail reports.)
partial=$("$qsplan" bench --merge --out "$work/partial" "$work/shard1" "$work/shard2" 2>&1)
grep -q "missing" <<< "$partial"
"$qsplan" bench "$here/tiny.qs" --runs 5 --no-progress --shard 1/3 --out "$work/other" > /dev/null
if "$qsplan" bench --merge --out "$work/bad" "$work/shard1" "$work/other" > /dev/null 2>&1; then
  echo "merging shards of different benches was accepted"; exit 1
fi
echo "ok"
