#!/usr/bin/env python3
"""report.py - regenerate doc/report.md: the scaling law from a documented sweep.

Runs (niced, resumable) the sweep examples/sweep_report.ini (three 2D lattices
x f_f x L_f x K2/K1 over the SPEC section 7 ranges) and the size sweep
examples/sweep_size.ini with `netfrac sweep`, fits alpha with `netfrac fit`,
draws the figures (`netfrac fit --plots`, `netfrac figures` for one case per
lattice), copies the PNGs to doc/figures/ and writes doc/report.md with the
sweep size, the wall time, the alpha tables and the figures.

    python3 bench/report.py [--jobs N] [--fresh]      (or: make report)

The sweeps resume: a killed run picks up where it stopped (the report then
says how many cases this invocation ran). --fresh starts them from scratch,
so the wall time is that of the whole sweep. Work files: build/report/.
"""
import argparse
import csv
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NF = ROOT / "build" / "netfrac"
WORK = ROOT / "build" / "report"
FIG = ROOT / "doc" / "figures"
REPORT = ROOT / "doc" / "report.md"
MAIN_SWEEP = ROOT / "examples" / "sweep_report.ini"
SIZE_SWEEP = ROOT / "examples" / "sweep_size.ini"
FIGURE_LAYERS = 40  # the per-run figures: one case per lattice at this size
LATTICES = ["triangular", "square", "hexagonal"]


def run(cmd, ok_codes=(0,), **kw):
    """Run a command niced, echoing it; raise on an exit code not in ok_codes."""
    print("+ " + " ".join(str(c) for c in cmd), file=sys.stderr, flush=True)
    p = subprocess.run(["nice", "-n", "10"] + [str(c) for c in cmd], **kw)
    if p.returncode not in ok_codes:
        raise subprocess.CalledProcessError(p.returncode, cmd, p.stdout, p.stderr)
    return p


