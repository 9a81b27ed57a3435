#!/usr/bin/env python3
"""petsc_study.py - the PETSc/MPI backend against CHOLMOD on this machine
(doc/cluster.md): wall time and peak memory per rank for P = 1, 2 ranks,
direct (MUMPS) and iterative (CG + GAMG), with CHOLMOD in the same run as
the baseline, and the relative differences of h_c and gamma0.

Each configuration is one `netfrac run` (niced); every rank runs under
GNU time, which writes that rank's peak resident set size. Results go to
bench/out/petsc_study.jsonl (one line per run, appended, resumable) and a
Markdown table on stdout.

usage: python3 bench/petsc_study.py [--layers 40,80,160] [--lattice triangular]
           [--configs cholmod,direct1,direct2,iter1,iter2] [--set k=v ...]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NF = os.path.join(ROOT, "build", "netfrac")
OUT = os.path.join(ROOT, "bench", "out")

CONFIGS = {
    "cholmod": (0, None),
    "direct1": (1, "direct"),
    "direct2": (2, "direct"),
    "iter1": (1, "iterative"),
    "iter2": (2, "iterative"),
}


def mpi_prefix(ranks):
    cmd = ["mpirun", "--oversubscribe", "-np", str(ranks)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd


def run_one(lattice, layers, name, sets):
    ranks, solver = CONFIGS[name]
    tmp = tempfile.mkdtemp(prefix="nf_petsc_study_")
    out = os.path.join(tmp, "out")
    args = [NF, "run", "--set", f"network.lattice={lattice}", "--set",
            f"network.layers={layers}", "--set", "output.curves=false", "--out", out]
    for s in sets:
        args += ["--set", s]
    if solver:
        args += ["--set", "solver.backend=petsc", "--set", f"solver.petsc_solver={solver}"]
    # every rank under GNU time: its own peak RSS in mem.<rank>
    wrapped = ["sh", "-c",
               'exec /usr/bin/time -f %M -o "$0/mem.${OMPI_COMM_WORLD_RANK:-0}" "$@"',
               tmp] + args
    cmd = ["nice"] + (mpi_prefix(ranks) if ranks else []) + wrapped
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    row = {"lattice": lattice, "layers": layers, "config": name, "ranks": max(ranks, 1),
           "solver": solver or "cholmod", "sets": sets, "exit": p.returncode,
           "wall_s": wall}
    mems = []
    for r in range(max(ranks, 1)):
        try:
            with open(os.path.join(tmp, f"mem.{r}")) as f:
                mems.append(int(f.read().split()[-1]) / 1024.0)
        except (OSError, ValueError, IndexError):
            pass
    row["peak_mb_per_rank"] = mems
    try:
        with open(os.path.join(out, "results.json")) as f:
            res = json.load(f)["results"]
        for k in ("h_c_over_h0", "gamma0", "nodes", "newton_iterations", "wall_time_s"):
            row[k] = res[k]
    except (OSError, KeyError, ValueError):
        row["stderr"] = p.stderr[-500:]
    shutil.rmtree(tmp, ignore_errors=True)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--layers", default="40,80,160")
    ap.add_argument("--lattice", default="triangular")
    ap.add_argument("--configs", default="cholmod,direct1,direct2,iter1,iter2")
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    log = os.path.join(OUT, "petsc_study.jsonl")
    rows = []
    for layers in [int(x) for x in a.layers.split(",")]:
        base = None
        for name in a.configs.split(","):
            row = run_one(a.lattice, layers, name, a.set)
            with open(log, "a") as f:
                f.write(json.dumps(row) + "\n")
            rows.append(row)
            if name == "cholmod":
                base = row
            print(json.dumps(row), file=sys.stderr)
            if base and name != "cholmod" and "gamma0" in row and "gamma0" in base:
                row["dh_c"] = abs(row["h_c_over_h0"] / base["h_c_over_h0"] - 1)
                row["dgamma0"] = abs(row["gamma0"] / base["gamma0"] - 1)
                row["time_ratio"] = row["wall_s"] / base["wall_s"]
                row["mem_ratio"] = max(row["peak_mb_per_rank"]) / max(
                    base["peak_mb_per_rank"])
    print("| lattice | layers | nodes | backend | P | wall [s] | / cholmod | peak MB per rank "
          "| / cholmod | Newton its | rel. diff h_c | rel. diff gamma0 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        mem = ", ".join(f"{m:.0f}" for m in r["peak_mb_per_rank"])
        print(f"| {r['lattice']} | {r['layers']} | {r.get('nodes', '-')} | {r['solver']} | "
              f"{r['ranks']} | {r['wall_s']:.1f} | {r.get('time_ratio', 1):.2f} | {mem} | "
              f"{r.get('mem_ratio', 1):.2f} | {r.get('newton_iterations', '-')} | "
              f"{r.get('dh_c', 0):.1e} | {r.get('dgamma0', 0):.1e} |"
              + ("" if r["exit"] == 0 else f" exit {r['exit']}"))


if __name__ == "__main__":
    main()
