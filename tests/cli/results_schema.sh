#!/usr/bin/env bash
# results_schema.sh - the results schema (results.h) and its documentation:
# `netfrac keys --results` prints the tables that doc/usage.md holds between
# its two markers, word for word; the fields of `results` and `derived` of a
# small run's results.json, of `results` of a small decay's and the columns of
# a small sweep's results.csv are those of the tables, in their order (t0 and
# section: 3D only).
# To update the doc after a change of the schema: replace the lines between
# the markers with the output of `netfrac keys --results`.
# usage: bash results_schema.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: results_schema.sh NETFRAC DATA_DIR}
DATA=${2:?usage: results_schema.sh NETFRAC DATA_DIR}
DOC=$(cd "$DATA/../.." && pwd)/doc/usage.md
. "$(dirname "$0")/lib/check.sh"

"$NF" keys --results >"$tmp/tables" 2>"$tmp/stderr" && [ -s "$tmp/tables" ] &&
    ok "keys --results" || bad "keys --results: $(cat "$tmp/stderr")"
sed -n '/^<!-- netfrac keys --results: begin -->$/,/^<!-- netfrac keys --results: end -->$/p' \
    "$DOC" | sed '1d;$d' >"$tmp/doc"
if [ -s "$tmp/doc" ] && cmp -s "$tmp/tables" "$tmp/doc"; then
    ok "doc/usage.md: the tables are those of keys --results"
else
    bad "doc/usage.md differs from keys --results (replace the lines between the markers):"
    diff "$tmp/doc" "$tmp/tables" | head -20 | sed 's/^/      /'
fi

# the names of table N (1: results, 3: a sweep's columns), in order
names() { awk -v n="$1" '/^\| field \|/ { t++ } t == n && /^\| `/ { split($0, c, "`"); print c[2] }' \
    "$tmp/tables"; }
"$NF" run --set network.layers=6 --out "$tmp/run" >/dev/null 2>&1 || bad "the small run"
python3 -c "import json,sys; print('\n'.join(json.load(open(sys.argv[1]))['results']))" \
    "$tmp/run/results.json" >"$tmp/run_fields"
names 1 | grep -vx -e t0 -e section >"$tmp/table_fields"
if [ -s "$tmp/run_fields" ] && cmp -s "$tmp/run_fields" "$tmp/table_fields"; then
    ok "results.json (2D): its $(wc -l <"$tmp/run_fields") fields are the table's, in order"
else
    bad "results.json fields differ from the table:"
    diff "$tmp/table_fields" "$tmp/run_fields" | sed 's/^/      /'
fi

# derived (table 4) and decay's results (table 5)
python3 -c "import json,sys; print('\n'.join(json.load(open(sys.argv[1]))['derived']))" \
    "$tmp/run/results.json" >"$tmp/derived_fields"
names 4 | cmp -s - "$tmp/derived_fields" && ok "derived: its fields are the table's, in order" ||
    bad "derived fields differ from the table: $(paste -sd' ' "$tmp/derived_fields")"
"$NF" decay --set network.layers=6 --set solver.threads=1 --out "$tmp/decay" >/dev/null 2>&1 ||
    bad "the small decay"
python3 -c "import json,sys; print('\n'.join(json.load(open(sys.argv[1]))['results']))" \
    "$tmp/decay/results.json" >"$tmp/decay_fields"
names 5 | cmp -s - "$tmp/decay_fields" && ok "decay results: its fields are the table's, in order" ||
    { bad "decay results differ from the table:"; diff <(names 5) "$tmp/decay_fields" | sed 's/^/      /'; }

printf '[network]\nlayers = 6\n[sweep]\nnetwork.lattice = square\n' >"$tmp/sweep.ini"
"$NF" sweep "$tmp/sweep.ini" --jobs 1 --out "$tmp/sw" >/dev/null 2>&1 || bad "the small sweep"
names 3 | awk 'NR == 3 { print "network.lattice" } { print }' | paste -sd, >"$tmp/columns"
if head -1 "$tmp/sw/results.csv" | cmp -s - "$tmp/columns"; then
    ok "results.csv: its columns are the table's (the varying key after status)"
else
    bad "results.csv columns: $(head -1 "$tmp/sw/results.csv") vs $(cat "$tmp/columns")"
fi

summary
