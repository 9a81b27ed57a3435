#!/usr/bin/env bash
# lammps_check.sh - cross-check of the LAMMPS export (lammps.h) against
# LAMMPS itself: for a few tiny notched samples at h_c (three lattices, both
# reference states, a very nonlinear strand), `netfrac export-lammps
# --affine` writes the network at the affine stretch to h_c; LAMMPS
# (Debian's `lammps` package, installed here if missing) minimises it with
# the grips held; its energy must equal netfrac's equilibrium energy to
# TOL relative. This checks the data file, the table (force = -dE/dr) and
# the boundary conditions at once. Not part of ctest (it needs LAMMPS).
# usage: bash bench/lammps_check.sh [PATH/TO/netfrac]
set -u
NF=${1:-build/netfrac}
TOL=1e-8 # table: 5000 spline rows; minimiser: ftol 1e-9 f_f
if ! command -v lmp >/dev/null; then
    echo "lammps_check: installing Debian's lammps package" >&2
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends lammps \
        >/dev/null || { echo "lammps_check: cannot install lammps" >&2; exit 1; }
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
printf "%-44s %22s %22s %10s\n" case netfrac lammps rel_diff
while read -r label sets; do
    out="$tmp/$label"
    # shellcheck disable=SC2086
    if ! "$NF" export-lammps --affine --out "$out" $sets >"$tmp/log" 2>&1; then
        echo "FAIL  $label: export failed"; sed 's/^/      /' "$tmp/log"; failed=1; continue
    fi
    (cd "$out" && lmp -in in.minimize -log none -screen "$tmp/$label.screen" >/dev/null 2>&1)
    a=$(awk '/^netfrac_energy/ {print $2}' "$tmp/$label.screen")
    b=$(awk '/^lammps_energy/ {print $2}' "$tmp/$label.screen")
    if [ -z "$a" ] || [ -z "$b" ]; then
        echo "FAIL  $label: LAMMPS did not finish"; tail -5 "$tmp/$label.screen"; failed=1; continue
    fi
    rel=$(python3 -c "a,b=$a,$b; print('%.2e' % (abs(a-b)/abs(a)))")
    printf "%-44s %22s %22s %10s\n" "$label" "$a" "$b" "$rel"
    python3 -c "import sys; sys.exit(0 if $rel <= $TOL else 1)" || failed=1
done <<'CASES'
triangular_6 --set network.layers=6
square_6 --set network.layers=6 --set network.lattice=square
hexagonal_6 --set network.layers=6 --set network.lattice=hexagonal
triangular_prestressed_8 --set network.layers=8 --set strand.reference=prestressed
triangular_k2k1_1e4_10 --set network.layers=10 --set strand.nonlinearity=1e4
CASES
if [ "$failed" -eq 0 ]; then echo "lammps_check: all agree to $TOL"; else echo "lammps_check: FAILED"; fi
exit "$failed"
