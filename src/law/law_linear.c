/* law_linear.c - the linear (Hookean) law of a strand (law.h, methods.md §1):
 * f = k_lin (L - L0) stress-free, f = k_lin L prestressed (a zero-rest-length
 * spring), k_lin from the rupture point (f_f, L_f) and stretch_f or L0.
 */
#include "law/law.h"

#include <math.h>

#include "netfrac/status.h"

static int linear_create(const nf_strand_params *p, nf_strand *s) {
    static const char combo[] = "law = linear (f_f, L_f, and stretch_f or L0)";
    NF_TRY(nf__strand_need("f_f", p->f_f, combo));
    NF_TRY(nf__strand_need("L_f", p->L_f, combo));
    NF_TRY(nf__strand_need_stretch_or_L0(p, combo));
    s->f_f = p->f_f, s->L_f = p->L_f;
    s->L0 = NF__GIVEN(p->L0) ? p->L0 : p->L_f / p->stretch_f;
    NF_TRY(nf__strand_check_L0_below(s->L0, s->L_f, ""));
    if (p->reference == NF_REF_STRESS_FREE) {
        s->k_lin = s->f_f / (s->L_f - s->L0);
    } else {
        s->k_lin = s->f_f / s->L_f; /* a zero-rest-length spring */
        s->f_L0 = s->k_lin * s->L0;
    }
    if (!(s->k_lin > 0.0 && isfinite(s->k_lin)))
        return nf__strand_bad("f_f", p->f_f, "gives the stiffness k_lin = %.15g",
                              s->k_lin);
    s->k0 = s->k_lin;
    return NF_OK;
}

static void linear_eval(const nf_strand *s, double L, double *f, double *k, double *u) {
    double kv = s->k_lin;
    *k = kv;
    if (s->reference == NF_REF_STRESS_FREE) {
        *f = kv * (L - s->L0);
        if (u) *u = 0.5 * kv * (L - s->L0) * (L - s->L0);
    } else {
        *f = kv * L;
        if (u) *u = 0.5 * kv * (L - s->L0) * (L + s->L0);
    }
}

static double linear_length(const nf_strand *s, double f) {
    return s->reference == NF_REF_STRESS_FREE ? s->L0 + f / s->k_lin : f / s->k_lin;
}

static void linear_info(const nf_strand *s, nf_strand_info *info) {
    info->k_lin = s->k_lin;
}

const nf__law_ops nf__law_linear_ops = {linear_create, linear_eval, linear_length,
                                        linear_info};
