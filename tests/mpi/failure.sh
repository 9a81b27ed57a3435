#!/usr/bin/env bash
# failure.sh - a KSP that cannot converge (-ksp_max_it 1) is handled like a
# serial Newton failure on every rank: restarts with larger shifts, load
# steps cut, then a clear stop (exit 3) naming PETSc's converged reasons,
# printed once, nothing written.
# usage: bash failure.sh NETFRAC MPIEXEC
set -u
NF=${1:?usage: failure.sh NETFRAC MPIEXEC}
MPIEXEC=${2:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mpi=("$MPIEXEC" --oversubscribe -np 2)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
"${mpi[@]}" "$NF" run --set network.layers=6 --set solver.backend=petsc \
    --set solver.petsc_solver=iterative --set solver.dh_min=2e-3 --out "$tmp/out" \
    -ksp_max_it 1 -ksp_rtol 1e-14 >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
failed=0
[ $rc -eq 3 ] && echo "ok    exit 3 (no answer)" || { echo "FAIL  exit $rc"; failed=1; }
grep -q "PETSc KSP DIVERGED_ITS" "$tmp/stderr" \
    && echo "ok    message names the KSP reason" || { echo "FAIL  message"; failed=1; }
n=$(grep -c "^netfrac: diverged" "$tmp/stderr")
[ "$n" -eq 1 ] && echo "ok    reported once" || { echo "FAIL  reported $n times"; failed=1; }
[ ! -e "$tmp/out/results.json" ] && echo "ok    nothing written" || { echo "FAIL  wrote results"; failed=1; }
sed 's/^/      /' "$tmp/stderr" | head -5
exit $failed
