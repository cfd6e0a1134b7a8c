#!/usr/bin/env bash
# qsplan under planner faults, interruption and failing output (issue 6):
# - an unsolvable problem stops at its iteration or time limit with exit 1 and says which;
#   a tiny time limit returns cleanly; an enclosed start ends at the time limit, not in a hang;
# - SIGINT or SIGTERM during a plan: exit 130 and a message, no output file, no temporary file;
# - a write that fails (no such directory, a directory in the way, a file size limit) exits 2
#   with a message and leaves no partial file, and an older file is kept whole;
# - every path planned here is checked by `qsplan verify`.
# The latency bound asserted here is generous (1 s) so that a loaded machine cannot fail it; the
# measured figure is in BENCHMARKS.md ("Interruption latency"), from `--latency N`.
#
# usage: test_reliability.sh PATH/TO/qsplan             the tests
#        test_reliability.sh PATH/TO/qsplan --latency N  N SIGINT and N SIGTERM trials; prints
#                                                        the latencies and their median
#        test_reliability.sh PATH/TO/qsplan --case NAME  only the case NAME (readonly-dir,
#                                                        char-device); exit 77 where the
#                                                        environment cannot run it (a skip)
set -uo pipefail
qsplan=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
faults="$here/faults"
root="$here/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
checks=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
pass() {
  checks=$((checks + 1))
}
# expect WHAT COND...: runs COND (a command); records a failure with WHAT when it fails.
expect() {
  local what=$1
  shift
  if "$@"; then pass; else fail "$what"; fi
}
# pending WHAT COND...: a known gap, reported; it fails once COND passes, so that the mark goes.
pending=0
known_gap() {
  local what=$1
  shift
  if "$@"; then fail "$what: marked pending but passes now: remove the mark"; else
    echo "PENDING: $what"; pending=$((pending + 1)); fi
}
now_ms() { echo $(($(date +%s%N) / 1000000)); }

# plan_ok DIR: DIR holds the plan's files; nothing but the named outputs may be left there.
only_files() {
  local dir=$1
  shift
  local left
  left=$(cd "$dir" && ls -A | sort | tr '\n' ' ')
  [[ "$left" == "$*" ]] || { echo "  files in $dir: '$left', expected '$*'"; return 1; }
}

# verify QS JSON: the path must pass `qsplan verify` (FCL at a tenth of the resolution).
verify() {
  local out
  out=$("$qsplan" verify "$1" "$2" 2>&1)
  local status=$?
  if ((status == 0)) && grep -qE "^path (valid|certified)" <<< "$out"; then pass; verified=$((verified + 1)); else
    fail "qsplan verify $1 $2: exit $status: $out"; fi
}
verified=0

# interrupt_once SIGNAL DIR [ARGS...]: starts a long plan, sends SIGNAL once it plans, and sets
# status, latency_ms (signal to exit) and planned_s (the planner's own figure).
interrupt_once() {
  local sig=$1 dir=$2
  shift 2
  mkdir -p "$dir"
  "$qsplan" "$faults/walled_goal.qs" --time 60 --out "$dir/out.json" "$@" > "$dir/stdout" 2> "$dir/stderr" &
  local pid=$!
  sleep "${QS_INTERRUPT_AFTER:-1}"
  # EPOCHREALTIME (microseconds, no fork) so that the figure is qsplan's, not date's.
  local t0 t1
  t0=${EPOCHREALTIME/./}
  kill "-$sig" "$pid"
  wait "$pid"
  status=$?
  t1=${EPOCHREALTIME/./}
  latency_ms=$(((t1 - t0) / 1000))
}

