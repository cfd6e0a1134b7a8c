#!/usr/bin/env bash
# Every bundled problem (robots/*.qs, tests/qs/*.qs, tests/faults/open_field.qs), planned with
# every one of its sequences under an iteration cap (so that the outcome does not depend on the
# machine) and a time cap (so that the hard ones stay short): each run ends with exit 0 or 1 and
# says why, and every path it finds passes `qsplan verify` (the FCL checker at a tenth of the
# problem's resolution). The paper's hard robots (the KUKA arm, the snakes) do not solve within
# the caps; their runs still have to end cleanly.
#
# usage: test_reliability_verify.sh PATH/TO/qsplan
# QS_VERIFY_ITERATIONS (40000), QS_VERIFY_TIME (10 s), QS_VERIFY_JOBS (2) change the caps.
set -uo pipefail
qsplan=$(realpath "$1")
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
iterations=${QS_VERIFY_ITERATIONS:-40000}
time_s=${QS_VERIFY_TIME:-10}
max_jobs=${QS_VERIFY_JOBS:-2}

# one N FILE SEQUENCE: plans, verifies a solved path, writes "VERDICT FILE SEQUENCE: WHY" to
# results/N.
one() {
  local n=$1 file=$2 seq=$3 dir="$work/run$1" status out
  mkdir -p "$dir"
  timeout -k 2 $((time_s * 6 + 60)) "$qsplan" "$file" --sequence "$seq" --iterations "$iterations" --time "$time_s" \
    --out "$dir/path.json" > "$dir/stdout" 2> "$dir/stderr"
  status=$?
  local summary
  summary=$(head -1 "$dir/stdout")
  if ((status == 0)); then
    out=$("$qsplan" verify "$file" "$dir/path.json" 2>&1)
    local v=$?
    if ((v == 0)) && grep -q "^path valid" <<< "$out"; then echo "VERIFIED $file $seq: $summary; $out"
    else echo "FAIL $file $seq: solved, but qsplan verify says (exit $v): $out"; fi
  elif ((status == 1)); then
    if grep -q "^not solved: \(iteration\|time\) limit" "$dir/stdout"; then echo "UNSOLVED $file $seq: $summary"
    else echo "FAIL $file $seq: exit 1 without saying which limit stopped it: $summary"; fi
  else
    echo "FAIL $file $seq: exit $status: $(head -c 400 "$dir/stderr")"
  fi > "$work/results/$n"
  rm -rf "$dir"
}

mkdir -p "$work/results"
n=0
failures=0
files=()
# Files that are only included (a scene) have no problem of their own.
for file in robots/*.qs tests/qs/*.qs tests/faults/open_field.qs; do
  grep -q '^problem' "$file" && files+=("$file")
done
for file in "${files[@]}"; do
  listing=$("$qsplan" check "$file") || { echo "FAIL: qsplan check $file"; failures=$((failures + 1)); continue; }
  mapfile -t seqs < <(sed -n 's/^sequence \([^:]*\):.*/\1/p' <<< "$listing")
  ((${#seqs[@]})) || { echo "FAIL: $file lists no sequence"; failures=$((failures + 1)); continue; }
  for seq in "${seqs[@]}"; do
    n=$((n + 1))
    while (($(jobs -rp | wc -l) >= max_jobs)); do wait -n; done
    one "$n" "$file" "$seq" < /dev/null &
  done
done
wait

verified=0 unsolved=0
for ((k = 1; k <= n; k++)); do
  line=$(cat "$work/results/$k" 2> /dev/null || echo "FAIL run $k: no result")
  echo "$line"
  case $line in
    VERIFIED*) verified=$((verified + 1)) ;;
    UNSOLVED*) unsolved=$((unsolved + 1)) ;;
    *) failures=$((failures + 1)) ;;
  esac
done
echo "planned $n (file, sequence) pairs in ${#files[@]} files: $verified paths verified, $unsolved not solved within $iterations iterations / $time_s s, $failures failed"
# The planar arms solve well within the caps: a run that verifies nothing checks nothing.
((verified >= 4)) || { echo "FAIL: only $verified paths to verify"; failures=$((failures + 1)); }
((failures == 0))
