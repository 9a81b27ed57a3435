/* bench_factor.c - time one assembly, one numeric factorisation and one
 * solve of the notched-sample Hessian, against each other in the same run;
 * and the factorisation with CHOLMOD's own OpenMP teams (the baseline)
 * against the inline regions netfrac uses (linsolve.c), interleaved rep by
 * rep, with the largest difference between the two solutions (0: the same
 * arithmetic). Then the factorisation's rate (CHOLMOD's flop count of the
 * analysis over the time) against DGEMM's on n x n matrices measured in the
 * same process, one thread (OPENBLAS_NUM_THREADS=1 by netfrac's default).
 * Usage: bench_factor [lattice] [layers] [repeats] [KEY=VALUE ...]: keys as
 * netfrac's --set (network.coarse=auto builds the coarse sample; the
 * strand's keys set the stretch). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/assembly.h"
#include "netfrac/coarse.h"
#include "netfrac/config.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/status.h"
#include "solve/linsolve.h"

#include "bench_common.h"

/* Fortran BLAS (the library CHOLMOD calls) */
void dgemm_(const char *ta, const char *tb, const int *m, const int *n, const int *k,
            const double *alpha, const double *a, const int *lda, const double *b,
            const int *ldb, const double *beta, double *c, const int *ldc);

/* The best of three DGEMM rates C = A B on n x n matrices [flop/s]. */
static double dgemm_rate(int n) {
    double *a = malloc(sizeof(double) * n * n), *b = malloc(sizeof(double) * n * n),
           *c = malloc(sizeof(double) * n * n);
    for (int64_t k = 0; k < (int64_t)n * n; k++)
        a[k] = 1.0 + 1e-3 * (double)(k % 97), b[k] = 1.0 - 1e-3 * (double)(k % 89),
        c[k] = 0;
    const double one = 1.0, zero = 0.0;
    double best = 0.0;
    for (int r = 0; r < 3; r++) {
        double t0 = nf_clock();
        dgemm_("N", "N", &n, &n, &n, &one, a, &n, b, &n, &zero, c, &n);
        double t = nf_clock() - t0;
        if (t > 0) best = fmax(best, 2.0 * n * (double)n * n / t);
    }
    free(a), free(b), free(c);
    return best;
}

int main(int argc, char **argv) {
    nf_case c;
    nf_case_default(&c);
    if (argc > 1) {
        char buf[128];
        snprintf(buf, sizeof buf, "network.lattice=%s", argv[1]);
        if (nf_case_set(&c, buf)) return fprintf(stderr, "%s\n", nf_error_message()), 2;
    }
    c.lattice.layers = argc > 2 ? atoll(argv[2]) : 80;
    int reps = argc > 3 ? atoi(argv[3]) : 10;
    for (int a = 4; a < argc; a++)
        if (nf_case_set(&c, argv[a]))
            return fprintf(stderr, "%s\n", nf_error_message()), 2;
    nf_strand *law = NULL;
    nf_network *net = NULL;
    nf_system *sys = NULL;
    nf_linsolve *ls = NULL;
    if (bench_system(&c, &law, &net, &sys)) return 1;
    double t0 = nf_clock();
    if (nf_linsolve_create(sys->n_free, sys->Ap, sys->Ai, sys->Ax, &ls))
        return fprintf(stderr, "%s\n", nf_error_message()), 1;
    double t_an = nf_clock() - t0;
    double *x = malloc(sizeof(double) * sys->n_full),
           *b = malloc(sizeof(double) * sys->n_free);
    const double lambda = 1.5;
    for (int64_t k = 0; k < sys->n_full; k++)
        x[k] = net->X[k] * (k % 2 ? lambda : 1.0);
    double *b_teams = malloc(sizeof(double) * sys->n_free);
    double U, t_as = 0, t_f = 0, t_s = 0, t_f_teams = 0, diff = 0;
    int posdef = 0;
    for (int r = 0; r < reps; r++) {
        t0 = nf_clock();
        nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT | NF_EVAL_HESSIAN, &U);
        t_as += nf_clock() - t0;
        nf__linsolve_inline_openmp(0); /* the baseline: CHOLMOD's teams */
        t0 = nf_clock();
        nf_linsolve_factor(ls, 0.0, &posdef);
        t_f_teams += nf_clock() - t0;
        for (int64_t k = 0; k < sys->n_free; k++)
            b_teams[k] = sys->g[sys->free_coord[k]];
        nf_linsolve_solve(ls, b_teams, b_teams);
        nf__linsolve_inline_openmp(1);
        t0 = nf_clock();
        nf_linsolve_factor(ls, 0.0, &posdef);
        t_f += nf_clock() - t0;
        for (int64_t k = 0; k < sys->n_free; k++)
            b[k] = sys->g[sys->free_coord[k]];
        t0 = nf_clock();
        nf_linsolve_solve(ls, b, b);
        t_s += nf_clock() - t0;
        for (int64_t k = 0; k < sys->n_free; k++)
            diff = fmax(diff, fabs(b[k] - b_teams[k]));
    }
    printf("%s layers=%lld nodes=%lld dofs=%lld nnz(H)=%lld nnz(L)=%lld ordering=%s "
           "posdef=%d\n",
           nf_lattice_name(c.lattice.kind), (long long)c.lattice.layers,
           (long long)net->n_nodes, (long long)sys->n_free, (long long)sys->nnz,
           (long long)nf_linsolve_factor_nnz(ls), nf_linsolve_ordering(ls), posdef);
    printf(
        "analysis %.4f s; per call: assembly %.5f s, factorisation %.5f s, solve %.5f s; "
        "factorisation/assembly = %.2f\n",
        t_an, t_as / reps, t_f / reps, t_s / reps, t_f / t_as);
    printf("factorisation with CHOLMOD's OpenMP teams %.5f s, inline %.5f s: ratio %.2f; "
           "max |x_teams - x_inline| = %.3g\n",
           t_f_teams / reps, t_f / reps, t_f_teams / t_f, diff);
    if (!posdef) { /* a factorisation stopped early: no rate */
        fprintf(stderr, "bench_factor: the Hessian is not positive definite\n");
        return 1;
    }
    const double flops = nf_linsolve_factor_flops(ls), rate = flops * reps / t_f;
    printf("factorisation: %.4g flop, %.3g Gflop/s", flops, 1e-9 * rate);
    for (int n = 128; n <= 1024; n *= 2) {
        const double gemm = dgemm_rate(n);
        printf("; DGEMM (n = %d) %.3g Gflop/s: %.1f %%", n, 1e-9 * gemm,
               100.0 * rate / gemm);
    }
    printf("\n");
    nf_linsolve_destroy(&ls);
    nf_system_destroy(&sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
    free(x), free(b), free(b_teams);
    return 0;
}
