#!/usr/bin/env python3
"""bench/finish_matrix.py - does every lattice finish with default settings?
(issue 17's target: all six lattices x K2/K1 in {1, 100, 1e4}.)

Usage:
  python3 bench/finish_matrix.py [--netfrac build/netfrac] [--out bench/out/finish]
                                 [--only GROUP[,GROUP]] [--reuse]

The groups (every case: defaults, solver.threads = 1, no solver key changed):
  full80    full triangular, square, hexagonal at 80 layers
  coarse200 network.coarse = auto at 200 layers: the three 2D lattices, bcc,
            simple_cubic and diamond
  tilted32  diamond with crack plane (1 1 1) and front [1 -1 0], 32 layers, full
each at K2/K1 = 1, 100 and 1e4.

One case runs at a time, started with --resume, so a run stopped by a
session's end continues from its last checkpoint when the command is given
again; with --reuse a finished case (its results.json) is not rerun, and a
case that gave no answer is rerun. Writes <out>.csv and <out>.md: outcome,
h_c/h0, alpha, exact counts (load steps, Newton iterations, factorisations),
CPU time (user + sys of the child), wall time and peak memory.
"""
import argparse, csv, json, os, subprocess, sys, tempfile, time

K = (1, 100, 10000)
TILT = ["--set", "network.crack_plane=1 1 1", "--set", "network.crack_front=1 -1 0"]
GROUPS = {
    "full80": [(lat, 80, False, []) for lat in ("triangular", "square", "hexagonal")],
    "coarse200": [(lat, 200, True, []) for lat in ("triangular", "square", "hexagonal", "bcc",
                                                    "simple_cubic", "diamond")],
    "tilted32": [("diamond", 32, False, TILT)],
}


def run(netfrac, outdir, lat, k, layers, coarse, extra, reuse):
    done = os.path.join(outdir, "results.json")
    meta = outdir + ".run.json"
    if reuse and os.path.exists(done) and os.path.exists(meta):
        row = json.load(open(meta))
    else:
        cmd = [netfrac, "run", "--out", outdir, "--resume",
               "--set", f"network.lattice={lat}", "--set", f"strand.nonlinearity={k}",
               "--set", f"network.layers={layers}", "--set", "solver.threads=1"] + extra
        if coarse:
            cmd += ["--set", "network.coarse=auto"]
        t0 = time.time()
        with tempfile.TemporaryFile("w+") as out:  # a file, not a pipe: wait4 waits
            p = subprocess.Popen(cmd, stdout=out, stderr=out, text=True)
            _, status, ru = os.wait4(p.pid, 0)
            out.seek(0)
            lines = [l for l in out.read().splitlines() if l.startswith("netfrac:")]
        row = dict(wall=time.time() - t0, cpu=ru.ru_utime + ru.ru_stime,
                   rss_mib=ru.ru_maxrss / 1024, rc=os.waitstatus_to_exitcode(status),
                   last=lines[-1] if lines else "")
        if row["rc"] in (130, 143):  # interrupted: a checkpoint stands, nothing to record
            sys.exit(row["rc"])
        json.dump(row, open(meta, "w"))
    if row["rc"] != 0 or not os.path.exists(done):
        row["outcome"] = row.get("last") or f"exit {row['rc']}"
        return row
    r = json.load(open(done))["results"]
    n = r["solver"]["notched"]
    row.update(outcome=r["outcome"], hc=r["h_c_over_h0"], alpha=r["alpha"],
               fact=r["factorizations"], its=r["newton_iterations"], steps=r["load_steps"],
               nodes=r["nodes"], cuts=n.get("step_cuts", ""), marginal=n.get("marginal", ""))
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--netfrac", default="build/netfrac")
    ap.add_argument("--out", default="bench/out/finish")
    ap.add_argument("--only", default=",".join(GROUPS))
    ap.add_argument("--reuse", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out + "_runs", exist_ok=True)
    rows = []
    for g in a.only.split(","):
        for lat, layers, coarse, extra in GROUPS[g]:
            for k in K:
                tag = f"{g}_{lat}_{k}"
                r = run(a.netfrac, os.path.join(a.out + "_runs", tag), lat, k, layers, coarse,
                        extra, a.reuse)
                r.update(group=g, lattice=lat, K2_K1=k, layers=layers)
                rows.append(r)
                print(f"{tag}: {r['outcome']} fact {r.get('fact', '-')} "
                      f"cpu {r['cpu']:.1f} s", flush=True)
                write(a.out, rows)


def write(prefix, rows):
    cols = ["group", "lattice", "K2_K1", "layers", "nodes", "outcome", "hc", "alpha", "steps",
            "its", "fact", "cuts", "marginal", "cpu", "wall", "rss_mib"]
    with open(prefix + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    fmt = dict(hc="{:.7f}", alpha="{:.6f}", cpu="{:.1f}", wall="{:.1f}", rss_mib="{:.0f}")
    with open(prefix + ".md", "w") as f:
        f.write("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n")
        for r in rows:
            cells = [fmt[c].format(r[c]) if c in fmt and isinstance(r.get(c), float)
                     else str(r.get(c, "")) for c in cols]
            f.write("| " + " | ".join(cells) + " |\n")


if __name__ == "__main__":
    sys.exit(main())
