/* strand.c - the force-length law of one strand: m-FJC, linear, table (methods.md §1).
 *
 * m-FJC: its closed forms and their inverse are in mfjc.c.
 *
 * Linear: f = k_lin (L - L0) stress-free, f = k_lin L prestressed.
 * Table: force vs full length L from a CSV file, interpolated by a monotone
 * piecewise cubic Hermite (Fritsch & Carlson, SIAM J. Numer. Anal. 17 (1980) 238;
 * slopes of Fritsch & Butland, SIAM J. Sci. Stat. Comput. 5 (1984) 300, as in
 * PCHIP), continued linearly with the end slopes outside the table; the energy
 * integrates the cubics exactly.
 *
 * Every function here is pure after nf_strand_create (thread-safe, no allocation).
 */
#include "netfrac/strand.h"

#include "law/mfjc.h"
#include "netfrac/measured.h"
#include "netfrac/status.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the strand ---------------------------------------------------------- */

struct nf_strand {
    nf_law_kind law;
    nf_reference reference;
    double f_f, L_f, L0; /* rupture force [force], rupture and initial length [length] */
    double K1, K2, Lx;   /* m-FJC [force], [force], [length]; NAN otherwise */
    double k_lin;        /* linear [force/length]; NAN otherwise */
    double k0;           /* zero-force stiffness [force/length] */
    double f_L0;         /* force at L0 [force] */
    double u_L0;     /* raw (or table) energy at L0, subtracted by eval [force*length] */
    double U_strand; /* int_{L0}^{L_f} f dL [force*length] */
    int64_t n;       /* table points (0 otherwise) */
    double *tL, *tF; /* size n: knot lengths [length], forces [force] */
    double *td, *tW; /* size n: slopes df/dL, energy int_{tL[0]}^{tL[i]} f dL */
};

/* Table knots closer than this fraction of the largest force count as zero
 * force (stress-free start): round-off of measured or converted data. */
#define TABLE_ZERO_FORCE_TOL 1e-12
/* Fewest table rows, in the whole table and between L0 and L_f: a cubic
 * Hermite with estimated slopes needs three secants to show a curvature. */
#define TABLE_MIN_POINTS 4

/* ---- table: monotone cubic Hermite ---------------------------------------- */

