#!/usr/bin/env bash
# identify_bias.sh - unit cell vs finite sample in `netfrac identify`
# (methods.md §8): noise-free un-notched curves of `netfrac run` (K2/K1 = 100,
# L_f/L0 = 5) on 10-80 layers, identified on the unit cell; prints the
# identified / true - 1 of K1, K2, Lx next to gamma0/gamma0_cell - 1.
# usage: bash bench/identify_bias.sh [build/netfrac]   (about 3 minutes, niced)
set -eu
NF=$(realpath "${1:-build/netfrac}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
for lat in triangular square hexagonal; do
    for n in 10 20 40 80; do
        [ "$lat" = hexagonal ] && [ "$n" = 80 ] && continue # full honeycomb: slow
        printf '[strand]\nf_f = 1\nL_f = 1\nnonlinearity = 100\nLx_over_Lf = 0.5\nL0 = 0.2\n[network]\nlattice = %s\nlayers = %s\n[solver]\ndh_max = 0.05\n' \
            "$lat" "$n" >b.ini
        nice "$NF" run b.ini --out "b$lat$n" >/dev/null
        printf '[strand]\nf_f = 1\nL0 = 0.2\n[network]\nlattice = %s\nlayers = %s\n' "$lat" "$n" >bi.ini
        "$NF" identify bi.ini "b$lat$n/unnotched.csv" --out "i$lat$n" >/dev/null
        python3 - "$lat" "$n" <<'PY'
import json, sys
lat, n = sys.argv[1], sys.argv[2]
run = json.load(open(f'b{lat}{n}/results.json'))
t, r = run['derived'], run['results']
d = json.load(open(f'i{lat}{n}/identify.json'))['identified']
print(f"{lat:10s} {n:>3s}  K1 {d['K1']/t['K1']-1:+.2e}  K2 {d['K2']/t['K2']-1:+.2e}  "
      f"Lx {d['Lx']/t['Lx']-1:+.2e}  rms {d['rms_rel']:.1e}  "
      f"gamma0/gamma0_cell-1 {r['gamma0']/r['gamma0_cell']-1:+.1e}")
PY
    done
done
