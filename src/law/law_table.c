/* law_table.c - a strand's law as a table (law.h, methods.md §1): force vs
 * full length L from a CSV file (measured.h), interpolated by a monotone
 * piecewise cubic Hermite (Fritsch & Carlson, SIAM J. Numer. Anal. 17 (1980)
 * 238; slopes of Fritsch & Butland, SIAM J. Sci. Stat. Comput. 5 (1984) 300, as
 * in PCHIP), continued linearly with the end slopes outside the table; the
 * energy integrates the cubics exactly. f_f defaults to the last tabulated
 * force, L0 to the first tabulated length.
 */
#include "law/law.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/measured.h"
#include "netfrac/status.h"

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

static int table_create(const nf_strand_params *p, nf_strand *s) {
    int sf = p->reference == NF_REF_STRESS_FREE;
    if (!p->table || !p->table[0])
        return nf__strand_bad("table", NAN,
                              "law = table needs a CSV file of length,force rows");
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
    s->L0 = NF__GIVEN(p->L0) ? p->L0 : s->tL[0];
    if (!(s->L0 >= s->tL[0] && s->L0 < s->tL[n - 1])) /* coverage of L0..L_f */
        return nf__strand_bad(
            "L0", s->L0,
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
        if (NF__GIVEN(p->L0))
            return nf__strand_bad("L0", p->L0, "the table force there is %.15g; %s", f0,
                                  what);
        return nf_error(
            NF_EINVAL,
            "strand.table = %s: the force at the first length (L0 = %.15g) is "
            "%.15g, not 0; %s",
            p->table, s->L0, f0, what);
    }
    if (!sf && f0 < 0.0)
        return nf__strand_bad(
            "L0", s->L0,
            "the table force there is %.15g < 0; with reference = prestressed L0 "
            "must be at or beyond the zero-force length %.15g",
            f0, table_length(s, 0.0));
    s->f_L0 = sf ? 0.0 : f0;
    s->f_f = NF__GIVEN(p->f_f) ? p->f_f : s->tF[n - 1];
    if (!(s->f_f > s->f_L0 && s->f_f <= s->tF[n - 1]))
        return nf__strand_bad(
            "f_f", s->f_f,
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

static void table_eval_at(const nf_strand *s, double L, double *f, double *k, double *u) {
    double W;
    table_eval(s, L, f, k, &W);
    if (u) *u = W - s->u_L0;
}

static void table_info(const nf_strand *s, nf_strand_info *info) {
    info->table_points = s->n;
}

const nf__law_ops nf__law_table_ops = {table_create, table_eval_at, table_length,
                                       table_info};
