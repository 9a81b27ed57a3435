#!/usr/bin/env python3
"""bench/coarse_study.py - coarse-graining (issue #3): validation against full
networks, size convergence, cost growth and the 4000-layer reference case.

Usage:
  python3 bench/coarse_study.py validate  [--layers 80,160,320] [--full-csv CSV]
                                          [--full-runs DIR] [--max-full N] [--reuse]
  python3 bench/coarse_study.py converge  [--layers 50,100,...,4000] [--reuse]
  python3 bench/coarse_study.py layout    [--layers 640,1600] [--layouts auto,x2]
  python3 bench/coarse_study.py reference
Common options: --netfrac build/netfrac --out bench/out/coarse --lattices ...
  --nonlinearity 1,100,10000 --threads N (solver.threads; default netfrac's)
  --set KEY=VALUE (any case key, every run; repeatable)
The honeycomb: --lattices hexagonal (its full networks are slow: 80 layers take
  about 5 minutes, 160 layers most of an hour on this machine).

Every run is started with --resume: one stopped by SIGTERM or SIGINT (or a
session's end, after its last timed checkpoint) continues where it was when the
same command is given again (with --reuse, finished runs are not rerun).

validate: runs each case coarse (network.coarse = auto) and full; full results
  may be taken from a core_table.csv of bench/core_table.py (same cases, full
  networks) instead of rerunning them. Writes <out>_validate.{csv,md}.
converge: alpha against h0 (layers), coarse; <out>_converge.{csv,md} and the
  plot <out>_converge.png/.svg (drawn by build/bench/plot_xy). Rows of other
  lattices already in <out>_converge.csv are kept (and plotted), so the
  lattices can be run one at a time.
layout: where no full network can be run, the coarse sample with auto's
  layout against larger layouts (fine radius R [L0] : cells per level W, or xF:
  F times the first layout) at the same size; the last layout of --layouts is
  the reference (the nearest to the full network, which is the limit
  R -> infinity). <out>_layout.{csv,md}.
reference: the triangular 4000 x 8000-layer case with the time breakdown.
Every run's wall time and peak memory (ru_maxrss of that child) are recorded;
ratios coarse/full come from runs on the same machine.
"""
import argparse, csv, json, os, re, subprocess, sys, tempfile, time

COMMON = ["--set", "strand.stretch_f=6", "--set", "strand.Lx_over_Lf=0.5"]


THREADS = []


def error_text(stderr, n=300):
    """netfrac's message from its standard error, without its progress lines
    (and GNU time's peak_kb= line, core_table.py's), at most its last n
    characters."""
    lines = [l for l in stderr.splitlines()
             if l.strip() and not l.startswith("peak_kb=")
             and not re.match(r"netfrac: \d+ s: ", l)]
    return " ".join(lines).strip()[-n:]


def run(netfrac, outdir, sets, reuse=False):
    """One netfrac run; with reuse, the results.json of an earlier run in outdir
    (its wall time is netfrac's own; its peak memory from a GNU time -v report
    beside the directory, <dir>.err or <dir>.stderr, else unknown)."""
    done = os.path.join(outdir, "results.json")
    if reuse and os.path.exists(done):
        r = json.load(open(done))["results"]
        r["wall"] = r["wall_time_s"]
        r["rss_mb"] = float("nan")
        r["reused"] = True
        # a run made by hand under GNU time -v: its report beside the directory
        for report in (os.path.realpath(outdir) + ".err", os.path.realpath(outdir) + ".stderr"):
            if os.path.exists(report):
                for line in open(report):
                    if "Maximum resident set size" in line:
                        r["rss_mb"] = int(line.split(":")[1]) / 1024
                break
        return r
    # --resume: a run killed earlier (a session's end, SIGTERM) continues from
    # its checkpoint in outdir; without one it starts from the beginning
    cmd = [netfrac, "run", "--out", outdir, "--resume"]
    for s in COMMON + THREADS + sets:
        cmd.append(s)
    t0 = time.time()
    # output to files, not pipes: a long run's progress lines cannot fill a
    # pipe nobody reads while wait4 waits
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        p = subprocess.Popen(cmd, stdout=out, stderr=err, text=True)
        _, status, ru = os.wait4(p.pid, 0)
        err.seek(0)
        message = error_text(err.read())
    wall = time.time() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        return dict(outcome="failed: " + message, wall=wall, rss_mb=ru.ru_maxrss / 1024)
    r = json.load(open(os.path.join(outdir, "results.json")))["results"]
    r["wall"] = r.get("wall_time_s", wall)  # netfrac's: includes the time before a resume
    r["rss_mb"] = ru.ru_maxrss / 1024
    return r


