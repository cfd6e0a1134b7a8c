#!/usr/bin/env bash
# The bad-input corpus: every row of tests/bad/expected.tsv is a bad input that must end with
# exit status 2 and a clear diagnostic (its message, at its file:line:column, with the source
# line and a caret under the span), within a bounded time and memory: never a crash, a hang or an
# output file. Rows naming gen/FILE are written at run time by generate.py (files too large or too
# odd to commit), plus the special inputs made here: a directory, a FIFO with no writer, a file
# the user may not read, a path through a regular file, a symlink loop.
#
# usage: run_bad.sh PATH/TO/qsplan
# The time bound is on CPU time (`ulimit -t`), so that a loaded machine cannot fail a row that
# does its work in time; a wall-clock limit five times as long catches a run blocked without
# spending CPU.
# QS_SANITIZED=1 (set by CTest in the sanitizer build): no `ulimit -v` (ASan reserves terabytes
# of virtual memory) and five times the time limits. QS_BAD_JOBS: rows run at once (2).
set -uo pipefail
qsplan=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/../.."   # the repository root, so that diagnostics name tests/bad/NNN_name.qs
work=$(mktemp -d)
trap 'chmod -R u+rwx "$work" 2> /dev/null; rm -rf "$work"' EXIT
chmod 755 "$work"  # the unreadable case runs as another user

sanitized=${QS_SANITIZED:-0}
limit_s=60
[[ $sanitized == 1 ]] && limit_s=300
wall_s=$((5 * limit_s))
memory_kb=$((4 * 1024 * 1024))

gen="$work/gen"
mkdir -p "$gen"
python3 "$here/generate.py" "$gen" "$qsplan" || { echo "generate.py failed"; exit 1; }
mkdir "$gen/directory.qs"
mkfifo "$gen/fifo.qs"
cp tests/bad/168_set_target.qs "$gen/unreadable.qs"
chmod 000 "$gen/unreadable.qs"
cp tests/bad/168_set_target.qs "$gen/regular_file.qs"
ln -s symlink_loop.qs "$gen/symlink_loop.qs"

# chmod 000 does not stop root: as root, the unreadable case runs as nobody (setpriv), so the
# open really fails with EACCES.
as_other=()
if [[ $(id -u) == 0 ]]; then
  command -v setpriv > /dev/null || { echo "setpriv is needed to run the unreadable case as root"; exit 1; }
  as_other=(setpriv --reuid=65534 --regid=65534 --clear-groups)
fi

max_jobs=${QS_BAD_JOBS:-2}

# run CMD...: runs it with the time and memory limits; sets status and the row's slowest time.
run() {
  local start end
  start=$(date +%s%N)
  if [[ $sanitized == 1 ]]; then
    (ulimit -t "$limit_s"; exec timeout -k 2 "$wall_s" "$@") > "$dir/stdout" 2> "$dir/stderr" < /dev/null
  else
    (ulimit -v "$memory_kb"; ulimit -t "$limit_s"; exec timeout -k 2 "$wall_s" "$@") > "$dir/stdout" 2> "$dir/stderr" < /dev/null
  fi
  status=$?
  end=$(date +%s%N)
  local ms=$(((end - start) / 1000000))
  ((ms > slowest)) && slowest=$ms
  runs=$((runs + 1))
}

