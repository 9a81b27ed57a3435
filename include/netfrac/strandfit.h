/* strandfit.h - least-squares fit of the m-FJC law (K1, K2, Lx, and L0 if
 * asked) to a measured single-strand force-length curve (methods.md §8).
 *
 * Model: f(L) = g(q; K1, K2, Lx), the m-FJC force at extension q = L - L0
 * (stress-free) or q = L (prestressed), strand.h. Residuals in force scaled
 * by the largest measured force, r_i = (f(L_i) - f_i) / max f; parameters
 * ln K1, ln K2, ln Lx (positive by construction) and L0 / (L_n - L_1).
 * Starts: the rupture-point form of strand.h through the last measured
 * point with K2/K1 in {1, 10, ..., 1e4} and Lx/L_f in {0.25, 0.5, 1}; the
 * lowest cost of the Levenberg-Marquardt runs (lsq.h) from each is kept.
 */
#ifndef NETFRAC_STRANDFIT_H
#define NETFRAC_STRANDFIT_H

#include <stdint.h>

#include "netfrac/lsq.h"
#include "netfrac/strand.h"

typedef struct nf_strandfit_result {
    double K1, K2, Lx, L0; /* fitted law [force], [force], [length], [length] */
    double K1_sd, K2_sd, Lx_sd,
        L0_sd;               /* standard errors, same units; L0_sd NAN if fixed */
    double rms_rel, max_rel; /* rms and max |f(L_i) - f_i| / max f of the fit [-] */
    double r2;               /* 1 - SS_res / SS_tot of the forces */
    int64_t n;               /* points used */
    int starts;              /* starts tried */
    nf_lsq_result lsq;       /* the best run */
} nf_strandfit_result;

/* Fit the n points (L[i], f[i]) (lengths increasing, forces increasing,
 * n >= 4). L0: the initial length (fixed unless fit_L0; then the start).
 * NF_OK with r filled (r->lsq.reason says whether it converged);
 * NF_EINVAL if the data or L0 cannot be fitted, NF_ENOMEM. */
int nf_strandfit_mfjc(const double *L, const double *f, int64_t n, nf_reference ref,
                      double L0, int fit_L0, nf_strandfit_result *r);

/* The fitted force at L (for curves and residuals). */
double nf_strandfit_force(const nf_strandfit_result *r, nf_reference ref, double L);

#endif
