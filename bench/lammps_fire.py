#!/usr/bin/env python3
"""lammps_fire.py - netfrac against LAMMPS's FIRE minimiser on the same
quasi-static load path, side by side (issue 17's "LAMMPS FIRE" target).

netfrac side: `netfrac run --set solver.threads=1 [--set ...]`, the whole
process timed (wall, and CPU user+sys from wait4), REPEATS times; the
notched sample's load path (notched.csv: one row per loading equilibrium,
in the order solved) and the counters are read from its outputs.

LAMMPS side: `netfrac export-lammps --affine` writes the notched network at
the affine stretch to h_c; it is mapped back to the reference (h = h0) and
every bond is checked to be at its rest length m L0 (else: failure). A
LAMMPS input then replays netfrac's notched path: from the reference, for
each h of notched.csv in order, the previous equilibrium is stretched
affinely so that the top grip lands at h and the bottom stays
(`displace_atoms all ramp`, then the top grip set to y = h exactly), and
`min_style fire` + `minimize 0.0 FTOL ...` finds the equilibrium with the
grips and sides held by the exported fixes. The grip force is the y force
that `fix setforce` removes from the top grip (its vector output, sign
flipped to a tension); the FIRE iterations are LAMMPS's own minimisation
stats. FTOL = ftol * f_f, f_f read from netfrac's results.json. LAMMPS's
ftol bounds the 2-norm of the whole force vector (min_modify norm two, the
default), netfrac's residual_tol bounds max |g|; since max|g| <= |g|_2,
LAMMPS's criterion is at least as strict at the same number.

FIRE's time step (LAMMPS's `timestep`; FIRE's other settings stay LAMMPS's
defaults) is tuned first: each of DTS on the first SCAN_STEPS load steps;
the fastest (CPU) that converges on all of them is run on the whole path
(if it fails there, the next fastest), and so, once each, is every time
step of FULL_DTS; the fastest of these on the whole path is the one timed.
The later load steps are larger and stiffer than the first few, so the
scan on the first ones alone need not pick the best one for the path.

The two runs must be the same test: LAMMPS's grip force at each h must match
netfrac's force column; the maximum relative difference (rows whose force is
above 1e-3 of the largest) is reported and checked against --force-rtol
before any timing is quoted.

Also timed at the chosen time step (REPEATS times each): a looser ftol
(--loose, in f_f) and netfrac's own criterion, `min_modify norm inf` (the
largest force component) at the same ftol (--also-norm).

Output: a table on stdout and OUT/lammps_fire.json (default
bench/out/lammps_fire). LAMMPS runs serial (OMP_NUM_THREADS=1), as netfrac.
usage: python3 bench/lammps_fire.py [--netfrac build/netfrac] [--set k=v ...]
           [--out DIR] [--repeats 3] [--dts 0.005,0.01,...] [--scan-steps 6]
           [--full-dts 0.02,0.025,...,0.2] [--ftol 1e-9] [--loose 1e-7]
           [--also-norm inf] [--prefix N]
"""
import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def die(msg):
    print("lammps_fire: " + msg, file=sys.stderr)
    sys.exit(1)


def ensure_lammps(lmp):
    if shutil.which(lmp):
        return
    print("lammps_fire: installing Debian's lammps package", file=sys.stderr)
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    cmd = sudo + ["apt-get", "install", "-y", "-qq", "--no-install-recommends", "lammps"]
    if subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL).returncode != 0:
        subprocess.run(sudo + ["apt-get", "update", "-qq"], env=env)
        if subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL).returncode != 0:
            die("cannot install lammps")
    if not shutil.which(lmp):
        die("lammps installed but '%s' is not on PATH" % lmp)


def serial_env():
    return dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")


def timed(cmd, cwd=None, stdout=None, timeout=None):
    """Run cmd; return (exit code, wall s, user+sys CPU s) of the whole process
    (wait4: the child and the descendants it reaped). timeout: kill after it
    (exit code None)."""
    out = open(stdout, "w") if stdout else subprocess.DEVNULL
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT,
                         env=serial_env())
    killed = False
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid == p.pid:
            break
        if timeout is not None and time.perf_counter() - t0 > timeout:
            p.kill()
            killed = True
            pid, status, ru = os.wait4(p.pid, 0)
            break
        time.sleep(0.002)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if stdout:
        out.close()
    return (None if killed else p.returncode), wall, ru.ru_utime + ru.ru_stime