# check_output WHAT: the exit status, the message, the location and the caret; sets ok and why.
check_output() {
  local what=$1 err
  err=$(tr -d '\0' < "$dir/stderr")
  # 124: timeout's wall-clock limit; 137 and 152: SIGKILL or SIGXCPU, the CPU limit.
  if ((status == 124 || status == 137 || status == 152)); then
    ok=0; why="$what: over the time limit (${limit_s} s of CPU or ${wall_s} s of wall time)"; return
  fi
  if ((status > 2)); then
    ok=0; why="$what: exit status $status (a crash or a signal): $(head -c 400 <<< "$err")"; return
  fi
  if ((status != expect_exit)); then
    ok=0; why="$what: exit status $status, expected $expect_exit: $(head -c 400 <<< "$err")"; return
  fi
  if ! grep -qF -- "$message" <<< "$err"; then
    ok=0; why="$what: no \"$message\" in: $(head -c 400 <<< "$err")"; return
  fi
  if [[ $location != - ]]; then
    local file=$path rest=$location
    # FILE:LINE:COL names a file beside the case's (an include); LINE:COL the case itself.
    if [[ $location == *:*:* ]]; then file="$(dirname "$path")/${location%%:*}"; rest=${location#*:}; fi
    local head="$file:$rest: error: "
    # The located line carries the message; the next two lines are the source and the caret.
    local n
    n=$(grep -nF -- "$head" <<< "$err" | grep -F -- "$message" | head -1 | cut -d: -f1)
    if [[ -z $n ]]; then
      ok=0; why="$what: no \"$head...$message\" in: $(head -c 400 <<< "$err")"; return
    fi
    local caret
    caret=$(sed -n "$((n + 2))p" <<< "$err")
    if ! grep -qE '^[[:space:]]*(\.\.\.)?[[:space:]]*\^+$' <<< "$caret"; then
      ok=0; why="$what: no caret line under \"$head\": got \"$caret\""; return
    fi
    if [[ $note == help:* ]]; then
      local help
      help=$(sed -n "$((n + 3))p" <<< "$err")
      if [[ $help != "  help: "* || $help != *"${note#help: }"* ]]; then
        ok=0; why="$what: no \"help: ...${note#help: }...\" under the caret: got \"$help\""; return
      fi
    fi
  fi
}

# row N CASE MODE ARGS EXIT LOCATION MESSAGE NOTE: writes one line to results/N:
# PASS, FAIL or PENDING, the case, then the number of runs and the slowest in ms.
row() {
  local n=$1 case=$2 mode=$3 args=$4 expect_exit=$5 location=$6 message=$7 note=$8
  local dir="$work/rows/$n" path status ok=1 why= runs=0 slowest=0 verdict
  mkdir -p "$dir/out"; chmod 777 "$dir/out"
  case $case in
    gen/*) path="$gen/${case#gen/}" ;;
    /*) path=$case ;;
    *) path="tests/bad/$case" ;;
  esac
  local extra=() prefix=()
  [[ $args != - ]] && read -r -a extra <<< "$args"
  [[ $case == gen/unreadable.qs ]] && prefix=("${as_other[@]}")
  if [[ $case != gen/* && $case != /* && ! -e $path ]]; then
    ok=0; why="no such case file"
  elif [[ $mode != check && $mode != check-only && $mode != plan ]]; then
    ok=0; why="unknown mode '$mode'"
  fi
  if [[ $ok == 1 && ( $mode == check || $mode == check-only ) ]]; then
    run "${prefix[@]}" "$qsplan" check "$path" "${extra[@]}"
    check_output "qsplan check"
  fi
  if [[ $ok == 1 && ( $mode == check || $mode == plan ) ]]; then
    run "${prefix[@]}" "$qsplan" "$path" "${extra[@]}" --out "$dir/out/result.json"
    check_output "qsplan FILE"
    if [[ $ok == 1 && -n $(ls -A "$dir/out") ]]; then ok=0; why="qsplan FILE left $(ls -A "$dir/out") behind"; fi
  fi
  if [[ $note == pending* ]]; then
    # A known gap (see the note): reported; it fails once it passes, so that the mark goes.
    if [[ $ok == 1 ]]; then verdict="FAIL $case $args: marked pending but passes now: remove the mark"
    else verdict="PENDING $case $args: ${note#pending: } [$why]"; fi
  elif [[ $ok == 1 ]]; then verdict="PASS $case $args"
  else verdict="FAIL $case $args: $why"; fi
  printf '%s\t%s\t%s\n' "$runs" "$slowest" "$verdict" > "$work/results/$n"
}

mkdir -p "$work/rows" "$work/results"
inputs=0
while IFS=$'\t' read -r case mode args expect_exit location message note; do
  [[ -z $case || $case == \#* ]] && continue
  inputs=$((inputs + 1))
  while (($(jobs -rp | wc -l) >= max_jobs)); do wait -n; done
  row "$inputs" "$case" "$mode" "$args" "$expect_exit" "$location" "$message" "${note:-}" < /dev/null &
done < "$here/expected.tsv"
wait

failures=0 pending_left=0 runs=0 slowest=0 slowest_case=
for ((n = 1; n <= inputs; n++)); do
  if [[ ! -f $work/results/$n ]]; then echo "FAIL row $n: no result"; failures=$((failures + 1)); continue; fi
  IFS=$'\t' read -r r s verdict < "$work/results/$n"
  runs=$((runs + r))
  if ((s > slowest)); then slowest=$s; slowest_case=${verdict#* }; fi
  case $verdict in
    FAIL*) echo "$verdict"; failures=$((failures + 1)) ;;
    PENDING*) echo "$verdict"; pending_left=$((pending_left + 1)) ;;
  esac
done

echo "bad inputs: $inputs tried, $runs runs, $failures failed, $pending_left pending; slowest run ${slowest} ms ($slowest_case)"
((inputs >= 100)) || { echo "FAIL: the corpus has fewer than 100 inputs"; exit 1; }
((failures == 0))
