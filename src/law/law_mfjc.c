/* law_mfjc.c - the m-FJC law of a strand (law.h, methods.md §1): its
 * parameters by the rupture point (f_f, L_f, nonlinearity = K2/K1,
 * Lx_over_Lf) or given directly (K1, K2, Lx, f_f), each with stretch_f or
 * L0; force, stiffness, energy and inverse by the closed forms of mfjc.c.
 * Stress-free, the raw law is in q = L - L0 (q < 0: the linear spring of k0);
 * prestressed, in q = L.
 */
#include "law/law.h"

#include <math.h>

#include "law/mfjc.h"
#include "netfrac/status.h"

static int mfjc_create(const nf_strand_params *p, nf_strand *s) {
    static const char by_point[] = "m-FJC by rupture point (f_f, L_f, nonlinearity, "
                                   "Lx_over_Lf, and stretch_f or L0)";
    static const char direct[] =
        "m-FJC given directly (K1, K2, Lx, f_f, and stretch_f or L0)";
    int sf = p->reference == NF_REF_STRESS_FREE;
    int is_direct = NF__GIVEN(p->K1) || NF__GIVEN(p->K2) || NF__GIVEN(p->Lx);
    if (is_direct) {
        static const char why[] = "cannot be combined with K1, K2, Lx: give either the "
                                  "rupture point (f_f, L_f, nonlinearity, Lx_over_Lf) or "
                                  "the law (K1, K2, Lx, f_f)";
        if (NF__GIVEN(p->nonlinearity))
            return nf__strand_bad("nonlinearity", p->nonlinearity, "%s", why);
        if (NF__GIVEN(p->Lx_over_Lf))
            return nf__strand_bad("Lx_over_Lf", p->Lx_over_Lf, "%s", why);
        if (NF__GIVEN(p->L_f)) return nf__strand_bad("L_f", p->L_f, "%s", why);
        NF_TRY(nf__strand_need("K1", p->K1, direct));
        NF_TRY(nf__strand_need("K2", p->K2, direct));
        NF_TRY(nf__strand_need("Lx", p->Lx, direct));
        NF_TRY(nf__strand_need("f_f", p->f_f, direct));
        NF_TRY(nf__strand_need_stretch_or_L0(p, direct));
        s->K1 = p->K1, s->K2 = p->K2, s->Lx = p->Lx, s->f_f = p->f_f;
        double q_f = nf_mfjc_extension(s->f_f, s->K1, s->K2, s->Lx);
        if (!(q_f > 0.0 && isfinite(q_f)))
            return nf__strand_bad("f_f", p->f_f,
                                  "gives the rupture extension q(f_f) = %.15g", q_f);
        if (sf) {
            s->L0 = NF__GIVEN(p->L0) ? p->L0 : q_f / (p->stretch_f - 1.0);
            s->L_f = s->L0 + q_f;
        } else {
            s->L_f = q_f;
            s->L0 = NF__GIVEN(p->L0) ? p->L0 : q_f / p->stretch_f;
            NF_TRY(nf__strand_check_L0_below(s->L0, s->L_f, " = q(f_f) (prestressed)"));
        }
    } else {
        NF_TRY(nf__strand_need("f_f", p->f_f, by_point));
        NF_TRY(nf__strand_need("L_f", p->L_f, by_point));
        NF_TRY(nf__strand_need("nonlinearity", p->nonlinearity, by_point));
        NF_TRY(nf__strand_need("Lx_over_Lf", p->Lx_over_Lf, by_point));
        NF_TRY(nf__strand_need_stretch_or_L0(p, by_point));
        s->f_f = p->f_f, s->L_f = p->L_f;
        s->Lx = p->Lx_over_Lf * p->L_f;
        s->L0 = NF__GIVEN(p->L0) ? p->L0 : p->L_f / p->stretch_f;
        NF_TRY(nf__strand_check_L0_below(s->L0, s->L_f, ""));
        double q_f = sf ? s->L_f - s->L0 : s->L_f;
        int it;
        double x = nf__mfjc_x(q_f / s->Lx, 1.0 / p->nonlinearity, &it); /* f_f/K1 */
        s->K1 = s->f_f / x;
        s->K2 = p->nonlinearity * s->K1;
        if (!(s->Lx > 0.0 && isfinite(s->Lx)))
            return nf__strand_bad(
                "Lx_over_Lf", p->Lx_over_Lf,
                "gives Lx = %.15g (with L_f = %.15g): outside the floating-point "
                "range",
                s->Lx, s->L_f);
        if (!(s->K1 > 0.0 && isfinite(s->K1) && s->K2 > 0.0 && isfinite(s->K2)))
            return nf__strand_bad(
                "nonlinearity", p->nonlinearity,
                "gives K1 = %.15g, K2 = %.15g (with f_f = %.15g): outside the "
                "floating-point range",
                s->K1, s->K2, s->f_f);
    }
    if (!(s->L0 > 0.0 && isfinite(s->L0) && s->L_f > s->L0 && isfinite(s->L_f)))
        return nf__strand_bad(
            "L0", s->L0, "gives L_f = %.15g: outside the floating-point range", s->L_f);
    s->k0 = 3.0 * s->K1 / s->Lx;
    if (!sf) nf_mfjc_force(s->L0, s->K1, s->K2, s->Lx, &s->f_L0, NULL, &s->u_L0);
    return NF_OK;
}

static void mfjc_eval(const nf_strand *s, double L, double *f, double *k, double *u) {
    int sf = s->reference == NF_REF_STRESS_FREE;
    /* q < 0 (stress-free compression) is the linear spring of k0 */
    nf_mfjc_force(sf ? L - s->L0 : L, s->K1, s->K2, s->Lx, f, k, u);
    if (u) *u -= s->u_L0;
}

static double mfjc_length(const nf_strand *s, double f) {
    double q = nf_mfjc_extension(f, s->K1, s->K2, s->Lx);
    return s->reference == NF_REF_STRESS_FREE ? s->L0 + q : q;
}

static void mfjc_info(const nf_strand *s, nf_strand_info *info) {
    info->K1 = s->K1, info->K2 = s->K2, info->Lx = s->Lx;
}

const nf__law_ops nf__law_mfjc_ops = {mfjc_create, mfjc_eval, mfjc_length, mfjc_info};
