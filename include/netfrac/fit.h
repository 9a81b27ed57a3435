/* fit.h - the scaling law from many results: gamma0/M = alpha f_f L_f per
 * lattice, and alpha against n_loop - 2 (methods.md §7; Hartquist et al.,
 * Phys. Rev. X 15, 011002 (2025)).
 *
 * With x = f_f L_f and y = gamma0/M (both > 0) of n cases:
 *   alpha        = exp(mean ln(y/x)): least squares of ln y = ln alpha + ln x,
 *                  the slope fixed at 1. Every case counts the same whatever
 *                  its scale, which is what a collapse over decades needs;
 *                  this is the alpha reported.
 *   alpha_ls     = sum x y / sum x^2: least squares of y = alpha x through the
 *                  origin (dominated by the largest x when x spans decades).
 *   slope_log    = the free least-squares slope of ln y against ln x (1 when
 *                  the law holds), with its intercept and R^2; NAN when x does
 *                  not vary (all ln x within 1e-12).
 *   r2           = 1 - SS_res / SS_tot of the slope-1 log model, SS_tot =
 *                  sum (ln y - mean ln y)^2; near 1 when x spans decades and
 *                  the law holds; 0 or less when x does not vary (then the
 *                  data say nothing about the scaling), NAN if SS_tot = 0.
 *   r2_ls        = 1 - sum (y - alpha_ls x)^2 / sum (y - mean y)^2.
 *   ratio_mean, ratio_sd = mean and sample standard deviation of y/x (the
 *                  spread of alpha over the cases);
 *   max_rel_dev  = max |y / (alpha x) - 1|.
 * alpha against n_loop - 2 (2D lattices): alpha = c (n_loop - 2) through the
 * origin, c = sum a m / sum m^2, R^2 = 1 - SS_res / sum (a - mean a)^2.
 */
#ifndef NETFRAC_FIT_H
#define NETFRAC_FIT_H

#include <stdint.h>

typedef struct nf_fit_result {
    int64_t n;
    double alpha, alpha_ls;
    double r2, r2_ls;
    double slope_log, intercept_log, r2_slope; /* ln y = intercept + slope ln x */
    double ratio_mean, ratio_sd;
    double max_rel_dev;
} nf_fit_result;

/* Fit n points (x[i], y[i]), all finite and > 0. NF_EINVAL if n < 1 or a
 * point is not; r->n = n. With n = 1: alpha = y/x, spreads 0, R^2 NAN. */
int nf_fit_alpha(const double *x, const double *y, int64_t n, nf_fit_result *r);

/* One case of a results table. */
typedef struct nf_fit_point {
    char id[40];
    char lattice[32];
    int n_loop;
    double f_f, L_f, gamma0_over_M; /* [force], [length], [force*length] */
    double U_strand, lake_thomas_ratio, K2_over_K1;
} nf_fit_point;

typedef struct nf_fit_data {
    nf_fit_point *p; /* size n: the cases with outcome "rupture" */
    int64_t n;
    int64_t excluded;  /* records without a usable result (failed, no rupture,
                          non-positive or missing values) */
    int64_t bad_lines; /* lines that are not records */
} nf_fit_data;

/* Read a results table: results.jsonl or results.csv of `netfrac sweep`
 * (told apart by content), or one results.json of `netfrac run`. Columns or
 * fields used: id, lattice, n_loop, f_f, L_f, gamma0_over_M (or gamma0 and
 * M), U_strand, lake_thomas_ratio, K2_over_K1, outcome (only "rupture" is
 * used). NF_EIO if unreadable, NF_EINVAL if it has no such columns. */
int nf_fit_read(const char *path, nf_fit_data *d);
void nf_fit_data_free(nf_fit_data *d);

/* Per lattice, in order of first appearance. */
typedef struct nf_fit_lattice {
    char lattice[32];
    int n_loop;
    nf_fit_result fit;
    double lt_min, lt_mean, lt_max; /* Lake-Thomas ratio over its cases */
    double K2_over_K1_min, K2_over_K1_max;
} nf_fit_lattice;

typedef struct nf_fit_loop {
    int64_t n; /* lattices used (2D: n_loop 3, 4, 6) */
    double c;  /* alpha = c (n_loop - 2) */
    double r2;
} nf_fit_loop;

/* Fit every lattice of d and alpha against n_loop - 2. *out (size *n_out)
 * is the caller's to free. loop->n = 0 when fewer than one 2D lattice. */
int nf_fit_by_lattice(const nf_fit_data *d, nf_fit_lattice **out, int *n_out,
                      nf_fit_loop *loop);

#endif
