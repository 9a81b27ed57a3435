/* config.c - the case: values parsed into nf_case through the key table
 * (config_keys.c), the defaults of [strand] resolved, case files read
 * (config.h). The cross-key checks are in config_validate.c, the echo and the
 * hash in config_echo.c.
 *
 * Method. nf__case_keys[] lists every {section, key, type, offset into nf_case,
 * default as text, unit, allowed range or choices, meaning}. A value is read
 * from text by parse_value() (strict: the whole string must be the number,
 * nan/inf rejected) and range-checked against its row before anything is
 * stored, so a failed assignment leaves the case unchanged; a failed file
 * read leaves it unchanged too (the file is read into a copy).
 *
 * Default resolution of [strand] (nf_case_strand_params): c->given records
 * which keys the user set. The defaults of keys that do not belong to the
 * chosen parametrisation are dropped (NAN): K1/K2/Lx given -> no default
 * nonlinearity, Lx_over_Lf, L_f; L0 given -> no default stretch_f; law
 * linear -> no nonlinearity, Lx_over_Lf; law table -> no nonlinearity,
 * Lx_over_Lf, L_f, stretch_f, f_f (the table of the laws, law/law.h:
 * no_default and form->replaces). The resolution is recomputed from the
 * defaults after every assignment, so it does not depend on the order of
 * assignments, and c->strand always holds the resolved parameters.
 *
 * Failure: NF_EINVAL with "section.key = 'value': reason (expected ...)",
 * NF_EIO naming the file, NF_ENOMEM. The INI reader (inih) limits lines to
 * INI_MAX_LINE characters; longer lines are rejected, not split.
 */
#include "netfrac/config.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "app/config_keys.h"
#include "base/text.h"
#include "netfrac/measured.h"
#include "netfrac/status.h"
#include "netfrac/version.h"
#include "solve/petsc_options.h"

