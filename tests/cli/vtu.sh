#!/usr/bin/env bash
# vtu.sh - output.vtk = true writes DIR/critical.vtu: well-formed VTK XML with
# one line cell per strand, the notch strands flagged broken, and the critical
# strand at L_f (max stretch of intact fine strands = 1 within hc_tol).
# usage: bash vtu.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: vtu.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"

if "$NF" run --set network.layers=8 --set output.vtk=true --out "$tmp/out" >"$tmp/stdout" 2>"$tmp/stderr"; then
    ok "run with output.vtk exits 0"
else
    bad "run exits $?"
    sed 's/^/      stderr: /' "$tmp/stderr"
fi
if python3 - "$tmp/out" <<'PY'; then
import json, sys
import xml.etree.ElementTree as ET
d = sys.argv[1]
res = json.load(open(d + "/results.json"))["results"]
piece = ET.parse(d + "/critical.vtu").getroot().find("UnstructuredGrid/Piece")
assert int(piece.get("NumberOfPoints")) == res["nodes"]
assert int(piece.get("NumberOfCells")) == res["strands"]
cell = {a.get("Name"): a.text.split() for a in piece.find("CellData")}
broken = [int(b) for b in cell["broken"]]
stretch = [float(s) for s in cell["stretch"]]
assert sum(broken) == res["notched_strands"], (sum(broken), res["notched_strands"])
top = max(s for s, b in zip(stretch, broken) if not b)
assert abs(top - 1.0) < 1e-6, top
k = res["critical_strand"]
assert abs(stretch[k] - top) < 1e-12, (stretch[k], top)
PY
    ok "critical.vtu: counts, broken flags, critical strand at L_f"
else
    bad "critical.vtu content"
fi
# the same folder again without the VTU and the curves: the earlier run's
# critical.vtu, notched.csv and unnotched.csv must not stay beside the new results
if "$NF" run --set network.layers=6 --set output.curves=false --out "$tmp/out" \
    >"$tmp/stdout" 2>"$tmp/stderr"; then
    stale=""
    for f in critical.vtu notched.csv unnotched.csv; do
        [ ! -e "$tmp/out/$f" ] || stale="$stale $f"
    done
    left=$(ls -A "$tmp/out" | grep -v -x -e results.json -e case.ini -e .netfrac)
    if [ -z "$stale" ] && [ -z "$left" ] && grep -Eq '"layers":[[:space:]]*6,' "$tmp/out/results.json"; then
        ok "a rerun into the same folder leaves one run's files"
    else
        bad "rerun into the same folder: stale$stale; other files: $left"
    fi
else
    bad "rerun exits $?"
fi
summary
