#!/usr/bin/env bash
# Install the Debian packages netfrac needs, only those missing.
# Used by `make run` and `make test`; safe to run again.
# --petsc: also the optional PETSc/MPI backend (petsc-dev with OpenMPI,
# MUMPS, hypre, PTScotch; mpirun), as `make test` and CI use it.
set -euo pipefail
pkgs=(cmake make gcc pkg-config libsuitesparse-dev libinih-dev libcjson-dev
      libcmocka-dev liblapack-dev libopenblas0-pthread libplplot-dev plplot-driver-cairo
      libgsl-dev python3)
[ "${1:-}" = "--petsc" ] && pkgs+=(petsc-dev mpi-default-bin)
# --fuzz: clang with libFuzzer and the sanitizer runtimes (make fuzz)
[ "${1:-}" = "--fuzz" ] && pkgs+=(clang libclang-rt-14-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "netfrac: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