def sweep(ini, out, jobs, fresh):
    """Run a sweep (resuming); return its timing: the wall time and the cases
    run of every invocation that ran cases since the sweep directory was
    made (OUT/timing.jsonl; --fresh removes the directory)."""
    if fresh and out.exists():
        shutil.rmtree(out)
    t0 = time.monotonic()
    # exit 4: the sweep completed with failed cases (counted in the report)
    p = run([NF, "sweep", ini, "--out", out, "--jobs", jobs], ok_codes=(0, 4),
            stdout=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    line = next((l for l in p.stdout.splitlines() if "recorded earlier" in l), "")
    m = re.search(r"(\d+) run now", line)
    run_now = int(m.group(1)) if m else 0
    timing = out / "timing.jsonl"
    if run_now > 0:
        with open(timing, "a") as f:
            f.write(json.dumps({"date": time.strftime("%Y-%m-%d %H:%M"), "wall_s": wall,
                                "cases_run": run_now, "jobs": jobs}) + "\n")
    hist = [json.loads(l) for l in open(timing)] if timing.exists() else []
    return {"wall_s": sum(h["wall_s"] for h in hist), "invocations": len(hist),
            "cases_run": sum(h["cases_run"] for h in hist),
            "jobs": sorted({h["jobs"] for h in hist}) or [jobs], "this_wall_s": wall,
            "this_run": run_now}


def records(path):
    with open(path) as f:
        return [json.loads(l) for l in f if l.strip()]


def machine():
    cpu = platform.processor() or "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return "%s, %d cores (shared)" % (cpu, os.cpu_count() or 1)


def git_commit():
    try:
        return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return "%.*g" % (digits, v)


def main():
    global NF
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--fresh", action="store_true", help="rerun every case")
    a = ap.parse_args()
    if not NF.exists():
        sys.exit("report.py: %s not found: build first (make build)" % NF)
    WORK.mkdir(parents=True, exist_ok=True)
    FIG.mkdir(parents=True, exist_ok=True)
    # a private copy: a rebuild of build/netfrac during the sweep cannot hit
    # the workers (they exec the program that runs the sweep)
    shutil.copy2(NF, WORK / "netfrac")
    NF = WORK / "netfrac"
    t_start = time.monotonic()

    # 1. the sweeps
    tm = sweep(MAIN_SWEEP, WORK / "sweep", a.jobs, a.fresh)
    ts = sweep(SIZE_SWEEP, WORK / "size", a.jobs, a.fresh)
    main_recs = records(WORK / "sweep" / "results.jsonl")
    size_recs = records(WORK / "size" / "results.jsonl")

    # 2. the fit and its figures
    fit = json.loads(run([NF, "fit", WORK / "sweep" / "results.jsonl", "--json", "--plots",
                          WORK / "fit"], stdout=subprocess.PIPE, text=True).stdout)
    for name in ("collapse", "alpha_loop"):
        shutil.copy(WORK / "fit" / (name + ".png"), FIG / (name + ".png"))

    # 3. per-run figures: one case per lattice
    t_fig = time.monotonic()
    for lat in LATTICES:
        out = WORK / ("figures_" + lat)
        run([NF, "figures", "--set", "network.lattice=" + lat, "--set",
             "network.layers=%d" % FIGURE_LAYERS, "--set", "case.name=figures_" + lat,
             "--out", out], stdout=subprocess.DEVNULL)
        shutil.copy(out / "network_tip.png", FIG / ("network_tip_%s.png" % lat))
        if lat == "triangular":
            shutil.copy(out / "strand_laws.png", FIG / "strand_laws.png")
            shutil.copy(out / "loading.png", FIG / "loading_triangular.png")
            shutil.copy(out / "network.png", FIG / "network_triangular.png")
    wall_fig = time.monotonic() - t_fig
    wall_total = time.monotonic() - t_start

    # 4. tables
    ok = [r for r in main_recs if r.get("outcome") == "rupture"]
    failed = [r for r in main_recs if r.get("status") != "ok"]
    case_time = sum(r.get("wall_time_s") or 0 for r in main_recs)
    ks = sorted({r["K2_over_K1"] for r in ok})
    by = defaultdict(list)  # (lattice, K2/K1) -> alpha of the f_f, L_f cases
    lt = defaultdict(list)
    hc = defaultdict(list)
    for r in ok:
        by[(r["lattice"], r["K2_over_K1"])].append(r["alpha"])
        lt[(r["lattice"], r["K2_over_K1"])].append(r["lake_thomas_ratio"])
        hc[(r["lattice"], r["K2_over_K1"])].append(r["h_c_over_h0"])
    # largest relative change of alpha and of h_c with f_f, L_f at fixed K2/K1
    scale_dev = defaultdict(float)
    hc_dev = defaultdict(float)
    for (lat, k), v in by.items():
        m = sum(v) / len(v)
        scale_dev[lat] = max(scale_dev[lat], max(abs(x / m - 1) for x in v))
        h = hc[(lat, k)]
        mh = sum(h) / len(h)
        hc_dev[lat] = max(hc_dev[lat], max(abs(x / mh - 1) for x in h))
    fxl = sorted({r["f_f"] * r["L_f"] for r in ok})
    size = defaultdict(dict)
    for r in size_recs:
        if r.get("outcome") == "rupture":
            size[r["lattice"]][r["layers"]] = r["alpha"]
    layers_list = sorted({r["layers"] for r in size_recs})

    # 5. the report
    L = []
    w = L.append
    w("# netfrac report: the scaling law Γ0/M = α f_f L_f on the 2D lattices")
    w("")
    w("Generated by `make report` (`bench/report.py`) on %s, netfrac %s (commit %s), "
      "%s. Do not edit: rerun." % (time.strftime("%Y-%m-%d"), netfrac_version(), git_commit(),
                                   machine()))
    w("")
    w("## The sweep")
    w("")
    w("`examples/sweep_report.ini`: the triangular, square and hexagonal lattices "
      "(n_loop = 3, 4, 6) × f_f ∈ {1e-9, 3.16e-5, 1} × L_f ∈ {1e-9, 3.16e-5, 1} × "
      "K2/K1 ∈ {1, 10, 100, 1e3, 1e4, 3e4} (the SPEC §7 ranges), m-FJC strands in the "
      "stress-free reference with L_f/L0 = 6 and Lx/L_f = 0.5, samples of **%d strand "
      "layers** (w0 = 2 h0, notch w0/2), h_c located to 1e-8 relative." %
      main_recs[0]["layers"] if main_recs else "(no records)")
    w("")
    w("| | |")
    w("|---|---|")
    w("| cases | %d (%d with a rupture, %d failed) |" % (len(main_recs), len(ok), len(failed)))
    w("| f_f L_f | %s … %s (%d decades) |" % (fmt(fxl[0]), fmt(fxl[-1]),
                                               round(math.log10(fxl[-1] / fxl[0]))))
    w("| wall time of the sweep | **%.0f s (%.1f min)** with %s worker processes%s |" %
      (tm["wall_s"], tm["wall_s"] / 60, "/".join(str(j) for j in tm["jobs"]),
       "" if tm["invocations"] == 1 else " (%d invocations: the sweep was resumed)" %
       tm["invocations"]))
    w("| sum of the case wall times | %.0f s (%.1f s per case) |" %
      (case_time, case_time / max(1, len(main_recs))))
    w("| size sweep (`examples/sweep_size.ini`) | %d cases, %.0f s |" % (len(size_recs),
                                                                         ts["wall_s"]))
    w("| figures of one case per lattice | %.0f s |" % wall_fig)
    w("| this `make report` | %.0f s (%d cases run, the others already recorded) |" %
      (wall_total, tm["this_run"] + ts["this_run"]))
    w("")
    w("f_f and L_f only rescale Γ0 (netfrac is unit-free): at fixed lattice and K2/K1 "
      "the nine (f_f, L_f) cases, 18 decades apart in f_f L_f, give the same α to " +
      ", ".join("**%.1e** (%s)" % (scale_dev[lat], lat) for lat in LATTICES) +
      " relative, and the same h_c/h0 to " +
      ", ".join("%.1e" % hc_dev[lat] for lat in LATTICES) + ". That is the collapse; "
      "what moves α is the topology and the strand nonlinearity K2/K1.")
    loose = [lat for lat in LATTICES if scale_dev[lat] > 1e-8]
    if loose:
        w("")
        w("Where α agrees less well than 1e-8 (%s) while h_c agrees, the difference is in "
          "the un-notched twin: round-off in the scaled units changed its adaptive load "
          "steps, and a lattice with floppy modes (the honeycomb has a mechanism per "
          "cell, SPEC §4) can end on a neighbouring equilibrium of the same h_c with a "
          "slightly different energy. Γ0 of such a lattice is path dependent at that "
          "level; read its α to about 3 digits." % ", ".join(loose))
    w("")
    w("## α per lattice (`netfrac fit`)")
    w("")
    w("Least squares of ln(Γ0/M) = ln α + ln(f_f L_f) (slope 1) over all cases of a "
      "lattice, every K2/K1 pooled; spread = standard deviation of Γ0/(M f_f L_f) over "
      "the cases (it is the K2/K1 dependence, see below); slope = free log–log slope "
      "(1 when the law holds).")
    w("")
    w("| lattice | n_loop | n | α | spread (sd) | α (LS through origin) | R² (log) | slope "
      "| max rel. dev. | α/(n_loop − 2) | Lake–Thomas ratio min … max |")
    w("|---|---|---|---|---|---|---|---|---|---|---|")
    for lat in LATTICES:
        f = fit.get(lat)
        if not f:
            continue
        w("| %s | %d | %d | **%s** | %s | %s | %s | %s | %s | %s | %s … %s |" % (
            lat, f["n_loop"], f["n"], fmt(f["alpha"]), fmt(f["ratio_sd"], 3),
            fmt(f["alpha_ls"]), fmt(f["r2"], 6), fmt(f["slope_log"], 6),
            fmt(f["max_rel_dev"], 3), fmt(f["alpha_over_n_loop_minus_2"]),
            fmt(f["lake_thomas_ratio_min"], 3), fmt(f["lake_thomas_ratio_max"], 3)))
    any_f = next(iter(fit.values()), None)
    if any_f:
        w("")
        w("α = c (n_loop − 2) through the origin over the three lattices: **c = %s, "
          "R² = %s**." % (fmt(any_f["loop_fit_c"]), fmt(any_f["loop_fit_r2"], 4)))
    w("")
    w("![collapse](figures/collapse.png)")
    w("")
    w("![alpha against n_loop - 2](figures/alpha_loop.png)")
    w("")
    w("## α against the strand nonlinearity K2/K1")
    w("")
    w("α of each (lattice, K2/K1), the same for all nine (f_f, L_f); in brackets the "
      "Lake–Thomas ratio Γ0/(M U_strand) and h_c/h0.")
    w("")
    w("| K2/K1 | " + " | ".join(LATTICES) + " |")
    w("|---|" + "---|" * len(LATTICES))
    for k in ks:
        cells = []
        for lat in LATTICES:
            v = by.get((lat, k))
            if not v:
                cells.append("-")
                continue
            cells.append("%s (%s, %s)" % (fmt(sum(v) / len(v)),
                                          fmt(sum(lt[(lat, k)]) / len(lt[(lat, k)]), 3),
                                          fmt(sum(hc[(lat, k)]) / len(hc[(lat, k)]), 4)))
        w("| %s | %s |" % (fmt(k), " | ".join(cells)))
    w("")
    w("![strand laws](figures/strand_laws.png)")
    w("")
    w("## Size dependence")
    w("")
    w("`examples/sweep_size.ini`: α at K2/K1 = 100, L_f/L0 = 6 against the number of "
      "strand layers. α is only weakly size dependent but not converged at these sizes "
      "(SPEC §2 asks for about 1,000 layers for very nonlinear strands, which needs the "
      "coarse-grained networks): read the tables above as the α of %d-layer samples." %
      (main_recs[0]["layers"] if main_recs else 0))
    w("")
    w("| layers | " + " | ".join(LATTICES) + " |")
    w("|---|" + "---|" * len(LATTICES))
    for n in layers_list:
        w("| %d | %s |" % (n, " | ".join(fmt(size[lat].get(n)) for lat in LATTICES)))
    w("")
    w("## The network at h_c")
    w("")
    w("`netfrac figures --set network.lattice=LATTICE --set network.layers=%d` (K2/K1 = "
      "100): the notched sample at the critical height, each strand coloured by its stored "
      "energy u/U_strand; the crack-tip region (the bridging strand at u = U_strand) and, "
      "for the triangular lattice, the whole sample and its loading curves." %
      FIGURE_LAYERS)
    w("")
    for lat in LATTICES:
        w("![crack tip, %s](figures/network_tip_%s.png)" % (lat, lat))
        w("")
    w("![triangular sample](figures/network_triangular.png)")
    w("")
    w("![loading](figures/loading_triangular.png)")
    w("")
    w("## Reproduce")
    w("")
    w("    make report                      # resumes the sweeps in build/report/")
    w("    python3 bench/report.py --fresh  # from scratch (the wall time above)")
    w("    build/netfrac fit build/report/sweep/results.csv   # the fit as text")
    w("")
    w("Results tables: `build/report/sweep/results.{csv,jsonl}` (one line per case: the "
      "varying keys, γ0, M, Γ0/M, α, h_c/h0, U_strand, the Lake–Thomas ratio, f_f, L_f, "
      "lattice, n_loop, wall time, outcome).")
    tmp = REPORT.with_name(".report.md.tmp")
    tmp.write_text("\n".join(L) + "\n")
    tmp.replace(REPORT)
    print("report.py: wrote %s and %s/*.png in %.0f s" % (REPORT, FIG, wall_total))


def netfrac_version():
    try:
        return subprocess.run([str(NF), "--version"], capture_output=True, text=True,
                              check=True).stdout.split()[-1]
    except (OSError, subprocess.CalledProcessError, IndexError):
        return "?"


if __name__ == "__main__":
    main()
