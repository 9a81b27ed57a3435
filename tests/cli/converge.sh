#!/usr/bin/env bash
# converge.sh - `netfrac converge`: three doubling sizes of a small case with
# coarse = auto, each size's run as `netfrac run` gives it (the same alpha
# and h_c/h0, bit for bit), the limit and its model in converge.json with the
# numbers of the library's extrapolation recomputed here, the CSV and the
# figure; --resume takes every size back without running it; bad options
# are refused with exit 2 and nothing written.
# usage: bash converge.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: converge.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"

CASE=(--set solver.threads=1 --set strand.nonlinearity=10)
exits0 "converge 8 to 32" converge "${CASE[@]}" --from 8 --to 32 --tol 0.9 \
    --out "$tmp/cv"
for f in converge.json converge.csv converge.png converge.svg layers_8/results.json \
    layers_16/results.json layers_32/results.json layers_32_wide/results.json; do
    verdict "writes $f" "$([ -s "$tmp/cv/$f" ] || echo missing)"
done
# the 16-layer size is what `netfrac run` gives for that case
exits0 "run 16 layers" run "${CASE[@]}" --set network.coarse=auto --set network.layers=16 \
    --out "$tmp/run16"
why=$(python3 - "$tmp/cv" "$tmp/run16/results.json" <<'PY' 2>&1
import json, math, sys
cv = json.load(open(sys.argv[1] + "/converge.json"))
run = json.load(open(sys.argv[2]))["results"]
sizes = cv["sizes"]
assert [s["layers"] for s in sizes] == [8, 16, 32], sizes
s16 = sizes[1]
assert s16["alpha"] == run["alpha"] and s16["h_c_over_h0"] == run["h_c_over_h0"], (s16, run)
assert cv["command"] == "converge" and cv["case"]["network"]["layers"] != 16
# the limit from the three sizes, recomputed
a1, a2, a3 = (s["alpha"] for s in sizes)
d1, d2 = a2 - a1, a3 - a2
lim = cv["limit"]
wide = cv["layout_check"][0]
layout = abs(wide["alpha"] - a3)
assert wide["coarse_fine_radius"] == 2 * sizes[2]["coarse_fine_radius"], wide
r = d2 / d1
if 0 < r <= 0.75:
    assert lim["model"] == "Richardson in 1/h0", lim
    A = a3 + d2 * r / (1 - r)
    assert abs(lim["order"] - (-math.log(r) / math.log(2))) <= 1e-12, lim
    err = max(abs(A - a3), abs(d2))
else:
    assert lim["model"] == "last size", lim
    A = a3
    err = abs(d2) * r / (1 - r) if 0.75 < r < 1 else abs(d2)
assert abs(lim["alpha_limit"] - A) <= 1e-14, (lim, A)
assert abs(lim["alpha_limit_err"] - (err + layout)) <= 1e-14, lim
assert abs(lim["layout_err"] - layout) <= 1e-15, lim
assert lim["converged"] == (abs(d2) <= 0.9 * abs(a3) and abs(d1) <= 0.9 * abs(a2)), lim
rows = open(sys.argv[1] + "/converge.csv").read().split()
assert rows[0].startswith("layers,h0,alpha") and len(rows) == 4, rows
PY
)
verdict "converge.json: sizes, the run's numbers, the limit" "$why"
# --no-layout-check: no wide run, layout_err null
exits0 "converge --no-layout-check" converge "${CASE[@]}" --from 8 --to 32 --no-layout-check \
    --out "$tmp/nolayout"
why=$(python3 - "$tmp/nolayout/converge.json" <<'PY' 2>&1
import json, sys
cv = json.load(open(sys.argv[1]))
assert cv["limit"]["layout_err"] is None and "layout_check" not in cv, cv["limit"]
assert len(cv["sizes"]) == 3, cv["sizes"]
PY
)
verdict "--no-layout-check: no layout error" "$why$([ -e "$tmp/nolayout/layers_32_wide" ] && echo ", ran the wide layout")"
# a rerun replaces each size's run as a set: a file of an earlier set goes
exits0 "converge again, curves off" converge "${CASE[@]}" --from 8 --to 32 --tol 0.9 \
    --set output.curves=false --out "$tmp/cv2"
exits0 "converge again, curves on" converge "${CASE[@]}" --from 8 --to 32 --tol 0.9 \
    --out "$tmp/cv2"
exits0 "converge again, curves off once more" converge "${CASE[@]}" --from 8 --to 32 \
    --tol 0.9 --set output.curves=false --out "$tmp/cv2"
verdict "a rerun leaves no file of the earlier set" \
    "$([ -e "$tmp/cv2/layers_16/notched.csv" ] && echo "layers_16/notched.csv stayed")"
# a prestressed sample that breaks at h0 is no answer (exit 3), not an alpha of 0
"$NF" converge --set strand.reference=prestressed --set strand.stretch_f=1.01 \
    --from 8 --to 32 --out "$tmp/broken" >/dev/null 2>"$tmp/err"
rc=$?
verdict "a size broken at h0 ends converge with exit 3" "$([ "$rc" -eq 3 ] || echo "exit $rc")" "$tmp/err"
# --resume: every size (and the wide layout) taken back, the same limit
cp "$tmp/cv/converge.json" "$tmp/first.json"
exits0 "converge --resume" converge "${CASE[@]}" --from 8 --to 32 --tol 0.9 \
    --resume --out "$tmp/cv"
n=$(grep -c "taken from" "$tmp/stderr")
verdict "--resume takes the 4 runs back" "$([ "$n" -eq 4 ] || echo "$n taken")" "$tmp/stderr"
why=$(python3 - "$tmp/first.json" "$tmp/cv/converge.json" <<'PY' 2>&1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
# results.json holds each number to about an ulp (the JSON writer prints 15
# digits when they read back within an ulp), so the limit agrees to 1e-13
# (absolute below 1: layout_err is a difference of two alphas)
for k, v in a["limit"].items():
    w = b["limit"][k]
    assert (w == v) if not isinstance(v, float) else abs(w - v) <= 1e-13 * max(abs(v), 1.0), (k, v, w)
assert all(s["reused"] for s in b["sizes"]), b["sizes"]
PY
)
verdict "--resume gives the same limit" "$why"
# refused options: exit 2, nothing written
for args in "--from 4" "--to 16 --from 32" "--to 31 --from 8" "--tol 0" "--tol 1.5" \
    "--tol x" "--from 8x" "--set network.coarse_fine_radius=12"; do
    # shellcheck disable=SC2086
    "$NF" converge $args --out "$tmp/bad" >/dev/null 2>"$tmp/err"
    rc=$?
    verdict "converge $args refused" "$([ "$rc" -eq 2 ] || echo "exit $rc")$([ -e "$tmp/bad" ] && echo ", wrote $tmp/bad")" "$tmp/err"
done
summary
