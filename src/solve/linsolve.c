/* linsolve.c - CHOLMOD behind one handle (linsolve.h).
 *
 * CHOLMOD is configured for LL' (final_ll = 1; simplicial or supernodal as
 * CHOLMOD judges by the flop count): its default simplicial LDL' factors
 * indefinite matrices without a word, and Newton must know when the Hessian
 * is not positive definite (test_linsolve fails without final_ll). The
 * symbolic analysis (fill-reducing ordering, elimination tree, supernodes)
 * is done once; each factor call is numeric only.
 *
 * Threads. Debian's CHOLMOD 3.0 wraps small per-supernode loops (zeroing a
 * supernode, scattering its relative map, assembling updates) in OpenMP
 * parallel regions of a fixed team size (CHOLMOD_OMP_NUM_THREADS = 4, fixed at
 * its compile time). Each region does microseconds of work, but libgomp's
 * team start and end cost a futex call each, even for a team of one thread:
 * on this project's machine the regions took three quarters of a
 * factorisation, and no run-time setting removes them (OMP_NUM_THREADS,
 * OMP_THREAD_LIMIT, OMP_DYNAMIC, OMP_WAIT_POLICY and max-active-levels were
 * measured: doc/benchmarks.md §7). CHOLMOD 3.0 has no control of its own.
 * So this file defines GOMP_parallel, the one libgomp entry point CHOLMOD
 * calls: while the calling thread is inside a CHOLMOD call of this file the
 * region runs inline, as one thread (what OpenMP does for an inactive
 * region: omp_get_thread_num() = 0, omp_get_num_threads() = 1, so the same
 * arithmetic in the same order); everywhere else (netfrac's own assembly
 * loops) it forwards to libgomp's. The definition in the executable takes
 * precedence over libgomp's for every shared library (ELF interposition).
 * nf__linsolve_inline_openmp(0) restores CHOLMOD's teams, for benchmarks.
 * A threaded BLAS did not pay at these supernode sizes and would
 * oversubscribe the cores beside the assembly, so OpenBLAS is set to one
 * thread unless OPENBLAS_NUM_THREADS says otherwise. */
#define _GNU_SOURCE /* dlvsym, RTLD_NEXT */
#include "solve/linsolve.h"

#include <dlfcn.h>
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
    omp_set_dynamic(1); /* when CHOLMOD's teams are restored: fewer when loaded */
#endif
    if (openblas_set_num_threads && !getenv("OPENBLAS_NUM_THREADS"))
        openblas_set_num_threads(1);
}

/* ---- CHOLMOD's OpenMP regions run inline (see the top of the file) ---- */

typedef void (*gomp_parallel_fn)(void (*)(void *), void *, unsigned, unsigned);

static _Thread_local int in_cholmod;  /* this thread is inside a CHOLMOD call */
static _Thread_local int64_t inlined; /* regions this thread ran inline */
static int inline_openmp = 1;         /* nf__linsolve_inline_openmp */

void nf__linsolve_inline_openmp(int on) {
    inline_openmp = on;
}

int64_t nf__linsolve_inlined_regions(void) {
    return inlined;
}

/* libgomp's entry point for "#pragma omp parallel": fn(data) on a team of
 * num_threads (0: the default), flags the proc_bind policy. */
void GOMP_parallel(void (*fn)(void *), void *data, unsigned num_threads, unsigned flags) {
    static gomp_parallel_fn next;
    if (in_cholmod && inline_openmp) {
        inlined++;
        fn(data);
        return;
    }
    gomp_parallel_fn f = __atomic_load_n(&next, __ATOMIC_ACQUIRE);
    if (!f) {
        f = (gomp_parallel_fn)dlvsym(RTLD_NEXT, "GOMP_parallel", "GOMP_4.0");
        if (!f) f = (gomp_parallel_fn)dlsym(RTLD_NEXT, "GOMP_parallel");
        if (!f) { /* no OpenMP runtime behind us: one thread is still correct */
            fn(data);
            return;
        }
        __atomic_store_n(&next, f, __ATOMIC_RELEASE);
    }
    f(fn, data, num_threads, flags);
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
    in_cholmod = 1;
    ls->L = cholmod_l_analyze(A, &ls->c);
    in_cholmod = 0;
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
    in_cholmod = 1;
    int ok = cholmod_l_factorize_p(&ls->A, beta, NULL, 0, ls->L, &ls->c);
    in_cholmod = 0;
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
    in_cholmod = 1;
    int ok = cholmod_l_solve2(CHOLMOD_A, ls->L, &B, NULL, &ls->X, NULL, &ls->Y, &ls->E,
                              &ls->c);
    in_cholmod = 0;
    if (!ok)
        return nf_error(NF_ESOLVER, "CHOLMOD solve failed (status %d)", ls->c.status);
    memmove(x, ls->X->x, (size_t)ls->n * sizeof *x);
    return NF_OK;
}

int64_t nf_linsolve_factor_nnz(const nf_linsolve *ls) {
    return (int64_t)ls->c.lnz;
}

double nf_linsolve_factor_flops(const nf_linsolve *ls) {
    return ls->c.fl;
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
