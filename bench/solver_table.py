#!/usr/bin/env python3
"""bench/solver_table.py - the nonlinear solver against a baseline binary, case by
case in the same run (issue 17): factorisations, Newton iterations, load steps,
CPU time (user + sys of the child), wall time, peak memory, and the difference in
h_c/h0 and gamma0.

Usage:
  python3 bench/solver_table.py --baseline PATH/TO/OLD/netfrac [--netfrac build/netfrac]
                                [--set floppy80|coarse3d|reference|all] [--jobs 2]
                                [--out bench/out/solver]
  python3 bench/solver_table.py --baseline-commit COMMIT ...
      builds the baseline from that commit first (git worktree + cmake, in
      bench/out/solver_base_<commit>).

The sets (every case with solver.threads = 1 and default settings otherwise):
  floppy80   full triangular, square, hexagonal at 80 layers, K2/K1 = 1, 100, 1e4
  coarse3d   coarse bcc and simple cubic at 64 layers, K2/K1 = 1, 100, 1e4
  diamond    coarse diamond at 32 and 64 layers, K2/K1 = 1, 100, 1e4 (slow: the
             64-layer baseline takes about 5 min CPU a case)
  reference  the triangular 4,000-layer reference (coarse), K2/K1 = 100 and 1e4
Each case runs the baseline and the new binary side by side (--jobs 2: both at
once, so both see the same machine); counts are exact, times are CPU seconds.
The ratio column is new/baseline factorisations; "x tri" is the new binary's
factorisations over the triangular lattice's at the same size and K2/K1.
Writes <out>_<set>.csv and .md."""
import argparse, csv, json, os, subprocess, sys, tempfile, time
from concurrent.futures import ThreadPoolExecutor

SETS = {
    "floppy80": [(lat, k, 80, False) for k in (1, 100, 10000)
                 for lat in ("triangular", "square", "hexagonal")],
    "coarse3d": [(lat, k, 64, True) for k in (1, 100, 10000) for lat in ("bcc", "simple_cubic")],
    "diamond": [("diamond", k, layers, True) for layers in (32, 64) for k in (1, 100, 10000)],
    "reference": [("triangular", k, 4000, True) for k in (100, 10000)],
}


def run(netfrac, outdir, lat, k, layers, coarse):
    cmd = [netfrac, "run", "--out", outdir, "--set", f"network.lattice={lat}",
           "--set", f"strand.nonlinearity={k}", "--set", f"network.layers={layers}",
           "--set", "solver.threads=1"]
    if coarse:
        cmd += ["--set", "network.coarse=auto"]
    t0 = time.time()
    with tempfile.TemporaryFile("w+") as out:  # files, not pipes: wait4 waits
        p = subprocess.Popen(cmd, stdout=out, stderr=out, text=True)
        _, status, ru = os.wait4(p.pid, 0)
        out.seek(0)
        lines = [l for l in out.read().splitlines() if l.startswith("netfrac:")]
    row = dict(wall=time.time() - t0, cpu=ru.ru_utime + ru.ru_stime,
               rss_mib=ru.ru_maxrss / 1024, rc=os.waitstatus_to_exitcode(status))
    if row["rc"] != 0:
        row["outcome"] = lines[-1] if lines else f"exit {row['rc']}"
        return row
    r = json.load(open(os.path.join(outdir, "results.json")))["results"]
    row.update(outcome=r["outcome"], hc=r["h_c_over_h0"], gamma0=r["gamma0"],
               fact=r["factorizations"], its=r["newton_iterations"], steps=r["load_steps"],
               nodes=r["nodes"])
    return row


