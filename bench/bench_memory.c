/* bench_memory.c - the memory one sample of the pure-shear test takes: the
 * sample as netfrac run builds it (full or coarse-grained), its system
 * (Hessian pattern, workspace), the symbolic analysis and one numeric
 * factorisation and solve; then nodes, strands, unknowns, nnz(L), the peak
 * resident set (getrusage) and netfrac's estimate of it before building
 * (nf_memory_sample, memory.c). A run's peak is one sample's plus the
 * critical state kept from the notched one (a copy of its network and
 * positions). Usage: bench_memory [--set section.key=value ...] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "base/memory.h"
#include "netfrac/assembly.h"
#include "netfrac/coarse.h"
#include "netfrac/config.h"
#include "netfrac/lattice.h"
#include "netfrac/status.h"
#include "solve/linsolve.h"

#include "bench_common.h"

int main(int argc, char **argv) {
    nf_case c;
    nf_case_default(&c);
    for (int k = 1; k < argc; k++) {
        if (!strcmp(argv[k], "--set") && k + 1 < argc) k++;
        if (nf_case_set(&c, argv[k]))
            return fprintf(stderr, "%s\n", nf_error_message()), 2;
    }
    if (nf_case_validate(&c)) return fprintf(stderr, "%s\n", nf_error_message()), 2;
    nf_strand *law = NULL;
    nf_network *net = NULL;
    nf_system *sys = NULL;
    nf_linsolve *ls = NULL;
    nf_memory_need need;
    if (bench_system(&c, &law, &net, &sys)) return 1;
    if (nf_linsolve_create(sys->n_free, sys->Ap, sys->Ai, sys->Ax, &ls))
        return fprintf(stderr, "%s\n", nf_error_message()), 1;
    double *x = malloc(sizeof(double) * sys->n_full),
           *b = malloc(sizeof(double) * sys->n_free);
    for (int64_t k = 0; k < sys->n_full; k++)
        x[k] = net->X[k] * (k % 2 ? 1.5 : 1.0);
    double U;
    int posdef = 0;
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT | NF_EVAL_HESSIAN, &U);
    nf_linsolve_factor(ls, 0.0, &posdef);
    for (int64_t k = 0; k < sys->n_free; k++)
        b[k] = sys->g[sys->free_coord[k]];
    nf_linsolve_solve(ls, b, b);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    int dim = nf_lattice_dim(c.lattice.kind);
    double t_nodes = net->t0 + (c.lattice.z_faces == NF_Z_FREE
                                    ? nf_lattice_cube_edge(c.lattice.kind, c.lattice.L0)
                                    : 0.0);
    double free_frac = (double)sys->n_free / (dim * (double)net->n_nodes);
    double shape[3] = {net->w0, free_frac * net->h0, dim == 3 ? t_nodes : 0.0};
    nf_memory_sample(dim, (double)net->n_nodes, (double)net->n_strands, free_frac,
                     c.coarse_mode == NF_COARSE_AUTO ? NULL : shape, &need);
    printf("%s layers=%lld thickness=%lld coarse=%s nodes=%lld strands=%lld dofs=%lld "
           "nnz(H)=%lld nnz(L)=%lld ordering=%s posdef=%d peak_MB=%.1f "
           "bytes/node=%.0f estimate_MB=%.1f estimate_nnzL=%.3g\n",
           nf_lattice_name(c.lattice.kind), (long long)c.lattice.layers,
           (long long)c.lattice.thickness,
           c.coarse_mode == NF_COARSE_AUTO ? "auto" : "off", (long long)net->n_nodes,
           (long long)net->n_strands, (long long)sys->n_free, (long long)sys->nnz,
           (long long)nf_linsolve_factor_nnz(ls), nf_linsolve_ordering(ls), posdef,
           ru.ru_maxrss / 1024.0, ru.ru_maxrss * 1024.0 / (double)net->n_nodes,
           need.bytes / 1048576.0, need.factor_nnz);
    nf_linsolve_destroy(&ls);
    nf_system_destroy(&sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
    free(x), free(b);
    return 0;
}
