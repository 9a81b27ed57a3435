/* lsq.c - nonlinear least squares by GSL's trust-region Levenberg-Marquardt
 * (lsq.h; methods.md §8).
 *
 * The caller's residual function is wrapped for gsl_multifit_nlinear with a
 * forward-difference Jacobian (fdf.df = NULL, GSL's default step). A point
 * outside the model's domain (fn returns -1) is given residuals of
 * OUTSIDE_RESIDUAL each: the trust region rejects the step and shrinks, so
 * the iteration never leaves the domain. Stopping: GSL's tests with
 * xtol = 1e-10 (relative step), gtol = 1e-12 (scaled gradient), ftol = 0.
 * Standard errors from the covariance (J^T J)^-1 at the solution, scaled by
 * the residual variance s^2 = cost/(n - np).
 */
#include "netfrac/lsq.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"

/* Residual of each point outside the domain: far above any fitted (scaled)
 * residual, finite so GSL's cost stays a number. */
#define OUTSIDE_RESIDUAL 1e6
#define XTOL             1e-10
#define GTOL             1e-12
/* Covariance: columns of J below this relative size count as rank deficient. */
#define COVAR_EPSREL 1e-12

typedef struct wrap {
    nf_lsq_residual_fn fn;
    void *ctx;
    int64_t n, evaluations;
    int np;
    double *r; /* size n: residuals (GSL may pass a strided column of J) */
} wrap;

static int gsl_f(const gsl_vector *x, void *params, gsl_vector *f) {
    wrap *w = params;
    double p[NF_LSQ_PMAX];
    for (int j = 0; j < w->np; j++)
        p[j] = gsl_vector_get(x, (size_t)j);
    w->evaluations++;
    int ok = w->fn(p, w->ctx, w->r) == 0;
    for (int64_t i = 0; i < w->n; i++)
        gsl_vector_set(f, (size_t)i,
                       ok && isfinite(w->r[i]) ? w->r[i] : OUTSIDE_RESIDUAL);
    return GSL_SUCCESS;
}

int nf_lsq_solve(nf_lsq_residual_fn fn, void *ctx, int64_t n, int np, const double *p0,
                 int64_t max_iter, nf_lsq_result *r) {
    memset(r, 0, sizeof *r);
    for (int j = 0; j < NF_LSQ_PMAX; j++)
        r->p[j] = r->sd[j] = NAN;
    r->cost = NAN;
    if (np < 1 || np > NF_LSQ_PMAX || n < np)
        return nf_error(NF_EINVAL,
                        "lsq: %lld residuals and %d parameters: need 1 <= np "
                        "<= %d and n >= np",
                        (long long)n, np, NF_LSQ_PMAX);
    gsl_set_error_handler_off(); /* every GSL status is handled here */
    int rc = NF_OK;
    wrap w = {fn, ctx, n, 0, np, malloc((size_t)n * sizeof(double))};
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_fdf fdf = {0};
    fdf.f = gsl_f;
    fdf.df = NULL;  /* forward differences */
    fdf.fvv = NULL; /* no geodesic acceleration */
    fdf.n = (size_t)n;
    fdf.p = (size_t)np;
    fdf.params = &w;
    gsl_vector *x = gsl_vector_alloc((size_t)np);
    gsl_matrix *cov = gsl_matrix_alloc((size_t)np, (size_t)np);
    gsl_multifit_nlinear_workspace *ws = gsl_multifit_nlinear_alloc(
        gsl_multifit_nlinear_trust, &par, (size_t)n, (size_t)np);
    if (!w.r || !x || !cov || !ws) {
        rc = nf_error(NF_ENOMEM, "lsq: out of memory (%lld residuals)", (long long)n);
        goto done;
    }
    for (int j = 0; j < np; j++)
        gsl_vector_set(x, (size_t)j, p0[j]);
    if (fn(p0, ctx, w.r) < 0) {
        rc = nf_error(NF_EINVAL, "lsq: the start point is outside the model's domain");
        goto done;
    }
    if (gsl_multifit_nlinear_init(x, &fdf, ws) != GSL_SUCCESS) {
        rc = nf_error(NF_EINVAL, "lsq: the start point could not be evaluated");
        goto done;
    }
    int info = 0;
    int st = gsl_multifit_nlinear_driver((size_t)max_iter, XTOL, GTOL, 0.0, NULL, NULL,
                                         &info, ws);
    r->reason = st == GSL_SUCCESS    ? NF_LSQ_CONVERGED
                : st == GSL_EMAXITER ? NF_LSQ_MAX_ITER
                                     : NF_LSQ_NO_PROGRESS;
    r->iterations = (int64_t)gsl_multifit_nlinear_niter(ws);
    gsl_vector *xb = gsl_multifit_nlinear_position(ws);
    gsl_vector *fb = gsl_multifit_nlinear_residual(ws);
    double chi2;
    gsl_blas_ddot(fb, fb, &chi2);
    r->cost = chi2;
    for (int j = 0; j < np; j++)
        r->p[j] = gsl_vector_get(xb, (size_t)j);
    if (n > np && gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(ws), COVAR_EPSREL,
                                             cov) == GSL_SUCCESS) {
        double s2 = chi2 / (double)(n - np);
        for (int j = 0; j < np; j++) {
            double c = gsl_matrix_get(cov, (size_t)j, (size_t)j);
            r->sd[j] = c > 0 ? sqrt(c * s2) : NAN;
        }
    }
done:
    r->evaluations = w.evaluations;
    gsl_multifit_nlinear_free(ws);
    gsl_matrix_free(cov);
    gsl_vector_free(x);
    free(w.r);
    return rc;
}
