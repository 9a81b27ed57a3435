/* sweep_spec.c - a sweep file read into a base case and axes to vary, and the
 * cases of their product with their ids (sweep.h).
 *
 * Method. nf_sweep_read() parses the sweep file with inih: [sweep] keys are
 * axes (nf_sweep_parse_values), every other key is a base assignment applied
 * with nf_case_set() in file order. Every case of the product is then built
 * and validated, and its id computed, before anything runs. The cases are run
 * by sweep_pool.c and recorded by sweep_store.c.
 */
#define _GNU_SOURCE
#include "netfrac/sweep.h"

#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/text.h"
#include "netfrac/io.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "study/sweep_store.h"

#define VALUE_MAX      1024 /* longest value text of one item */
#define SWEEP_FILE_MAX (1 << 20)

/* ---- value lists ----------------------------------------------------------- */

void nf_sweep_values_free(char ***values, int64_t n) {
    if (!values || !*values) return;
    for (int64_t i = 0; i < n; i++)
        free((*values)[i]);
    free(*values);
    *values = NULL;
}

typedef struct vlist {
    char **v;
    int64_t n, cap;
} vlist;

static int vlist_push(vlist *l, const char *key, const char *text) {
    if (l->n >= NF_SWEEP_MAX_VALUES)
        return nf_error(NF_EINVAL, "[sweep] %s: more than %d values", key,
                        NF_SWEEP_MAX_VALUES);
    if (l->n == l->cap) {
        int64_t cap = l->cap ? 2 * l->cap : 16;
        char **v = realloc(l->v, (size_t)cap * sizeof *v);
        if (!v) return nf_error(NF_ENOMEM, "[sweep] %s: out of memory", key);
        l->v = v, l->cap = cap;
    }
    size_t len = strlen(text) + 1;
    if (!(l->v[l->n] = malloc(len)))
        return nf_error(NF_ENOMEM, "[sweep] %s: out of memory", key);
    memcpy(l->v[l->n++], text, len);
    return NF_OK;
}

/* A finite number, the whole (trimmed) text. */
int nf__sweep_number(const char *text, double *out) {
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end || errno == ERANGE || !isfinite(v)) return 0;
    *out = v;
    return 1;
}

/* One range item "lin(a, b, n)" or "log(a, b, n)" (is_log), inner = "a, b, n". */
static int expand_range(const char *key, const char *item, const char *inner, int is_log,
                        vlist *l) {
    char buf[VALUE_MAX], *arg[3];
    int nargs = 0;
    snprintf(buf, sizeof buf, "%s", inner);
    for (char *p = buf, *start = buf;; p++) {
        if (*p == ',' || *p == '\0') {
            int last = *p == '\0';
            *p = '\0';
            if (nargs < 3) arg[nargs] = start;
            nargs++;
            start = p + 1;
            if (last) break;
        }
    }
    const char *form = is_log ? "log(a, b, n)" : "lin(a, b, n)";
    if (nargs != 3)
        return nf_error(NF_EINVAL, "[sweep] %s: '%s' has %d arguments (expected %s)", key,
                        item, nargs, form);
    double a, b, nd;
    for (int k = 0; k < 3; k++)
        nf_text_trim(arg[k]);
    if (!nf__sweep_number(arg[0], &a) || !nf__sweep_number(arg[1], &b))
        return nf_error(NF_EINVAL,
                        "[sweep] %s: '%s': '%s' is not a finite number (expected %s)",
                        key, item, nf__sweep_number(arg[0], &a) ? arg[1] : arg[0], form);
    if (!nf__sweep_number(arg[2], &nd) || nd != floor(nd) || nd < 2 ||
        nd > NF_SWEEP_MAX_VALUES)
        return nf_error(NF_EINVAL,
                        "[sweep] %s: '%s': n = '%s' (expected an integer in [2, %d])",
                        key, item, arg[2], NF_SWEEP_MAX_VALUES);
    if (a == b)
        return nf_error(NF_EINVAL,
                        "[sweep] %s: '%s': a = b gives %g values that are all the same "
                        "(give one value instead)",
                        key, item, nd);
    if (is_log && (a <= 0 || b <= 0))
        return nf_error(NF_EINVAL, "[sweep] %s: '%s': log ranges need a > 0 and b > 0",
                        key, item);
    int64_t n = (int64_t)nd;
    for (int64_t i = 0; i < n; i++) {
        double t = (double)i / (double)(n - 1), v;
        if (i == 0)
            v = a;
        else if (i == n - 1)
            v = b;
        else if (is_log)
            v = pow(10.0, log10(a) + t * (log10(b) - log10(a)));
        else
            v = a + t * (b - a);
        char num[64];
        snprintf(num, sizeof num, "%.15g", v);
        NF_TRY(vlist_push(l, key, num));
    }
    return NF_OK;
}

