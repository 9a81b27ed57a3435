#!/usr/bin/env python3
"""bench/tables.py - one markdown table from the run directories of the
benchmarks (each holds a results.json), e.g. the runs of core_table.py:

    python3 bench/tables.py 'bench/out/core_table*_runs/*' > table.md

Columns: alpha, h_c/h0, Lake-Thomas ratio, the finite sample against the unit
cell, the work counters and the time per Newton iteration and factorisation
(both from the same run)."""
import glob, json, os, sys


def rows_from(pattern):
    rows = []
    for d in sorted(glob.glob(pattern)):
        f = os.path.join(d, "results.json")
        if not os.path.exists(f):
            continue
        j = json.load(open(f))
        r, c = j["results"], j["case"]
        sv = r["solver"]
        it = sum(sv[k]["newton_iterations"] for k in sv)
        fac = sum(sv[k]["factorizations"] for k in sv)
        tf = sum(sv[k]["t_factor"] for k in sv)
        tt = sum(sv[k]["t_total"] for k in sv)
        cell = r["gamma0"] / r["gamma0_cell"] - 1 if r.get("gamma0_cell") else float("nan")
        rows.append(dict(lattice=c["network"]["lattice"], nl=c["strand"]["nonlinearity"],
                         layers=c["network"]["layers"], nodes=r["nodes"], dofs=r["dofs"],
                         alpha=r["alpha"], hc=r["h_c_over_h0"], lt=r["lake_thomas_ratio"],
                         cell=cell, steps=r["load_steps"], it=it, fac=fac,
                         wall=r["wall_time_s"], spi=tt / max(it, 1), spf=tf / max(fac, 1)))
    order = {"triangular": 0, "square": 1, "hexagonal": 2}
    rows.sort(key=lambda r: (order.get(r["lattice"], 9), r["nl"], r["layers"]))
    return rows


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) > 1 else 2
    rows = rows_from(sys.argv[1])
    print("| lattice | K2/K1 | layers | nodes | DOF | α | h_c/h0 | Γ0/(M U_strand) | "
          "Γ0/Γ0_cell − 1 | load steps | Newton it. | factorisations | wall [s] | "
          "s / Newton it. | s / factorisation |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['lattice']} | {r['nl']:g} | {r['layers']} | {r['nodes']} | {r['dofs']} | "
              f"{r['alpha']:.5f} | {r['hc']:.5f} | {r['lt']:.3f} | {r['cell']:+.1e} | "
              f"{r['steps']} | {r['it']} | {r['fac']} | {r['wall']:.1f} | {r['spi']:.3f} | "
              f"{r['spf']:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
