#!/usr/bin/env bash
# --vs-ompl: every qsplan run is followed by a qsplan_ompl run of the same sequence and seed, for
# every one of the 2^J sequences (qsplan_ompl --levels), not only the file's named ones; both go
# into runs.jsonl and the OMPL log, and the summary compares their medians. With
# --ompl-planner rrt, only the trivial sequence gets an OMPL run. `--extend partial` is refused.
# usage: vs_ompl_test.sh PATH/TO/qsplan PATH/TO/qsplan_ompl
set -euo pipefail
qsplan=$1
ompl=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$qsplan" bench "$here/tiny.qs" --sequences all --runs 2 --vs-ompl --ompl-bin "$ompl" --jobs 2 --no-progress \
  --out "$work/b" > /dev/null
"$qsplan" bench "$here/tiny.qs" --sequences all --runs 2 --vs-ompl --ompl-planner rrt --ompl-bin "$ompl" --jobs 2 \
  --no-progress --out "$work/r" > /dev/null
# OMPL keeps only whole steps: --vs-ompl refuses `extend partial` before any run, and says how to fix it.
if "$qsplan" bench "$here/tiny.qs" --runs 1 --vs-ompl --extend partial --ompl-bin "$ompl" --no-progress \
    --out "$work/p" 2> "$work/p.err"; then
  echo "--vs-ompl with --extend partial should fail"; exit 1
fi
grep -q "add --extend whole" "$work/p.err"
test ! -e "$work/p/runs.jsonl"
python3 - "$work/b" "$work/r" << 'PY'
import json, sys
d, r = sys.argv[1], sys.argv[2]
runs = [json.loads(l) for l in open(d + "/runs.jsonl")]
q = {(x["sequence"], x["seed"]) for x in runs if x["tool"] == "qsplan"}
o = {(x["sequence"], x["seed"]) for x in runs if x["tool"] == "ompl"}
# tiny.qs: R1, R2 and the arm, 2^2 = 4 sequences, two of them unnamed in the file.
assert len(runs) == 16 and q == o, (len(runs), q, o)
assert all(x["planner"] == "QRRT" and "error" not in x for x in runs), [x.get("error") for x in runs]
# OMPL ran the same levels as qsplan, one tree per level.
for x in runs:
    if x["tool"] == "ompl":
        assert len(x["nodes"]) == len(x["levels"]), x
s = json.load(open(d + "/summary.json"))
v = s["groups"][0]["vs_ompl"]
assert sorted(x["sequence"] for x in v) == ["QRRT_(1,2,3)", "QRRT_(1,3)", "QRRT_(2,3)", "QRRT_(3)"], v
assert all(x["ompl_median"] > 0 and x["qsplan_median"] > 0 for x in v), v
log = open(d + "/ompl.log").read()
assert "\nompl_QRRT_(1,3)\n" in log and "\nQRRT_(1,3)\n" in log
rruns = [json.loads(l) for l in open(r + "/runs.jsonl")]
rompl = [x for x in rruns if x["tool"] == "ompl"]
assert len(rruns) == 10 and len(rompl) == 2, len(rruns)
assert all(x["planner"] == "RRT" and x["sequence"] == "QRRT_(3)" and "error" not in x for x in rompl), rompl
print("ok:", [(x["sequence"], round(x["median_ratio"], 2)) for x in v])
PY