int nf_sweep_parse_values(const char *key, const char *text, char ***values, int64_t *n) {
    vlist l = {0};
    char item[VALUE_MAX];
    int rc = NF_OK;
    *values = NULL, *n = 0;
    if (!text) text = "";
    const char *p = text;
    for (;;) {
        /* the next item: up to a comma outside parentheses */
        const char *start = p;
        int depth = 0;
        while (*p && !(*p == ',' && depth == 0)) {
            if (*p == '(') depth++;
            if (*p == ')' && --depth < 0) break;
            p++;
        }
        if (depth != 0) {
            rc = nf_error(NF_EINVAL, "[sweep] %s = '%s': unbalanced parentheses", key,
                          text);
            goto fail;
        }
        size_t len = (size_t)(p - start);
        if (len >= sizeof item) {
            rc = nf_error(NF_EINVAL, "[sweep] %s: an item is longer than %d characters",
                          key, VALUE_MAX - 1);
            goto fail;
        }
        memcpy(item, start, len);
        item[len] = '\0';
        nf_text_trim(item);
        if (!item[0]) {
            rc = nf_error(NF_EINVAL,
                          "[sweep] %s = '%s': empty item (expected values separated by "
                          "commas, lin(a, b, n) or log(a, b, n))",
                          key, text);
            goto fail;
        }
        size_t il = strlen(item);
        int is_lin = !strncmp(item, "lin", 3), is_log = !strncmp(item, "log", 3);
        const char *open = strchr(item, '(');
        if (open) {
            const char *q = item + 3;
            while (q < open && (*q == ' ' || *q == '\t'))
                q++;
            if (!(is_lin || is_log) || q != open || item[il - 1] != ')') {
                rc =
                    nf_error(NF_EINVAL,
                             "[sweep] %s: '%s' is not a value, lin(a, b, n) or log(a, b, "
                             "n)",
                             key, item);
                goto fail;
            }
            char inner[VALUE_MAX];
            snprintf(inner, sizeof inner, "%.*s", (int)(item + il - 1 - open - 1),
                     open + 1);
            rc = expand_range(key, item, inner, is_log, &l);
        } else {
            rc = vlist_push(&l, key, item);
        }
        if (rc < 0) goto fail;
        if (*p == ',') {
            p++;
            continue;
        }
        if (*p == ')') {
            rc = nf_error(NF_EINVAL, "[sweep] %s = '%s': unbalanced parentheses", key,
                          text);
            goto fail;
        }
        break;
    }
    *values = l.v, *n = l.n;
    return NF_OK;
fail:
    nf_sweep_values_free(&l.v, l.n);
    return rc;
}

/* ---- reading a sweep file --------------------------------------------------- */

typedef struct read_ctx {
    nf_sweep *sw;
    int rc;
    const char *dir; /* the sweep file's directory, absolute */
} read_ctx;

static int strdup_to(char **dst, const char *src) {
    size_t n = strlen(src) + 1;
    if (!(*dst = malloc(n)))
        return nf_error(NF_ENOMEM, "reading the sweep: out of memory");
    memcpy(*dst, src, n);
    return NF_OK;
}

