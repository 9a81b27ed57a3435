/* config_keys.h - private to app/: the key table of the case (config_keys.c)
 * and the helpers the files of config.h share: parsing and defaults
 * (config.c), the cross-key checks (config_validate.c), the echo and the hash
 * (config_echo.c). Errors follow status.h.
 */
#ifndef NF_APP_CONFIG_KEYS_H
#define NF_APP_CONFIG_KEYS_H

#include <stddef.h>

#include "law/law.h"
#include "netfrac/config.h"

/* KT_TRIPLE: three integers (Miller indices), stored as int[3]. */
typedef enum key_type {
    KT_DOUBLE,
    KT_INT64,
    KT_BOOL,
    KT_ENUM,
    KT_STRING,
    KT_TRIPLE
} key_type;

/* Numeric range lo <(=) v <(=) hi; an infinite bound is open. */
typedef struct range {
    double lo, hi;
    unsigned char lo_incl, hi_incl;
} range;

/* KF_PATH: string is a path, resolved against the case file dir; KF_AUTO: a
 * real whose absence (NAN) means "chosen by the program"; KF_PETSC: options
 * for PETSc, only the reviewed set of petsc_options.h */
enum { KF_PATH = 1, KF_AUTO = 2, KF_PETSC = 4 };

typedef struct key_def {
    const char *section, *key;
    key_type type;
    size_t offset;              /* of the value in nf_case */
    size_t size;                /* KT_STRING: buffer size incl. NUL */
    const char *def;            /* default as text; NULL = not given */
    const char *unit;           /* "-" = dimensionless / not a quantity */
    range r;                    /* KT_DOUBLE, KT_INT64 */
    const char *const *choices; /* KT_ENUM: names in enum order, NULL-terminated */
    unsigned flags;             /* KF_* */
    const char *meaning;
} key_def;

/* Every key, in echo order (nf__case_nkeys rows; c->given is indexed alike). */
extern const key_def nf__case_keys[];
extern const int nf__case_nkeys;
/* The names of network.z_faces, in enum order (strand.law's: nf__law_names). */
extern const char *const nf__case_z_faces_names[];

/* The value of key k inside case c. */
static inline void *nf__case_field(nf_case *c, const key_def *k) {
    return (char *)c + k->offset;
}
static inline const void *nf__case_cfield(const nf_case *c, const key_def *k) {
    return (const char *)c + k->offset;
}

/* config_keys.c */
/* The row of section.key, or -1. */
int nf__case_find_key(const char *section, const char *key);
/* Shortest text that reads back to v ("100", not "1e+02"). */
void nf__case_fmt_double(double v, char *buf, size_t n);
/* What key k allows: "> 0", "in (0, 1)", "true|false", ... */
void nf__case_allowed_text(const key_def *k, char *buf, size_t n);
/* 1 if v lies in r. */
int nf__case_in_range(const range *r, double v);
/* NF_EINVAL: "section.key = 'text': why (expected ...)". */
int nf__case_bad_value(const key_def *k, const char *text, const char *why);
/* 1 if a path reads back from an INI line as it was written. */
int nf__case_path_text_ok(const char *p);
/* solver.petsc_options: only the reviewed set (petsc_options.h). */
int nf__case_check_petsc(const key_def *k, const char *text);
/* NF_EINVAL naming the unknown section or key, with the valid ones. */
int nf__case_unknown_key(const char *section, const char *key);
/* 1 if key k is a member of c->strand (nf_strand_params). */
int nf__case_strand_member(const key_def *k);
/* The value of row i of c as text ("(not given)" for a NAN real): buf. */
const char *nf__case_value_text(const nf_case *c, int i, char *buf, size_t n);

/* config.c */
/* 1 if row i was set by the user (c->given, or a value off its default). */
int nf__case_is_given_at(const nf_case *c, int i);
/* 1 if strand.key was set by the user. */
int nf__case_given_strand(const nf_case *c, const char *key);

#endif
