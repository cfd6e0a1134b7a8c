#!/usr/bin/env bash
# `qsplan --sequence auto`, `--restart` and `--threads` end to end, as a user runs them: the same
# seed gives the same path, restart and sequence; the result names the job that solved and that
# job alone replays the path; two threads return a path `qsplan verify` accepts; the file's
# `sequence auto` and `restart luby UNIT` are read; `qsplan bench` runs `auto` as a sequence.
# usage: test_portfolio_cli.sh PATH/TO/qsplan
set -euo pipefail
qsplan=$(realpath "$1")
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
check() {  # check WHAT COMMAND...: the command must succeed
    local what=$1
    shift
    if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
field() { python3 -c "import json,sys; print(json.dumps(json.load(open(sys.argv[1]))[sys.argv[2]]))" "$1" "$2"; }
same_field() { [[ "$(field "$1" "$3")" == "$(field "$2" "$3")" ]]; }

arm=robots/planar_arm_6.qs
# One thread: twice the same seed, the same plan. Iterations bound the run, not the clock.
"$qsplan" "$arm" --sequence auto --seed 3 --iterations 3000000 --time 120 --out "$work/a.json" > "$work/a.txt"
"$qsplan" "$arm" --sequence auto --seed 3 --iterations 3000000 --time 120 --out "$work/b.json" > /dev/null
for f in path sequence restart run_seed iterations jobs; do check "auto, same seed: same $f" same_field "$work/a.json" "$work/b.json" $f; done
check "auto: the result names its candidates" grep -q '"candidates": \["even","q4","trivial"\]' "$work/a.json"
check "auto: the summary names the restart" grep -q "portfolio: 3 candidates, restart luby" "$work/a.txt"
check "auto: the path verifies" "$qsplan" verify "$arm" "$work/a.json"
# The winning job alone: its sequence, its run seed and its restart's Luby budget.
read -r name seed budget < <(python3 - "$work/a.json" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
def luby(i):
    k = 1
    while (1 << k) - 1 < i: k += 1
    return 1 << (k - 1) if (1 << k) - 1 == i else luby(i - (1 << (k - 1)) + 1)
unit = int(j["restart_policy"].split()[1])
print(j["sequence"]["name"], j["run_seed"], luby(j["restart"] + 1) * unit)
EOF
)
"$qsplan" "$arm" --sequence "$name" --seed "$seed" --iterations "$budget" --out "$work/replay.json" > /dev/null
check "auto: its job alone replays the path" same_field "$work/a.json" "$work/replay.json" path

# Restarts of one sequence: deterministic, and another seed plans another path.
"$qsplan" "$arm" --sequence trivial --restart luby:500 --seed 5 --time 120 --out "$work/r1.json" > /dev/null
"$qsplan" "$arm" --sequence trivial --restart luby:500 --seed 5 --time 120 --out "$work/r2.json" > /dev/null
"$qsplan" "$arm" --sequence trivial --restart luby:500 --seed 6 --time 120 --out "$work/r3.json" > /dev/null
check "restarts, same seed: same path" same_field "$work/r1.json" "$work/r2.json" path
check "restarts, same seed: same restart" same_field "$work/r1.json" "$work/r2.json" restart
differ() { python3 -c "import json,sys; a,b=(json.load(open(f))['path'] for f in sys.argv[1:]); sys.exit(a == b)" "$1" "$2"; }
check "restarts: another seed, another path" differ "$work/r1.json" "$work/r3.json"
check "restarts: plain RRT needed some" python3 -c "import json,sys; sys.exit(0 if json.load(open('$work/r1.json'))['restart'] > 0 else 1)"

# Two threads: a valid path, named by its job.
"$qsplan" "$arm" --sequence auto --threads 2 --seed 3 --time 120 --out "$work/t.json" > /dev/null
check "two threads: solved" grep -q '"solved": true' "$work/t.json"
check "two threads: recorded" grep -q '"threads": 2' "$work/t.json"
check "two threads: the path verifies" "$qsplan" verify "$arm" "$work/t.json"

# The file's own `sequence auto` and `restart luby UNIT`.
sed 's/^  time 60 s$/  sequence auto\n  restart luby 700\n  time 60 s/' "$arm" > "$work/auto.qs"
sed -i 's|include "scenes/|include "'"$PWD"'/robots/scenes/|' "$work/auto.qs"
"$qsplan" check "$work/auto.qs" > "$work/check.txt"
check "check: shows auto and its candidates" grep -q "sequence auto: the portfolio (3 candidates)" "$work/check.txt"
check "check: shows the restart" grep -q "^restart luby 700$" "$work/check.txt"
"$qsplan" "$work/auto.qs" --seed 3 --time 120 --out "$work/f.json" > /dev/null
check "the file's auto and unit are used" grep -q '"restart_policy": "luby 700"' "$work/f.json"

# `range F of full` and `resolution F of full` in the file are the command line's scopes.
sed 's/^  time 60 s$/  range 0.2 of full\n  resolution 0.01 of full\n  time 60 s/' "$arm" > "$work/full.qs"
sed -i 's|include "scenes/|include "'"$PWD"'/robots/scenes/|' "$work/full.qs"
"$qsplan" check "$work/full.qs" > "$work/check_full.txt"
check "check: shows the range's scope" grep -q "^range 0.2 of full$" "$work/check_full.txt"
check "check: shows the resolution's scope" grep -q "^resolution 0.01 of full$" "$work/check_full.txt"
"$qsplan" "$work/full.qs" --seed 2 --out "$work/s1.json" > /dev/null
"$qsplan" "$arm" --seed 2 --range-scope full --resolution-scope full --out "$work/s2.json" > /dev/null
"$qsplan" "$arm" --seed 2 --out "$work/s3.json" > /dev/null
check "scopes: the file's and the command line's plan alike" same_field "$work/s1.json" "$work/s2.json" path
check "scopes: of full plans otherwise than per level" differ "$work/s1.json" "$work/s3.json"

# qsplan bench runs `auto` as a sequence and logs who solved.
"$qsplan" bench "$arm" --sequences even,auto --runs 2 --time 20 --jobs 1 --no-progress --out "$work/bench" > /dev/null 2>&1
check "bench: auto's runs are logged with solved_by" python3 - "$work/bench/runs.jsonl" <<'EOF'
import json, sys
runs = [json.loads(l) for l in open(sys.argv[1])]
auto = [r for r in runs if r["sequence"] == "auto"]
sys.exit(0 if len(auto) == 2 and all(r["solved"] and r["solved_by"] in ("even", "q4", "trivial") for r in auto) else 1)
EOF

[[ $fails == 0 ]] && echo "all portfolio CLI checks passed" || { echo "$fails failed"; exit 1; }