/* A relative table path is relative to the sweep file. */
static int resolve_path(const char *dir, const char *value, char **out) {
    char buf[NF_PATH_MAX];
    if (value[0] == '/' || value[0] == '\0') return strdup_to(out, value);
    if (snprintf(buf, sizeof buf, "%s/%s", dir, value) >= (int)sizeof buf)
        return nf_error(NF_EINVAL, "strand.table = '%s': path too long", value);
    return strdup_to(out, buf);
}

static int on_pair(void *user, const char *section, const char *name, const char *value) {
    read_ctx *x = user;
    nf_sweep *sw = x->sw;
    char full[160];
    if (x->rc < 0) return 1;
    if (!strcmp(section, "sweep")) {
        if (!strchr(name, '.')) {
            x->rc = nf_error(NF_EINVAL,
                             "[sweep] %s: expected a case key written section.key (e.g. "
                             "strand.f_f = log(1e-9, 1, 10))",
                             name);
            return 0;
        }
        for (int a = 0; a < sw->n_axes; a++)
            if (!strcmp(sw->axes[a].key, name)) {
                x->rc = nf_error(NF_EINVAL,
                                 "[sweep] %s = '%s': given a second time (or on an "
                                 "indented line, which continues the previous value)",
                                 name, value);
                return 0;
            }
        if (sw->n_axes >= NF_SWEEP_MAX_AXES) {
            x->rc = nf_error(NF_EINVAL, "[sweep] %s: more than %d keys to vary", name,
                             NF_SWEEP_MAX_AXES);
            return 0;
        }
        nf_sweep_axis *ax = &sw->axes[sw->n_axes];
        if (strlen(name) >= sizeof ax->key) {
            x->rc = nf_error(NF_EINVAL, "[sweep] %.60s...: key too long", name);
            return 0;
        }
        snprintf(ax->key, sizeof ax->key, "%s", name);
        x->rc = nf_sweep_parse_values(name, value, &ax->values, &ax->n);
        if (x->rc < 0) return 0;
        sw->n_axes++;
        if (!strcmp(name, "strand.table"))
            for (int64_t i = 0; i < ax->n && x->rc >= 0; i++) {
                char *r = NULL;
                x->rc = resolve_path(x->dir, ax->values[i], &r);
                if (x->rc >= 0) free(ax->values[i]), ax->values[i] = r;
            }
        if (!strcmp(name, "solver.threads")) sw->sets_threads = 1;
        return x->rc < 0 ? 0 : 1;
    }
    if (snprintf(full, sizeof full, "%s.%s", section, name) >= (int)sizeof full) {
        x->rc = nf_error(NF_EINVAL, "%s.%.40s...: key too long", section, name);
        return 0;
    }
    for (int i = 0; i < sw->n_base; i++) {
        size_t n = strlen(full);
        if (!strncmp(sw->base_sets[i], full, n) && sw->base_sets[i][n] == '=') {
            x->rc = nf_error(NF_EINVAL,
                             "%s = '%s': given a second time (or on an indented line, "
                             "which continues the previous value)",
                             full, value);
            return 0;
        }
    }
    char *v = NULL;
    x->rc = !strcmp(full, "strand.table") ? resolve_path(x->dir, value, &v)
                                          : strdup_to(&v, value);
    if (x->rc < 0) return 0;
    size_t len = strlen(full) + strlen(v) + 2;
    char *set = malloc(len);
    char **sets = realloc(sw->base_sets, (size_t)(sw->n_base + 1) * sizeof *sets);
    if (!set || !sets) {
        free(set), free(v);
        if (sets) sw->base_sets = sets;
        x->rc = nf_error(NF_ENOMEM, "reading the sweep: out of memory");
        return 0;
    }
    snprintf(set, len, "%s=%s", full, v);
    free(v);
    sw->base_sets = sets;
    sw->base_sets[sw->n_base++] = set;
    if (!strcmp(full, "solver.threads")) sw->sets_threads = 1;
    return 1;
}

