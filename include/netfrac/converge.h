/* converge.h - the large-sample limit of alpha from samples of doubling size.
 *
 * alpha(h0), measured at sample heights h0_1 < h0_2 < ... (each twice the
 * last), approaches its large-sample value as alpha_inf + c h0^-p when the
 * sizes are in the asymptotic range. From the last three sizes, with
 * d1 = a2 - a1, d2 = a3 - a2 and r = d2 / d1:
 *   0 < r <= 0.75 (monotone, contracting): Richardson extrapolation with the
 *     order estimated from the data, p = -ln r / ln q (q = h0_3 / h0_2),
 *     alpha_inf = a3 + d2 r / (1 - r); its error is the larger of the
 *     correction |alpha_inf - a3| (a wrong p moves the limit by about that
 *     much) and the last change |d2| (the sizes also scatter: the coarse
 *     layout changes with the size, and Richardson amplifies that scatter),
 *     plus the layout's;
 *   0.75 < r < 1 (contracting too slowly to extrapolate): alpha_inf = a3,
 *     error |d2| r / (1 - r), what the geometric series of the changes still
 *     holds, plus the layout's;
 *   otherwise (oscillating, or not contracting: not in the asymptotic range)
 *     no extrapolation: alpha_inf = a3, error |d2| plus the layout's.
 * With two sizes: the last value, error |a2 - a1|. Converged: each of the
 * last two doublings changed alpha by at most tol of its value (three sizes
 * at least: one small change can be a crossing of the scatter). */
#ifndef NETFRAC_CONVERGE_H
#define NETFRAC_CONVERGE_H

#include <stdint.h>

typedef enum nf_converge_model {
    NF_CONVERGE_NONE = 0,      /* fewer than two sizes: no limit */
    NF_CONVERGE_LAST = 1,      /* the largest size's value, not extrapolated */
    NF_CONVERGE_RICHARDSON = 2 /* extrapolated in 1/h0 with the fitted order */
} nf_converge_model;

typedef struct nf_converge_limit {
    nf_converge_model model;
    double alpha_limit;       /* NAN with NF_CONVERGE_NONE */
    double alpha_limit_err;   /* extrapolation + layout; NAN with NF_CONVERGE_NONE */
    double extrapolation_err; /* the extrapolation's part of it */
    double order;             /* p (NF_CONVERGE_RICHARDSON), else NAN */
    double last_change;       /* (a_n - a_{n-1}) / a_n, NAN with one size */
    double previous_change;   /* (a_{n-1} - a_{n-2}) / a_{n-1}, NAN with two or fewer */
    int converged;            /* the last two changes <= tol (n >= 3) */
} nf_converge_limit;

/* The limit of alpha[0..n) at heights h0[0..n) (increasing, each size's
 * ratio to the last the same to 1e-9 where Richardson is used), tol > 0,
 * layout_err >= 0 (an estimate of the coarse layout's error at the largest
 * size, added to the error bar; 0 if not measured). NF_EINVAL for
 * non-finite or non-increasing input. */
int nf_converge_limit_of(const double *h0, const double *alpha, int64_t n, double tol,
                         double layout_err, nf_converge_limit *out);

/* "none", "last size", "Richardson in 1/h0". */
const char *nf_converge_model_name(nf_converge_model m);

#endif