def sets_for(lat, nl, layers, coarse):
    s = ["--set", f"network.lattice={lat}", "--set", f"strand.nonlinearity={nl}",
         "--set", f"network.layers={layers}"]
    if coarse:
        s += ["--set", "network.coarse=auto"]
    return s


def write_table(path, rows, keys):
    with open(path + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    fmt = lambda v: f"{v:.6g}" if isinstance(v, float) else str(v)
    with open(path + ".md", "w") as f:
        f.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            f.write("| " + " | ".join(fmt(r.get(k, "")) for k in keys) + " |\n")
    print(f"wrote {path}.csv and {path}.md")


def validate(a):
    full_known = {}
    if a.full_csv and os.path.exists(a.full_csv):
        for r in csv.DictReader(open(a.full_csv)):
            if r.get("outcome") == "rupture":
                full_known[(r["lattice"], r["nonlinearity"], r["layers"])] = r
    rows = []
    for lat in a.lattices.split(","):
        for nl in a.nonlinearity.split(","):
            for layers in a.layers.split(","):
                c = run(a.netfrac, f"{a.out}_runs/c_{lat}_{nl}_{layers}",
                        sets_for(lat, nl, layers, True), a.reuse)
                k = (lat, nl, layers)
                known_json = os.path.join(a.full_runs, f"{lat}_{nl}_{layers}", "results.json")
                if k not in full_known and os.path.exists(known_json):
                    jr = run(a.netfrac, os.path.dirname(known_json), [], reuse=True)
                    full_known[k] = dict(h_c_over_h0=jr["h_c_over_h0"], alpha=jr["alpha"],
                                         nodes=jr["nodes"], wall_time_s=jr["wall_time_s"],
                                         rss_mb=jr["rss_mb"], source="--full-runs")
                if k not in full_known and int(layers) > a.max_full:
                    rows.append(dict(lattice=lat, nonlinearity=nl, layers=layers,
                                     nodes_coarse=c.get("nodes"),
                                     h_c_coarse=c.get("h_c_over_h0"),
                                     alpha_coarse=c.get("alpha"), wall_coarse=c["wall"],
                                     full_from="not run (above --max-full)", ok=""))
                    print(rows[-1], flush=True)
                    continue
                if k in full_known:
                    fr = full_known[k]
                    f = dict(h_c_over_h0=float(fr["h_c_over_h0"]), alpha=float(fr["alpha"]),
                             nodes=int(fr["nodes"]), wall=float(fr["wall_time_s"]),
                             rss_mb=float(fr.get("rss_mb") or fr.get("peak_mb") or "nan"),
                             source=fr.get("source", "core_table"))
                else:
                    f = run(a.netfrac, f"{a.out}_runs/f_{lat}_{nl}_{layers}",
                            sets_for(lat, nl, layers, False), a.reuse)
                    f["source"] = "earlier run" if f.get("reused") else "this run"
                row = dict(lattice=lat, nonlinearity=nl, layers=layers)
                if "alpha" in c and "alpha" in f:
                    row.update(nodes_coarse=c["nodes"], nodes_full=f["nodes"],
                               h_c_coarse=c["h_c_over_h0"], h_c_full=f["h_c_over_h0"],
                               dh_c_rel=c["h_c_over_h0"] / f["h_c_over_h0"] - 1,
                               alpha_coarse=c["alpha"], alpha_full=f["alpha"],
                               dgamma0_rel=c["alpha"] / f["alpha"] - 1,
                               wall_coarse=c["wall"], wall_full=f["wall"],
                               rss_coarse_mb=c["rss_mb"], rss_full_mb=f["rss_mb"],
                               full_from=f["source"],
                               ok=abs(c["h_c_over_h0"] / f["h_c_over_h0"] - 1) < 5e-3 and
                               abs(c["alpha"] / f["alpha"] - 1) < 1e-2)
                else:
                    row.update(ok=False, full_from=f.get("outcome", f.get("source")),
                               alpha_coarse=c.get("alpha", c.get("outcome")))
                rows.append(row)
                print(row, flush=True)
    write_table(a.out + "_validate", rows,
                ["lattice", "nonlinearity", "layers", "nodes_coarse", "nodes_full",
                 "h_c_coarse", "h_c_full", "dh_c_rel", "alpha_coarse", "alpha_full",
                 "dgamma0_rel", "wall_coarse", "wall_full", "rss_coarse_mb", "rss_full_mb",
                 "full_from", "ok"])


def converge(a):
    rows = []
    lattices = a.lattices.split(",")
    if os.path.exists(a.out + "_converge.csv"):
        for r in csv.DictReader(open(a.out + "_converge.csv")):
            if (r["lattice"] in lattices and r["nonlinearity"] in a.nonlinearity.split(",")
                    and r["layers"] in a.layers.split(",")):
                continue  # run again below
            for k in ("alpha", "h_c_over_h0", "wall_s", "rss_mb"):
                r[k] = float(r[k]) if r.get(k) not in (None, "") else None
            r["layers"] = int(r["layers"])
            r["nodes"] = int(r["nodes"]) if r.get("nodes") else None
            rows.append(r)
    for lat in a.lattices.split(","):
        for nl in a.nonlinearity.split(","):
            for layers in a.layers.split(","):
                r = run(a.netfrac, f"{a.out}_runs/v_{lat}_{nl}_{layers}",
                        sets_for(lat, nl, layers, True), a.reuse)
                row = dict(lattice=lat, nonlinearity=nl, layers=int(layers),
                           alpha=r.get("alpha"), h_c_over_h0=r.get("h_c_over_h0"),
                           nodes=r.get("nodes"), wall_s=r["wall"], rss_mb=r["rss_mb"],
                           outcome=r.get("outcome"))
                rows.append(row)
                print(row, flush=True)
    write_table(a.out + "_converge", rows, ["lattice", "nonlinearity", "layers", "alpha",
                                            "h_c_over_h0", "nodes", "wall_s", "rss_mb",
                                            "outcome"])
    plot = os.path.join(os.path.dirname(a.netfrac), "bench", "plot_xy")
    if os.path.exists(plot):
        args = [plot, a.out + "_converge", "alpha against sample size (coarse-grained)",
                "layers in h#d0#u", "#ga"]
        al = [r["alpha"] for r in rows if r["alpha"]]
        if al:  # headroom: the legend sits in the top left corner
            args += [f"ymin={0.8 * min(al):.3g}", f"ymax={max(al) + 1.3 * (max(al) - min(al)):.3g}"]
        series = []
        for r in rows:
            if (r["lattice"], str(r["nonlinearity"])) not in series:
                series.append((r["lattice"], str(r["nonlinearity"])))
        for lat, nl in series:
            pts = [(r["layers"], r["alpha"]) for r in rows
                   if r["lattice"] == lat and str(r["nonlinearity"]) == nl and r["alpha"]]
            args.append(f"{lat} K2/K1={nl}:" + ";".join(f"{x},{y}" for x, y in pts))
        subprocess.run(args, check=False)


def layout(a):
    rows = []
    layouts = a.layouts.split(",")
    for lat in a.lattices.split(","):
        for nl in a.nonlinearity.split(","):
            for layers in a.layers.split(","):
                res = []
                for lay in layouts:
                    sets = sets_for(lat, nl, layers, True)
                    if lay.startswith("x"):  # a multiple of the first run's layout
                        f = float(lay[1:])
                        lay = (f"{res[0]['coarse_fine_radius'] * f:g}:"
                               f"{res[0]['coarse_level_width'] * f:g}")
                    if lay != "auto":
                        R, W = lay.split(":")
                        sets += ["--set", f"network.coarse_fine_radius={R}",
                                 "--set", f"network.coarse_level_width={W}"]
                    name = lay.replace(":", "_")
                    res.append(run(a.netfrac, f"{a.out}_runs/l_{lat}_{nl}_{layers}_{name}",
                                   sets, a.reuse))
                ref = res[-1]
                for lay, r in zip(layouts, res):
                    row = dict(lattice=lat, nonlinearity=nl, layers=layers, layout=lay,
                               fine_radius=r.get("coarse_fine_radius"),
                               level_width=r.get("coarse_level_width"),
                               nodes=r.get("nodes"), h_c_over_h0=r.get("h_c_over_h0"),
                               alpha=r.get("alpha"), wall_s=r["wall"], rss_mb=r["rss_mb"],
                               outcome=r.get("outcome"))
                    if r.get("alpha") is not None and ref.get("alpha") is not None:
                        row.update(dh_c_rel=r["h_c_over_h0"] / ref["h_c_over_h0"] - 1,
                                   dgamma0_rel=r["alpha"] / ref["alpha"] - 1)
                    rows.append(row)
                    print(row, flush=True)
    write_table(a.out + "_layout", rows,
                ["lattice", "nonlinearity", "layers", "layout", "fine_radius",
                 "level_width", "nodes", "h_c_over_h0", "alpha", "dh_c_rel", "dgamma0_rel",
                 "wall_s", "rss_mb", "outcome"])


def reference(a):
    r = run(a.netfrac, a.out + "_runs/reference",
            ["--set", "network.lattice=triangular", "--set", "network.layers=4000",
             "--set", "strand.nonlinearity=100", "--set", "network.coarse=auto"])
    with open(a.out + "_reference.md", "w") as f:
        f.write("| quantity | value |\n|---|---|\n")
        for k in ("nodes", "strands", "dofs", "alpha", "gamma0_over_M", "h_c_over_h0",
                  "lake_thomas_ratio", "load_steps", "newton_iterations", "factorizations",
                  "wall_time_s"):
            f.write(f"| {k} | {r.get(k)} |\n")
        f.write(f"| peak memory [MB] | {r['rss_mb']:.0f} |\n")
        for ph in ("notched", "unnotched"):
            s = r["solver"][ph]
            f.write(f"| {ph}: assembly / factorisation / solves / line search / total [s] | "
                    f"{s['t_assembly']:.2f} / {s['t_factor']:.2f} / {s['t_solve']:.2f} / "
                    f"{s['t_linesearch']:.2f} / {s['t_total']:.2f} |\n")
    print(open(a.out + "_reference.md").read())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["validate", "converge", "layout", "reference"])
    ap.add_argument("--netfrac", default="build/netfrac")
    ap.add_argument("--out", default="bench/out/coarse")
    ap.add_argument("--lattices", default="triangular,square")
    ap.add_argument("--nonlinearity", default="1,100,10000")
    ap.add_argument("--layers", default=None)
    ap.add_argument("--full-csv", default="bench/out/core_table.csv")
    ap.add_argument("--full-runs", default="bench/out/core_table_runs",
                    help="directory of core_table.py runs to take full results from")
    ap.add_argument("--max-full", type=int, default=160,
                    help="largest layers for which a missing full run is run here")
    ap.add_argument("--layouts", default="auto,x2",
                    help="layout: fine radius:level width pairs, auto, or xF (F times the "
                         "first layout's radius and width); the last is the reference")
    ap.add_argument("--reuse", action="store_true",
                    help="take the results of runs already in the run directories "
                         "(validate: the coarse and full runs; converge, layout)")
    ap.add_argument("--threads", type=int, default=None,
                    help="solver.threads of every run (default: netfrac's, all cores)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a case key for every run, coarse and full (repeatable), "
                         "e.g. solver.max_newton=1000 for diamond")
    a = ap.parse_args()
    if a.threads is not None:
        THREADS.extend(["--set", f"solver.threads={a.threads}"])
    for kv in a.set:
        THREADS.extend(["--set", kv])
    if a.layers is None:
        a.layers = {"validate": "80,160,320", "converge": "50,100,200,400,800,1600,4000",
                    "layout": "640,1600", "reference": ""}[a.mode]
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    {"validate": validate, "converge": converge, "layout": layout,
     "reference": reference}[a.mode](a)


if __name__ == "__main__":
    main()
