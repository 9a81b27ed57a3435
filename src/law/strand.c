/* strand.c - the force-length law of one strand (strand.h, methods.md §1): the
 * table of the laws (nf__laws: each law's name, its ops, the [strand] keys it
 * takes; law.h) and the dispatcher over it. The laws are one file each:
 * law_mfjc.c (on the closed forms of mfjc.c), law_linear.c, law_table.c.
 *
 * nf_strand_create checks what holds for every law (the law, the reference,
 * each given number in its domain, not both stretch_f and L0), refuses the
 * given keys the law does not take, and hands the rest to the law's create.
 *
 * Every function here but create is pure (thread-safe, no allocation).
 */
#include "netfrac/strand.h"

#include "law/law.h"
#include "netfrac/status.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the table of the laws ---------------------------------------------- */

static const char *const mfjc_keys[] = {"f_f", "L_f", "nonlinearity", "Lx_over_Lf", "K1",
                                        "K2",  "Lx",  "stretch_f",    "L0",         NULL};
static const char *const mfjc_direct[] = {"K1", "K2", "Lx", NULL};
static const char *const mfjc_by_point[] = {"nonlinearity", "Lx_over_Lf", "L_f", NULL};
static const nf__law_form mfjc_form = {
    mfjc_direct, mfjc_by_point,
    "give either K1, K2, Lx (and f_f) or nonlinearity, Lx_over_Lf, L_f (and f_f)"};

static const char *const linear_keys[] = {"f_f", "L_f", "stretch_f", "L0", NULL};
static const char *const linear_no_default[] = {"nonlinearity", "Lx_over_Lf", NULL};

static const char *const table_keys[] = {
    "f_f", "L0", "table", "table_length_unit", "table_force_unit", NULL};
static const char *const table_no_default[] = {"nonlinearity", "Lx_over_Lf", "L_f",
                                               "stretch_f",    "f_f",        NULL};
static const nf__law_refusal table_refused_as[] = {
    {"L_f", "not used with law = table (L_f = L(f_f) follows from the table)"},
    {"stretch_f", "not used with law = table (give L0, a length in the table; default: "
                  "its first)"},
    {NULL, NULL}};

static const char *const none[] = {NULL};
static const nf__law_refusal no_refusal[] = {{NULL, NULL}};

/* Indexed by nf_law_kind. */
const nf__law nf__laws[] = {
    {"mfjc", &nf__law_mfjc_ops, mfjc_keys, none, NULL, no_refusal, &mfjc_form},
    {"linear", &nf__law_linear_ops, linear_keys, linear_no_default,
     "not used with law = linear (give f_f, L_f, and stretch_f or L0)", no_refusal, NULL},
    {"table", &nf__law_table_ops, table_keys, table_no_default,
     "not used with law = table (give table, and optionally f_f and L0)",
     table_refused_as, NULL},
};
const int nf__nlaws = (int)(sizeof nf__laws / sizeof nf__laws[0]);
const char *const nf__law_names[] = {"mfjc", "linear", "table", NULL};
_Static_assert(NF_LAW_MFJC == 0 && NF_LAW_LINEAR == 1 && NF_LAW_TABLE == 2 &&
                   sizeof nf__laws / sizeof nf__laws[0] == 3 &&
                   sizeof nf__law_names / sizeof nf__law_names[0] == 4,
               "nf__laws and nf__law_names follow nf_law_kind");

const nf__law *nf__law_of(int law) {
    return law >= 0 && law < nf__nlaws ? &nf__laws[law] : NULL;
}

int nf__law_listed(const char *const *list, const char *key) {
    for (int j = 0; list && list[j]; j++)
        if (!strcmp(list[j], key)) return 1;
    return 0;
}

int nf__law_takes(int law, const char *key) {
    const nf__law *l = nf__law_of(law);
    if (!strcmp(key, "law") || !strcmp(key, "reference")) return 1;
    return l && nf__law_listed(l->keys, key);
}

/* ---- parameters ----------------------------------------------------------- */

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

int nf__strand_bad(const char *key, double v, const char *fmt, ...) {
    char what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (isnan(v)) return nf_error(NF_EINVAL, "strand.%s = (not given): %s", key, what);
    return nf_error(NF_EINVAL, "strand.%s = %.15g: %s", key, v, what);
}

int nf__strand_need(const char *key, double v, const char *combo) {
    return NF__GIVEN(v) ? NF_OK : nf__strand_bad(key, v, "required for %s", combo);
}

int nf__strand_need_stretch_or_L0(const nf_strand_params *p, const char *combo) {
    if (NF__GIVEN(p->stretch_f) || NF__GIVEN(p->L0)) return NF_OK;
    return nf__strand_bad("stretch_f", NAN,
                          "%s needs strand.stretch_f (L_f/L0) or strand.L0", combo);
}

int nf__strand_check_L0_below(double L0, double L_f, const char *why) {
    if (L0 < L_f) return NF_OK;
    return nf__strand_bad("L0", L0, "must be below the rupture length L_f = %.15g%s", L_f,
                          why);
}

/* The number keys whose "not given" is NAN, in the order a law refuses them
 * (the table's unit factors are always given: 1 unless set). */