/* Strict real: the whole text, finite, no hex. */
static int parse_real(const char *text, double *out) {
    char *end;
    if (!text[0] || strpbrk(text, "xX")) return -1;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

static int parse_int64(const char *text, int64_t *out) {
    char *end;
    if (!text[0]) return -1;
    errno = 0;
    long long v = strtoll(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE) return -1;
    *out = (int64_t)v;
    return 0;
}

/* Directory part of path ("." if none). */
static void dir_of(const char *path, char *out, size_t n) {
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(out, n, ".");
    else if (slash == path)
        snprintf(out, n, "/");
    else
        snprintf(out, n, "%.*s", (int)(slash - path), path);
}

/* Parse text for key k and store it at dst (only on success). base_dir
 * resolves relative paths (NULL: keep them as given). */
static int parse_value(const key_def *k, const char *text, void *dst,
                       const char *base_dir) {
    switch (k->type) {
    case KT_DOUBLE: {
        double v;
        if (parse_real(text, &v) < 0) return nf__case_bad_value(k, text, "not a number");
        if (!nf__case_in_range(&k->r, v))
            return nf__case_bad_value(k, text, "out of range");
        *(double *)dst = v;
        return NF_OK;
    }
    case KT_INT64: {
        int64_t v;
        if (parse_int64(text, &v) < 0)
            return nf__case_bad_value(k, text, "not an integer");
        if (!nf__case_in_range(&k->r, (double)v))
            return nf__case_bad_value(k, text, "out of range");
        *(int64_t *)dst = v;
        return NF_OK;
    }
    case KT_BOOL:
        if (!strcasecmp(text, "true"))
            *(int64_t *)dst = 1;
        else if (!strcasecmp(text, "false"))
            *(int64_t *)dst = 0;
        else
            return nf__case_bad_value(k, text, "not a boolean");
        return NF_OK;
    case KT_ENUM:
        for (int j = 0; k->choices[j]; j++) {
            if (!strcmp(text, k->choices[j])) {
                *(int *)dst = j;
                return NF_OK;
            }
        }
        return nf__case_bad_value(k, text, "unknown value");
    case KT_TRIPLE: {
        int v[3], used = 0;
        const char *q = text;
        for (int j = 0; j < 3; j++) {
            char *end;
            errno = 0;
            long x = strtol(q, &end, 10);
            if (end == q || errno == ERANGE)
                return nf__case_bad_value(k, text, "not three integers");
            if (x < -NF_INDEX_MAX || x > NF_INDEX_MAX)
                return nf__case_bad_value(k, text, "out of range");
            v[j] = (int)x, used |= x != 0;
            q = end;
            while (*q == ' ' || *q == '\t' || (*q == ',' && j < 2))
                q++;
        }
        if (*q) return nf__case_bad_value(k, text, "not three integers");
        if (!used) return nf__case_bad_value(k, text, "all three are 0");
        memcpy(dst, v, sizeof v);
        return NF_OK;
    }
    case KT_STRING: {
        char *s = dst;
        int n;
        if ((k->flags & KF_PATH) && base_dir && text[0] && text[0] != '/')
            n = snprintf(NULL, 0, "%s/%s", base_dir, text);
        else
            n = (int)strlen(text);
        if (n < 0 || (size_t)n >= k->size) {
            char why[64];
            snprintf(why, sizeof why, "too long (at most %zu characters)", k->size - 1);
            return nf__case_bad_value(k, text, why);
        }
        if (k->flags & KF_PETSC) NF_TRY(nf__case_check_petsc(k, text));
        if ((k->flags & KF_PATH) && !nf__case_path_text_ok(text))
            return nf__case_bad_value(
                k, text,
                "a path here may not hold control characters, ';' or '#', "
                "nor begin or end with a space (the echoed case could not "
                "be read back)");
        if ((k->flags & KF_PATH) && base_dir && text[0] && text[0] != '/')
            snprintf(s, k->size, "%s/%s", base_dir, text);
        else
            memcpy(s, text, (size_t)n + 1);
        if ((k->flags & KF_PATH) && !nf__case_path_text_ok(s))
            return nf__case_bad_value(
                k, s,
                "the case file's folder makes a path that holds control "
                "characters, ';' or '#' (the echoed case could not be read "
                "back)");
        return NF_OK;
    }
    }
    return nf_error(NF_EINTERNAL, "config: bad key type");
}

/* ---- default resolution ------------------------------------------------- */

static double default_real(const key_def *k) {
    double v = NAN;
    if (k->def) parse_real(k->def, &v);
    return v;
}

/* Set by the user: recorded in c->given, or (for code that fills the struct
 * directly) a real value that is not NAN and differs from its default, or a
 * non-empty path. */
int nf__case_is_given_at(const nf_case *c, int i) {
    const key_def *k = &nf__case_keys[i];
    if (c->given[i]) return 1;
    if (k->type == KT_DOUBLE) {
        double v = *(const double *)nf__case_cfield(c, k);
        double d = default_real(k);
        return !isnan(v) && (isnan(d) || v != d);
    }
    if (k->type == KT_STRING && (k->flags & KF_PATH))
        return ((const char *)nf__case_cfield(c, k))[0] != '\0';
    return 0;
}

int nf__case_given_strand(const nf_case *c, const char *key) {
    int i = nf__case_find_key("strand", key);
    return i >= 0 && nf__case_is_given_at(c, i);
}

/* strand.key back to "not given" (NAN) unless the user set it. */
static void drop_default(const nf_case *c, nf_strand_params *p, const char *key) {
    int i = nf__case_find_key("strand", key);
    if (i < 0 || nf__case_keys[i].type != KT_DOUBLE || nf__case_is_given_at(c, i)) return;
    *(double *)((char *)p + (nf__case_keys[i].offset - offsetof(nf_case, strand))) = NAN;
}

static void drop_defaults(const nf_case *c, nf_strand_params *p,
                          const char *const *keys) {
    for (int j = 0; keys && keys[j]; j++)
        drop_default(c, p, keys[j]);
}

/* 1 if any of the strand keys was set by the user. */
static int given_any(const nf_case *c, const char *const *keys) {
    for (int j = 0; keys && keys[j]; j++)
        if (nf__case_given_strand(c, keys[j])) return 1;
    return 0;
}

int nf_case_strand_params(const nf_case *c, nf_strand_params *p) {
    *p = c->strand;
    for (int i = 0; i < nf__case_nkeys;
         i++) { /* non-given reals back to their defaults */
        const key_def *k = &nf__case_keys[i];
        if (k->type != KT_DOUBLE || !nf__case_strand_member(k) ||
            nf__case_is_given_at(c, i))
            continue;
        *(double *)((char *)p + (k->offset - offsetof(nf_case, strand))) =
            default_real(k);
    }
    const nf__law *law = nf__law_of((int)p->law);
    if (law) { /* the defaults that do not belong to the law or its form given */
        drop_defaults(c, p, law->no_default);
        if (law->form && given_any(c, law->form->keys))
            drop_defaults(c, p, law->form->replaces);
    }
    if (nf__case_given_strand(c, "L0")) drop_default(c, p, "stretch_f");
    p->table = c->table_path[0] ? c->table_path : NULL;
    return NF_OK;
}

static void resolve_in_place(nf_case *c) {
    nf_strand_params p;
    nf_case_strand_params(c, &p);
    c->strand = p;
}

int nf_case_is_given(const nf_case *c, const char *section_key) {
    char sec[64];
    const char *dot = strchr(section_key, '.');
    if (!dot || (size_t)(dot - section_key) >= sizeof sec) return 0;
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - section_key), section_key);
    int i = nf__case_find_key(sec, dot + 1);
    return i >= 0 && nf__case_is_given_at(c, i);
}