/* Largest i in [0, n-2] with a[i] <= v, for a[0] <= v <= a[n-1]. */
static int64_t table_seg(const double *a, int64_t n, double v) {
    int64_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int64_t mid = lo + (hi - lo) / 2;
        if (a[mid] <= v)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* Force, stiffness and energy int_{tL[0]}^{L} f dL of the interpolant. */
static void table_eval(const nf_strand *s, double L, double *f, double *k, double *W) {
    const double *tL = s->tL, *tF = s->tF, *td = s->td, *tW = s->tW;
    int64_t n = s->n;
    if (L < tL[0] || L > tL[n - 1]) { /* linear continuation with the end slope */
        int64_t e = L < tL[0] ? 0 : n - 1;
        double dL = L - tL[e];
        *f = tF[e] + td[e] * dL;
        *k = td[e];
        *W = tW[e] + dL * (tF[e] + 0.5 * td[e] * dL);
        return;
    }
    int64_t i = table_seg(tL, n, L);
    double h = tL[i + 1] - tL[i], t = (L - tL[i]) / h, m = 1.0 - t;
    double F0 = tF[i], F1 = tF[i + 1], d0 = h * td[i], d1 = h * td[i + 1];
    *f = F0 * (1.0 + 2.0 * t) * m * m + d0 * t * m * m + F1 * t * t * (3.0 - 2.0 * t) +
         d1 * t * t * (t - 1.0);
    *k = (6.0 * t * m * (F1 - F0) + d0 * m * (1.0 - 3.0 * t) + d1 * t * (3.0 * t - 2.0)) /
         h;
    double t2 = t * t, t3 = t2 * t, t4 = t3 * t; /* integrated Hermite basis */
    *W = tW[i] + h * (F0 * (t - t3 + 0.5 * t4) + d0 * (0.5 * t2 - t3 / 1.5 + 0.25 * t4) +
                      F1 * (t3 - 0.5 * t4) + d1 * (0.25 * t4 - t3 / 3.0));
}

/* Length at force f: the inverse of table_eval. */
static double table_length(const nf_strand *s, double f) {
    const double *tL = s->tL, *tF = s->tF, *td = s->td;
    int64_t n = s->n;
    if (f <= tF[0]) return tL[0] + (f - tF[0]) / td[0];
    if (f >= tF[n - 1]) return tL[n - 1] + (f - tF[n - 1]) / td[n - 1];
    int64_t i = table_seg(tF, n, f);
    double h = tL[i + 1] - tL[i];
    double lo = 0.0, hi = 1.0, t = (f - tF[i]) / (tF[i + 1] - tF[i]);
    for (int it = 0; it < 100; it++) { /* Newton on the monotone cubic, bisection guard */
        double fv, kv, W;
        table_eval(s, tL[i] + t * h, &fv, &kv, &W);
        double r = fv - f;
        if (r == 0.0) break;
        if (r > 0.0)
            hi = t;
        else
            lo = t;
        double tn = kv > 0.0 ? t - r / (kv * h) : 0.5 * (lo + hi);
        if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
        double dt = fabs(tn - t);
        t = tn;
        if (dt <= 4.0 * DBL_EPSILON || hi - lo <= 4.0 * DBL_EPSILON) break;
    }
    return tL[i] + t * h;
}

/* Slopes (Fritsch-Butland weighted harmonic mean inside, the three-point
 * formula at the ends, floored at a quarter of the end secant so the end
 * stiffness stays positive where PCHIP would set 0) and cumulative energy. */
static void table_setup(nf_strand *s) {
    int64_t n = s->n;
    const double *L = s->tL, *F = s->tF;
    double *d = s->td, *W = s->tW;
    for (int64_t i = 1; i + 1 < n; i++) {
        double h0 = L[i] - L[i - 1], h1 = L[i + 1] - L[i];
        double s0 = (F[i] - F[i - 1]) / h0, s1 = (F[i + 1] - F[i]) / h1;
        double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
        d[i] = (w0 + w1) / (w0 / s0 + w1 / s1); /* <= 3 min(s0, s1): monotone */
    }
    for (int e = 0; e < 2; e++) {
        int64_t a = e ? n - 1 : 0, b = e ? n - 2 : 1, c = e ? n - 3 : 2;
        double h0 = fabs(L[b] - L[a]), h1 = fabs(L[c] - L[b]);
        double s0 = (F[b] - F[a]) / (L[b] - L[a]), s1 = (F[c] - F[b]) / (L[c] - L[b]);
        double de = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
        d[a] = fmin(fmax(de, 0.25 * s0), 3.0 * s0);
    }
    W[0] = 0.0;
    for (int64_t i = 0; i + 1 < n; i++) {
        double h = L[i + 1] - L[i];
        W[i + 1] = W[i] + h * (0.5 * (F[i] + F[i + 1]) + h * (d[i] - d[i + 1]) / 12.0);
    }
}

/* Read p->table into s->tL, s->tF (scaled by the units), with room for the
 * slopes td and energies tW (measured.h checks format and monotonicity). */
static int table_load(const nf_strand_params *p, nf_strand *s) {
    nf_measured m;
    NF_TRY(nf_measured_read(p->table, "strand.table", "length,force",
                            p->table_length_unit, p->table_force_unit, TABLE_MIN_POINTS,
                            &m));
    int64_t n = m.n;
    s->tL = malloc((size_t)(4 * n) * sizeof(double));
    if (!s->tL) {
        nf_measured_free(&m);
        return nf_error(NF_ENOMEM, "strand.table = %s: out of memory (%lld rows)",
                        p->table, (long long)n);
    }
    s->tF = s->tL + n, s->td = s->tL + 2 * n, s->tW = s->tL + 3 * n;
    memcpy(s->tL, m.x, (size_t)n * sizeof(double));
    memcpy(s->tF, m.y, (size_t)n * sizeof(double));
    s->n = n;
    nf_measured_free(&m);
    return NF_OK;
}

/* ---- parameters ----------------------------------------------------------- */

#define GIVEN(v) (!isnan(v))

void nf_strand_params_init(nf_strand_params *p) {
    memset(p, 0, sizeof *p);
    p->law = NF_LAW_MFJC;
    p->reference = NF_REF_STRESS_FREE;
    p->f_f = p->L_f = p->nonlinearity = p->Lx_over_Lf = NAN;
    p->K1 = p->K2 = p->Lx = p->stretch_f = p->L0 = NAN;
    p->table = NULL;
    p->table_length_unit = 1.0;
    p->table_force_unit = 1.0;
}

/* NF_EINVAL with "strand.<key> = <v>: <what>". */
__attribute__((format(printf, 3, 4))) static int bad(const char *key, double v,
                                                     const char *fmt, ...) {
    char what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (isnan(v)) return nf_error(NF_EINVAL, "strand.%s = (not given): %s", key, what);
    return nf_error(NF_EINVAL, "strand.%s = %.15g: %s", key, v, what);
}

static int need(const char *key, double v, const char *combo) {
    return GIVEN(v) ? NF_OK : bad(key, v, "required for %s", combo);
}

static int unused(const char *key, double v, const char *why) {
    return GIVEN(v) ? bad(key, v, "%s", why) : NF_OK;
}

static int no_table(const nf_strand_params *p, const char *law) {
    if (!p->table || !p->table[0]) return NF_OK;
    return nf_error(NF_EINVAL,
                    "strand.table = %s: not used with law = %s (only with law = table)",
                    p->table, law);
}

/* Every given number in its domain, whatever the law. */
static int check_domains(const nf_strand_params *p) {
    static const char *const keys[] = {"f_f", "L_f", "nonlinearity", "Lx_over_Lf",
                                       "K1",  "K2",  "Lx",           "L0"};
    const double vals[] = {p->f_f, p->L_f, p->nonlinearity, p->Lx_over_Lf,
                           p->K1,  p->K2,  p->Lx,           p->L0};
    for (int i = 0; i < 8; i++)
        if (GIVEN(vals[i]) && !(vals[i] > 0.0 && isfinite(vals[i])))
            return bad(keys[i], vals[i], "must be a positive finite number");
    if (GIVEN(p->stretch_f) && !(p->stretch_f > 1.0 && isfinite(p->stretch_f)))
        return bad("stretch_f", p->stretch_f,
                   "must be a finite number > 1 (stretch_f = L_f/L0 of the strand)");
    if (GIVEN(p->stretch_f) && GIVEN(p->L0))
        return bad("stretch_f", p->stretch_f,
                   "give either strand.stretch_f or strand.L0 (= %.15g), not both",
                   p->L0);
    return NF_OK;
}

static int need_stretch_or_L0(const nf_strand_params *p, const char *combo) {
    if (GIVEN(p->stretch_f) || GIVEN(p->L0)) return NF_OK;
    return bad("stretch_f", NAN, "%s needs strand.stretch_f (L_f/L0) or strand.L0",
               combo);
}

/* L0 below L_f: a strand must stretch to break. */
static int check_L0_below(double L0, double L_f, const char *why) {
    if (L0 < L_f) return NF_OK;
    return bad("L0", L0, "must be below the rupture length L_f = %.15g%s", L_f, why);
}

static int create_mfjc(const nf_strand_params *p, nf_strand *s) {
    static const char by_point[] = "m-FJC by rupture point (f_f, L_f, nonlinearity, "
                                   "Lx_over_Lf, and stretch_f or L0)";
    static const char direct[] =
        "m-FJC given directly (K1, K2, Lx, f_f, and stretch_f or L0)";
    int sf = p->reference == NF_REF_STRESS_FREE;
    NF_TRY(no_table(p, "mfjc"));
    int is_direct = GIVEN(p->K1) || GIVEN(p->K2) || GIVEN(p->Lx);
    if (is_direct) {
        static const char why[] = "cannot be combined with K1, K2, Lx: give either the "
                                  "rupture point (f_f, L_f, nonlinearity, Lx_over_Lf) or "
                                  "the law (K1, K2, Lx, f_f)";
        NF_TRY(unused("nonlinearity", p->nonlinearity, why));
        NF_TRY(unused("Lx_over_Lf", p->Lx_over_Lf, why));
        NF_TRY(unused("L_f", p->L_f, why));
        NF_TRY(need("K1", p->K1, direct));
        NF_TRY(need("K2", p->K2, direct));
        NF_TRY(need("Lx", p->Lx, direct));
        NF_TRY(need("f_f", p->f_f, direct));
        NF_TRY(need_stretch_or_L0(p, direct));
        s->K1 = p->K1, s->K2 = p->K2, s->Lx = p->Lx, s->f_f = p->f_f;
        double q_f = nf_mfjc_extension(s->f_f, s->K1, s->K2, s->Lx);
        if (!(q_f > 0.0 && isfinite(q_f)))
            return bad("f_f", p->f_f, "gives the rupture extension q(f_f) = %.15g", q_f);
        if (sf) {
            s->L0 = GIVEN(p->L0) ? p->L0 : q_f / (p->stretch_f - 1.0);
            s->L_f = s->L0 + q_f;
        } else {
            s->L_f = q_f;
            s->L0 = GIVEN(p->L0) ? p->L0 : q_f / p->stretch_f;
            NF_TRY(check_L0_below(s->L0, s->L_f, " = q(f_f) (prestressed)"));
        }
    } else {
        NF_TRY(need("f_f", p->f_f, by_point));
        NF_TRY(need("L_f", p->L_f, by_point));
        NF_TRY(need("nonlinearity", p->nonlinearity, by_point));
        NF_TRY(need("Lx_over_Lf", p->Lx_over_Lf, by_point));
        NF_TRY(need_stretch_or_L0(p, by_point));
        s->f_f = p->f_f, s->L_f = p->L_f;
        s->Lx = p->Lx_over_Lf * p->L_f;
        s->L0 = GIVEN(p->L0) ? p->L0 : p->L_f / p->stretch_f;
        NF_TRY(check_L0_below(s->L0, s->L_f, ""));
        double q_f = sf ? s->L_f - s->L0 : s->L_f;
        int it;
        double x = nf__mfjc_x(q_f / s->Lx, 1.0 / p->nonlinearity, &it); /* f_f/K1 */
        s->K1 = s->f_f / x;
        s->K2 = p->nonlinearity * s->K1;
        if (!(s->Lx > 0.0 && isfinite(s->Lx)))
            return bad("Lx_over_Lf", p->Lx_over_Lf,
                       "gives Lx = %.15g (with L_f = %.15g): outside the floating-point "
                       "range",
                       s->Lx, s->L_f);
        if (!(s->K1 > 0.0 && isfinite(s->K1) && s->K2 > 0.0 && isfinite(s->K2)))
            return bad("nonlinearity", p->nonlinearity,
                       "gives K1 = %.15g, K2 = %.15g (with f_f = %.15g): outside the "
                       "floating-point range",
                       s->K1, s->K2, s->f_f);
    }
    if (!(s->L0 > 0.0 && isfinite(s->L0) && s->L_f > s->L0 && isfinite(s->L_f)))
        return bad("L0", s->L0, "gives L_f = %.15g: outside the floating-point range",
                   s->L_f);
    s->k0 = 3.0 * s->K1 / s->Lx;
    if (!sf) nf_mfjc_force(s->L0, s->K1, s->K2, s->Lx, &s->f_L0, NULL, &s->u_L0);
    return NF_OK;
}

static int create_linear(const nf_strand_params *p, nf_strand *s) {
    static const char combo[] = "law = linear (f_f, L_f, and stretch_f or L0)";
    static const char why[] = "not used with law = linear (give f_f, L_f, and stretch_f "
                              "or L0)";
    NF_TRY(no_table(p, "linear"));
    NF_TRY(unused("nonlinearity", p->nonlinearity, why));
    NF_TRY(unused("Lx_over_Lf", p->Lx_over_Lf, why));
    NF_TRY(unused("K1", p->K1, why));
    NF_TRY(unused("K2", p->K2, why));
    NF_TRY(unused("Lx", p->Lx, why));
    NF_TRY(need("f_f", p->f_f, combo));
    NF_TRY(need("L_f", p->L_f, combo));
    NF_TRY(need_stretch_or_L0(p, combo));
    s->f_f = p->f_f, s->L_f = p->L_f;
    s->L0 = GIVEN(p->L0) ? p->L0 : p->L_f / p->stretch_f;
    NF_TRY(check_L0_below(s->L0, s->L_f, ""));
    if (p->reference == NF_REF_STRESS_FREE) {
        s->k_lin = s->f_f / (s->L_f - s->L0);
    } else {
        s->k_lin = s->f_f / s->L_f; /* a zero-rest-length spring */
        s->f_L0 = s->k_lin * s->L0;
    }
    if (!(s->k_lin > 0.0 && isfinite(s->k_lin)))
        return bad("f_f", p->f_f, "gives the stiffness k_lin = %.15g", s->k_lin);
    s->k0 = s->k_lin;
    return NF_OK;
}

static int create_table(const nf_strand_params *p, nf_strand *s) {
    static const char why[] = "not used with law = table (give table, and optionally f_f "
                              "and L0)";
    int sf = p->reference == NF_REF_STRESS_FREE;
    NF_TRY(unused("nonlinearity", p->nonlinearity, why));
    NF_TRY(unused("Lx_over_Lf", p->Lx_over_Lf, why));
    NF_TRY(unused("K1", p->K1, why));
    NF_TRY(unused("K2", p->K2, why));
    NF_TRY(unused("Lx", p->Lx, why));
    NF_TRY(unused("L_f", p->L_f,
                  "not used with law = table (L_f = L(f_f) follows from the table)"));
    NF_TRY(unused("stretch_f", p->stretch_f,
                  "not used with law = table (give L0, a length in the table; default: "
                  "its first)"));
    if (!p->table || !p->table[0])
        return bad("table", NAN, "law = table needs a CSV file of length,force rows");
    if (!(p->table_length_unit > 0.0 && isfinite(p->table_length_unit)))
        return nf_error(
            NF_EINVAL,
            "strand.table_length_unit = %.15g: must be a positive finite factor "
            "(table length -> case length unit)",
            p->table_length_unit);
    if (!(p->table_force_unit > 0.0 && isfinite(p->table_force_unit)))
        return nf_error(
            NF_EINVAL,
            "strand.table_force_unit = %.15g: must be a positive finite factor "
            "(table force -> case force unit)",
            p->table_force_unit);
    NF_TRY(table_load(p, s));
    int64_t n = s->n;
    double fbig = fmax(fabs(s->tF[0]), fabs(s->tF[n - 1]));
    s->L0 = GIVEN(p->L0) ? p->L0 : s->tL[0];
    if (!(s->L0 >= s->tL[0] && s->L0 < s->tL[n - 1])) /* coverage of L0..L_f */
        return bad("L0", s->L0,
                   "outside the lengths of strand.table = %s (%.15g to %.15g in case "
                   "units); the table must cover L0..L_f, not be extrapolated",
                   p->table, s->tL[0], s->tL[n - 1]);
    if (sf) { /* snap a knot at L0 with round-off force to exactly zero */
        int64_t i = s->L0 <= s->tL[0] ? 0 : table_seg(s->tL, n, s->L0);
        if (s->tL[i] == s->L0 && fabs(s->tF[i]) <= TABLE_ZERO_FORCE_TOL * fbig)
            s->tF[i] = 0.0;
        if (i > 0 && !(s->tF[i - 1] < s->tF[i]))
            return nf_error(NF_EINVAL, "strand.table = %s: forces must increase strictly",
                            p->table);
    }
    table_setup(s);
    double f0, k0, W0;
    table_eval(s, s->L0, &f0, &k0, &W0);
    s->u_L0 = W0;
    if (sf && !(fabs(f0) <= TABLE_ZERO_FORCE_TOL * fbig)) {
        static const char what[] = "with reference = stress-free a strand at L0 carries "
                                   "no force (use reference = prestressed for a table "
                                   "that starts under load)";
        if (GIVEN(p->L0))
            return bad("L0", p->L0, "the table force there is %.15g; %s", f0, what);
        return nf_error(
            NF_EINVAL,
            "strand.table = %s: the force at the first length (L0 = %.15g) is "
            "%.15g, not 0; %s",
            p->table, s->L0, f0, what);
    }
    if (!sf && f0 < 0.0)
        return bad("L0", s->L0,
                   "the table force there is %.15g < 0; with reference = prestressed L0 "
                   "must be at or beyond the zero-force length %.15g",
                   f0, table_length(s, 0.0));
    s->f_L0 = sf ? 0.0 : f0;
    s->f_f = GIVEN(p->f_f) ? p->f_f : s->tF[n - 1];
    if (!(s->f_f > s->f_L0 && s->f_f <= s->tF[n - 1]))
        return bad("f_f", s->f_f,
                   "must lie in the table: above the force at L0 (%.15g) and at most the "
                   "last tabulated force (%.15g)",
                   s->f_L0, s->tF[n - 1]);
    s->L_f = s->f_f == s->tF[n - 1] ? s->tL[n - 1] : table_length(s, s->f_f);
    int64_t inside = 0; /* knots in [L0, L_f]: the curve the strand uses */
    for (int64_t i = 0; i < n; i++)
        inside += s->tL[i] >= s->L0 && s->tL[i] <= s->L_f;
    if (inside < TABLE_MIN_POINTS)
        return nf_error(
            NF_EINVAL,
            "strand.table = %s: %lld rows between L0 = %.15g and L_f = %.15g; "
            "at least %d are needed to interpolate the curve the strand uses",
            p->table, (long long)inside, s->L0, s->L_f, TABLE_MIN_POINTS);
    double Lz = table_length(s, 0.0), fz, Wz;
    table_eval(s, Lz, &fz, &s->k0, &Wz); /* stiffness at zero force */
    return NF_OK;
}

int nf_strand_create(const nf_strand_params *p, nf_strand **out) {
    *out = NULL;
    if (p->law != NF_LAW_MFJC && p->law != NF_LAW_LINEAR && p->law != NF_LAW_TABLE)
        return nf_error(NF_EINVAL, "strand.law = %d: must be mfjc, linear or table",
                        (int)p->law);
    if (p->reference != NF_REF_STRESS_FREE && p->reference != NF_REF_PRESTRESSED)
        return nf_error(NF_EINVAL,
                        "strand.reference = %d: must be stress-free or prestressed",
                        (int)p->reference);
    NF_TRY(check_domains(p));
    nf_strand *s = calloc(1, sizeof *s);
    if (!s) return nf_error(NF_ENOMEM, "strand: out of memory");
    s->law = p->law;
    s->reference = p->reference;
    s->K1 = s->K2 = s->Lx = s->k_lin = NAN;
    int rc = p->law == NF_LAW_MFJC     ? create_mfjc(p, s)
             : p->law == NF_LAW_LINEAR ? create_linear(p, s)
                                       : create_table(p, s);
    if (rc == NF_OK) {
        double u;
        nf_strand_eval(s, s->L_f, NULL, NULL, &u);
        s->U_strand = u;
        *out = s;
    } else {
        nf_strand_destroy(&s);
    }
    return rc;
}

void nf_strand_destroy(nf_strand **s) {
    if (!s || !*s) return;
    free((*s)->tL);
    free(*s);
    *s = NULL;
}

void nf_strand_get_info(const nf_strand *s, nf_strand_info *info) {
    info->law = s->law;
    info->reference = s->reference;
    info->f_f = s->f_f, info->L_f = s->L_f, info->L0 = s->L0;
    info->K1 = s->K1, info->K2 = s->K2, info->Lx = s->Lx;
    info->k_lin = s->k_lin;
    info->k0 = s->k0;
    info->f_L0 = s->f_L0;
    info->U_strand = s->U_strand;
    info->table_points = s->n;
}

void nf_strand_eval(const nf_strand *s, double L, double *f, double *k, double *u) {
    double fv, kv, uv = 0.0;
    int sf = s->reference == NF_REF_STRESS_FREE;
    switch (s->law) {
    case NF_LAW_MFJC:
        /* q < 0 (stress-free compression) is the linear spring of k0 */
        nf_mfjc_force(sf ? L - s->L0 : L, s->K1, s->K2, s->Lx, &fv, &kv, u ? &uv : NULL);
        uv -= s->u_L0;
        break;
    case NF_LAW_LINEAR:
        kv = s->k_lin;
        if (sf)
            fv = kv * (L - s->L0), uv = 0.5 * kv * (L - s->L0) * (L - s->L0);
        else
            fv = kv * L, uv = 0.5 * kv * (L - s->L0) * (L + s->L0);
        break;
    default:
        table_eval(s, L, &fv, &kv, &uv);
        uv -= s->u_L0;
        break;
    }
    if (f) *f = fv;
    if (k) *k = kv;
    if (u) *u = uv;
}

double nf_strand_length(const nf_strand *s, double f) {
    int sf = s->reference == NF_REF_STRESS_FREE;
    switch (s->law) {
    case NF_LAW_MFJC: {
        double q = nf_mfjc_extension(f, s->K1, s->K2, s->Lx);
        return sf ? s->L0 + q : q;
    }
    case NF_LAW_LINEAR:
        return sf ? s->L0 + f / s->k_lin : f / s->k_lin;
    default:
        return table_length(s, f);
    }
}