# ---------------------------------------------------------------- netfrac side

def netfrac_once(nf, sets, out):
    if os.path.exists(out):
        shutil.rmtree(out)
    cmd = [nf, "run", "--out", out, "--set", "solver.threads=1"]
    for s in sets:
        cmd += ["--set", s]
    rc, wall, cpu = timed(cmd, stdout=out + ".log")
    if rc != 0:
        die("netfrac run failed (exit %s), see %s.log" % (rc, out))
    with open(os.path.join(out, "results.json")) as f:
        res = json.load(f)
    path = []
    with open(os.path.join(out, "notched.csv")) as f:
        head = f.readline().strip().split(",")
        ih, iF = head.index("h"), head.index("force")
        for line in f:
            p = line.strip().split(",")
            if len(p) >= 2:
                path.append((float(p[ih]), float(p[iF])))
    return wall, cpu, res, path


# ----------------------------------------------------------------- the export

def read_export(d, h0):
    """The exported data file mapped back to the reference: returns the data
    file's lines with reference positions, and a summary."""
    with open(os.path.join(d, "network.data")) as f:
        lines = f.read().split("\n")
    m = re.search(r"h = ([0-9.eE+-]+)", lines[0])
    if not m:
        die("no 'h = ' in the data file's title line")
    h = float(m.group(1))
    n_atoms = int(lines[2].split()[0])
    ia = lines.index("Atoms # bond") + 2
    ib = lines.index("Bonds") + 2
    n_bonds = int(lines[4].split()[0])
    atoms = {}
    for k in range(ia, ia + n_atoms):
        p = lines[k].split()
        atoms[int(p[0])] = [int(p[2]), float(p[3]), float(p[4])]
    ybot = min(a[2] for a in atoms.values())
    lam = (h - ybot) / (h0 - ybot)
    for k in range(ia, ia + n_atoms):
        p = lines[k].split()
        i = int(p[0])
        yref = ybot + (atoms[i][2] - ybot) / lam
        atoms[i][2] = yref
        p[4] = repr(yref)
        lines[k] = " ".join(p)
    # rest lengths per bond type: m L0 (table comments)
    with open(os.path.join(d, "strand.table")) as f:
        table = f.read()
    L0 = float(re.search(r"L0 = ([0-9.eE+-]+)", table).group(1))
    f_f = float(re.search(r"f_f = ([0-9.eE+-]+)", table).group(1))
    spans = [float(s) for s in re.findall(r"# span m = ([0-9.eE+-]+)", table)]
    worst = 0.0
    for k in range(ib, ib + n_bonds):
        _, t, a, b = (int(x) for x in lines[k].split())
        xa, ya = atoms[a][1:]
        xb, yb = atoms[b][1:]
        r = math.hypot(xb - xa, yb - ya)
        rest = spans[t - 1] * L0
        worst = max(worst, abs(r - rest) / rest)
    if worst > 1e-12:
        die("the exported network mapped back to h0 is not at rest: a bond is "
            "%.3g off its rest length m L0 (relative)" % worst)
    tops = [a[2] for a in atoms.values() if a[0] == 3]
    if max(tops) - min(tops) > 1e-12 * h0 or abs(max(tops) - h0) > 1e-12 * h0:
        die("the top grip is not at y = h0 after the mapping")
    # the title: say it is the reference now
    lines[0] = "LAMMPS data file: netfrac's notched sample at the reference h = h0 = %r " \
               "(mapped back from the export's affine stretch to h = %r)" % (h0, h)
    return lines, {"atoms": n_atoms, "bonds": n_bonds, "h_export": h, "ybot": ybot,
                   "L0": L0, "f_f": f_f, "max_rest_length_rel_error": worst}


def header_from(d):
    """in.minimize's set-up (units .. fixes, neighbour settings), without its
    minimiser and prints."""
    out = []
    with open(os.path.join(d, "in.minimize")) as f:
        for line in f:
            s = line.strip()
            if s.startswith("#") or not s:
                continue
            if s.startswith(("thermo", "min_style", "minimize", "variable", "print")):
                continue
            if s.startswith("read_data"):
                s = "read_data network_ref.data"
            out.append(s)
    return out