def build_baseline(commit, out):
    src = os.path.abspath(f"{out}_base_{commit}")
    exe = os.path.join(src, "build", "netfrac")
    if os.path.exists(exe):
        return exe
    subprocess.run(["git", "worktree", "add", "--detach", src, commit], check=True)
    subprocess.run(["cmake", "-S", src, "-B", os.path.join(src, "build"),
                    "-DCMAKE_BUILD_TYPE=Release"], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", os.path.join(src, "build"), "-j", "2", "--target",
                    "netfrac"], check=True, stdout=subprocess.DEVNULL)
    return exe


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--netfrac", default="build/netfrac")
    ap.add_argument("--baseline")
    ap.add_argument("--baseline-commit")
    ap.add_argument("--set", default="floppy80", choices=list(SETS) + ["all"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="bench/out/solver")
    a = ap.parse_args()
    if not a.baseline and not a.baseline_commit:
        ap.error("give --baseline or --baseline-commit")
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    base = a.baseline or build_baseline(a.baseline_commit, a.out)
    for name in (SETS if a.set == "all" else [a.set]):
        rows = []
        for lat, k, layers, coarse in SETS[name]:
            tag = f"{lat}_{layers}_{k}{'_coarse' if coarse else ''}"
            with ThreadPoolExecutor(max_workers=a.jobs) as ex:
                fb = ex.submit(run, base, f"{a.out}_runs/{tag}_base", lat, k, layers, coarse)
                fn = ex.submit(run, a.netfrac, f"{a.out}_runs/{tag}_new", lat, k, layers, coarse)
                rb, rn = fb.result(), fn.result()
            rows.append(dict(lattice=lat, K2_K1=k, layers=layers, coarse=coarse, base=rb,
                             new=rn))
            print(f"{tag}: base {rb.get('fact', rb.get('outcome'))} fact {rb['cpu']:.1f} s, "
                  f"new {rn.get('fact', rn.get('outcome'))} fact {rn['cpu']:.1f} s", flush=True)
        write(a.out + "_" + name, rows)


def write(prefix, rows):
    tri = {(r["K2_K1"], r["layers"]): r["new"].get("fact") for r in rows
           if r["lattice"] == "triangular"}
    cols = ["lattice", "K2_K1", "layers", "coarse", "nodes", "fact_base", "fact_new", "ratio",
            "x_tri", "its_base", "its_new", "steps_base", "steps_new", "cpu_base", "cpu_new",
            "wall_base", "wall_new", "rss_base", "rss_new", "d_hc_rel", "d_gamma0_rel",
            "outcome_base", "outcome_new"]
    out = []
    for r in rows:
        b, n = r["base"], r["new"]
        t = tri.get((r["K2_K1"], r["layers"]))
        out.append(dict(
            lattice=r["lattice"], K2_K1=r["K2_K1"], layers=r["layers"], coarse=r["coarse"],
            nodes=n.get("nodes", b.get("nodes", "")), fact_base=b.get("fact", ""),
            fact_new=n.get("fact", ""),
            ratio=f"{n['fact'] / b['fact']:.2f}" if "fact" in n and "fact" in b else "",
            x_tri=f"{n['fact'] / t:.1f}" if t and "fact" in n else "",
            its_base=b.get("its", ""), its_new=n.get("its", ""),
            steps_base=b.get("steps", ""), steps_new=n.get("steps", ""),
            cpu_base=f"{b['cpu']:.1f}", cpu_new=f"{n['cpu']:.1f}",
            wall_base=f"{b['wall']:.1f}", wall_new=f"{n['wall']:.1f}",
            rss_base=f"{b['rss_mib']:.0f}", rss_new=f"{n['rss_mib']:.0f}",
            d_hc_rel=f"{n['hc'] / b['hc'] - 1:.1e}" if "hc" in n and "hc" in b else "",
            d_gamma0_rel=(f"{n['gamma0'] / b['gamma0'] - 1:.1e}"
                          if "gamma0" in n and "gamma0" in b else ""),
            outcome_base=b.get("outcome", ""), outcome_new=n.get("outcome", "")))
    with open(prefix + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(out)
    with open(prefix + ".md", "w") as f:
        f.write("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n")
        for r in out:
            f.write("| " + " | ".join(str(r[c]) for c in cols) + " |\n")
    print(open(prefix + ".md").read())


if __name__ == "__main__":
    sys.exit(main())
