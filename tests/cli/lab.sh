#!/usr/bin/env bash
# lab.sh - the commands for lab data end to end: fit-strand recovers the law
# of a table made from a known m-FJC; identify recovers the law of an
# un-notched curve made by `netfrac run` (finite sample) with 1% noise added;
# predict gives both estimates and --simulate; bad tables and curves are
# refused with file, line and value named, a non-zero exit and no outputs;
# every command has --help.
# usage: bash lab.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: lab.sh NETFRAC DATA_DIR}
DATA=${2:?usage: lab.sh NETFRAC DATA_DIR}
DATA=$(cd "$DATA" && pwd)
. "$(dirname "$0")/lib/check.sh"
bad() { failed=$((failed + 1)); echo "FAIL  $1"; sed 's/^/      /' "$tmp/stderr" 2>/dev/null; }

# json FILE EXPR: a Python expression on the parsed file (d), printed
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

for cmd in fit-strand identify predict; do
    "$NF" "$cmd" --help >"$tmp/help" 2>&1 && grep -q "usage: netfrac $cmd" "$tmp/help" &&
        ok "$cmd --help" || bad "$cmd --help"
done

# 1. fit-strand on the 41-row m-FJC table (K1 = 1, K2 = 100, Lx = 10, L0 = 2)
printf '[strand]\nlaw = table\ntable = %s\n' "$DATA/strand_mfjc_table.csv" >"$tmp/t.ini"
if "$NF" fit-strand "$tmp/t.ini" --out "$tmp/fs" >"$tmp/stdout" 2>"$tmp/stderr"; then
    read -r k1 k2 lx rms <<<"$(json "$tmp/fs/fit.json" \
        "'%.9g %.9g %.9g %.3g' % tuple(d['fit'][k] for k in ('K1','K2','Lx','rms_rel'))")"
    if python3 -c "import sys; k1,k2,lx=map(float,sys.argv[1:4]); \
        sys.exit(not(abs(k1-1)<1e-6 and abs(k2/100-1)<1e-6 and abs(lx/10-1)<1e-6))" \
        "$k1" "$k2" "$lx" && [ -s "$tmp/fs/fit.png" ] && [ -s "$tmp/fs/fit.svg" ] &&
        grep -q "^K1 = " "$tmp/fs/case.ini"; then
        ok "fit-strand recovers K1 = $k1, K2 = $k2, Lx = $lx (rms $rms)"
    else
        bad "fit-strand: K1 $k1 K2 $k2 Lx $lx or outputs missing"
    fi
else
    bad "fit-strand ran"
fi

# 2. identify: a 16-layer triangular run, its un-notched curve with 1% noise
cat >"$tmp/true.ini" <<INI
[strand]
f_f = 1
L_f = 1
nonlinearity = 100
Lx_over_Lf = 0.5
L0 = 0.2
[network]
layers = 16
INI
"$NF" run "$tmp/true.ini" --out "$tmp/true" >/dev/null 2>"$tmp/stderr" || bad "the true run"
python3 - "$tmp/true/unnotched.csv" "$tmp/noisy.csv" <<'PY'
import random, sys
random.seed(5)
rows = [tuple(map(float, l.split(','))) for l in open(sys.argv[1]).read().split()[1:]]
out, prev = ['h_mm,force_per_width'], -1.0
for h, s in rows:
    v = s * (1 + 0.01 * random.gauss(0, 1)) if s > 1e-12 else 0.0
    v = max(v, prev * (1 + 1e-9) + 1e-300)  # keep it increasing
    out.append('%.12g,%.12g' % (h, v)); prev = v
open(sys.argv[2], 'w').write('\n'.join(out) + '\n')
PY
printf '[strand]\nf_f = 1\nL0 = 0.2\n[network]\nlayers = 16\n' >"$tmp/lab.ini"
if "$NF" identify "$tmp/lab.ini" "$tmp/noisy.csv" --check-sample --out "$tmp/id" \
    >"$tmp/stdout" 2>"$tmp/stderr"; then
    K1=$(json "$tmp/true/results.json" "d['derived']['K1']")
    K2=$(json "$tmp/true/results.json" "d['derived']['K2']")
    line=$(json "$tmp/id/identify.json" "'%g %g %g %g %g %g %g %g' % ( \
        d['identified']['K1']/$K1-1, d['identified']['K2']/$K2-1, \
        d['identified']['Lx']/0.5-1, d['identified']['K1_sd']/$K1, \
        d['identified']['K2_sd']/$K2, d['identified']['Lx_sd']/0.5, \
        d['identified']['rms_rel'], d['sample_check']['rms_rel_vs_measured'])")
    read -r e1 e2 e3 s1 s2 s3 rms srms <<<"$line"
    # each parameter within 4 standard errors plus the 1% by which the
    # 16-layer sample's force per width falls below the unit cell's (the
    # model identify fits; methods.md §8)
    if python3 -c "import sys; v=list(map(float,sys.argv[1:])); \
        sys.exit(not all(abs(v[i])<4*v[i+3]+0.01 for i in range(3)))" \
        "$e1" "$e2" "$e3" "$s1" "$s2" "$s3" && [ -s "$tmp/id/identify.png" ] &&
        [ -s "$tmp/id/case.ini" ]; then
        ok "identify recovers the law: K1, K2, Lx off by $e1, $e2, $e3 (sd $s1, $s2, $s3; rms $rms; sample $srms)"
    else
        bad "identify: K1, K2, Lx off by $e1, $e2, $e3 (sd $s1, $s2, $s3)"
    fi
