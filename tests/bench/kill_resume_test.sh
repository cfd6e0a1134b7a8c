#!/usr/bin/env bash
# A bench killed with SIGKILL at fixed points and resumed each time loses no finished run,
# duplicates none, and ends with the summary of an uninterrupted bench. The points are counts of
# finished runs (runs.jsonl lines), from a fixed list, not moments, so the test is the same on a
# fast machine and a loaded one: each kill lands in a bench that is still running (it is asserted,
# from the exit status 137) and that has logged at least the chosen number of runs.
# SIGINT ends a bench with status 130, keeping its finished runs, and --resume goes on.
# Runs are iteration-limited (tests/bench/tiny.qs), so their outcomes repeat exactly.
# usage: kill_resume_test.sh PATH/TO/qsplan
set -euo pipefail
qsplan=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# 200 runs x 2 sweep points x 4 sequences = 1600 runs (about 1.5 s in Release): every kill below
# comes at most 480 runs in, so the bench is far from finished when it comes.
args=(bench "$here/tiny.qs" --runs 200 --sweep post_r=0.1,0.15 --jobs 2 --no-progress)
total=1600

"$qsplan" "${args[@]}" --out "$work/ref" > /dev/null

lines() { if [[ -f $1 ]]; then wc -l < "$1"; else echo 0; fi; }
# interrupt SIGNAL AT: starts a (resumed) bench into $work/cut, waits until its log holds AT
# lines, sends SIGNAL and prints the bench's exit status. Fails if the bench ends by itself or
# the log does not grow to AT within 60 s.
interrupt() {
  local signal=$1 at=$2 resume=() pid status=0 start=$SECONDS
  [[ -f "$work/cut/runs.jsonl" ]] && resume=(--resume)
  "$qsplan" "${args[@]}" --out "$work/cut" "${resume[@]}" > /dev/null 2> "$work/err" &
  pid=$!
  while (($(lines "$work/cut/runs.jsonl") < at)); do
    if [[ ! -e /proc/$pid ]] || grep -q '^[^ ]* ([^)]*) Z' /proc/$pid/stat 2> /dev/null || ((SECONDS - start > 60)); then
      break
    fi
    sleep 0.002
  done
  kill "-$signal" "$pid" 2> /dev/null || true
  wait "$pid" || status=$?
  echo "$status"
}

# Six SIGKILLs, each after a fixed number of new runs.
kills=0
for step in 5 60 1 120 33 200; do
  before=$(lines "$work/cut/runs.jsonl")
  status=$(interrupt KILL $((before + step)))
  after=$(lines "$work/cut/runs.jsonl")
  if ((status != 137)); then
    echo "SIGKILL after $before + $step runs: exit status $status, expected 137 (killed); it ended by itself"
    cat "$work/err"; exit 1
  fi
  if ((after < before + step || after >= total)); then
    echo "SIGKILL after $before + $step runs: the log holds $after of $total runs"; exit 1
  fi
  kills=$((kills + 1))
  echo "killed at $after runs (asked for $before + $step)"
done
if ((kills != 6)); then echo "killed $kills times, expected 6"; exit 1; fi
echo "killed $kills times; runs kept after the kills: $(lines "$work/cut/runs.jsonl") of $total"

# SIGINT: status 130, finished runs kept.
before=$(lines "$work/cut/runs.jsonl")
status=$(interrupt INT $((before + 40)))
after=$(lines "$work/cut/runs.jsonl")
if ((status != 130)); then
  echo "SIGINT: exit status $status, expected 130"; cat "$work/err"; exit 1
fi
if ((after < before + 40 || after >= total)) || [[ -e "$work/cut/summary.json" ]]; then
  echo "SIGINT after $before + 40 runs: the log holds $after of $total runs, or a summary was written"; exit 1
fi
echo "SIGINT: exit status $status at $after runs"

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