/* ---- defaults ------------------------------------------------------------ */

void nf_case_default(nf_case *c) {
    memset(c, 0, sizeof *c);
    for (int i = 0; i < nf__case_nkeys; i++) {
        const key_def *k = &nf__case_keys[i];
        if (k->def)
            parse_value(k, k->def, nf__case_field(c, k),
                        NULL); /* table defaults are valid */
        else if (k->type == KT_DOUBLE)
            *(double *)nf__case_field(c, k) = NAN;
        else if (k->type == KT_STRING)
            ((char *)nf__case_field(c, k))[0] = '\0';
    }
    c->lattice.L0 = NAN; /* filled from the strand */
    resolve_in_place(c);
}

void nf_solver_params_default(nf_solver_params *p) {
    nf_case c;
    nf_case_default(&c);
    *p = c.solver;
}

/* ---- assignments ---------------------------------------------------------- */

static int assign(nf_case *c, const char *section, const char *key, const char *value,
                  const char *base_dir, int *index) {
    int i = nf__case_find_key(section, key);
    if (i < 0) return nf__case_unknown_key(section, key);
    NF_TRY(parse_value(&nf__case_keys[i], value, nf__case_field(c, &nf__case_keys[i]),
                       base_dir));
    c->given[i] = 1;
    if (index) *index = i;
    return NF_OK;
}

int nf_case_set(nf_case *c, const char *assignment) {
    char sec[64], key[64], value[NF_PATH_MAX];
    const char *eq = strchr(assignment, '=');
    if (!eq)
        return nf_error(NF_EINVAL,
                        "override '%s': expected section.key=value (e.g. strand.f_f=2)",
                        assignment);
    char lhs[160];
    if ((size_t)(eq - assignment) >= sizeof lhs)
        return nf_error(NF_EINVAL, "override '%.60s...': key too long", assignment);
    snprintf(lhs, sizeof lhs, "%.*s", (int)(eq - assignment), assignment);
    nf_text_trim(lhs);
    if (strlen(eq + 1) >= sizeof value)
        return nf_error(NF_EINVAL, "override '%s': value too long", lhs);
    snprintf(value, sizeof value, "%s", eq + 1);
    nf_text_trim(value);
    const char *dot = strchr(lhs, '.');
    if (!dot || dot == lhs || !dot[1])
        return nf_error(NF_EINVAL,
                        "override '%s': the key must be section.key (e.g. strand.f_f=2)",
                        assignment);
    if ((size_t)(dot - lhs) >= sizeof sec || strlen(dot + 1) >= sizeof key)
        return nf__case_unknown_key(lhs, "");
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - lhs), lhs);
    snprintf(key, sizeof key, "%s", dot + 1);
    NF_TRY(assign(c, sec, key, value, NULL, NULL));
    resolve_in_place(c);
    return NF_OK;
}

/* ---- reading a case file ---------------------------------------------------- */

typedef struct read_ctx {
    nf_case *c;
    const char *base_dir;
    int rc;
    unsigned char seen[NF_CASE_KEYS_MAX];
} read_ctx;

