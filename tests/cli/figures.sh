#!/usr/bin/env bash
# figures.sh - `netfrac figures` runs a case and draws its figures (PNG with
# the PNG signature, SVG with <svg>), and `netfrac export-lammps` writes the
# LAMMPS data, table and input files with the counts it reports.
# usage: bash figures.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: figures.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"

exits0 figures figures --set network.layers=6 --out "$tmp/f"
for f in network_tip network loading strand_laws; do
    if [ "$(head -c 4 "$tmp/f/$f.png" 2>/dev/null | od -An -c | tr -d ' ')" = "211PNG" ] &&
        [ "$(stat -c %s "$tmp/f/$f.png")" -gt 2000 ] && grep -q "<svg" "$tmp/f/$f.svg"; then
        ok "$f.png and $f.svg"
    else
        bad "$f figure"
    fi
done
[ -s "$tmp/f/results.json" ] && ok "figures also writes the run's results" || bad "results.json"
ls -A "$tmp/f" | grep '^\.' | grep -qvx '\.netfrac' && bad "temporary files left" || ok "no temporary files (the .netfrac manifest only)"

exits0 export-lammps export-lammps --set network.layers=6 --out "$tmp/l"
atoms=$(awk '/atoms, bonds/ {sub(",", "", $3); print $3}' "$tmp/stdout")
bonds=$(awk '/atoms, bonds/ {print $4}' "$tmp/stdout")
if grep -q "^$atoms atoms$" "$tmp/l/network.data" && grep -q "^$bonds bonds$" "$tmp/l/network.data" &&
    grep -q "^STRAND_1$" "$tmp/l/strand.table" && grep -q "read_data network.data" "$tmp/l/in.minimize"; then
    ok "LAMMPS files: $atoms atoms, $bonds bonds, table, input"
else
    bad "LAMMPS files"; cat "$tmp/stdout"
fi
"$NF" export-lammps --table-points 3 >/dev/null 2>&1; [ $? -eq 2 ] && ok "bad --table-points: exit 2" \
    || bad "bad --table-points"

summary
