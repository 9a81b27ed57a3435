/* law.h - private to src/ and its tests: the strand laws behind one ops table,
 * and the one table of the laws (strand.c): each law's name, its ops, and which
 * [strand] keys it takes. A law is one file (law_mfjc.c, law_linear.c,
 * law_table.c) filling an nf__law_ops, plus one row of nf__laws[] in strand.c;
 * strand.c dispatches to it. The case layer (app/config*.c) reads the same rows
 * to validate, resolve the defaults of and echo [strand].
 */
#ifndef NETFRAC_LAW_LAW_H
#define NETFRAC_LAW_LAW_H

#include <stddef.h>
#include <stdint.h>

#include "netfrac/strand.h"

struct nf__law;

/* The strand, shared by the law files. Every law fills L0, L_f, f_f, k0 and,
 * where they are not 0, f_L0 and u_L0; the rest only the law it belongs to. */
struct nf_strand {
    const struct nf__law *law_row; /* its row of nf__laws */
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

/* What a law does. create: with the keys the law does not take already refused
 * (nf_strand_create), check the keys it takes, solve for the missing
 * parameters and fill s (s->law_row, law, reference set; K1, K2, Lx, k_lin
 * NAN); a message names strand.<key>. eval: force *f and stiffness *k (both
 * non-NULL) and, if u is not NULL, energy *u = int_{L0}^{L} f dL at length L.
 * length: L at force f. info: the law's own fields of *info (the dispatcher
 * fills the shared ones). eval and length are pure and thread-safe. */
typedef struct nf__law_ops {
    int (*create)(const nf_strand_params *p, nf_strand *s);
    void (*eval)(const nf_strand *s, double L, double *f, double *k, double *u);
    double (*length)(const nf_strand *s, double f);
    void (*info)(const nf_strand *s, nf_strand_info *info);
} nf__law_ops;

/* A given key a law does not take, refused with its own reason. */
typedef struct nf__law_refusal {
    const char *key, *why;
} nf__law_refusal;

/* A second form of a law's parameters: the keys in `keys` go together (all or
 * none) and replace those in `replaces` (not given with them; their defaults
 * dropped). `either`: what to give instead, for the message. */
typedef struct nf__law_form {
    const char *const *keys;
    const char *const *replaces;
    const char *either;
} nf__law_form;

/* One law: a row of nf__laws. Key lists are NULL-terminated [strand] key names
 * (law and reference are taken by every law). */
typedef struct nf__law {
    const char *name;                  /* strand.law = name */
    const nf__law_ops *ops;            /* its file */
    const char *const *keys;           /* the keys it takes */
    const char *const *no_default;     /* taken or not, keys whose case-file default it
                                          drops (not given unless given) */
    const char *refused;               /* why a given number key it does not take is
                                          refused (NULL: it takes every number key) */
    const nf__law_refusal *refused_as; /* keys refused with a reason of their own
                                          ({NULL, NULL} ends) */
    const nf__law_form *form;          /* NULL, or its second form */
} nf__law;

/* The laws, indexed by nf_law_kind; nf__law_names: their names in that order,
 * NULL-terminated (the choices of strand.law). */
extern const nf__law nf__laws[];
extern const int nf__nlaws;
extern const char *const nf__law_names[];

/* The row of law, or NULL if law is no law. */
const nf__law *nf__law_of(int law);
/* 1 if law takes strand.key (law and reference: always), else 0. */
int nf__law_takes(int law, const char *key);
/* 1 if key is in the NULL-terminated list. */
int nf__law_listed(const char *const *list, const char *key);

/* The law files. */
extern const nf__law_ops nf__law_mfjc_ops, nf__law_linear_ops, nf__law_table_ops;

/* Checks the law files share (strand.c). NF_EINVAL with
 * "strand.<key> = <v>: <what>" ("(not given)" for a NAN v). */
__attribute__((format(printf, 3, 4))) int nf__strand_bad(const char *key, double v,
                                                         const char *fmt, ...);
/* v given (not NAN), else "required for <combo>". */
int nf__strand_need(const char *key, double v, const char *combo);
/* stretch_f or L0 given, else "<combo> needs strand.stretch_f (L_f/L0) or
 * strand.L0". */
int nf__strand_need_stretch_or_L0(const nf_strand_params *p, const char *combo);
/* L0 < L_f, else "must be below the rupture length L_f = ...<why>". */
int nf__strand_check_L0_below(double L0, double L_f, const char *why);

#define NF__GIVEN(v) (!isnan(v))

#endif
