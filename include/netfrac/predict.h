/* predict.h - Gamma0 of a network predicted without simulating it
 * (methods.md §8): by the scaling law Gamma0 = alpha M f_f L_f, with alpha of
 * the lattice at the strand's nonlinearity K2/K1 taken from netfrac's own
 * measured runs, and by Lake-Thomas, Gamma0_LT = M U_strand.
 *
 * The table of alpha (predict.c, the one place it is stored) holds, per 2D
 * lattice and K2/K1 in {1, 100, 1e4}, alpha of the largest sample run, its
 * spread over sample sizes and its provenance (doc/benchmarks.md §1, §4). All
 * rows: m-FJC, stress-free, L_f/L0 = 6, Lx/L_f = 0.5, angle 0. alpha at
 * another K2/K1 is interpolated linearly in log10(K2/K1) (alpha and spread);
 * outside 1..1e4 the nearest row is used and the prediction says so. A law
 * without K2/K1 (table, linear) gets the middle of the lattice's alpha range
 * with half that range added to its spread.
 */
#ifndef NETFRAC_PREDICT_H
#define NETFRAC_PREDICT_H

#include <stdint.h>

#include "netfrac/lattice.h"
#include "netfrac/strand.h"

typedef struct nf_alpha_row {
    nf_lattice_kind kind;
    double K2_over_K1;  /* strand nonlinearity of the runs [-] */
    double alpha;       /* Gamma0/(M f_f L_f) of the largest sample [-] */
    double spread;      /* max - min of alpha over the sample sizes listed [-] */
    int64_t layers;     /* strand layers of the sample giving alpha */
    const char *source; /* where the runs are recorded and how they were made */
} nf_alpha_row;

/* The table: *n rows, grouped by lattice, K2/K1 increasing. */
const nf_alpha_row *nf_predict_alpha_table(int *n);

/* Table conditions that alpha also depends on (not tabulated). */
#define NF_PREDICT_TABLE_STRETCH_F  6.0 /* L_f / L0 */
#define NF_PREDICT_TABLE_LX_OVER_LF 0.5 /* Lx / L_f */

typedef enum nf_alpha_basis {
    NF_ALPHA_INTERPOLATED = 0, /* K2/K1 inside the table: interpolated */
    NF_ALPHA_NEAREST = 1,      /* K2/K1 outside: the nearest row */
    NF_ALPHA_RANGE = 2         /* no K2/K1 (table, linear law): middle of the range */
} nf_alpha_basis;

typedef struct nf_prediction {
    double f_f, L_f, L0, U_strand; /* the strand [force], [length], [force*length] */
    double K2_over_K1;             /* NAN when the law has none */
    double M;                      /* strands crossing the crack plane [1/length] */
    int M_given;                /* 1: M from the caller, 0: the lattice's closed form */
    double alpha, alpha_spread; /* from the table [-] */
    int basis;                  /* nf_alpha_basis */
    double gamma0, gamma0_lo, gamma0_hi; /* alpha M f_f L_f, +- spread [force/length] */
    double gamma0_LT;                    /* M U_strand [force/length] */
    double ratio_to_LT;                  /* gamma0 / gamma0_LT [-] */
} nf_prediction;

/* Predict for strand s on lattice kind at angle (degrees). M: the strands
 * crossing the crack plane per unit length, measured (e.g. the areal chain
 * density of a gel), or NAN for the lattice's closed form at spacing L0.
 * NF_EINVAL when the table has no row for the lattice or M is not > 0. */
int nf_predict_gamma0(nf_lattice_kind kind, double angle, const nf_strand *s, double M,
                      nf_prediction *p);

/* "interpolated", "nearest", "range". */
const char *nf_predict_basis_name(int basis);

#endif
