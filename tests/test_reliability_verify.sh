#!/usr/bin/env bash
# Every bundled problem (robots/*.qs, tests/qs/*.qs, tests/faults/open_field.qs), planned with
# every one of its sequences under an iteration cap, and every path it finds checked by
# `qsplan verify` (the FCL checker at a tenth of the problem's resolution). Each run's verdict,
# VERIFIED (solved, and the path verifies) or UNSOLVED (the iteration cap ended it), must be the
# one pinned in test_reliability_verify.pins; anything else (a crash, a path that fails verify, a
# run the time cap ended) fails, and so does a pair listed by `qsplan check` but not pinned, or
# pinned but not listed. The runs are capped by iterations only, so their verdicts do not depend
# on the machine: the time cap is a guard against a hang, and a run it ends fails (give the pair
# a lower iteration cap in the pins).
#
# Scaling: QS_TEST_SCALE (1; 0.1 under the sanitizers) multiplies every pair's iteration cap, and
# the pins hold one verdict per scale (their header names the scales). On a mismatch the script
# prints the whole table of this scale's actual verdicts in the pins' format, to re-pin by copying.
#
# usage: test_reliability_verify.sh PATH/TO/qsplan
# QS_VERIFY_TIME (60 s, the hang guard), QS_VERIFY_JOBS (2) change the limits.
set -uo pipefail
qsplan=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
pins="$here/test_reliability_verify.pins"
cd "$here/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scale=${QS_TEST_SCALE:-1}
time_s=${QS_VERIFY_TIME:-60}
max_jobs=${QS_VERIFY_JOBS:-2}

# The pins: "# scales S1 S2 ..." then "FILE SEQUENCE ITERATIONS VERDICT_AT_S1 VERDICT_AT_S2 ...",
# ITERATIONS the cap at scale 1.
read -r -a scales < <(sed -n 's/^# scales //p' "$pins")
column=-1
for i in "${!scales[@]}"; do [[ ${scales[i]} == "$scale" ]] && column=$i; done
if ((column < 0)); then
  echo "FAIL: no pinned verdicts for QS_TEST_SCALE=$scale (the pins have scales ${scales[*]})"; exit 1
fi
declare -A pinned_cap pinned_verdict
while read -r file seq cap rest; do
  [[ -z $file || $file == \#* ]] && continue
  read -r -a verdicts <<< "$rest"
  pinned_cap["$file $seq"]=$cap
  pinned_verdict["$file $seq"]=${verdicts[column]}
done < "$pins"

# one N FILE SEQUENCE CAP: plans, verifies a solved path, writes "VERDICT FILE SEQUENCE: WHY" to
# results/N.
one() {
  local n=$1 file=$2 seq=$3 iterations=$4 dir="$work/run$1" status out
  mkdir -p "$dir"
  timeout -k 2 $((time_s * 2 + 60)) "$qsplan" "$file" --sequence "$seq" --iterations "$iterations" --time "$time_s" \
    --out "$dir/path.json" > "$dir/stdout" 2> "$dir/stderr"
  status=$?
  local summary
  summary=$(head -1 "$dir/stdout")
  if ((status == 0)); then
    out=$("$qsplan" verify "$file" "$dir/path.json" 2>&1)
    local v=$?
    if ((v == 0)) && grep -qE "^path (valid|certified)" <<< "$out"; then echo "VERIFIED $file $seq: $summary; $out"
    else echo "FAIL $file $seq: solved, but qsplan verify says (exit $v): $out"; fi
  elif ((status == 1)); then
    if grep -q "^not solved: iteration limit" "$dir/stdout"; then echo "UNSOLVED $file $seq: $summary"
    elif grep -q "^not solved: time limit" "$dir/stdout"; then
      echo "FAIL $file $seq: the time cap ($time_s s) ended it before $iterations iterations, so its verdict depends on the machine: $summary"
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
pairs=()
# Files that are only included (a scene) have no problem of their own.
for file in robots/*.qs tests/qs/*.qs tests/faults/open_field.qs; do
  grep -q '^problem' "$file" && files+=("$file")
done
declare -A listed
for file in "${files[@]}"; do
  listing=$("$qsplan" check "$file") || { echo "FAIL: qsplan check $file"; failures=$((failures + 1)); continue; }
  mapfile -t seqs < <(sed -n 's/^sequence \([^:]*\):.*/\1/p' <<< "$listing")
  ((${#seqs[@]})) || { echo "FAIL: $file lists no sequence"; failures=$((failures + 1)); continue; }
  for seq in "${seqs[@]}"; do
    listed["$file $seq"]=1
    if [[ -z ${pinned_cap["$file $seq"]:-} ]]; then
      echo "FAIL $file $seq: listed by qsplan check but not pinned in $(basename "$pins")"; failures=$((failures + 1))
      continue
    fi
    cap=${pinned_cap["$file $seq"]}
    # The scaled cap, rounded, at least 1.
    iterations=$(awk -v c="$cap" -v s="$scale" 'BEGIN { i = int(c * s + 0.5); print (i < 1 ? 1 : i) }')
    n=$((n + 1))
    pairs[n]="$file $seq"
    while (($(jobs -rp | wc -l) >= max_jobs)); do wait -n; done
    one "$n" "$file" "$seq" "$iterations" < /dev/null &
  done
done
wait
for key in "${!pinned_cap[@]}"; do
  [[ -n ${listed["$key"]:-} ]] || { echo "FAIL $key: pinned in $(basename "$pins") but not listed by qsplan check"; failures=$((failures + 1)); }
done

verified=0 unsolved=0 mismatches=0
table=()
for ((k = 1; k <= n; k++)); do
  line=$(cat "$work/results/$k" 2> /dev/null || echo "FAIL run $k: no result")
  echo "$line"
  verdict=${line%% *}
  key=${pairs[k]}
  case $verdict in
    VERIFIED) verified=$((verified + 1)) ;;
    UNSOLVED) unsolved=$((unsolved + 1)) ;;
    *) failures=$((failures + 1)) ;;
  esac
  table+=("$key ${pinned_cap[$key]} $verdict")
  if [[ $verdict != "${pinned_verdict[$key]}" ]]; then
    echo "MISMATCH $key: pinned ${pinned_verdict[$key]} at scale $scale, got $verdict"
    mismatches=$((mismatches + 1))
  fi
done
echo "planned $n (file, sequence) pairs in ${#files[@]} files at scale $scale: $verified paths verified, $unsolved not solved within their iteration caps, $failures failed, $mismatches unlike their pins"
if ((mismatches)); then
  echo "The actual verdicts at scale $scale (FILE SEQUENCE ITERATIONS VERDICT), for the column of scale $scale in $(basename "$pins"):"
  printf '%s\n' "${table[@]}"
fi
((failures == 0 && mismatches == 0))