static int accept_all(void *user, const char *section, const char *name,
                      const char *value) {
    return 1;
}

void nf_sweep_destroy(nf_sweep **p) {
    if (!p || !*p) return;
    nf_sweep *sw = *p;
    for (int i = 0; i < sw->n_base; i++)
        free(sw->base_sets[i]);
    free(sw->base_sets);
    for (int a = 0; a < sw->n_axes; a++)
        nf_sweep_values_free(&sw->axes[a].values, sw->axes[a].n);
    free(sw->ids);
    free(sw);
    *p = NULL;
}

/* "key = value, key = value" of case index, for messages. */
static void case_label(const nf_sweep *sw, int64_t index, char *buf, size_t size) {
    size_t used = 0;
    buf[0] = '\0';
    int64_t k[NF_SWEEP_MAX_AXES];
    for (int a = sw->n_axes - 1; a >= 0; a--) {
        k[a] = index % sw->axes[a].n;
        index /= sw->axes[a].n;
    }
    for (int a = 0; a < sw->n_axes && used < size; a++)
        used += (size_t)snprintf(buf + used, size - used, "%s%s = %s", a ? ", " : "",
                                 sw->axes[a].key, sw->axes[a].values[k[a]]);
}

int nf__sweep_cmp_id(const void *a, const void *b) {
    return strcmp((const char *)a, (const char *)b);
}

/* The sweep file read whole into *buf (NUL-terminated, malloc'd): a text file
 * of at most SWEEP_FILE_MAX bytes, its lines within inih's limit. */
static int read_text(const char *path, FILE *fp, char **buf) {
    *buf = malloc(SWEEP_FILE_MAX + 1);
    if (!*buf) return nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
    size_t n = fread(*buf, 1, SWEEP_FILE_MAX + 1, fp);
    if (ferror(fp))
        return nf_error(NF_EIO, "cannot read sweep file '%s': %s", path, strerror(errno));
    if (n > SWEEP_FILE_MAX)
        return nf_error(NF_EINVAL, "sweep file '%s': larger than %d bytes", path,
                        SWEEP_FILE_MAX);
    (*buf)[n] = '\0'; /* terminate first, then look for an embedded NUL */
    size_t len = strlen(*buf);
    if (len != n)
        return nf_error(NF_EINVAL,
                        "sweep file '%s': NUL byte at offset %zu (not a text file)", path,
                        len);
    return nf_ini_check_lines(*buf, path, "use lin()/log() ranges or split the sweep");
}

/* The axes and the base assignments of the file's text: INI syntax first,
 * then every pair (paths relative to the file's folder). */
static int read_pairs(nf_sweep *sw, const char *path, const char *buf) {
    char dir[NF_PATH_MAX], absdir[PATH_MAX], msg[2048];
    int err = ini_parse_string(buf, accept_all, NULL);
    if (err != 0)
        return err > 0
                   ? nf_error(NF_EINVAL,
                              "%s:%d: INI syntax error (expected [section], key = "
                              "value or a ; comment)",
                              path, err)
                   : nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *(slash == dir ? slash + 1 : slash) = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    read_ctx x = {sw, NF_OK, realpath(dir, absdir) ? absdir : dir};
    ini_parse_string(buf, on_pair, &x);
    if (x.rc < 0) {
        snprintf(msg, sizeof msg, "%s", nf_error_message());
        return nf_error(x.rc, "sweep file '%s': %s", path, msg);
    }
    if (sw->n_axes == 0)
        return nf_error(NF_EINVAL,
                        "sweep file '%s': no [sweep] section with keys to vary (e.g. "
                        "[sweep] strand.f_f = log(1e-9, 1, 10)); for one case use "
                        "'netfrac run'",
                        path);
    return NF_OK;
}

