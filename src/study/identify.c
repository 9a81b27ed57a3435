/* identify.c - the inverse method: the m-FJC law from a measured un-notched
 * pure-shear curve (identify.h; methods.md §8).
 *
 * Each residual evaluation builds the law (K1, K2, Lx, L0, f_f) with
 * nf_strand_create and evaluates the unit-cell stress at every measured
 * stretch. Starts: the rupture-point form with L_f = 1.1 lambda_max L0 (the
 * longest strand of the cell stretches about lambda L0), K2/K1 in {1, 10,
 * ..., 1e4} and Lx/L_f in {0.3, 0.6}; both forces are then scaled so the start
 * passes through the last measured point (s is proportional to the force
 * scale at fixed shape). The lowest cost of the Levenberg-Marquardt runs is
 * kept.
 */
#include "netfrac/identify.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/unitcell.h"

#define MAX_ITER 200
/* On the finite sample each evaluation loads it once: keep the budget small. */
#define MAX_ITER_SAMPLE 30

typedef struct model {
    const nf_identify_input *in;
    double smax;
    const nf_case *sample; /* NULL: the unit cell; else its finite sample */
} model;

int nf_identify_cell_stress(nf_lattice_kind kind, double angle, const nf_strand *s,
                            double lambda, double *stress) {
    double W;
    return nf_unitcell_energy(kind, angle, s, lambda, &W, stress);
}

static int make_law(const nf_identify_input *in, double K1, double K2, double Lx,
                    nf_strand **s) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.reference = in->reference;
    p.K1 = K1, p.K2 = K2, p.Lx = Lx, p.L0 = in->L0, p.f_f = in->f_f;
    return nf_strand_create(&p, s);
}

static int residuals(const double *u, void *ctx, double *r) {
    const model *m = ctx;
    const nf_identify_input *in = m->in;
    double K1 = exp(u[0]), K2 = exp(u[1]), Lx = exp(u[2]);
    if (!(isfinite(K1) && isfinite(K2) && isfinite(Lx) && K1 > 0 && K2 > 0 && Lx > 0))
        return -1;
    nf_strand *s = NULL;
    if (make_law(in, K1, K2, Lx, &s) < 0) return -1;
    int rc = 0;
    if (m->sample) { /* one loading of the finite sample through every lambda_i */
        int outcome;
        char msg[256];
        if (nf_puretest_unnotched_at(m->sample, s, in->lambda, in->n, r, &outcome, msg,
                                     sizeof msg) < 0 ||
            outcome < 0)
            rc = -1;
        for (int64_t i = 0; i < in->n && rc == 0; i++)
            r[i] = (r[i] - in->s[i]) / m->smax;
        nf_strand_destroy(&s);
        return rc;
    }
    for (int64_t i = 0; i < in->n && rc == 0; i++) {
        double sv;
        if (nf_identify_cell_stress(in->kind, in->angle, s, in->lambda[i], &sv) < 0)
            rc = -1;
        else
            r[i] = (sv - in->s[i]) / m->smax;
    }
    nf_strand_destroy(&s);
    return rc;
}

/* Parameters, standard errors and fit quality of the best run r->lsq. */
static int quality(const model *m, nf_identify_result *r) {
    const double *u = r->lsq.p, *sd = r->lsq.sd;
    r->K1 = exp(u[0]), r->K2 = exp(u[1]), r->Lx = exp(u[2]);
    r->K1_sd = r->K1 * sd[0], r->K2_sd = r->K2 * sd[1], r->Lx_sd = r->Lx * sd[2];
    const nf_identify_input *in = m->in;
    double *res = malloc((size_t)in->n * sizeof *res);
    if (!res) return nf_error(NF_ENOMEM, "identify: out of memory");
    if (residuals(u, (void *)m, res) < 0) {
        free(res);
        return nf_error(NF_ESOLVER,
                        "identify: the identified law (K1 = %g, K2 = %g, Lx = "
                        "%g) cannot be evaluated",
                        r->K1, r->K2, r->Lx);
    }
    double ss = 0, mean = 0, tot = 0, mx = 0;
    for (int64_t i = 0; i < in->n; i++)
        mean += in->s[i] / (double)in->n;
    for (int64_t i = 0; i < in->n; i++) {
        double d = res[i] * m->smax;
        ss += d * d, tot += (in->s[i] - mean) * (in->s[i] - mean);
        mx = fmax(mx, fabs(d));
    }
    free(res);
    r->rms_rel = sqrt(ss / (double)in->n) / m->smax;
    r->max_rel = mx / m->smax;
    r->r2 = tot > 0 ? 1 - ss / tot : NAN;
    nf_error_clear();
    return NF_OK;
}

