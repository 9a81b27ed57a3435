/* linsolve.c - CHOLMOD behind one handle (linsolve.h).
 *
 * CHOLMOD is configured for LL' (final_ll = 1; simplicial or supernodal as
 * CHOLMOD judges by the flop count): its default simplicial LDL' factors
 * indefinite matrices without a word, and Newton must know when the Hessian
 * is not positive definite (test_linsolve fails without final_ll). The
 * symbolic analysis (fill-reducing ordering, elimination tree, supernodes)
 * is done once; each factor call is numeric only.
 *
 * Threads. CHOLMOD's supernodal kernels open OpenMP teams of a fixed size
 * (4, whatever OMP_NUM_THREADS says); on a 2-core machine the team's futex
 * traffic made a factorisation 1.5x slower (bench_factor, triangular, 160
 * layers: 0.33 s vs 0.22 s), so teams are made dynamic. A threaded BLAS did
 * not pay at these supernode sizes (0.22 s with 1 or 2 OpenBLAS threads) and
 * oversubscribes the cores beside the OpenMP team, so OpenBLAS is set to one
 * thread unless OPENBLAS_NUM_THREADS says otherwise. */
#include "netfrac/linsolve.h"

#include <stdlib.h>
#include <string.h>

#include <suitesparse/cholmod.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "netfrac/status.h"

/* OpenBLAS's thread control, if OpenBLAS is the BLAS behind CHOLMOD. */
extern void openblas_set_num_threads(int) __attribute__((weak));

static void set_thread_policy(void) {
#ifdef _OPENMP
    omp_set_dynamic(1);
#endif
    if (openblas_set_num_threads && !getenv("OPENBLAS_NUM_THREADS"))
        openblas_set_num_threads(1);
}

struct nf_linsolve {
    cholmod_common c;
    int started;
    cholmod_sparse A; /* header over the caller's arrays (no copy) */
    cholmod_factor *L;
    cholmod_dense *X, *Y, *E; /* solve workspace, reused */
    int64_t n;
};

int nf_linsolve_create(int64_t n, const int64_t *Ap, const int64_t *Ai, double *Ax,
                       nf_linsolve **out) {
    *out = NULL;
    nf_linsolve *ls = calloc(1, sizeof *ls);
    if (!ls) return nf_error(NF_ENOMEM, "out of memory creating the linear solver");
    set_thread_policy();
    cholmod_l_start(&ls->c);
    ls->started = 1;
    ls->c.supernodal = CHOLMOD_AUTO;
    ls->c.final_ll = 1;
    ls->c.quick_return_if_not_posdef = 1;
    ls->c.print = 0;
    ls->n = n;
    cholmod_sparse *A = &ls->A;
    A->nrow = A->ncol = (size_t)n;
    A->nzmax = (size_t)Ap[n];
    A->p = (void *)Ap;
    A->i = (void *)Ai;
    A->nz = NULL;
    A->x = Ax;
    A->z = NULL;
    A->stype = 1; /* upper triangle holds the matrix */
    A->itype = CHOLMOD_LONG;
    A->xtype = CHOLMOD_REAL;
    A->dtype = CHOLMOD_DOUBLE;
    A->sorted = 1;
    A->packed = 1;
    ls->L = cholmod_l_analyze(A, &ls->c);
    if (!ls->L) {
        int st = ls->c.status;
        nf_linsolve_destroy(&ls);
        return st == CHOLMOD_OUT_OF_MEMORY
                   ? nf_error(NF_ENOMEM, "out of memory analysing a %lld x %lld matrix",
                              (long long)n, (long long)n)
                   : nf_error(NF_ESOLVER, "CHOLMOD analysis failed (status %d)", st);
    }
    *out = ls;
    return NF_OK;
}

void nf_linsolve_destroy(nf_linsolve **p) {
    if (!p || !*p) return;
    nf_linsolve *ls = *p;
    if (ls->started) {
        cholmod_l_free_factor(&ls->L, &ls->c);
        cholmod_l_free_dense(&ls->X, &ls->c);
        cholmod_l_free_dense(&ls->Y, &ls->c);
        cholmod_l_free_dense(&ls->E, &ls->c);
        cholmod_l_finish(&ls->c);
    }
    free(ls);
    *p = NULL;
}

int nf_linsolve_factor(nf_linsolve *ls, double shift, int *posdef) {
    double beta[2] = {shift, 0.0};
    *posdef = 0;
    int ok = cholmod_l_factorize_p(&ls->A, beta, NULL, 0, ls->L, &ls->c);
    if (ls->c.status == CHOLMOD_NOT_POSDEF || (ok && ls->L->minor < ls->L->n))
        return NF_OK;
    if (!ok || ls->c.status < 0)
        return ls->c.status == CHOLMOD_OUT_OF_MEMORY
                   ? nf_error(NF_ENOMEM, "out of memory in the Cholesky factorisation")
                   : nf_error(NF_ESOLVER, "CHOLMOD factorisation failed (status %d)",
                              ls->c.status);
    *posdef = 1;
    return NF_OK;
}

int nf_linsolve_solve(nf_linsolve *ls, const double *b, double *x) {
    cholmod_dense B = {0};
    B.nrow = (size_t)ls->n;
    B.ncol = 1;
    B.nzmax = (size_t)ls->n;
    B.d = (size_t)ls->n;
    B.x = (void *)b;
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_l_solve2(CHOLMOD_A, ls->L, &B, NULL, &ls->X, NULL, &ls->Y, &ls->E,
                          &ls->c))
        return nf_error(NF_ESOLVER, "CHOLMOD solve failed (status %d)", ls->c.status);
    memmove(x, ls->X->x, (size_t)ls->n * sizeof *x);
    return NF_OK;
}

int64_t nf_linsolve_factor_nnz(const nf_linsolve *ls) {
    return (int64_t)ls->c.lnz;
}

const char *nf_linsolve_ordering(const nf_linsolve *ls) {
    switch (ls->L->ordering) {
    case CHOLMOD_NATURAL:
        return "natural";
    case CHOLMOD_AMD:
        return "AMD";
    case CHOLMOD_METIS:
        return "METIS";
    case CHOLMOD_NESDIS:
        return "NESDIS";
    case CHOLMOD_COLAMD:
        return "COLAMD";
    default:
        return "other";
    }
}