def write_replay(work, header, path, dt, ftol_abs, norm, maxiter):
    """LAMMPS input replaying the load path (list of h) from the reference."""
    L = ["# netfrac's notched load path replayed with FIRE (bench/lammps_fire.py)"]
    L += header
    L += ["thermo_style custom step pe fnorm", "thermo 0",
          "thermo_modify norm no format float %.15g",
          "min_style fire", "min_modify norm %s" % norm, "timestep %r" % dt]
    hprev = path[0]
    for i, h in enumerate(path):
        if i > 0:
            L.append("displace_atoms all ramp y 0.0 %r y %r %r units box"
                     % (h - hprev, YBOT, hprev))
            L.append("set group top y %r" % h)
        L.append("minimize 0.0 %r %d %d" % (ftol_abs, maxiter, maxiter))
        L.append('print "NFSTEP %d %r $(step) $(f_hold_top[2]:%%.17g) '
                 '$(f_hold_bottom[2]:%%.17g) $(fnorm:%%.6g)"' % (i, h))
        hprev = h
    with open(os.path.join(work, "in.replay"), "w") as f:
        f.write("\n".join(L) + "\n")


def lammps_once(lmp, work, timeout):
    scr = os.path.join(work, "screen.txt")
    rc, wall, cpu = timed([lmp, "-in", "in.replay", "-log", "none", "-screen", scr],
                          cwd=work, timeout=timeout)
    with open(scr) as f:
        text = f.read()
    crit = re.findall(r"Stopping criterion = (.*)", text)
    its = [int(a) for a, b in re.findall(r"Iterations, force evaluations = (\d+) (\d+)",
                                         text)]
    evals = [int(b) for a, b in re.findall(r"Iterations, force evaluations = (\d+) (\d+)",
                                           text)]
    steps = []
    for m in re.finditer(r"^NFSTEP (\d+) (\S+) (\d+) (\S+) (\S+) (\S+)", text, re.M):
        steps.append({"h": float(m.group(2)), "force": -float(m.group(4)),
                      "force_bottom": float(m.group(5)), "fnorm": float(m.group(6))})
    ok = (rc == 0 and len(steps) == len(crit) and
          all(c.strip() == "force tolerance" for c in crit))
    return {"rc": rc, "wall": wall, "cpu": cpu, "criteria": crit, "iterations": its,
            "force_evaluations": evals, "steps": steps, "ok": ok,
            "timed_out": rc is None}


def force_agreement(path_nf, steps):
    fmax = max(abs(f) for _, f in path_nf)
    worst, worst_i, rows = 0.0, -1, []
    for i, ((h, f), s) in enumerate(zip(path_nf, steps)):
        rel = abs(s["force"] - f) / abs(f) if f != 0 else float("inf")
        rows.append({"h": h, "netfrac": f, "lammps": s["force"],
                     "lammps_bottom": s["force_bottom"], "rel": rel})
        if abs(f) > 1e-3 * fmax and rel > worst:
            worst, worst_i = rel, i
    return worst, worst_i, rows


YBOT = 0.0