/* The base case: the defaults, then the base assignments in file order. */
static int build_base(nf_sweep *sw, const char *path) {
    char msg[2048];
    nf_case_default(&sw->base);
    for (int i = 0; i < sw->n_base; i++) {
        int rc = nf_case_set(&sw->base, sw->base_sets[i]);
        if (rc < 0) {
            snprintf(msg, sizeof msg, "%s", nf_error_message());
            return nf_error(rc, "sweep file '%s': %s", path, msg);
        }
    }
    return NF_OK;
}

/* Every case of the product, up front: built, validated, its strand made,
 * its id computed (sw->ids); sw->n_unique counts the distinct ids. */
static int check_cases(nf_sweep *sw, const char *path) {
    char msg[2048], label[1024];
    int rc = NF_OK;
    sw->n_cases = 1;
    for (int a = 0; a < sw->n_axes; a++) {
        if (sw->n_cases > NF_SWEEP_MAX_CASES / sw->axes[a].n)
            return nf_error(NF_EINVAL, "sweep file '%s': more than %d cases", path,
                            NF_SWEEP_MAX_CASES);
        sw->n_cases *= sw->axes[a].n;
    }
    sw->ids = malloc((size_t)sw->n_cases * sizeof *sw->ids);
    if (!sw->ids)
        return nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
    for (int64_t i = 0; i < sw->n_cases; i++) {
        nf_case c;
        nf_strand *s = NULL;
        nf_strand_params sp;
        rc = nf_sweep_case(sw, i, &c, NULL);
        if (rc >= 0) {
            nf_case_strand_params(&c, &sp);
            rc = nf_strand_create(&sp, &s);
            nf_strand_destroy(&s);
        }
        if (rc >= 0) rc = nf_sweep_case_id(&c, sw->ids[i]);
        if (rc < 0) {
            snprintf(msg, sizeof msg, "%s", nf_error_message());
            case_label(sw, i, label, sizeof label);
            return nf_error(rc, "sweep file '%s': case %lld of %lld (%s): %s", path,
                            (long long)i + 1, (long long)sw->n_cases, label, msg);
        }
    }
    char(*sorted)[NF_SWEEP_ID_LEN + 1] = malloc((size_t)sw->n_cases * sizeof *sorted);
    if (!sorted)
        return nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
    memcpy(sorted, sw->ids, (size_t)sw->n_cases * sizeof *sorted);
    qsort(sorted, (size_t)sw->n_cases, sizeof *sorted, nf__sweep_cmp_id);
    sw->n_unique = sw->n_cases > 0;
    for (int64_t i = 1; i < sw->n_cases; i++)
        if (strcmp(sorted[i], sorted[i - 1])) sw->n_unique++;
    free(sorted);
    return rc;
}

int nf_sweep_read(const char *path, nf_sweep **out) {
    char *buf = NULL;
    int rc = NF_OK;
    *out = NULL;
    nf_sweep *sw = calloc(1, sizeof *sw);
    FILE *fp = fopen(path, "rb");
    if (!sw) {
        if (fp) fclose(fp);
        return nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
    }
    if (!fp) {
        free(sw);
        return nf_error(NF_EIO, "cannot open sweep file '%s': %s", path, strerror(errno));
    }
    snprintf(sw->path, sizeof sw->path, "%s", path);
    if ((rc = read_text(path, fp, &buf)) >= 0 && (rc = read_pairs(sw, path, buf)) >= 0 &&
        (rc = build_base(sw, path)) >= 0)
        rc = check_cases(sw, path);
    fclose(fp);
    free(buf);
    if (rc < 0)
        nf_sweep_destroy(&sw);
    else
        *out = sw;
    return rc;
}

/* The value index of each axis for case index. */
static void decode(const nf_sweep *sw, int64_t index, int64_t *k) {
    for (int a = sw->n_axes - 1; a >= 0; a--) {
        k[a] = index % sw->axes[a].n;
        index /= sw->axes[a].n;
    }
}

