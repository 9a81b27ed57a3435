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

#include "netfrac/case.h"
#include "netfrac/path.h"
#include "netfrac/puretest.h"
#include "netfrac/results.h"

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

/* ---- a size study (converge_output.c): the records of `netfrac converge` --- */

#define NF_CONVERGE_MAX_SIZES 14 /* 8 * 2^13 = 65536 layers */

/* One size: its run's folder and the fields of the results schema that a
 * study keeps of it (h0, alpha, h_c/h0, gamma0/M, nodes, load steps,
 * factorisations, the coarse layout, the wall time). */
typedef struct nf_converge_size {
    long long layers;
    char dir[NF_PATH_MAX];
    int reused;   /* read back from dir (--resume), not run */
    void *fields; /* a cJSON object of those fields; NULL until run or read */
} nf_converge_size;

typedef struct nf_converge_study {
    long long from, to; /* first and largest size [layers] */
    double tol;         /* the relative change that counts as converged */
    int layout_check;   /* the largest size run again, its layout twice as wide */
    nf_converge_size size[NF_CONVERGE_MAX_SIZES];
    int n;
    nf_converge_size layout; /* the layout check's run */
    int have_layout;
    double layout_err; /* |alpha(layout) - alpha(largest size)| */
    nf_converge_limit limit;
} nf_converge_study;

/* Field id of size z (NAN if missing or null). */
double nf_converge_field(const nf_converge_size *z, nf_result_id id);
/* The fields kept of run r of case c into z. */
int nf_converge_keep(nf_converge_size *z, const nf_case *c, const nf_puretest_result *r);
/* --resume: z's fields from z->dir/results.json when z->dir/case.ini is c's
 * echo byte for byte and the run reached a rupture. 1 if taken, 0 if not. */
int nf_converge_read_back(nf_converge_size *z, const nf_case *c);
/* s->limit from its sizes (with the layout's error once measured). */
int nf_converge_update(nf_converge_study *s);
/* stage/converge.json (the case base, the settings, every size, the limit),
 * converge.csv and converge.png/.svg (alpha against 1/h0 with the limit). */
int nf_converge_write(const char *stage, const nf_case *base, const nf_converge_study *s);
/* The fields of every size. */
void nf_converge_study_free(nf_converge_study *s);

#endif
