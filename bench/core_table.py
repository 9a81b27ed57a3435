#!/usr/bin/env python3
"""bench/core_table.py - the issue #2 table: alpha, h_c/h0 and cost of full
(not coarse-grained) networks for the three 2D lattices, K2/K1 = 1, 100, 1e4,
stretch_f = 6, Lx/L_f = 0.5, layers = 40, 80, 160, 320; the same for the 3D
lattices with --lattices simple_cubic,bcc,diamond (issue #4).

Usage: python3 bench/core_table.py [--netfrac build/netfrac] [--layers 40,80]
       [--out bench/out/core_table]
Writes <out>.csv and <out>.md. Each case runs `netfrac run` in its own
directory and the numbers are read back from its results.json; the peak
resident memory of each run is GNU time's %M (when /usr/bin/time exists). Times are this
machine's; the per-iteration and per-factorisation times come from the same
run, so their ratio is meaningful even on a noisy machine.
"""
import argparse, csv, json, os, subprocess, sys, time

from coarse_study import error_text  # netfrac's message without progress lines

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--netfrac", default="build/netfrac")
    ap.add_argument("--layers", default="40,80,160,320")
    ap.add_argument("--lattices", default="triangular,square,hexagonal")
    ap.add_argument("--nonlinearity", default="1,100,10000")
    ap.add_argument("--out", default="bench/out/core_table")
    ap.add_argument("--set", action="append", default=[], help="extra --set passed on")
    a = ap.parse_args()
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    rows = []
    for lat in a.lattices.split(","):
        for nl in a.nonlinearity.split(","):
            for layers in a.layers.split(","):
                d = f"{a.out}_runs/{lat}_{nl}_{layers}"
                cmd = [a.netfrac, "run", "--out", d,
                       "--set", f"network.lattice={lat}",
                       "--set", f"network.layers={layers}",
                       "--set", f"strand.nonlinearity={nl}",
                       "--set", "strand.stretch_f=6", "--set", "strand.Lx_over_Lf=0.5"]
                for s in a.set:
                    cmd += ["--set", s]
                if os.path.exists("/usr/bin/time"):
                    cmd = ["/usr/bin/time", "-f", "peak_kb=%M"] + cmd
                t0 = time.time()
                p = subprocess.run(cmd, capture_output=True, text=True)
                peak = [l for l in p.stderr.splitlines() if l.startswith("peak_kb=")]
                peak_mb = int(peak[-1][8:]) / 1024 if peak else None
                wall = time.time() - t0
                if p.returncode != 0:
                    msg = error_text(p.stderr, 200)
                    print(f"{lat} K2/K1={nl} layers={layers}: FAILED {msg}", file=sys.stderr)
                    rows.append(dict(lattice=lat, nonlinearity=nl, layers=layers,
                                     outcome="failed: " + msg))
                    continue
                r = json.load(open(os.path.join(d, "results.json")))["results"]
                sv = r["solver"]
                it = sum(sv[k]["newton_iterations"] for k in ("notched", "unnotched"))
                fac = sum(sv[k]["factorizations"] for k in ("notched", "unnotched"))
                tf = sum(sv[k]["t_factor"] for k in ("notched", "unnotched"))
                tt = sum(sv[k]["t_total"] for k in ("notched", "unnotched"))
                row = dict(lattice=lat, nonlinearity=nl, layers=layers,
                           nodes=r["nodes"], dofs=r["dofs"], alpha=r["alpha"],
                           h_c_over_h0=r["h_c_over_h0"],
                           lake_thomas_ratio=r["lake_thomas_ratio"],
                           gamma0_vs_cell=r["gamma0"] / r["gamma0_cell"] - 1
                           if r.get("gamma0_cell") else None,
                           load_steps=r["load_steps"], newton_iterations=it,
                           factorizations=fac, wall_time_s=r["wall_time_s"],
                           s_per_newton=tt / max(it, 1), s_per_factorization=tf / max(fac, 1),
                           peak_mb=peak_mb, outcome=r["outcome"])
                rows.append(row)
                print(f"{lat:10s} K2/K1={nl:>6s} layers={layers:>4s} alpha={row['alpha']:.6g} "
                      f"h_c/h0={row['h_c_over_h0']:.6g} wall={row['wall_time_s']:.2f}s "
                      f"({wall:.2f}s with start-up)", flush=True)
    keys = ["lattice", "nonlinearity", "layers", "nodes", "dofs", "alpha", "h_c_over_h0",
            "lake_thomas_ratio", "gamma0_vs_cell", "load_steps", "newton_iterations",
            "factorizations", "wall_time_s", "s_per_newton", "s_per_factorization",
            "peak_mb", "outcome"]
    with open(a.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    def fmt(v):
        return f"{v:.6g}" if isinstance(v, float) else str(v)
    with open(a.out + ".md", "w") as f:
        f.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            f.write("| " + " | ".join(fmt(r.get(k, "")) for k in keys) + " |\n")
    print(f"wrote {a.out}.csv and {a.out}.md")

if __name__ == "__main__":
    main()
