/* test_linsolve.c - the CHOLMOD handle: solves SPD systems to round-off,
 * reports an indefinite matrix as not positive definite (small matrices,
 * which CHOLMOD factors simplicially, and large ones, supernodally), and
 * factors A + shift*I. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "solve/linsolve.h"
#include "netfrac/status.h"

#define SOLVE_TOL 1e-10 /* residual / (|A| |x|) for well-conditioned systems */

/* Upper triangle of the m x m grid Laplacian plus diag_shift on the diagonal
 * (n = m*m), with entry 0 of the diagonal replaced by d0. */
typedef struct csc {
    int64_t n, *Ap, *Ai;
    double *Ax;
} csc;

static csc laplacian(int64_t m, double diag_shift, double d0) {
    csc A;
    A.n = m * m;
    A.Ap = calloc((size_t)A.n + 1, sizeof(int64_t));
    A.Ai = malloc((size_t)A.n * 3 * sizeof(int64_t));
    A.Ax = malloc((size_t)A.n * 3 * sizeof(double));
    int64_t nz = 0;
    for (int64_t c = 0; c < A.n; c++) {
        int64_t i = c % m, j = c / m;
        A.Ap[c] = nz;
        if (j > 0) A.Ai[nz] = c - m, A.Ax[nz++] = -1.0;
        if (i > 0) A.Ai[nz] = c - 1, A.Ax[nz++] = -1.0;
        A.Ai[nz] = c, A.Ax[nz++] = c == 0 ? d0 : 4.0 + diag_shift;
    }
    A.Ap[A.n] = nz;
    return A;
}

static void csc_free(csc *A) {
    free(A->Ap), free(A->Ai), free(A->Ax);
}

/* y = (A + shift I) x with A given by its upper triangle */
static void matvec(const csc *A, double shift, const double *x, double *y) {
    for (int64_t r = 0; r < A->n; r++)
        y[r] = shift * x[r];
    for (int64_t c = 0; c < A->n; c++)
        for (int64_t k = A->Ap[c]; k < A->Ap[c + 1]; k++) {
            int64_t r = A->Ai[k];
            y[r] += A->Ax[k] * x[c];
            if (r != c) y[c] += A->Ax[k] * x[r];
        }
}

static void check_solve(int64_t m) {
    csc A = laplacian(m, 0.01, 4.01);
    nf_linsolve *ls = NULL;
    assert_int_equal(nf_linsolve_create(A.n, A.Ap, A.Ai, A.Ax, &ls), NF_OK);
    for (int rep = 0; rep < 2; rep++) { /* refactor with the same analysis */
        const double shift = rep * 0.5;
        int posdef = 0;
        assert_int_equal(nf_linsolve_factor(ls, shift, &posdef), NF_OK);
        assert_int_equal(posdef, 1);
        double *b = malloc(sizeof(double) * A.n), *x = malloc(sizeof(double) * A.n);
        double *y = malloc(sizeof(double) * A.n);
        for (int64_t k = 0; k < A.n; k++)
            b[k] = sin(0.37 * k) + 1.0;
        assert_int_equal(nf_linsolve_solve(ls, b, x), NF_OK);
        matvec(&A, shift, x, y);
        double rmax = 0, xmax = 0;
        for (int64_t k = 0; k < A.n; k++) {
            rmax = fmax(rmax, fabs(y[k] - b[k]));
            xmax = fmax(xmax, fabs(x[k]));
        }
        assert_true(rmax <= SOLVE_TOL * 8.5 * xmax);
        free(b), free(x), free(y);
    }
    assert_true(nf_linsolve_factor_nnz(ls) >= A.Ap[A.n]);
    nf_linsolve_destroy(&ls);
    assert_null(ls);
    csc_free(&A);
}

static void test_solve_small(void **st) {
    (void)st;
    check_solve(6);
}

static void test_solve_large(void **st) {
    (void)st;
    check_solve(150);
}

