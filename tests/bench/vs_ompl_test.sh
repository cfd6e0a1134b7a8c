#!/usr/bin/env bash
# --vs-ompl: every qsplan run is followed by a qsplan_ompl run of the same sequence and seed;
# both go into runs.jsonl and the OMPL log, and the summary compares their medians.
# usage: vs_ompl_test.sh PATH/TO/qsplan PATH/TO/qsplan_ompl
set -euo pipefail
qsplan=$1
ompl=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$qsplan" bench "$here/tiny.qs" --sequences file --runs 2 --vs-ompl --ompl-bin "$ompl" --jobs 2 --no-progress \
  --out "$work/b" > /dev/null
python3 - "$work/b" << 'PY'
import json, sys
d = sys.argv[1]
runs = [json.loads(l) for l in open(d + "/runs.jsonl")]
q = {(r["sequence"], r["seed"]) for r in runs if r["tool"] == "qsplan"}
o = {(r["sequence"], r["seed"]) for r in runs if r["tool"] == "ompl"}
assert len(runs) == 8 and q == o, (len(runs), q, o)
assert all(r["planner"] == "QRRT" and "error" not in r for r in runs), [r.get("error") for r in runs]
s = json.load(open(d + "/summary.json"))
v = s["groups"][0]["vs_ompl"]
assert sorted(x["sequence"] for x in v) == ["best", "plain"], v
assert all(x["ompl_median"] > 0 and x["qsplan_median"] > 0 for x in v), v
log = open(d + "/ompl.log").read()
assert "\nompl_best\n" in log and "\nbest\n" in log
print("ok:", [(x["sequence"], round(x["median_ratio"], 2)) for x in v])
PY
