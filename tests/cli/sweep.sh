#!/usr/bin/env bash
# sweep.sh - `netfrac sweep` and `netfrac fit` end to end: bad sweep files
# are rejected before anything runs (exit 2, the message names the key and
# the value, no output directory); a sweep with failing cases records them
# with their reasons and completes (exit 4, "2 failed"); an --out directory
# whose name begins with '-' reaches the workers as a path; --list prints the
# cases; `fit` prints per-lattice alpha, --json is keyed by lattice with
# alpha, r2, n, max_rel_dev, and --plots draws PNG and SVG figures.
# usage: bash sweep.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: sweep.sh NETFRAC DATA_DIR}
DATA=${2:?usage: sweep.sh NETFRAC DATA_DIR}
case $NF in /*) ;; *) NF=$PWD/$NF ;; esac # the --out -dash case runs elsewhere
. "$(dirname "$0")/lib/check.sh"

# bad sweep files: "sweep body|text the message must contain"
while IFS='|' read -r body want; do
    printf '%b\n' "$body" >"$tmp/bad.ini"
    "$NF" sweep "$tmp/bad.ini" --out "$tmp/bad_out" >"$tmp/out" 2>"$tmp/err"
    code=$?
    if [ "$code" -eq 2 ] && grep -qF -- "$want" "$tmp/err" && [ ! -e "$tmp/bad_out" ]; then
        ok "rejected: $(head -c 60 "$tmp/err" | tr '\n' ' ')..."
    else
        bad "sweep '$body': exit $code, stderr: $(cat "$tmp/err")"
    fi
done <<'BAD'
[sweep]\nstrand.f_f = log(0, 1, 3)|strand.f_f: 'log(0, 1, 3)'
[sweep]\nstrand.f_f = lin(1, 2, 1)|n = '1'
[sweep]\nstrand.f_f = 1, , 2|empty item
[sweep]\nstrand.f_f = 1, -2|strand.f_f = '-2'
[sweep]\nnetwork.lattice = triangular, pentagon|network.lattice = 'pentagon'
[sweep]\nstrand.bogus = 1, 2|strand.bogus
[network]\nlayers = 6|no [sweep] section
BAD
"$NF" sweep >/dev/null 2>&1; [ $? -eq 2 ] && ok "no sweep file: exit 2" || bad "no sweep file"
"$NF" sweep "$tmp/none.ini" >/dev/null 2>"$tmp/err"
[ $? -ne 0 ] && grep -q "none.ini" "$tmp/err" && ok "missing file named" || bad "missing file"
"$NF" sweep --help | grep -q "log(a, b, n)" && ok "sweep --help" || bad "sweep --help"

# a sweep with one failing case (stops before any rupture)
cat >"$tmp/s.ini" <<'INI'
[network]
layers = 6
lattice = square
[sweep]
solver.h_max_over_h0 = 1.05, 20
strand.L_f = 1, 1e-6
INI
[ "$("$NF" sweep "$tmp/s.ini" --list | wc -l)" -eq 5 ] && ok "--list: header + 4 cases" \
    || bad "--list"
"$NF" sweep "$tmp/s.ini" --out "$tmp/o" --jobs 2 >"$tmp/out" 2>"$tmp/err"
code=$?
if [ "$code" -eq 4 ] && grep -qF "2 of 4 cases failed (exit code 4)" "$tmp/err"; then
    ok "sweep with failing cases completes with exit 4"
else
    bad "sweep with failing cases exits $code"; sed 's/^/      /' "$tmp/err"
fi
grep -q "(2 ok, 2 failed)" "$tmp/out" && ok "summary counts the failed cases" \
    || { bad "summary"; cat "$tmp/out"; }
if python3 - "$tmp/o" <<'PY'; then
import csv, json, sys
out = sys.argv[1]
recs = [json.loads(l) for l in open(out + "/results.jsonl")]
assert len(recs) == 4, recs
bad = [r for r in recs if r["status"] == "failed"]
assert len(bad) == 2 and all(r["outcome"] == "no rupture" for r in bad), bad
assert all("h_max_over_h0" in r["reason"] for r in bad), bad
assert all(r["solver.h_max_over_h0"] == 1.05 for r in bad), bad
good = [r for r in recs if r["status"] == "ok"]
for r in good:
    for k in ("gamma0", "M", "gamma0_over_M", "alpha", "h_c_over_h0", "U_strand",
              "lake_thomas_ratio", "f_f", "L_f", "n_loop", "wall_time_s"):
        assert r[k] is not None and r[k] > 0, (k, r)
    assert r["lattice"] == "square" and r["n_loop"] == 4
# unit invariance: L_f 1 and 1e-6 give the same alpha
a = sorted(r["alpha"] for r in good)
assert abs(a[0] / a[1] - 1) < 1e-8, a
rows = list(csv.DictReader(open(out + "/results.csv")))
assert len(rows) == 4 and "strand.L_f" in rows[0] and "reason" in rows[0]
PY
    ok "results: failed cases with outcome and reason, results of the others"
else
    bad "results contents"
fi

# --out -dir (relative, beginning with '-'): the workers get a path, not an
# option; every case runs, exit 0
cp "$DATA/sweep_two_cases.ini" "$tmp/dash.ini"
(cd "$tmp" && "$NF" sweep dash.ini --out -dash --jobs 2 >"$tmp/out" 2>"$tmp/err")
code=$?
if [ "$code" -eq 0 ] && grep -q "(2 ok, 0 failed)" "$tmp/out" &&
    [ "$(grep -c '"status":"ok"' "$tmp/-dash/results.jsonl")" -eq 2 ] &&
    [ -s "$tmp/-dash/cases/$(sed -n 2p "$tmp/-dash/results.csv" | cut -d, -f1)/results.json" ]; then
    ok "--out -dash: both cases ok, exit 0"
else
    bad "--out -dash: exit $code"; sed 's/^/      /' "$tmp/out" "$tmp/err"
    cat "$tmp"/-dash/cases/*/log.txt 2>/dev/null | sed 's/^/      log: /'
