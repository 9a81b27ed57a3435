/* strand.h - the force-length law of one strand (methods.md §1).
 *
 * A law is a monotonic raw curve g: extension q >= 0 -> force f >= 0 with
 * g(0) = 0. The reference state maps the strand length L to q:
 *   stress-free (default): q = L - L0; for L < L0 the strand is a linear
 *                          spring with the zero-force stiffness k0.
 *   prestressed:           q = L (the raw law in the full length), so a
 *                          strand at L0 already carries g(L0) > 0.
 * nf_strand_eval() returns force, stiffness df/dL and energy
 * u(L) = int_{L0}^{L} f dL (so u(L0) = 0 in both references).
 * Rupture: when f reaches f_f, i.e. L reaches L_f.
 *
 * Units: any consistent set; every length in [length], force in [force],
 * energy in [force*length].
 */
#ifndef NETFRAC_STRAND_H
#define NETFRAC_STRAND_H

#include <stdint.h>

typedef enum nf_law_kind { NF_LAW_MFJC = 0, NF_LAW_LINEAR, NF_LAW_TABLE } nf_law_kind;
typedef enum nf_reference { NF_REF_STRESS_FREE = 0, NF_REF_PRESTRESSED } nf_reference;

/* What the user gives (case file section [strand]). A double is "not given"
 * when it is NAN. Accepted combinations (checked by nf_strand_create):
 *  m-FJC by rupture point: f_f, L_f, nonlinearity (K2/K1), Lx_over_Lf,
 *                          and one of stretch_f (L_f/L0) or L0;
 *  m-FJC directly:         K1, K2, Lx, f_f, and one of stretch_f or L0;
 *  linear:                 f_f, L_f, and one of stretch_f or L0;
 *  table:                  table (CSV of length,force), optional f_f
 *                          (default: the last tabulated force), and L0
 *                          (default: first tabulated length). */
typedef struct nf_strand_params {
    nf_law_kind law;
    nf_reference reference;
    double f_f;               /* rupture force [force] */
    double L_f;               /* length at rupture [length] */
    double nonlinearity;      /* K2/K1 [-] */
    double Lx_over_Lf;        /* Lx/L_f [-] */
    double K1, K2;            /* m-FJC forces [force] */
    double Lx;                /* m-FJC crossover length [length] */
    double stretch_f;         /* L_f/L0 [-] */
    double L0;                /* initial (lattice) length [length] */
    const char *table;        /* CSV path, columns length,force; NULL if none */
    double table_length_unit; /* factor: table length -> case length unit */
    double table_force_unit;  /* factor: table force -> case force unit */
} nf_strand_params;

/* Fill p with "nothing given": law m-FJC, stress-free, every double NAN,
 * table NULL, table units 1. */
void nf_strand_params_init(nf_strand_params *p);

typedef struct nf_strand nf_strand; /* opaque; immutable after create */

/* Validate p, solve for the missing parameters (e.g. K1, K2 from the rupture
 * point), load a table. On error returns NF_EINVAL / NF_EIO / NF_ENOMEM with a
 * message naming the key (strand.<key>), its value and what is allowed, and
 * sets *out = NULL. */
int nf_strand_create(const nf_strand_params *p, nf_strand **out);
void nf_strand_destroy(nf_strand **s);

/* Derived quantities of a created law. */
typedef struct nf_strand_info {
    nf_law_kind law;
    nf_reference reference;
    double f_f, L_f, L0;  /* rupture force, rupture length, initial length */
    double K1, K2, Lx;    /* m-FJC (NAN for other laws) */
    double k_lin;         /* linear stiffness (NAN for other laws) [force/length] */
    double k0;            /* zero-force stiffness dg/dq at q = 0 [force/length] */
    double f_L0;          /* force at L0 (0 stress-free) [force] */
    double U_strand;      /* int_{L0}^{L_f} f dL [force*length] */
    int64_t table_points; /* number of table rows (0 otherwise) */
} nf_strand_info;
void nf_strand_get_info(const nf_strand *s, nf_strand_info *info);

/* Force f [force], stiffness k = df/dL [force/length] and energy
 * u = int_{L0}^{L} f dL at length L > 0. Any of f, k, u may be NULL.
 * Pure and thread-safe. Beyond L_f the law continues smoothly (the protocol
 * decides about rupture). */
void nf_strand_eval(const nf_strand *s, double L, double *f, double *k, double *u);

/* Length L at force f (0 <= f), the inverse of eval; for f = 0 returns the
 * zero-force length (L0 stress-free, 0 prestressed). */
double nf_strand_length(const nf_strand *s, double f);

/* --- m-FJC building blocks (exposed for tests) --------------------------- */
/* Raw m-FJC extension q(f) = Lx [coth(f/K1) - K1/f] (1 + f/K2). */
double nf_mfjc_extension(double f, double K1, double K2, double Lx);
/* Raw m-FJC inverse f(q), its stiffness df/dq and energy int_0^q f dq. */
void nf_mfjc_force(double q, double K1, double K2, double Lx, double *f, double *k,
                   double *u);

#endif
