#!/usr/bin/env bash
# decay.sh - `netfrac decay` end to end on a tiny sample: exit 0, every
# output (decay.csv, decay.png, decay.svg, case.ini, results.json) with the
# documented keys, the energy balance held, U_total = U_strand + U_nonlocal,
# no temporary files; the echoed case.ini reruns; bad [decay] keys and a
# test without rupture exit non-zero and write nothing; the examples parse.
# usage: bash decay.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: decay.sh NETFRAC DATA_DIR}
EXAMPLES=$(cd "$(dirname "$0")/../../examples" && pwd)
. "$(dirname "$0")/lib/check.sh"

exits0 decay decay --set network.layers=6 --set solver.threads=1 --out "$tmp/out"
grep -q "U_nonlocal" "$tmp/stdout" && ok "summary names U_nonlocal" || bad "summary lacks U_nonlocal"
for f in decay.csv decay.png decay.svg case.ini results.json; do
    [ -s "$tmp/out/$f" ] && ok "$f written" || bad "$f missing"
done
head -1 "$tmp/out/decay.csv" |
    grep -qx "distance,force,U_network,U_with_spring,rest,stretch_max_other,work,distance_spread" &&
    ok "decay.csv header" || bad "decay.csv header"
if python3 - "$tmp/out/results.json" "$tmp/out/decay.csv" <<'PY'; then
import csv, json, math, sys
doc = json.load(open(sys.argv[1]))
r = doc["results"]
assert doc["command"] == "decay"
assert doc["case"]["network"]["layers"] == 6
assert doc["case"]["decay"]["stiffness"] == 1000
for k in ("U_strand", "U_nonlocal", "U_total", "gamma0_over_M", "relative_difference",
          "end_distance_over_Lf", "relaxation_length_over_Lf", "n_loop",
          "spring_stiffness", "energy_balance_error", "steps", "n_springs"):
    assert k in r and r[k] is not None, k
assert r["U_strand"] > 0 and r["U_nonlocal"] > 0
assert math.isclose(r["U_total"], r["U_strand"] + r["U_nonlocal"], rel_tol=1e-12)
assert math.isclose(r["relative_difference"],
                    (r["U_total"] - r["gamma0_over_M"]) / r["gamma0_over_M"], rel_tol=1e-9)
assert r["energy_balance_ok"] and r["energy_balance_error"] < r["energy_balance_tol"]
assert math.isclose(r["relaxation_length_over_Lf"], r["end_distance_over_Lf"] - 1, abs_tol=1e-12)
assert 0 < r["relaxation_length_over_Lf"] < 2 * (r["n_loop"] - 1)
assert r["end"] == "force tolerance"
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == r["steps"] + 1
area = sum(0.5 * (float(a["force"]) + float(b["force"])) *
           (float(b["distance"]) - float(a["distance"])) for a, b in zip(rows, rows[1:]))
assert math.isclose(area, r["U_nonlocal"], rel_tol=1e-9), (area, r["U_nonlocal"])
assert r["n_springs"] == 1  # 2D: the bridging strand has no equivalent
assert math.isclose(float(rows[-1]["work"]), r["U_nonlocal"], rel_tol=1e-12)
assert all(float(row["distance_spread"]) == 0 for row in rows)
PY
    ok "results.json: keys, U_total, energy balance, the area of decay.csv"
else
    bad "results.json checks"
fi
head -c 8 "$tmp/out/decay.png" | od -An -c | grep -q "P   N   G" && ok "decay.png is a PNG" \
    || bad "decay.png is not a PNG"
grep -q "<svg" "$tmp/out/decay.svg" && ok "decay.svg is an SVG" || bad "decay.svg is not an SVG"
ls -A "$tmp/out" | grep '^\.' | grep -qvx '\.netfrac' && bad "temporary files left" || ok "no temporary files (the .netfrac manifest only)"

# the echoed case reruns
if "$NF" decay "$tmp/out/case.ini" --out "$tmp/rerun" >/dev/null 2>"$tmp/stderr" &&
    python3 -c "import json,sys; a,b=(json.load(open(p))['results'] for p in sys.argv[1:]);
assert abs(a['U_nonlocal']-b['U_nonlocal']) <= 1e-9*a['U_nonlocal']" \
        "$tmp/out/results.json" "$tmp/rerun/results.json"; then
    ok "rerun from the echoed case.ini"
else
    bad "rerun from the echoed case.ini"
    sed 's/^/      stderr: /' "$tmp/stderr"
fi

# bad input: exit 2, the key named, nothing written
"$NF" decay --set network.layers=6 --set decay.force_tol=2 --out "$tmp/bad" \
    >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" -eq 2 ] && grep -q "decay.force_tol" "$tmp/stderr" && [ ! -e "$tmp/bad/results.json" ]; then
    ok "bad decay.force_tol refused (exit 2)"
else
    bad "bad decay.force_tol: exit $rc"
    sed 's/^/      stderr: /' "$tmp/stderr"
fi
"$NF" decay --set network.layers=6 --set decay.step_min=1 --out "$tmp/bad" \
    >/dev/null 2>"$tmp/stderr"
rc=$?
[ "$rc" -eq 2 ] && grep -q "decay.step_max" "$tmp/stderr" && ok "step_min > step_max refused" \
    || bad "step_min > step_max: exit $rc"
# no rupture below h_max: no answer (exit 3), nothing written
"$NF" decay --set network.layers=6 --set solver.h_max_over_h0=1.5 --out "$tmp/none" \
    >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" -eq 3 ] && [ -z "$(ls -A "$tmp/none" 2>/dev/null)" ]; then
    ok "no rupture: exit 3, nothing written"
else
    bad "no rupture: exit $rc (expected 3), or files written"
fi
"$NF" decay --help | grep -q "usage: netfrac decay" && ok "decay --help" || bad "decay --help"
"$NF" --help | grep -q "decay" && ok "decay in the main help" || bad "decay missing from --help"

# the examples are valid cases
for ini in "$EXAMPLES"/decay_*.ini; do
    [ -e "$ini" ] || continue
    "$NF" strand "$ini" --points 3 >/dev/null 2>"$tmp/stderr" && ok "$(basename "$ini") parses" \
        || { bad "$(basename "$ini") does not parse"; sed 's/^/      stderr: /' "$tmp/stderr"; }
done

summary
