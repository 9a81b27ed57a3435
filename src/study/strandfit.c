/* strandfit.c - the m-FJC law fitted to a measured strand curve (strandfit.h;
 * methods.md §8).
 *
 * Parameters u = (ln K1, ln K2, ln Lx [, L0 / span]), span = L_n - L_1; the
 * residuals r_i = (g(q_i; K1, K2, Lx) - f_i) / f_max use the exact m-FJC
 * inverse of mfjc.c (nf_mfjc_force), so the fit sees the law netfrac
 * simulates. Several starts (the rupture-point form through the last point)
 * guard against the flat valleys of K2 when the curve does not reach the
 * stretching regime; the standard errors then say so (large K2_sd).
 */
#include "netfrac/strandfit.h"

#include <math.h>
#include <string.h>

#include "netfrac/status.h"

/* Iterations per Levenberg-Marquardt run: ample for 3-4 parameters. */
#define MAX_ITER 400

typedef struct model {
    const double *L, *f;
    int64_t n;
    nf_reference ref;
    double L0, span, fmax;
    int fit_L0;
} model;

static void unpack(const model *m, const double *u, double *K1, double *K2, double *Lx,
                   double *L0) {
    *K1 = exp(u[0]), *K2 = exp(u[1]), *Lx = exp(u[2]);
    *L0 = m->fit_L0 ? u[3] * m->span : m->L0;
}

static double law_force(nf_reference ref, double K1, double K2, double Lx, double L0,
                        double L) {
    double f;
    nf_mfjc_force(ref == NF_REF_STRESS_FREE ? L - L0 : L, K1, K2, Lx, &f, NULL, NULL);
    return f;
}

static int residuals(const double *u, void *ctx, double *r) {
    const model *m = ctx;
    double K1, K2, Lx, L0;
    unpack(m, u, &K1, &K2, &Lx, &L0);
    if (!(isfinite(K1) && isfinite(K2) && isfinite(Lx) && K1 > 0 && K2 > 0 && Lx > 0))
        return -1;
    if (m->fit_L0 && !(L0 > 0)) return -1;
    for (int64_t i = 0; i < m->n; i++)
        r[i] = (law_force(m->ref, K1, K2, Lx, L0, m->L[i]) - m->f[i]) / m->fmax;
    return 0;
}

double nf_strandfit_force(const nf_strandfit_result *r, nf_reference ref, double L) {
    return law_force(ref, r->K1, r->K2, r->Lx, r->L0, L);
}

int nf_strandfit_mfjc(const double *L, const double *f, int64_t n, nf_reference ref,
                      double L0, int fit_L0, nf_strandfit_result *r) {
    static const double ratios[] = {1, 10, 100, 1e3, 1e4};
    static const double lx[] = {0.25, 0.5, 1.0};
    memset(r, 0, sizeof *r);
    r->K1 = r->K2 = r->Lx = r->L0 = NAN;
    r->K1_sd = r->K2_sd = r->Lx_sd = r->L0_sd = NAN;
    if (n < 4)
        return nf_error(NF_EINVAL, "fit-strand: %lld points; at least 4 are needed",
                        (long long)n);
    if (!(L0 > 0 && L0 < L[n - 1]))
        return nf_error(NF_EINVAL,
                        "strand.L0 = %.15g: must be positive and below the last measured "
                        "length %.15g",
                        L0, L[n - 1]);
    if (fit_L0 && ref != NF_REF_STRESS_FREE)
        return nf_error(NF_EINVAL, "fit-strand: --fit-L0 needs strand.reference = "
                                   "stress-free (prestressed: L0 only sets the start)");
    model m = {L, f, n, ref, L0, L[n - 1] - L[0], 0, fit_L0};
    if (!(m.span > 0)) m.span = L[n - 1];
    for (int64_t i = 0; i < n; i++)
        m.fmax = fmax(m.fmax, fabs(f[i]));
    if (!(m.fmax > 0))
        return nf_error(NF_EINVAL, "fit-strand: every measured force is 0");
    int np = fit_L0 ? 4 : 3;
    double best = INFINITY;
    for (size_t a = 0; a < sizeof ratios / sizeof ratios[0]; a++)
        for (size_t b = 0; b < sizeof lx / sizeof lx[0]; b++) {
            nf_strand_params p;
            nf_strand_params_init(&p);
            p.reference = ref;
            p.f_f = f[n - 1], p.L_f = L[n - 1], p.L0 = L0;
            p.nonlinearity = ratios[a], p.Lx_over_Lf = lx[b];
            nf_strand *s = NULL;
            if (nf_strand_create(&p, &s) < 0) continue; /* not a valid start */
            nf_strand_info in;
            nf_strand_get_info(s, &in);
            nf_strand_destroy(&s);
            double u0[4] = {log(in.K1), log(in.K2), log(in.Lx), L0 / m.span};
            nf_lsq_result lr;
            int rc = nf_lsq_solve(residuals, &m, n, np, u0, MAX_ITER, &lr);
            if (rc == NF_ENOMEM) return rc;
            r->starts++;
            if (rc < 0 || !(lr.cost < best)) continue;
            best = lr.cost;
            r->lsq = lr;
        }
    nf_error_clear();
    if (!isfinite(best))
        return nf_error(NF_EINVAL,
                        "fit-strand: no m-FJC start fits these %lld points "
                        "(is the curve a stiffening, monotone strand?)",
                        (long long)n);
    const double *u = r->lsq.p, *sd = r->lsq.sd;
    unpack(&m, u, &r->K1, &r->K2, &r->Lx, &r->L0);
    r->K1_sd = r->K1 * sd[0], r->K2_sd = r->K2 * sd[1], r->Lx_sd = r->Lx * sd[2];
    if (fit_L0) r->L0_sd = sd[3] * m.span;
    double ss = 0, mean = 0, tot = 0, mx = 0;
    for (int64_t i = 0; i < n; i++)
        mean += f[i] / (double)n;
    for (int64_t i = 0; i < n; i++) {
        double d = law_force(ref, r->K1, r->K2, r->Lx, r->L0, L[i]) - f[i];
        ss += d * d, tot += (f[i] - mean) * (f[i] - mean);
        mx = fmax(mx, fabs(d));
    }
    r->rms_rel = sqrt(ss / (double)n) / m.fmax;
    r->max_rel = mx / m.fmax;
    r->r2 = tot > 0 ? 1 - ss / tot : NAN;
    r->n = n;
    return NF_OK;
}
