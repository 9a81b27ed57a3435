/* memory.h - the memory a pure-shear sample will take, estimated before it
 * is built, and the memory this process may use (doc/security.md, Limits).
 *
 * A run holds one sample at a time (the notched one, then its un-notched
 * twin) and the critical state; its peak is one sample's network, system and
 * Cholesky factor. Measured on the project's machine (bench/bench_memory.c,
 * GNU time on netfrac run; doc/benchmarks.md §8): peak = 40 MB + 730 bytes
 * per unknown + 10.5 bytes per entry of the factor L, within -16..+13 % over
 * full 2D samples of 11,000-711,000 nodes, full 3D slabs and bars and coarse
 * samples. The factor's entries are estimated by nested dissection of the
 * box the nodes fill (each separator a dense block), scaled by the
 * coordination: within 0.8-1.9x of CHOLMOD's count for 2D samples and 3D
 * slabs, up to 3.3x above for small coarse samples and 6.6x above for bars a
 * few cells across (an estimate, not a bound).
 */
#ifndef NETFRAC_MEMORY_H
#define NETFRAC_MEMORY_H

typedef struct nf_memory_need {
    double nodes, strands; /* of the sample */
    double factor_nnz;     /* entries of its Cholesky factor L */
    double bytes;          /* peak resident memory of the run [bytes] */
    int at_least;          /* 1: counting stopped early, the need is larger */
} nf_memory_need;

/* The need of a dim-dimensional sample of about `nodes` nodes and `strands`
 * strands, a fraction `free_frac` (0, 1] of the nodes free (not gripped), whose
 * free nodes fill a box of shape[0] x shape[1] x shape[2] (any unit; only
 * the ratios count; shape[2] ignored in 2D). shape = NULL: a square (a
 * coarse-grained sample, whose factor is far below a box's). */
void nf_memory_sample(int dim, double nodes, double strands, double free_frac,
                      const double *shape, nf_memory_need *out);

/* Bytes this process may use: the least of the physical memory, the
 * address-space and data-segment limits (ulimit -v, -d) and the cgroup's
 * memory.max; *what (if not NULL) names which. INFINITY if none is known. */
double nf_memory_limit(const char **what);

/* NF_OK if need->bytes fits in nf_memory_limit(); else NF_EINVAL with one
 * message: `keys` (the keys and values that set the size, e.g.
 * "network.layers = 40, network.width_ratio = 1e+06"), the estimate (nodes,
 * strands, factor entries, bytes), the limit and what to change. */
int nf_memory_check(const nf_memory_need *need, const char *keys);

#endif