def main():
    global YBOT
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--netfrac", default=os.path.join(ROOT, "build", "netfrac"))
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--out", default=os.path.join(HERE, "out", "lammps_fire"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--dts", default="0.005,0.01,0.02,0.05,0.1,0.2,0.5")
    ap.add_argument("--scan-steps", type=int, default=6,
                    help="load steps (rows of notched.csv) of the time-step scan")
    ap.add_argument("--ftol", type=float, default=1e-9, help="in units of f_f")
    ap.add_argument("--loose", type=float, default=1e-7,
                    help="also time this ftol (units of f_f); 0: skip")
    ap.add_argument("--norm", default="two", choices=["two", "max", "inf"],
                    help="LAMMPS min_modify norm (two: the 2-norm, the default)")
    ap.add_argument("--prefix", type=int, default=0,
                    help="LAMMPS replays only the first N rows of the path (0: all); "
                         "a test aid: netfrac still runs whole, so the ratio is not "
                         "the benchmark's then")
    ap.add_argument("--maxiter", type=int, default=10000000)
    ap.add_argument("--timeout", type=float, default=1200.0,
                    help="seconds for one whole LAMMPS run before it is stopped")
    ap.add_argument("--force-rtol", type=float, default=1e-5)
    ap.add_argument("--full-dts", default="0.02,0.025,0.03,0.035,0.04,0.05,0.07,0.2",
                    help="time steps also run once on the whole path (the fastest "
                         "there is used); empty: none")
    ap.add_argument("--also-norm", default="inf",
                    help="also time ftol with this min_modify norm (inf: max |f_i|, "
                         "netfrac's own criterion); empty: skip")
    a = ap.parse_args()

    ensure_lammps(a.lmp)
    nf = os.path.abspath(a.netfrac)
    if not os.access(nf, os.X_OK):
        die("no netfrac at %s (build it first)" % nf)
    os.makedirs(a.out, exist_ok=True)
    out = os.path.abspath(a.out)
    report = {"command": " ".join(["python3", "bench/lammps_fire.py"] + sys.argv[1:]),
              "sets": a.sets, "repeats": a.repeats}

    # --- netfrac, REPEATS times
    nf_runs = []
    for k in range(a.repeats):
        wall, cpu, res, path = netfrac_once(nf, a.sets, os.path.join(out, "netfrac"))
        nf_runs.append({"wall": wall, "cpu": cpu})
        print("netfrac run %d: wall %.3f s, cpu %.3f s" % (k + 1, wall, cpu), flush=True)
    r = res["results"]
    solv = r["solver"]
    h0 = r["h0"]
    f_f = res["derived"]["f_f"]
    resid = res["case"]["solver"]["residual_tol"]
    report["netfrac"] = {
        "runs": nf_runs,
        "wall_median_s": statistics.median(x["wall"] for x in nf_runs),
        "cpu_median_s": statistics.median(x["cpu"] for x in nf_runs),
        "h_c": r["h_c"], "h_c_over_h0": r["h_c_over_h0"], "h0": h0,
        "nodes": r["nodes"], "strands": r["strands"], "dofs": r["dofs"],
        "load_steps": r["load_steps"], "newton_iterations": r["newton_iterations"],
        "factorizations": r["factorizations"],
        "notched": {k: solv["notched"][k] for k in
                    ("load_steps", "newton_iterations", "factorizations")},
        "unnotched": {k: solv["unnotched"][k] for k in
                      ("load_steps", "newton_iterations", "factorizations")},
        "notched_path_rows": len(path),
        "residual_tol_over_f_f": resid, "f_f": f_f,
        "criterion": "max |g| < residual_tol * f_f (and Newton step < newton_tol)",
    }

    # --- the export, mapped back to the reference
    ex = os.path.join(out, "export")
    if os.path.exists(ex):
        shutil.rmtree(ex)
    cmd = [nf, "export-lammps", "--affine", "--out", ex, "--set", "solver.threads=1"]
    for s in a.sets:
        cmd += ["--set", s]
    if subprocess.run(cmd, stdout=subprocess.DEVNULL, env=serial_env()).returncode != 0:
        die("netfrac export-lammps failed")
    lines, summ = read_export(ex, h0)
    if abs(summ["f_f"] - f_f) > 1e-12 * f_f:
        die("f_f of the table (%r) is not results.json's (%r)" % (summ["f_f"], f_f))
    YBOT = summ["ybot"]
    report["export"] = summ
    print("export: %d atoms, %d bonds; mapped back to h0, every bond at m L0 to %.1e"
          % (summ["atoms"], summ["bonds"], summ["max_rest_length_rel_error"]), flush=True)
    work = os.path.join(out, "lammps")
    if os.path.exists(work):
        shutil.rmtree(work)
    os.makedirs(work)
    with open(os.path.join(work, "network_ref.data"), "w") as f:
        f.write("\n".join(lines))
    shutil.copy(os.path.join(ex, "strand.table"), work)
    header = header_from(ex)

    hs = [h for h, _ in path]
    path_nf = path
    if a.prefix > 0:
        hs, path_nf = hs[:a.prefix], path[:a.prefix]
        report["prefix_rows"] = a.prefix
    ftol_abs = a.ftol * f_f
    report["lammps"] = {"ftol_over_f_f": a.ftol, "ftol": ftol_abs, "norm": a.norm,
                        "min_style": "fire (LAMMPS defaults but the time step)",
                        "path_rows": len(hs)}

    # --- time-step scan on the first SCAN_STEPS rows
    dts = [float(x) for x in a.dts.split(",")]
    scan = []
    nscan = min(a.scan_steps, len(hs))
    for dt in dts:
        write_replay(work, header, hs[:nscan], dt, ftol_abs, a.norm, a.maxiter)
        L = lammps_once(a.lmp, work, a.timeout)
        row = {"dt": dt, "ok": L["ok"], "cpu": L["cpu"], "wall": L["wall"],
               "fire_iterations": sum(L["iterations"]), "criteria": L["criteria"]}
        scan.append(row)
        print("scan dt %-6g: %s, %7d FIRE iterations, cpu %.2f s" %
              (dt, "converged" if L["ok"] else "FAILED (%s)" % ",".join(set(L["criteria"]))
               if L["criteria"] else "FAILED", row["fire_iterations"], L["cpu"]), flush=True)
    report["lammps"]["dt_scan"] = {"rows": nscan, "results": scan}
    good = sorted((x for x in scan if x["ok"]), key=lambda x: x["cpu"])
    if not good:
        die("no time step of the scan converged")

    # --- the whole path with the fastest dt that converges on it
    chosen, full = None, None
    for cand in good:
        write_replay(work, header, hs, cand["dt"], ftol_abs, a.norm, a.maxiter)
        L = lammps_once(a.lmp, work, a.timeout)
        print("full path dt %g: %s, wall %.1f s, cpu %.1f s, %d FIRE iterations" %
              (cand["dt"], "converged" if L["ok"] else "FAILED", L["wall"], L["cpu"],
               sum(L["iterations"])), flush=True)
        if L["timed_out"]:
            die("LAMMPS took over %g s on the whole path: use --prefix N" % a.timeout)
        if L["ok"]:
            chosen, full = cand["dt"], L
            break
        report["lammps"].setdefault("failed_on_full_path", []).append(cand["dt"])
    if chosen is None:
        die("no time step converged on the whole path")
    # --- the whole path once at a few more time steps: if one is faster there,
    # it is taken (in LAMMPS's favour)
    fullscan = [{"dt": chosen, "ok": True, "cpu": full["cpu"], "wall": full["wall"],
                 "fire_iterations": sum(full["iterations"])}]
    for dt in [float(x) for x in a.full_dts.split(",") if x]:
        if dt == chosen:
            continue
        write_replay(work, header, hs, dt, ftol_abs, a.norm, a.maxiter)
        L = lammps_once(a.lmp, work, a.timeout)
        fullscan.append({"dt": dt, "ok": L["ok"], "cpu": L["cpu"], "wall": L["wall"],
                         "fire_iterations": sum(L["iterations"])})
        print("full path dt %g: %s, wall %.1f s, cpu %.1f s, %d FIRE iterations" %
              (dt, "converged" if L["ok"] else "FAILED", L["wall"], L["cpu"],
               sum(L["iterations"])), flush=True)
        if L["ok"] and L["cpu"] < full["cpu"]:
            chosen, full = dt, L
    report["lammps"]["dt_full_path_check"] = fullscan
    report["lammps"]["dt"] = chosen
    write_replay(work, header, hs, chosen, ftol_abs, a.norm, a.maxiter)

    # --- the same test? grip force along the path
    worst, wi, rows = force_agreement(path_nf, full["steps"])
    report["force_agreement"] = {"max_rel_diff": worst, "at_row": wi,
                                 "h_at_worst": path_nf[wi][0] if wi >= 0 else None,
                                 "rows": rows}
    print("grip force: max relative difference %.2e (row %d, h/h0 = %.4f)" %
          (worst, wi, path_nf[wi][0] / h0), flush=True)
    if not worst <= a.force_rtol:
        json.dump(report, open(os.path.join(out, "lammps_fire.json"), "w"), indent=1)
        die("the grip forces do not agree (%.2e > %.1e): not the same test" %
            (worst, a.force_rtol))

    # --- timing repeats (the whole path; the validation run counts as the first)
    runs = [full]
    for k in range(a.repeats - 1):
        L = lammps_once(a.lmp, work, a.timeout)
        if not L["ok"]:
            die("a repeat of the LAMMPS run did not converge")
        runs.append(L)
    for k, L in enumerate(runs):
        print("lammps run %d: wall %.2f s, cpu %.2f s" % (k + 1, L["wall"], L["cpu"]),
              flush=True)
    lam = report["lammps"]
    lam["runs"] = [{"wall": L["wall"], "cpu": L["cpu"]} for L in runs]
    lam["wall_median_s"] = statistics.median(L["wall"] for L in runs)
    lam["cpu_median_s"] = statistics.median(L["cpu"] for L in runs)
    lam["fire_iterations"] = sum(full["iterations"])
    lam["force_evaluations"] = sum(full["force_evaluations"])
    lam["fire_iterations_per_step"] = full["iterations"]
    lam["equilibria"] = len(full["steps"])
    report["ratio"] = {
        "cpu": lam["cpu_median_s"] / report["netfrac"]["cpu_median_s"],
        "wall": lam["wall_median_s"] / report["netfrac"]["wall_median_s"]}

    # --- variants at the same dt: a looser ftol; netfrac's own norm
    variants = []
    if a.loose > 0:
        variants.append(("loose", a.loose, a.norm))
    if a.also_norm and a.also_norm != a.norm:
        variants.append(("norm_" + a.also_norm, a.ftol, a.also_norm))
    lam["variants"] = {}
    for name, ftol, norm in variants:
        write_replay(work, header, hs, chosen, ftol * f_f, norm, a.maxiter)
        lr = []
        for k in range(a.repeats):
            L = lammps_once(a.lmp, work, a.timeout)
            lr.append(L)
            if not L["ok"]:
                break
        ok = all(L["ok"] for L in lr)
        w2 = force_agreement(path_nf, lr[0]["steps"])[0] if ok else None
        v = {"ftol_over_f_f": ftol, "norm": norm, "ok": ok,
             "cpu_median_s": statistics.median(L["cpu"] for L in lr),
             "wall_median_s": statistics.median(L["wall"] for L in lr),
             "runs": [{"wall": L["wall"], "cpu": L["cpu"]} for L in lr],
             "fire_iterations": sum(lr[0]["iterations"]),
             "force_max_rel_diff": w2}
        v["ratio_cpu"] = v["cpu_median_s"] / report["netfrac"]["cpu_median_s"]
        v["ratio_wall"] = v["wall_median_s"] / report["netfrac"]["wall_median_s"]
        lam["variants"][name] = v
        print("variant %s (ftol %g f_f, norm %s): %s, CPU %.2f s" %
              (name, ftol, norm, "converged" if ok else "FAILED", v["cpu_median_s"]),
              flush=True)

    with open(os.path.join(out, "lammps_fire.json"), "w") as f:
        json.dump(report, f, indent=1)
    n = report["netfrac"]
    print()
    print("%-34s %12s %12s" % ("", "netfrac", "LAMMPS FIRE"))
    print("%-34s %12.3f %12.2f" % ("whole process CPU (median) [s]", n["cpu_median_s"],
                                   lam["cpu_median_s"]))
    print("%-34s %12.3f %12.2f" % ("whole process wall (median) [s]", n["wall_median_s"],
                                   lam["wall_median_s"]))
    print("%-34s %12d %12d" % ("equilibria", n["load_steps"], lam["equilibria"]))
    print("%-34s %12d %12d" % ("Newton / FIRE iterations", n["newton_iterations"],
                               lam["fire_iterations"]))
    print("%-34s %12d %12s" % ("factorisations", n["factorizations"], "-"))
    print("ratio LAMMPS/netfrac: CPU %.1fx, wall %.1fx (dt = %g, ftol = %g f_f, norm %s)"
          % (report["ratio"]["cpu"], report["ratio"]["wall"], chosen, a.ftol, a.norm))
    for name, lo in lam["variants"].items():
        print("%s: ftol = %g f_f, norm %s: %s, CPU %.2f s (%.1fx), wall %.2f s (%.1fx), "
              "%d FIRE iterations, force max rel diff %s"
              % (name, lo["ftol_over_f_f"], lo["norm"],
                 "converged" if lo["ok"] else "FAILED", lo["cpu_median_s"],
                 lo["ratio_cpu"], lo["wall_median_s"], lo["ratio_wall"],
                 lo["fire_iterations"], "%.1e" % lo["force_max_rel_diff"]
                 if lo["force_max_rel_diff"] is not None else "-"))
    print("report: %s" % os.path.join(out, "lammps_fire.json"))


if __name__ == "__main__":
    main()
