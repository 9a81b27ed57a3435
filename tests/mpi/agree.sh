#!/usr/bin/env bash
# agree.sh - the PETSc backend on 1 and 2 MPI ranks gives the CHOLMOD
# backend's h_c and gamma0 to a stated relative tolerance.
# usage: bash agree.sh NETFRAC MPIEXEC TOL PETSC_SOLVER [--set k=v ...]
#   TOL: 1e-8 for the direct solver (MUMPS), the tolerance stated for the
#   iterative one. Extra arguments (the case) go to every run.
set -u
NF=${1:?usage: agree.sh NETFRAC MPIEXEC TOL PETSC_SOLVER [ARGS]}
MPIEXEC=${2:?}
TOL=${3:?}
SOLVER=${4:?}
shift 4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# as root OpenMPI wants --allow-run-as-root; a 2-core machine --oversubscribe
mpi=("$MPIEXEC" --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
failed=0
run() { # name, launcher..., then netfrac arguments
    local name=$1
    shift
    "$@" >"$tmp/$name.out" 2>"$tmp/$name.err"
    local rc=$?
    if [ $rc -ne 0 ]; then
        echo "FAIL  $name exits $rc"
        sed 's/^/      /' "$tmp/$name.err" | head -20
        failed=1
    fi
}
run cholmod "$NF" run "$@" --out "$tmp/cholmod"
run petsc1 "${mpi[@]}" -np 1 "$NF" run "$@" --set solver.backend=petsc \
    --set solver.petsc_solver="$SOLVER" --out "$tmp/petsc1"
run petsc2 "${mpi[@]}" -np 2 "$NF" run "$@" --set solver.backend=petsc \
    --set solver.petsc_solver="$SOLVER" --out "$tmp/petsc2"
[ $failed -eq 0 ] || exit 1
python3 - "$tmp" "$TOL" <<'PY' || exit 1
import json, sys
tmp, tol = sys.argv[1], float(sys.argv[2])
ref = json.load(open(f"{tmp}/cholmod/results.json"))["results"]
bad = 0
for p in ("petsc1", "petsc2"):
    r = json.load(open(f"{tmp}/{p}/results.json"))["results"]
    for k in ("h_c_over_h0", "gamma0"):
        d = abs(r[k] - ref[k]) / abs(ref[k])
        ok = d <= tol
        bad += not ok
        print(f"{'ok  ' if ok else 'FAIL'}  {p} {k} = {r[k]!r} vs cholmod {ref[k]!r}: "
              f"relative difference {d:.2e} (tolerance {tol:g})")
sys.exit(1 if bad else 0)
PY
# rank 0 alone speaks: one summary on stdout
n=$(grep -c "^netfrac .*: case" "$tmp/petsc2.out")
[ "$n" -eq 1 ] && echo "ok    one summary from 2 ranks" || { echo "FAIL  $n summaries"; exit 1; }
