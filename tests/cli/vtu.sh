#!/usr/bin/env bash
# vtu.sh - output.vtk = true writes DIR/critical.vtu: well-formed VTK XML with
# one line cell per strand, the notch strands flagged broken, and the critical
# strand at L_f (max stretch of intact fine strands = 1 within hc_tol).
# usage: bash vtu.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: vtu.sh NETFRAC DATA_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
failed=0
ok() { pass=$((pass + 1)); echo "ok    $1"; }
bad() { failed=$((failed + 1)); echo "FAIL  $1"; }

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
echo "$pass passed, $failed failed"
[ "$failed" -eq 0 ]
