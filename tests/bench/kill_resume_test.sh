#!/usr/bin/env bash
# A bench killed with SIGKILL at random moments (a fixed seed picks them) and resumed each time
# loses no finished run, duplicates none, and ends with the summary of an uninterrupted bench.
# SIGINT ends a bench with status 130, keeping its finished runs, and --resume goes on.
# Runs are iteration-limited (tests/bench/tiny.qs), so their outcomes repeat exactly.
# usage: kill_resume_test.sh PATH/TO/qsplan
set -euo pipefail
qsplan=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(bench "$here/tiny.qs" --runs 25 --sweep post_r=0.1,0.15 --jobs 2 --no-progress)

"$qsplan" "${args[@]}" --out "$work/ref" > /dev/null

RANDOM=4242
kills=0
for attempt in 1 2 3 4 5 6; do
  resume=()
  [[ -f "$work/cut/runs.jsonl" ]] && resume=(--resume)
  "$qsplan" "${args[@]}" --out "$work/cut" "${resume[@]}" > /dev/null 2>&1 &
  pid=$!
  # 20 to 400 ms into the bench.
  sleep "0.$(printf '%03d' $((20 + RANDOM % 380)))"
  if kill -KILL "$pid" 2> /dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2> /dev/null || true
done
echo "killed $kills times"
lines=$(wc -l < "$work/cut/runs.jsonl" || echo 0)
echo "runs kept after the kills: $lines"

# SIGINT: status 130, finished runs kept.
"$qsplan" "${args[@]}" --out "$work/cut" --resume > /dev/null 2> "$work/int.err" &
pid=$!
sleep 0.1
kill -INT "$pid" 2> /dev/null || true
status=0
wait "$pid" || status=$?
if [[ $status -ne 130 && $status -ne 0 ]]; then
  echo "SIGINT: exit status $status, expected 130 (or 0 if it had finished)"; cat "$work/int.err"; exit 1
fi
echo "SIGINT: exit status $status"

# A kill in the middle of a write leaves a torn last line: --resume ignores it and cuts it off.
printf '{"index":7,"tool":"qsp' >> "$work/cut/runs.jsonl"
"$qsplan" "${args[@]}" --out "$work/cut" --resume > /dev/null
python3 "$here/compare.py" "$work/ref" "$work/cut"

# Resuming a finished bench runs nothing and changes nothing.
before=$(md5sum < "$work/cut/runs.jsonl")
# (Read whole, not piped into `grep -q`, which may quit before qsplan's last write: SIGPIPE.)
resumed=$("$qsplan" "${args[@]}" --out "$work/cut" --resume)
grep -qF "(0 new)" <<< "$resumed"
[[ "$(md5sum < "$work/cut/runs.jsonl")" == "$before" ]]

# A different bench in the same directory is refused, and so is starting over without --force.
if "$qsplan" "${args[@]}" --runs 3 --out "$work/cut" --resume > /dev/null 2>&1; then
  echo "resuming with other options was accepted"; exit 1
fi
if "$qsplan" "${args[@]}" --out "$work/cut" > /dev/null 2>&1; then
  echo "a second bench into a used directory was accepted without --force"; exit 1
fi
echo "ok"