if [[ ${2:-} == --latency ]]; then
  trials=${3:-20}
  for sig in INT TERM; do
    all=()
    for ((k = 0; k < trials; k++)); do
      interrupt_once "$sig" "$work/lat$k"
      if ((status != 130)) || ! grep -q "interrupted" "$work/lat$k/stderr"; then
        echo "trial $k: exit $status: $(cat "$work/lat$k/stderr")"; exit 1
      fi
      all+=("$latency_ms")
      rm -rf "$work/lat$k"
    done
    sorted=$(printf '%s\n' "${all[@]}" | sort -n | tr '\n' ' ')
    read -r -a s <<< "$sorted"
    n=${#s[@]}
    if ((n % 2)); then median=${s[n / 2]}; else median=$(((s[n / 2 - 1] + s[n / 2]) / 2)); fi
    echo "SIG$sig: $n trials, latency ms (sorted): $sorted"
    echo "SIG$sig: median ${median} ms, min ${s[0]} ms, max ${s[n - 1]} ms"
  done
  exit 0
fi

# The cases that depend on the environment run only as their own ctest tests (`--case NAME`,
# tests/CMakeLists.txt), which report a skip (exit 77) where the environment cannot run them.
# A directory the user may not write to (as root: run as nobody, since root may write anywhere;
# without setpriv, root cannot be refused: skipped).
case_readonly_dir() {
  local as_other=()
  [[ $(id -u) == 0 ]] && command -v setpriv > /dev/null && as_other=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  if [[ $(id -u) == 0 && ${#as_other[@]} -eq 0 ]]; then
    echo "SKIP: running as root without setpriv, no user to be refused a read-only directory"; return 77
  fi
  mkdir "$work/locked"; chmod 555 "$work/locked"; chmod 755 "$work"
  # The other user reads its own copy: the checkout may sit in a directory only root can enter
  # (a fresh `mktemp -d` clone is mode 700).
  cp "$faults/open_field.qs" "$work/open_field.qs"; chmod 644 "$work/open_field.qs"
  "${as_other[@]}" "$qsplan" "$work/open_field.qs" --out "$work/locked/out.json" > /dev/null 2> "$work/err"
  status=$?
  expect "--out into a read-only directory: exit $status, expected 2" test "$status" -eq 2
  expect "--out into a read-only directory: the message names PATH: $(cat "$work/err")" \
    grep -q "^qsplan: cannot create $work/locked/out.json: Permission denied$" "$work/err"
  expect "--out into a read-only directory: nothing made" test -z "$(ls -A "$work/locked")"
}

# A character device as the output (`--out /dev/null`, which as root could be replaced): the
# text goes into the device, which stays a device. Shown on a copy of /dev/null made here (as
# root), never on /dev/null itself; without root, on /dev/null, which the user cannot replace.
# As root where mknod is refused (a container without CAP_MKNOD): skipped.
case_char_device() {
  local null=/dev/null
  [[ $(id -u) == 0 ]] && mknod "$work/null" c 1 3 2> /dev/null && null="$work/null"
  if [[ $null == /dev/null && $(id -u) == 0 ]]; then
    echo "SKIP: running as root and mknod refused, no character device to write to but /dev/null itself"; return 77
  fi
  "$qsplan" "$faults/open_field.qs" --out "$null" > /dev/null 2> "$work/err"
  status=$?
  expect "--out onto a character device: exit $status, expected 0: $(cat "$work/err")" test "$status" -eq 0
  expect "--out onto a character device: it is still a character device" test -c "$null"
  expect "--out onto a character device: no temporary file beside it" \
    test -z "$(find "$(dirname "$null")" -maxdepth 1 -name "$(basename "$null").tmp.*" -print -quit)"
  [[ $null != /dev/null ]] && rm -f "$null"
  return 0
}

if [[ ${2:-} == --case ]]; then
  case ${3:-} in
    readonly-dir) case_readonly_dir ;;
    char-device) case_char_device ;;
    *) echo "usage: $0 QSPLAN --case readonly-dir|char-device"; exit 2 ;;
  esac
  status=$?
  ((status == 77)) && exit 77
  echo "reliability (${3}): $checks checks, $failures failed"
  ((checks > 0 && failures == 0))
  exit
fi

echo "== planner faults"
d="$work/unsolvable"; mkdir -p "$d"
"$qsplan" "$faults/walled_goal.qs" --iterations 5000 --out "$d/out.json" > "$d/stdout" 2> "$d/stderr"
status=$?
expect "walled goal, iteration limit: exit $status, expected 1" test "$status" -eq 1
expect "walled goal, iteration limit: the message says so" grep -q "^not solved: iteration limit 5000 reached" "$d/stdout"
# An unsolved plan still writes its (whole) result, saying why it stopped.
expect "walled goal: the result says solved false, stop iterations" \
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(not (j['solved'] is False and 'iteration' in j['stop'] and j['path'] == []))" "$d/out.json"
expect "walled goal: no temporary file" only_files "$d" "out.json stderr stdout "

d="$work/unsolvable_time"; mkdir -p "$d"
for seq in QRRT_\(2,3,4\) plain; do
  t0=$(now_ms)
  "$qsplan" "$faults/walled_goal.qs" --time 0.5 --sequence "$seq" > "$d/stdout" 2> "$d/stderr"
  status=$?
  elapsed=$(($(now_ms) - t0))
  expect "walled goal ($seq), time limit: exit $status, expected 1: $(cat "$d/stderr")" test "$status" -eq 1
  expect "walled goal ($seq), time limit: the message says so" grep -q "^not solved: time limit 0.5 s reached" "$d/stdout"
  expect "walled goal ($seq), time limit 0.5 s: took $elapsed ms" test "$elapsed" -lt 10000
done

d="$work/tiny"; mkdir -p "$d"
for t in 0.001 1e-9; do
  t0=$(now_ms)
  timeout 60 "$qsplan" "$root/robots/narrow_passage.qs" --time "$t" --out "$d/out.json" > "$d/stdout" 2> "$d/stderr"
  status=$?
  elapsed=$(($(now_ms) - t0))
  # It may even solve within the limit; either way it ends cleanly, at once.
  if ((status == 0)); then verify "$root/robots/narrow_passage.qs" "$d/out.json"; else
    expect "--time $t: exit $status, expected 0 or 1: $(cat "$d/stderr")" test "$status" -eq 1
    expect "--time $t: the message says so" grep -q "^not solved: time limit $(printf '%g' "$t") s reached" "$d/stdout"
  fi
  expect "--time $t took $elapsed ms" test "$elapsed" -lt 10000
  expect "--time $t: only the result is left" only_files "$d" "out.json stderr stdout "
  rm -f "$d/out.json"
done

d="$work/enclosed"; mkdir -p "$d"
t0=$(now_ms)
timeout 60 "$qsplan" "$faults/enclosed_start.qs" > "$d/stdout" 2> "$d/stderr"
status=$?
elapsed=$(($(now_ms) - t0))
expect "enclosed start: exit $status, expected 1 (124 is a hang): $(cat "$d/stderr")" test "$status" -eq 1
expect "enclosed start: the message says so" grep -q "^not solved: time limit 2 s reached" "$d/stdout"
expect "enclosed start, time limit 2 s: took $elapsed ms" test "$elapsed" -lt 20000

# A start or goal in collision is bad input for `qsplan bench` as for a plan: exit 2 before any
# run, with the statement's file:line:column, the body and the obstacle (tests/bad has the plan
# cases), and for each point of a sweep.
d="$work/bench_hit"; mkdir -p "$d"
(cd "$root" && "$qsplan" bench tests/bad/151_start_in_collision.qs --runs 1 --no-progress --out "$d/out") > "$d/stdout" 2> "$d/stderr"
status=$?
expect "bench, start in collision: exit $status, expected 2" test "$status" -eq 2
expect "bench, start in collision: located: $(cat "$d/stderr")" \
  grep -q "^tests/bad/151_start_in_collision.qs:21:3: error: start is in collision: body base hits box wall$" "$d/stderr"
(cd "$root" && "$qsplan" bench tests/bad/168_set_target.qs --runs 1 --no-progress --sweep alpha=0.2:8:7.8 --out "$d/out") > "$d/stdout" 2> "$d/stderr"
status=$?
expect "bench sweep, start in collision at one point: exit $status, expected 2" test "$status" -eq 2
expect "bench sweep, start in collision at one point: located, with the point: $(cat "$d/stderr")" \
  grep -q "^tests/bad/168_set_target.qs:22:3: error: start is in collision with alpha=8: body base hits box wall$" "$d/stderr"

echo "== interruption"
for sig in INT TERM; do
  for checker in native fcl; do
    d="$work/int_${sig}_$checker"
    interrupt_once "$sig" "$d" --checker "$checker"
    expect "SIG$sig ($checker): exit $status, expected 130: $(cat "$d/stderr")" test "$status" -eq 130
    expect "SIG$sig ($checker): the message says it was interrupted" grep -q "interrupted" "$d/stderr"
    expect "SIG$sig ($checker): no output, no temporary file" only_files "$d" "stderr stdout "
    expect "SIG$sig ($checker): stopped ${latency_ms} ms after the signal" test "$latency_ms" -lt 1000
    echo "SIG$sig ($checker): exit $status after ${latency_ms} ms"
  done
done
# Two signals end it at once, even if the first is not acted upon.
d="$work/int_twice"; mkdir -p "$d"
"$qsplan" "$faults/walled_goal.qs" --time 60 --out "$d/out.json" > "$d/stdout" 2> "$d/stderr" &
pid=$!
sleep 1
kill -INT "$pid"; kill -INT "$pid" 2> /dev/null
wait "$pid"
status=$?
expect "two SIGINTs: exit $status, expected 130" test "$status" -eq 130
expect "two SIGINTs: no output, no temporary file" only_files "$d" "stderr stdout "

echo "== output files"
d="$work/out"; mkdir -p "$d"
# A solved plan: the JSON is whole, nothing else is left, and the path verifies.
"$qsplan" "$faults/open_field.qs" --out "$d/ok.json" > /dev/null 2> "$d/err"
status=$?
expect "open field: exit $status, expected 0: $(cat "$d/err")" test "$status" -eq 0
expect "open field: the JSON parses" python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$d/ok.json"
verify "$faults/open_field.qs" "$d/ok.json"
rm -f "$d/err"
expect "open field: only the result is left" only_files "$d" "ok.json "

# No such directory.
"$qsplan" "$faults/open_field.qs" --out "$d/missing/out.json" > /dev/null 2> "$work/err"
status=$?
expect "--out into a missing directory: exit $status, expected 2" test "$status" -eq 2
expect "--out into a missing directory: a message" grep -q "cannot create .*missing/out.json" "$work/err"
expect "--out into a missing directory: nothing made" only_files "$d" "ok.json "
"$qsplan" render "$faults/open_field.qs" -o "$d/missing/scene.svg" > /dev/null 2> "$work/err"
status=$?
expect "render -o into a missing directory: exit $status, expected 2" test "$status" -eq 2
expect "render -o into a missing directory: a message" grep -q "cannot create .*missing/scene.svg" "$work/err"

# A directory where the file should go: the rename fails; the temporary file must go too.
mkdir "$d/taken.json"
"$qsplan" "$faults/open_field.qs" --out "$d/taken.json" > /dev/null 2> "$work/err"
status=$?
expect "--out onto a directory: exit $status, expected 2" test "$status" -eq 2
expect "--out onto a directory: a message" grep -q "cannot replace .*taken.json" "$work/err"
expect "--out onto a directory: no temporary file" only_files "$d" "ok.json taken.json "
expect "--out onto a directory: the directory is untouched" test -z "$(ls -A "$d/taken.json")"
rmdir "$d/taken.json"

# A failing write (the file size limit, with SIGXFSZ ignored, so write() fails with EFBIG):
# the old file stays whole and no temporary file is left.
echo "OLD" > "$d/old.json"
echo "OLD" > "$d/old.svg"
(trap '' XFSZ; ulimit -f 1; exec "$qsplan" "$faults/open_field.qs" --out "$d/old.json") > /dev/null 2> "$work/err"
status=$?
expect "--out past the file size limit: exit $status, expected 2" test "$status" -eq 2
expect "--out past the file size limit: a message" grep -q "cannot write .*old.json: File too large" "$work/err"
expect "--out past the file size limit: the old file is kept" test "$(cat "$d/old.json")" == OLD
(trap '' XFSZ; ulimit -f 1; exec "$qsplan" render "$faults/open_field.qs" --path "$d/ok.json" -o "$d/old.svg") > /dev/null 2> "$work/err"
status=$?
expect "render past the file size limit: exit $status, expected 2" test "$status" -eq 2
expect "render past the file size limit: a message" grep -q "cannot write .*old.svg: File too large" "$work/err"
expect "render past the file size limit: the old file is kept" test "$(cat "$d/old.svg")" == OLD
expect "failed writes: no temporary file" only_files "$d" "ok.json old.json old.svg "

# Every message names the user's PATH, never the temporary file beside it.
"$qsplan" "$faults/open_field.qs" --out "$d/missing/out.json" > /dev/null 2> "$work/err"
expect "--out into a missing directory: the message names PATH, not PATH.tmp.PID: $(cat "$work/err")" \
  grep -q "^qsplan: cannot create $d/missing/out.json: No such file or directory$" "$work/err"
(trap '' XFSZ; ulimit -f 1; exec "$qsplan" "$faults/open_field.qs" --out "$d/old.json") > /dev/null 2> "$work/err"
expect "--out past the file size limit: the message names PATH, not PATH.tmp.PID: $(cat "$work/err")" \
  grep -q "^qsplan: cannot write $d/old.json: File too large$" "$work/err"
# A replaced file keeps its permissions; a symbolic link to a file stays a link, and its
# target gets the new text.
cp "$d/ok.json" "$d/mode.json"; chmod 600 "$d/mode.json"
"$qsplan" "$faults/open_field.qs" --out "$d/mode.json" > /dev/null 2> "$work/err"
expect "--out over a mode 600 file: it stays 600 (got $(stat -c %a "$d/mode.json"))" test "$(stat -c %a "$d/mode.json")" == 600
echo "OLD" > "$d/target.json"; ln -s target.json "$d/link.json"
"$qsplan" "$faults/open_field.qs" --out "$d/link.json" > /dev/null 2> "$work/err"
status=$?
expect "--out through a symbolic link: exit $status, expected 0: $(cat "$work/err")" test "$status" -eq 0
expect "--out through a symbolic link: the link stays a link" test -L "$d/link.json"
expect "--out through a symbolic link: its target has the result" grep -q '"solved": true' "$d/target.json"
expect "--out through a symbolic link: no temporary file" only_files "$d" "link.json mode.json ok.json old.json old.svg target.json "
rm -f "$d/mode.json" "$d/link.json" "$d/target.json"

# A FIFO as the output: the whole result goes down it, and it stays a FIFO.
mkfifo "$work/pipe"
timeout 60 cat "$work/pipe" > "$work/piped.json" &
reader=$!
timeout 60 "$qsplan" "$faults/open_field.qs" --out "$work/pipe" > /dev/null 2> "$work/err"
status=$?
wait "$reader"
expect "--out onto a FIFO: exit $status, expected 0: $(cat "$work/err")" test "$status" -eq 0
expect "--out onto a FIFO: it is still a FIFO" test -p "$work/pipe"
expect "--out onto a FIFO: the reader got the whole result" \
  python3 -c "import json,sys; sys.exit(json.load(open(sys.argv[1]))['solved'] is not True)" "$work/piped.json"
rm -f "$work/pipe" "$work/piped.json"
# A socket is neither a file to replace nor a stream to write: refused, and left alone.
python3 -c "import socket,sys; socket.socket(socket.AF_UNIX).bind(sys.argv[1])" "$work/sock"
"$qsplan" "$faults/open_field.qs" --out "$work/sock" > /dev/null 2> "$work/err"
status=$?
expect "--out onto a socket: exit $status, expected 2" test "$status" -eq 2
expect "--out onto a socket: a message: $(cat "$work/err")" \
  grep -q "^qsplan: cannot write $work/sock: it is neither a regular file, a character device nor a FIFO$" "$work/err"
expect "--out onto a socket: it is still a socket" test -S "$work/sock"
rm -f "$work/sock"

# The render that can be written is whole.
"$qsplan" render "$faults/open_field.qs" --path "$d/ok.json" -o "$d/scene.svg" > /dev/null 2> "$work/err"
status=$?
expect "render: exit $status, expected 0: $(cat "$work/err")" test "$status" -eq 0
expect "render: the SVG is whole" grep -q "</svg>" "$d/scene.svg"

echo "reliability: $checks checks, $failures failed, $pending pending, $verified paths verified"
((failures == 0))