static const struct {
    const char *key;
    size_t off;
} number_keys[] = {
    {"nonlinearity", offsetof(nf_strand_params, nonlinearity)},
    {"Lx_over_Lf", offsetof(nf_strand_params, Lx_over_Lf)},
    {"K1", offsetof(nf_strand_params, K1)},
    {"K2", offsetof(nf_strand_params, K2)},
    {"Lx", offsetof(nf_strand_params, Lx)},
    {"L_f", offsetof(nf_strand_params, L_f)},
    {"stretch_f", offsetof(nf_strand_params, stretch_f)},
    {"f_f", offsetof(nf_strand_params, f_f)},
    {"L0", offsetof(nf_strand_params, L0)},
};

/* Every given number in its domain, whatever the law. */
static int check_domains(const nf_strand_params *p) {
    static const char *const keys[] = {"f_f", "L_f", "nonlinearity", "Lx_over_Lf",
                                       "K1",  "K2",  "Lx",           "L0"};
    const double vals[] = {p->f_f, p->L_f, p->nonlinearity, p->Lx_over_Lf,
                           p->K1,  p->K2,  p->Lx,           p->L0};
    for (int i = 0; i < 8; i++)
        if (NF__GIVEN(vals[i]) && !(vals[i] > 0.0 && isfinite(vals[i])))
            return nf__strand_bad(keys[i], vals[i], "must be a positive finite number");
    if (NF__GIVEN(p->stretch_f) && !(p->stretch_f > 1.0 && isfinite(p->stretch_f)))
        return nf__strand_bad(
            "stretch_f", p->stretch_f,
            "must be a finite number > 1 (stretch_f = L_f/L0 of the strand)");
    if (NF__GIVEN(p->stretch_f) && NF__GIVEN(p->L0))
        return nf__strand_bad(
            "stretch_f", p->stretch_f,
            "give either strand.stretch_f or strand.L0 (= %.15g), not both", p->L0);
    return NF_OK;
}

/* The given keys law l does not take: the table first, then the numbers. */
static int refuse_untaken(const nf__law *l, const nf_strand_params *p) {
    if (p->table && p->table[0] && !nf__law_listed(l->keys, "table")) {
        char takers[128];
        size_t used = 0;
        takers[0] = '\0';
        for (int i = 0; i < nf__nlaws; i++)
            if (nf__law_listed(nf__laws[i].keys, "table") && used < sizeof takers)
                used += (size_t)snprintf(takers + used, sizeof takers - used, "%s%s",
                                         used ? " or " : "", nf__laws[i].name);
        return nf_error(NF_EINVAL,
                        "strand.table = %s: not used with law = %s (only with law = %s)",
                        p->table, l->name, takers);
    }
    for (size_t i = 0; i < sizeof number_keys / sizeof number_keys[0]; i++) {
        double v = *(const double *)((const char *)p + number_keys[i].off);
        if (!NF__GIVEN(v) || nf__law_listed(l->keys, number_keys[i].key)) continue;
        const char *why = l->refused;
        for (int j = 0; l->refused_as[j].key; j++)
            if (!strcmp(l->refused_as[j].key, number_keys[i].key))
                why = l->refused_as[j].why;
        return nf__strand_bad(number_keys[i].key, v, "%s", why ? why : "not used");
    }
    return NF_OK;
}

/* ---- the strand ------------------------------------------------------------ */

int nf_strand_create(const nf_strand_params *p, nf_strand **out) {
    *out = NULL;
    const nf__law *l = nf__law_of((int)p->law);
    if (!l) {
        char names[128];
        size_t used = 0;
        names[0] = '\0';
        for (int i = 0; i < nf__nlaws && used < sizeof names; i++)
            used += (size_t)snprintf(names + used, sizeof names - used, "%s%s",
                                     !i                  ? ""
                                     : i + 1 < nf__nlaws ? ", "
                                                         : " or ",
                                     nf__laws[i].name);
        return nf_error(NF_EINVAL, "strand.law = %d: must be %s", (int)p->law, names);
    }
    if (p->reference != NF_REF_STRESS_FREE && p->reference != NF_REF_PRESTRESSED)
        return nf_error(NF_EINVAL,
                        "strand.reference = %d: must be stress-free or prestressed",
                        (int)p->reference);
    NF_TRY(check_domains(p));
    NF_TRY(refuse_untaken(l, p));
    nf_strand *s = calloc(1, sizeof *s);
    if (!s) return nf_error(NF_ENOMEM, "strand: out of memory");
    s->law_row = l;
    s->law = p->law;
    s->reference = p->reference;
    s->K1 = s->K2 = s->Lx = s->k_lin = NAN;
    int rc = l->ops->create(p, s);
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
    info->K1 = info->K2 = info->Lx = info->k_lin = NAN;
    info->k0 = s->k0;
    info->f_L0 = s->f_L0;
    info->U_strand = s->U_strand;
    info->table_points = 0;
    s->law_row->ops->info(s, info);
}

void nf_strand_eval(const nf_strand *s, double L, double *f, double *k, double *u) {
    double fv, kv, uv = 0.0;
    s->law_row->ops->eval(s, L, &fv, &kv, u ? &uv : NULL);
    if (f) *f = fv;
    if (k) *k = kv;
    if (u) *u = uv;
}

double nf_strand_length(const nf_strand *s, double f) {
    return s->law_row->ops->length(s, f);
}