static int accept_all(void *user, const char *section, const char *name,
                      const char *value) {
    return 1;
}

static int on_pair(void *user, const char *section, const char *name, const char *value) {
    read_ctx *x = user;
    int i = -1;
    if (x->rc < 0) return 1; /* report the first error only */
    int j = nf__case_find_key(section, name);
    if (j >= 0 && x->seen[j]) {
        x->rc = nf_error(NF_EINVAL,
                         "%s.%s = '%s': given a second time (or on an indented line, "
                         "which continues the previous value)",
                         section, name, value);
        return 0;
    }
    x->rc = assign(x->c, section, name, value, x->base_dir, &i);
    if (x->rc < 0) return 0;
    x->seen[i] = 1;
    return 1;
}

/* Line n (1-based) of text into out, truncated. */
static void line_of(const char *text, int n, char *out, size_t size) {
    const char *p = text;
    for (int i = 1; i < n && p; i++) {
        p = strchr(p, '\n');
        if (p) p++;
    }
    if (!p) p = "";
    size_t len = strcspn(p, "\r\n");
    if (len > 60) len = 60;
    snprintf(out, size, "%.*s", (int)len, p);
}

#define CASE_FILE_MAX (1 << 20) /* a case file is a few hundred bytes */

int nf_ini_check_lines(const char *text, const char *path, const char *hint) {
    /* inih splits lines longer than INI_MAX_LINE - 2: refuse them instead. */
    int line = 1;
    for (const char *p = text; *p; line++) {
        size_t len = strcspn(p, "\n");
        if (len > INI_MAX_LINE - 3)
            return nf_error(NF_EINVAL, "%s:%d: line longer than %d characters (%s)", path,
                            line, INI_MAX_LINE - 3, hint);
        p += len;
        if (*p) p++;
    }
    return NF_OK;
}

int nf_case_read_file(nf_case *c, const char *path) {
    char dir[NF_PATH_MAX], absdir[PATH_MAX], msg[1024], text[80];
    int rc = NF_OK;
    char *buf = NULL;
    nf_case *tmp = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return nf_error(NF_EIO, "cannot open case file '%s': %s", path, strerror(errno));
    buf = malloc(CASE_FILE_MAX + 1);
    tmp = malloc(sizeof *tmp);
    if (!buf || !tmp) {
        rc = nf_error(NF_ENOMEM, "reading case file '%s': out of memory", path);
        goto done;
    }
    size_t n = fread(buf, 1, CASE_FILE_MAX + 1, fp);
    if (ferror(fp)) {
        rc = nf_error(NF_EIO, "cannot read case file '%s': %s", path, strerror(errno));
        goto done;
    }
    if (n > CASE_FILE_MAX) {
        rc = nf_error(NF_EINVAL, "case file '%s' is larger than %d bytes", path,
                      CASE_FILE_MAX);
        goto done;
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        rc =
            nf_error(NF_EINVAL, "case file '%s' is not text (contains a NUL byte)", path);
        goto done;
    }
    if ((rc = nf_ini_check_lines(buf, path, "use a shorter or relative path")) < 0)
        goto done;
    int err_line = ini_parse_string(buf, accept_all, NULL); /* syntax only */
    if (err_line > 0) {
        line_of(buf, err_line, text, sizeof text);
        rc = nf_error(NF_EINVAL,
                      "%s:%d: INI syntax error at '%s' (expected [section], key = value "
                      "or a ; comment)",
                      path, err_line, text);
        goto done;
    } else if (err_line < 0) {
        rc = nf_error(NF_ENOMEM, "reading case file '%s': out of memory", path);
        goto done;
    }
    dir_of(path, dir, sizeof dir);
    const char *base = realpath(dir, absdir) ? absdir : dir;
    *tmp = *c;
    read_ctx x = {.c = tmp, .base_dir = base, .rc = NF_OK};
    err_line = ini_parse_string(buf, on_pair, &x);
    if (x.rc < 0) {
        snprintf(msg, sizeof msg, "%s", nf_error_message());
        rc = nf_error(x.rc, "%s:%d: %s", path, err_line, msg);
        goto done;
    }
    *c = *tmp;
    resolve_in_place(c);
done:
    fclose(fp);
    free(buf);
    free(tmp);
    return rc;
}
