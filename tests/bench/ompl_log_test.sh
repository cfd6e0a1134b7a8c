#!/usr/bin/env bash
# The OMPL benchmark logs of a small bench are read by OMPL's own statistics script (Debian's
# ompl-demos: /usr/bin/ompl_benchmark_statistics) into its sqlite database, one experiment per
# sweep point, every run a row.
# usage: ompl_log_test.sh PATH/TO/qsplan
set -euo pipefail
qsplan=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
script=$(command -v ompl_benchmark_statistics || command -v ompl_benchmark_statistics.py || true)
[[ -n "$script" ]] || { echo "ompl_benchmark_statistics is missing: bash tools/install-deps.sh (ompl-demos)"; exit 1; }

"$qsplan" bench "$here/tiny.qs" --runs 3 --sweep post_r=0.1,0.15 --no-progress --jobs 2 --out "$work/b" > /dev/null
"$script" -d "$work/b.db" "$work/b/ompl_post_r=0.1.log" "$work/b/ompl_post_r=0.15.log" > "$work/script.out"
python3 - "$work/b.db" << 'PY'
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
runs = c.execute("select count(*) from runs").fetchone()[0]
assert runs == 2 * 3 * 4, f"{runs} runs in the database"
exps = c.execute("select name, timelimit, runcount, post_r from experiments order by id").fetchall()
assert [e[0] for e in exps] == ["tiny_post_r=0.1", "tiny_post_r=0.15"], exps
assert [e[3] for e in exps] == [0.1, 0.15], exps
assert all(e[1] == 1000 and e[2] == 3 for e in exps), exps
planners = {r[0] for r in c.execute("select name from plannerConfigs")}
assert planners == {"QRRT_(3)", "QRRT_(1,3)", "QRRT_(2,3)", "QRRT_(1,2,3)"}, planners
solved = c.execute("select sum(solved) from runs").fetchone()[0]
total = c.execute("select count(*) from runs where time >= 0 and iterations > 0 and status in (4, 6)").fetchone()[0]
assert total == runs, total
best = c.execute("select count(*) from bestPlannerConfigs").fetchone()[0]
assert best == 4, best
print(f"ok: {runs} runs, {solved} solved, experiments {exps}")
PY