int nf_identify_mfjc(const nf_identify_input *in, nf_identify_result *r) {
    static const double ratios[] = {1, 10, 100, 1e3, 1e4};
    static const double lx[] = {0.3, 0.6};
    memset(r, 0, sizeof *r);
    r->K1 = r->K2 = r->Lx = r->K1_sd = r->K2_sd = r->Lx_sd = NAN;
    if (in->n < 4)
        return nf_error(NF_EINVAL, "curve: %lld points; at least 4 are needed",
                        (long long)in->n);
    if (!(in->L0 > 0 && isfinite(in->L0)))
        return nf_error(NF_EINVAL, "strand.L0 = %g: must be a positive lattice spacing",
                        in->L0);
    if (!(in->f_f > 0 && isfinite(in->f_f)))
        return nf_error(NF_EINVAL, "strand.f_f = %g: must be a positive rupture force",
                        in->f_f);
    model m = {in, 0, NULL};
    double lmax = 0;
    for (int64_t i = 0; i < in->n; i++) {
        m.smax = fmax(m.smax, fabs(in->s[i]));
        lmax = fmax(lmax, in->lambda[i]);
    }
    if (!(lmax > 1))
        return nf_error(NF_EINVAL,
                        "curve: the largest stretch h/h0 is %g; the curve "
                        "must stretch the sample (h > h0)",
                        lmax);
    if (!(m.smax > 0)) return nf_error(NF_EINVAL, "curve: every measured force is 0");
    double best = INFINITY;
    for (size_t a = 0; a < sizeof ratios / sizeof ratios[0]; a++)
        for (size_t b = 0; b < sizeof lx / sizeof lx[0]; b++) {
            nf_strand_params p;
            nf_strand_params_init(&p);
            p.reference = in->reference;
            p.f_f = 1.0, p.L_f = 1.1 * lmax * in->L0, p.L0 = in->L0;
            p.nonlinearity = ratios[a], p.Lx_over_Lf = lx[b];
            nf_strand *s = NULL;
            if (nf_strand_create(&p, &s) < 0) continue;
            nf_strand_info si;
            nf_strand_get_info(s, &si);
            double s1;
            int ok = nf_identify_cell_stress(in->kind, in->angle, s, lmax, &s1) == NF_OK;
            nf_strand_destroy(&s);
            if (!ok || !(s1 > 0)) continue;
            double scale = m.smax / s1; /* forces scale the stress at fixed shape */
            double u0[3] = {log(si.K1 * scale), log(si.K2 * scale), log(si.Lx)};
            nf_lsq_result lr;
            int rc = nf_lsq_solve(residuals, &m, in->n, 3, u0, MAX_ITER, &lr);
            if (rc == NF_ENOMEM) return rc;
            if (rc < 0) continue;
            r->starts++;
            if (!(lr.cost < best)) continue;
            best = lr.cost;
            r->lsq = lr;
        }
    if (!isfinite(best))
        return nf_error(NF_EINVAL, "identify: no m-FJC start could be evaluated on the "
                                   "unit cell for this curve");
    return quality(&m, r);
}

int nf_identify_refine_sample(const nf_identify_input *in, const nf_case *c,
                              nf_identify_result *r) {
    model m = {in, 0, c};
    for (int64_t i = 0; i < in->n; i++)
        m.smax = fmax(m.smax, fabs(in->s[i]));
    double u0[3] = {log(r->K1), log(r->K2), log(r->Lx)};
    nf_lsq_result lr;
    int rc = nf_lsq_solve(residuals, &m, in->n, 3, u0, MAX_ITER_SAMPLE, &lr);
    if (rc == NF_EINVAL)
        return nf_error(NF_ESOLVER,
                        "identify --model sample: the %lld-layer sample has "
                        "no equilibrium along the curve with the unit cell's "
                        "law",
                        (long long)c->lattice.layers);
    NF_TRY(rc);
    r->lsq = lr;
    r->starts = 1;
    return quality(&m, r);
}
