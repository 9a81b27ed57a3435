#!/usr/bin/env bash
# run_default.sh - the default case on a small sample runs end to end:
# exit 0, results.json with gamma0 > 0 and alpha > 0, the curves, and
# `netfrac strand` tabulates the default law.
# usage: bash run_default.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: run_default.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"

exits0 run run --set network.layers=8 --out "$tmp/out"
grep -q "gamma0" "$tmp/stdout" && ok "summary names gamma0" || bad "summary lacks gamma0"
for f in results.json case.ini notched.csv unnotched.csv; do
    [ -s "$tmp/out/$f" ] && ok "$f written" || bad "$f missing"
done
if python3 - "$tmp/out/results.json" <<'PY'; then
import json, sys
r = json.load(open(sys.argv[1]))
res = r["results"]
assert res["gamma0"] > 0, res["gamma0"]
assert res["alpha"] > 0, res["alpha"]
assert res["h_c_over_h0"] > 1, res["h_c_over_h0"]
assert r["case"]["network"]["layers"] == 8
assert r["reference_state"] in ("stress-free", "prestressed")
PY
    ok "results.json: gamma0 > 0, alpha > 0"
else
    bad "results.json checks"
fi
head -1 "$tmp/out/notched.csv" | grep -qx "h,force,stretch_max" && ok "notched.csv header" \
    || bad "notched.csv header"
head -1 "$tmp/out/unnotched.csv" | grep -qx "h,s" && ok "unnotched.csv header" \
    || bad "unnotched.csv header"
ls -A "$tmp/out" | grep '^\.' | grep -qvx '\.netfrac' && bad "temporary files left" || ok "no temporary files (the .netfrac manifest only)"

# the echoed case reruns (provenance): same key values
if "$NF" strand "$tmp/out/case.ini" --points 11 >"$tmp/strand.csv" 2>"$tmp/stderr" &&
    [ "$(wc -l <"$tmp/strand.csv")" -eq 12 ] &&
    head -1 "$tmp/strand.csv" | grep -qx "L,f,k,u"; then
    ok "strand from the echoed case.ini"
else
    bad "strand from the echoed case.ini"
    sed 's/^/      stderr: /' "$tmp/stderr"
fi

# --set strand.table=RELATIVE (to the working directory): the echoed case.ini
# names the table by its absolute path and reruns from another directory to
# the same result
DATA=${2:?usage: run_default.sh NETFRAC DATA_DIR}
case $NF in /*) ;; *) NF=$PWD/$NF ;; esac
mkdir -p "$tmp/w/elsewhere"
cp "$DATA/strand_mfjc_table.csv" "$tmp/w/t.csv"
if (cd "$tmp/w" && "$NF" run --set strand.law=table --set strand.table=t.csv \
    --set network.layers=6 --out o >/dev/null 2>"$tmp/stderr") &&
    grep -qx "table = $(realpath "$tmp/w/t.csv")" "$tmp/w/o/case.ini" &&
    (cd "$tmp/w/elsewhere" && "$NF" run ../o/case.ini --out o2 >/dev/null 2>>"$tmp/stderr") &&
    python3 - "$tmp/w/o/results.json" "$tmp/w/elsewhere/o2/results.json" <<'PY'; then
import json, sys
a, b = (json.load(open(p))["results"] for p in sys.argv[1:3])
assert a["gamma0"] > 0 and a["gamma0"] == b["gamma0"], (a["gamma0"], b["gamma0"])
PY
    ok "echoed case.ini with --set strand.table=t.csv reruns elsewhere, same gamma0"
else
    bad "echoed case.ini with a relative strand.table"
    sed 's/^/      stderr: /' "$tmp/stderr"
    grep "table" "$tmp/w/o/case.ini" | sed 's/^/      case.ini: /'
fi

summary
