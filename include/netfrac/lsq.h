/* lsq.h - nonlinear least squares, min_p sum_i r_i(p)^2, behind one call:
 * GSL's trust-region Levenberg-Marquardt (gsl_multifit_nlinear, geodesic
 * acceleration off) with a forward-difference Jacobian (methods.md §8).
 *
 * Used by the strand fit (strandfit.h) and the inverse identification
 * (identify.h). GSL's abort-on-error handler is switched off here; every
 * GSL status becomes a reason. Non-convergence is an outcome, not an error.
 */
#ifndef NETFRAC_LSQ_H
#define NETFRAC_LSQ_H

#include <stdint.h>

#define NF_LSQ_PMAX 8 /* most parameters */

/* Residuals r (size n) at parameters p (size np). Return 0, or -1 when p is
 * outside the model's domain (the step is then rejected). */
typedef int (*nf_lsq_residual_fn)(const double *p, void *ctx, double *r);

typedef enum nf_lsq_reason {
    NF_LSQ_CONVERGED = 1,   /* small step or small gradient */
    NF_LSQ_MAX_ITER = -1,   /* iteration budget used up */
    NF_LSQ_NO_PROGRESS = -2 /* no step reduces the cost (GSL_ENOPROG) */
} nf_lsq_reason;

typedef struct nf_lsq_result {
    int reason;             /* nf_lsq_reason */
    int64_t iterations;     /* trust-region iterations */
    int64_t evaluations;    /* residual evaluations (Jacobian columns included) */
    double p[NF_LSQ_PMAX];  /* best parameters */
    double sd[NF_LSQ_PMAX]; /* standard errors sqrt(C_jj s^2), s^2 = cost/(n-np);
                               NAN when n <= np or J is rank deficient */
    double cost;            /* sum r_i^2 at p */
} nf_lsq_result;

/* Minimise from p0 (size np <= NF_LSQ_PMAX, n >= np residuals), at most
 * max_iter iterations. NF_OK with r->reason set; NF_EINVAL for bad sizes or
 * a p0 outside the domain; NF_ENOMEM. */
int nf_lsq_solve(nf_lsq_residual_fn fn, void *ctx, int64_t n, int np, const double *p0,
                 int64_t max_iter, nf_lsq_result *r);

#endif