else
    bad "identify ran"
fi

# 2b. --model sample removes the unit cell's finite-size bias: a 10-layer
# square sample (force per width 5% above the cell's), noise-free
sed 's/layers = 16/layers = 10\nlattice = square/' "$tmp/true.ini" >"$tmp/sq.ini"
sed 's/layers = 16/layers = 10\nlattice = square/' "$tmp/lab.ini" >"$tmp/sqlab.ini"
"$NF" run "$tmp/sq.ini" --out "$tmp/sq" >/dev/null 2>"$tmp/stderr" || bad "the square run"
"$NF" identify "$tmp/sqlab.ini" "$tmp/sq/unnotched.csv" --out "$tmp/sqc" >/dev/null 2>&1
if "$NF" identify "$tmp/sqlab.ini" "$tmp/sq/unnotched.csv" --model sample --out "$tmp/sqs" \
    >"$tmp/stdout" 2>"$tmp/stderr"; then
    K1=$(json "$tmp/sq/results.json" "d['derived']['K1']")
    ec=$(json "$tmp/sqc/identify.json" "'%.3g' % (d['identified']['K1']/$K1-1)")
    es=$(json "$tmp/sqs/identify.json" "'%.3g' % (d['identified']['K1']/$K1-1)")
    # cell: the 5% bias; sample: Newton's tolerance and the FD Jacobian (1e-6)
    python3 -c "import sys; c,s=map(float,sys.argv[1:]); sys.exit(not(abs(c-0.05)<0.005 and abs(s)<1e-6))" \
        "$ec" "$es" && ok "identify --model sample: K1 off by $es (unit cell: $ec)" ||
        bad "identify --model sample: K1 off by $es (unit cell: $ec)"
else
    bad "identify --model sample ran"
fi

# 3. predict (and --simulate) on the identified case
if "$NF" predict "$tmp/id/case.ini" --simulate --out "$tmp/pr" >"$tmp/stdout" 2>"$tmp/stderr"; then
    line=$(json "$tmp/pr/predict.json" "'%g %g %g' % (d['prediction']['gamma0'], \
        d['prediction']['gamma0_lake_thomas'], d['simulation']['gamma0_over_predicted'])")
    read -r g lt ratio <<<"$line"
    python3 -c "import sys; g,lt,r=map(float,sys.argv[1:]); sys.exit(not(g>lt>0 and 0.7<r<1.3))" \
        "$g" "$lt" "$ratio" && ok "predict: gamma0 $g (Lake-Thomas $lt), simulated/predicted $ratio" ||
        bad "predict: gamma0 $g LT $lt ratio $ratio"
else
    bad "predict ran"
fi
"$NF" predict --table | grep -q "^hexagonal" && ok "predict --table" || bad "predict --table"

# 4. bad input: exit 2, file/line/value named, no outputs
# expect_bad NAME WHAT -- ARGS...
expect_bad() {
    local name=$1 what=$2
    shift 3
    "$NF" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    local rc=$?
    if [ "$rc" -eq 2 ] && grep -qF -- "$what" "$tmp/stderr" && [ ! -e "$tmp/none" ]; then
        ok "$name refused (exit 2): $(head -1 "$tmp/stderr" | cut -c1-110)"
    else
        bad "$name: exit $rc, stderr lacks '$what' or outputs written"
    fi
}
printf 'length,force\n2,0\n3,0.1\n4,0.05\n5,0.3\n6,0.6\n' >"$tmp/down.csv"
printf 'length,force\n2,0\n3,0.1\n4,0.2\n' >"$tmp/few.csv"
printf 'length,force\n2,0\n3,0.1\nfour,0.2\n5,0.3\n6,0.5\n' >"$tmp/text.csv"
for f in down few text; do
    printf '[strand]\nlaw = table\ntable = %s\n' "$tmp/$f.csv" >"$tmp/$f.ini"
done
expect_bad table_nonmonotone "down.csv: line 4: force 0.05 is not greater than 0.1" -- \
    fit-strand "$tmp/down.ini" --out "$tmp/none"
expect_bad table_few "few.csv: 3 data rows; at least 4" -- fit-strand "$tmp/few.ini" --out "$tmp/none"
expect_bad table_text 'text.csv: line 4: cannot read "four,0.2"' -- \
    fit-strand "$tmp/text.ini" --out "$tmp/none"
expect_bad table_L0_outside "strand.L0 = 1: outside the lengths" -- \
    fit-strand "$tmp/t.ini" --set strand.L0=1 --set strand.reference=prestressed --out "$tmp/none"
expect_bad fit_not_table "strand.law = mfjc" -- fit-strand "$tmp/lab.ini" --out "$tmp/none"
expect_bad run_bad_table "down.csv: line 4" -- run "$tmp/down.ini" --out "$tmp/none"
expect_bad identify_no_L0 "strand.L0 = (not given)" -- \
    identify "$tmp/t.ini" "$tmp/noisy.csv" --out "$tmp/none"
expect_bad identify_bad_curve "curve = $tmp/down.csv: line 4" -- \
    identify "$tmp/lab.ini" "$tmp/down.csv" --out "$tmp/none"
expect_bad identify_bad_w0 "--w0 '-3'" -- identify "$tmp/lab.ini" "$tmp/noisy.csv" --w0 -3

summary
