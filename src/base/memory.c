/* memory.c - estimated memory of a sample before it is built, and the
 * memory this process may use (memory.h).
 *
 * Peak of a run (bench/bench_memory.c and GNU time on netfrac run, fitted by
 * least squares in relative error; doc/benchmarks.md §8):
 *   bytes = BASE + BYTES_PER_DOF d n + BYTES_PER_NNZ nnz(L).
 * nnz(L) by nested dissection of a box of n nodes (the box of the sample's
 * shape scaled so that its volume is n): cut the longest side, the cut
 * plane is a separator of S nodes, a dense block of S^2/2, recurse on the
 * halves (methods of George's nested dissection; S^2 dominates in 3D, each
 * level adds ~n in 2D, giving n log n). Then nnz(L) = K z d^2 F, z the mean
 * coordination, K fitted on the largest samples measured: 2D 0.9
 * (triangular 640, square 320, honeycomb 160 layers: 0.92, 0.95, 0.91), 3D
 * 0.34 (the bcc slab of 1,024 layers, 270 M entries).
 */
#include "base/memory.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "netfrac/status.h"

#define BASE          40e6  /* libraries, the process [bytes] */
#define BYTES_PER_DOF 730.0 /* network, Hessian, workspace, states per unknown */
#define BYTES_PER_NNZ 10.5  /* per entry of L: value, supernodal padding, indices */
#define K_FILL_2D     0.9
#define K_FILL_3D     0.34

/* entries of a nested-dissection factor of an a x b x c box of nodes, in
 * node pairs; the two halves are alike, so one is followed (O(log n)) */
static double nd_fill(double a, double b, double c) {
    double t;
    if (a < b) t = a, a = b, b = t;
    if (b < c) t = b, b = c, c = t;
    if (a < b) t = a, a = b, b = t;
    double n = a * b * c;
    if (n <= 8 || a < 2) return 0.5 * n * n;
    double S = b * c; /* the separator across the longest side */
    return 0.5 * S * S + 2.0 * nd_fill(0.5 * a, b, c);
}

void nf_memory_sample(int dim, double nodes, double strands, double free_frac,
                      const double *shape, nf_memory_need *out) {
    memset(out, 0, sizeof *out);
    out->nodes = nodes, out->strands = strands;
    if (!(nodes > 0)) return;
    double z = 2.0 * strands / nodes;                       /* mean coordination */
    if (free_frac > 0 && free_frac < 1) nodes *= free_frac; /* the unknowns' nodes */
    double d = dim == 3 ? 3.0 : 2.0, box[3] = {1, 1, 1};
    int thick = dim == 3 && shape && shape[2] > 0;
    if (shape && shape[0] > 0 && shape[1] > 0) {
        double v = shape[0] * shape[1] * (thick ? shape[2] : 1.0);
        double s = thick ? cbrt(nodes / v) : sqrt(nodes / v);
        box[0] = shape[0] * s, box[1] = shape[1] * s, box[2] = thick ? shape[2] * s : 1.0;
    } else {
        box[0] = box[1] = sqrt(nodes);
    }
    double K = thick ? K_FILL_3D : K_FILL_2D;
    out->factor_nnz = K * z * d * d * nd_fill(box[0], box[1], box[2]);
    out->bytes = BASE + BYTES_PER_DOF * d * nodes + BYTES_PER_NNZ * out->factor_nnz;
}

/* the cgroup (v2) memory.max of this process, or INFINITY */
static double cgroup_max(void) {
    char line[4096], path[4200];
    double v = INFINITY;
    FILE *fp = fopen("/proc/self/cgroup", "r");
    if (!fp) return v;
    while (fgets(line, sizeof line, fp)) {
        if (strncmp(line, "0::", 3)) continue;
        line[strcspn(line, "\n")] = '\0';
        snprintf(path, sizeof path, "/sys/fs/cgroup%s/memory.max", line + 3);
        FILE *m = fopen(path, "r");
        double x;
        if (m && fscanf(m, "%lf", &x) == 1 && x > 0) v = x; /* "max": no number */
        if (m) fclose(m);
    }
    fclose(fp);
    return v;
}

double nf_memory_limit(const char **what) {
    const char *w = "the physical memory";
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    double lim = pages > 0 && page > 0 ? (double)pages * (double)page : INFINITY;
    struct rlimit rl;
    if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
        (double)rl.rlim_cur < lim)
        lim = (double)rl.rlim_cur, w = "the address-space limit (ulimit -v)";
    if (getrlimit(RLIMIT_DATA, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
        (double)rl.rlim_cur < lim)
        lim = (double)rl.rlim_cur, w = "the data-segment limit (ulimit -d)";
    double cg = cgroup_max();
    if (cg < lim) lim = cg, w = "the cgroup's memory.max";
    if (what) *what = w;
    return lim;
}

int nf_memory_check(const nf_memory_need *need, const char *keys) {
    const char *what;
    double lim = nf_memory_limit(&what);
    if (!(need->bytes > lim)) return NF_OK; /* NaN estimates pass: nothing known */
    const char *about = need->at_least ? "at least" : "about";
    return nf_error(NF_EINVAL,
                    "%s: the sample would have %s %.3g nodes and %.3g strands and its "
                    "Cholesky factor %s %.3g entries: %s %.4g GB in all, more than "
                    "the %.4g GB of %s; refused before building it (make the sample "
                    "smaller%s)",
                    keys, about, need->nodes, need->strands, about, need->factor_nnz,
                    about, need->bytes / 1e9, lim / 1e9, what,
                    strstr(keys, "network.coarse")
                        ? ""
                        : ", or coarse-grain it: network.coarse = auto");
}