fi
# every case failing: exit 4
cat >"$tmp/allbad.ini" <<'INI'
[network]
layers = 6
lattice = square
[solver]
h_max_over_h0 = 1.05
[sweep]
strand.L_f = 1, 2
INI
"$NF" sweep "$tmp/allbad.ini" --out "$tmp/allbad" --jobs 2 >"$tmp/out" 2>"$tmp/err"
code=$?
if [ "$code" -eq 4 ] && grep -q "(0 ok, 2 failed)" "$tmp/out"; then
    ok "every case failed: exit 4"
else
    bad "every case failed: exit $code"; sed 's/^/      /' "$tmp/out" "$tmp/err"
fi
"$NF" sweep --help | grep -q "4 the sweep" && ok "sweep --help documents exit 4" \
    || bad "sweep --help: exit 4"

# fit
if "$NF" fit "$tmp/o/results.jsonl" >"$tmp/fit.txt" 2>"$tmp/err"; then
    ok "fit exits 0"
else
    bad "fit exits $?"; sed 's/^/      /' "$tmp/err"
fi
grep -q "^square " "$tmp/fit.txt" && grep -q "2 without a rupture result" "$tmp/fit.txt" \
    && ok "fit text: the lattice row, the excluded cases" || { bad "fit text"; cat "$tmp/fit.txt"; }
if "$NF" fit "$tmp/o/results.csv" --json --plots "$tmp/fig" >"$tmp/fit.json" 2>"$tmp/err" &&
    python3 - "$tmp/fit.json" "$tmp/o/results.jsonl" <<'PY'; then
import json, sys
f = json.load(open(sys.argv[1]))
assert list(f) == ["square"], f.keys()
s = f["square"]
for k in ("alpha", "r2", "n", "max_rel_dev"):
    assert k in s, k
assert s["n"] == 2
recs = [json.loads(l) for l in open(sys.argv[2])]
a = [r["alpha"] for r in recs if r["status"] == "ok"]
assert abs(s["alpha"] / a[0] - 1) < 1e-8, (s["alpha"], a)
assert s["max_rel_dev"] < 1e-8
PY
    ok "fit --json (from the CSV): keyed by lattice, alpha = the cases' alpha"
else
    bad "fit --json"; sed 's/^/      /' "$tmp/err"
fi
for f in collapse alpha_loop; do
    if [ "$(head -c 4 "$tmp/fig/$f.png" | od -An -c | tr -d ' ')" = "211PNG" ] &&
        grep -q "<svg" "$tmp/fig/$f.svg"; then
        ok "fit --plots: $f.png and $f.svg"
    else
        bad "fit --plots: $f"
    fi
done
"$NF" fit "$tmp/none.jsonl" >/dev/null 2>&1; [ $? -ne 0 ] && ok "fit: missing file fails" \
    || bad "fit: missing file"

# a worker that caught SIGTERM (here the test hook that stops every run after two
# load steps, as a batch system's kill would) is recorded as killed by signal 15
cat >"$tmp/k.ini" <<'INI'
[network]
layers = 6
[sweep]
strand.f_f = 1, 2
INI
NF_TEST_STOP_AFTER_STEPS=2 "$NF" sweep "$tmp/k.ini" --out "$tmp/k_out" --jobs 1 >/dev/null 2>&1
code=$?
if [ "$code" -eq 4 ] && [ "$(grep -c '"killed by signal 15' "$tmp/k_out/results.jsonl")" -eq 2 ]; then
    ok "an interrupted worker is recorded as killed by signal 15 (exit 4)"
else
    bad "interrupted workers: exit $code; $(head -c 300 "$tmp/k_out/results.jsonl" 2>&1)"
fi

# the sweep run again: each stopped worker resumes from its checkpoint (kept in
# its case folder) and the sweep ends with both cases ok
"$NF" sweep "$tmp/k.ini" --out "$tmp/k_out" --jobs 1 >/dev/null 2>&1
code=$?
resumed=$(cat "$tmp"/k_out/cases/*/log.txt | grep -c "resumed from .*checkpoint.bin")
okl=$(grep -c '"status": *"ok"' "$tmp/k_out/results.jsonl")
if [ "$code" -eq 0 ] && [ "$resumed" -eq 2 ] && [ "$okl" -eq 2 ] &&
    [ -z "$(ls "$tmp"/k_out/cases/*/checkpoint.bin 2>/dev/null)" ]; then
    ok "the sweep rerun: both stopped workers resume from their checkpoints, both ok"
else
    bad "sweep rerun after stopped workers: exit $code, $resumed resumed, $okl ok"
fi

# cases on the PETSc backend (which writes no checkpoints and refuses --resume)
printf '[network]\nlayers = 4\n[solver]\nbackend = petsc\n[sweep]\nstrand.f_f = 1, 2\n' >"$tmp/p.ini"
"$NF" sweep "$tmp/p.ini" --out "$tmp/p_out" --jobs 1 >"$tmp/p.out" 2>&1
code=$?
[ "$code" -eq 0 ] && grep -q "(2 ok, 0 failed)" "$tmp/p.out" \
    && ok "a sweep of PETSc cases: both ok (workers get --resume only with a checkpoint)" \
    || bad "PETSc sweep: exit $code; $(tail -2 "$tmp/p.out")"

summary