int nf_sweep_case(const nf_sweep *sw, int64_t index, nf_case *c, const char **values) {
    int64_t k[NF_SWEEP_MAX_AXES];
    char set[NF_PATH_MAX + 160];
    if (index < 0 || index >= sw->n_cases)
        return nf_error(NF_EINVAL, "sweep case %lld: out of range [0, %lld)",
                        (long long)index, (long long)sw->n_cases);
    decode(sw, index, k);
    *c = sw->base;
    for (int a = 0; a < sw->n_axes; a++) {
        const char *v = sw->axes[a].values[k[a]];
        if (values) values[a] = v;
        if (snprintf(set, sizeof set, "%s=%s", sw->axes[a].key, v) >= (int)sizeof set)
            return nf_error(NF_EINVAL, "[sweep] %s = '%.40s...': value too long",
                            sw->axes[a].key, v);
        NF_TRY(nf_case_set(c, set));
    }
    return nf_case_validate(c);
}

/* ---- case ids ---------------------------------------------------------------- */

int nf_sweep_case_id(const nf_case *c, char id[NF_SWEEP_ID_LEN + 1]) {
    uint64_t h;
    NF_TRY(nf_case_hash(c, &h));
    snprintf(id, NF_SWEEP_ID_LEN + 1, "%016llx", (unsigned long long)h);
    return NF_OK;
}

int nf_sweep_case_ini(const nf_sweep *sw, int64_t index, FILE *fp) {
    int64_t k[NF_SWEEP_MAX_AXES];
    enum { MAX_PAIRS = 256 };
    const char *sec[MAX_PAIRS];
    int seclen[MAX_PAIRS], n = 0;
    const char *pairs[MAX_PAIRS]; /* "section.key=value" */
    if (index < 0 || index >= sw->n_cases)
        return nf_error(NF_EINVAL, "sweep case %lld: out of range", (long long)index);
    decode(sw, index, k);
    fprintf(fp, "; netfrac sweep: case %s of %s\n", sw->ids[index], sw->path);
    for (int i = 0; i < sw->n_base && n < MAX_PAIRS; i++) {
        int overridden = 0;
        for (int a = 0; a < sw->n_axes; a++) {
            size_t l = strlen(sw->axes[a].key);
            if (!strncmp(sw->base_sets[i], sw->axes[a].key, l) &&
                sw->base_sets[i][l] == '=')
                overridden = 1;
        }
        if (!overridden) pairs[n++] = sw->base_sets[i];
    }
    for (int i = 0; i < n; i++) {
        sec[i] = pairs[i];
        seclen[i] = (int)strcspn(pairs[i], ".");
    }
    /* sections in order of first appearance, base pairs then axes */
    char written[MAX_PAIRS][64];
    int n_written = 0;
    for (int pass = 0; pass < n + sw->n_axes; pass++) {
        const char *s = pass < n ? sec[pass] : sw->axes[pass - n].key;
        int sl = (int)strcspn(s, ".");
        int seen = 0;
        for (int w = 0; w < n_written; w++)
            if ((int)strlen(written[w]) == sl && !strncmp(written[w], s, (size_t)sl))
                seen = 1;
        if (seen || n_written >= MAX_PAIRS) continue;
        snprintf(written[n_written++], sizeof written[0], "%.*s", sl, s);
        fprintf(fp, "\n[%.*s]\n", sl, s);
        for (int i = 0; i < n; i++)
            if (seclen[i] == sl && !strncmp(sec[i], s, (size_t)sl)) {
                const char *eq = strchr(pairs[i], '=');
                fprintf(fp, "%.*s = %s\n", (int)(eq - pairs[i] - sl - 1),
                        pairs[i] + sl + 1, eq + 1);
            }
        for (int a = 0; a < sw->n_axes; a++) {
            const char *key = sw->axes[a].key;
            if ((int)strcspn(key, ".") == sl && !strncmp(key, s, (size_t)sl))
                fprintf(fp, "%s = %s\n", key + sl + 1, sw->axes[a].values[k[a]]);
        }
    }
    if (ferror(fp)) return nf_error(NF_EIO, "writing a sweep case: %s", strerror(errno));
    return NF_OK;
}