/* A negative pivot must be reported, never factored as LDL'; a shift past
 * the negative eigenvalue makes it factorisable again. */
static void check_indefinite(int64_t m) {
    csc A = laplacian(m, 0.0, -3.0);
    nf_linsolve *ls = NULL;
    assert_int_equal(nf_linsolve_create(A.n, A.Ap, A.Ai, A.Ax, &ls), NF_OK);
    int posdef = 1;
    assert_int_equal(nf_linsolve_factor(ls, 0.0, &posdef), NF_OK);
    assert_int_equal(posdef, 0);
    assert_int_equal(nf_linsolve_factor(ls, 20.0, &posdef), NF_OK);
    assert_int_equal(posdef, 1);
    nf_linsolve_destroy(&ls);
    csc_free(&A);
    /* a singular (zero) pivot is not positive definite either */
    A = laplacian(m, 0.0, 0.0);
    for (int64_t k = 0; k < A.Ap[1]; k++)
        A.Ax[k] = 0.0;
    for (int64_t c = 1; c < A.n; c++)
        for (int64_t k = A.Ap[c]; k < A.Ap[c + 1]; k++)
            if (A.Ai[k] == 0) A.Ax[k] = 0.0;
    assert_int_equal(nf_linsolve_create(A.n, A.Ap, A.Ai, A.Ax, &ls), NF_OK);
    assert_int_equal(nf_linsolve_factor(ls, 0.0, &posdef), NF_OK);
    assert_int_equal(posdef, 0);
    nf_linsolve_destroy(&ls);
    csc_free(&A);
}

static void test_indefinite_small(void **st) {
    (void)st;
    check_indefinite(5);
}

static void test_indefinite_large(void **st) {
    (void)st;
    check_indefinite(150);
}

/* CHOLMOD's OpenMP regions run inline (linsolve.c): the same factor and
 * solution as with CHOLMOD's own teams, bit for bit, on a supernodal factor
 * (the 150 x 150 grid); and OpenMP regions outside CHOLMOD still get their
 * threads (the interposed GOMP_parallel forwards to libgomp). */
static void test_inline_openmp(void **st) {
    (void)st;
    csc A = laplacian(150, 0.01, 4.01);
    double *b = malloc(sizeof(double) * A.n), *x[2];
    for (int64_t k = 0; k < A.n; k++)
        b[k] = cos(0.11 * k);
    for (int mode = 0; mode < 2; mode++) {
        nf__linsolve_inline_openmp(mode);
        nf_linsolve *ls = NULL;
        int posdef = 0;
        x[mode] = malloc(sizeof(double) * A.n);
        assert_int_equal(nf_linsolve_create(A.n, A.Ap, A.Ai, A.Ax, &ls), NF_OK);
        int64_t before = nf__linsolve_inlined_regions();
        assert_int_equal(nf_linsolve_factor(ls, 0.0, &posdef), NF_OK);
        assert_int_equal(posdef, 1);
        assert_int_equal(nf_linsolve_solve(ls, b, x[mode]), NF_OK);
        /* the factor is supernodal: CHOLMOD opened regions, inline iff mode */
        if (mode)
            assert_true(nf__linsolve_inlined_regions() > before);
        else
            assert_true(nf__linsolve_inlined_regions() == before);
        nf_linsolve_destroy(&ls);
    }
    nf__linsolve_inline_openmp(1);
    assert_memory_equal(x[0], x[1], sizeof(double) * A.n);
#ifdef _OPENMP
    int team = 0;
    omp_set_dynamic(0); /* a loaded machine must not shrink the team */
#pragma omp parallel num_threads(2)
    {
#pragma omp master
        team = omp_get_num_threads();
    }
    assert_int_equal(team, 2);
#endif
    free(b), free(x[0]), free(x[1]);
    csc_free(&A);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solve_small),      cmocka_unit_test(test_solve_large),
        cmocka_unit_test(test_indefinite_small), cmocka_unit_test(test_indefinite_large),
        cmocka_unit_test(test_inline_openmp),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
