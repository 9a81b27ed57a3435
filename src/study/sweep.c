/* sweep.c - a base case plus axes to vary, run as parallel worker processes,
 * recorded line by line and resumable (sweep.h).
 *
 * Method. nf_sweep_read() parses the sweep file with inih: [sweep] keys are
 * axes (nf_sweep_parse_values), every other key is a base assignment applied
 * with nf_case_set() in file order. Every case of the product is then built
 * and validated, and its id computed, before anything runs.
 *
 * nf_sweep_run() keeps up to `jobs` workers busy. A worker is the program
 * itself (fork + execv: `netfrac run input.ini --out DIR/cases/ID`), so a
 * crash or a runaway case cannot take the sweep down, and its stdout/stderr
 * go to DIR/cases/ID/log.txt. On Linux a worker is sent SIGTERM if the sweep
 * dies (PR_SET_PDEATHSIG), so a killed sweep leaves no orphans. When a
 * worker ends, its record (the varying keys, the case's lattice and strand
 * law, the results from its results.json, or its outcome and the reason from
 * the last line of its log; the columns of results.h) is formatted in memory
 * and appended to results.jsonl and then to results.csv, each with one write()
 * on an O_APPEND descriptor: a line is either whole or absent.
 * results.jsonl is the record:
 * at start a torn last line (no newline: a crash mid-write, which one write()
 * makes practically impossible) is cut off, the recorded ids are read, and
 * results.csv is rebuilt from the records (temporary + rename), so the two
 * files cannot drift apart even if the sweep was killed between the two
 * appends. No fsync: an OS crash may lose the last lines, and then those
 * cases simply run again.
 *
 * Only the parent writes the result files; an flock() on DIR/.sweep.lock
 * keeps a second sweep out of the same directory.
 */
#define _GNU_SOURCE
#include "netfrac/sweep.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "netfrac/io.h"
#include "netfrac/clock.h"
#include "netfrac/puretest.h" /* NF_CHECKPOINT_FILE, which a worker resumes from */
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#define VALUE_MAX      1024 /* longest value text of one item */
#define REASON_MAX     400  /* longest failure reason kept in a record */
#define SWEEP_FILE_MAX (1 << 20)

/* ---- value lists ----------------------------------------------------------- */

static void trim(char *s) {
    size_t n = strlen(s), a = 0;
    while (n > 0 &&
           (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
        s[--n] = '\0';
    while (s[a] == ' ' || s[a] == '\t')
        a++;
    memmove(s, s + a, n - a + 1);
}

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
static int parse_number(const char *text, double *out) {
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
        trim(arg[k]);
    if (!parse_number(arg[0], &a) || !parse_number(arg[1], &b))
        return nf_error(NF_EINVAL,
                        "[sweep] %s: '%s': '%s' is not a finite number (expected %s)",
                        key, item, parse_number(arg[0], &a) ? arg[1] : arg[0], form);
    if (!parse_number(arg[2], &nd) || nd != floor(nd) || nd < 2 ||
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
        trim(item);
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

static int cmp_id(const void *a, const void *b) {
    return strcmp((const char *)a, (const char *)b);
}

int nf_sweep_read(const char *path, nf_sweep **out) {
    char dir[NF_PATH_MAX], absdir[PATH_MAX], msg[2048], label[1024];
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
    buf = malloc(SWEEP_FILE_MAX + 1);
    if (!buf) {
        rc = nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
        goto done;
    }
    size_t n = fread(buf, 1, SWEEP_FILE_MAX + 1, fp);
    if (ferror(fp)) {
        rc = nf_error(NF_EIO, "cannot read sweep file '%s': %s", path, strerror(errno));
        goto done;
    }
    if (n > SWEEP_FILE_MAX) {
        rc = nf_error(NF_EINVAL, "sweep file '%s': larger than %d bytes", path,
                      SWEEP_FILE_MAX);
        goto done;
    }
    buf[n] = '\0'; /* terminate first, then look for an embedded NUL */
    size_t len = strlen(buf);
    if (len != n) {
        rc = nf_error(NF_EINVAL,
                      "sweep file '%s': NUL byte at offset %zu (not a text file)", path,
                      len);
        goto done;
    }
    if ((rc = nf_ini_check_lines(buf, path,
                                 "use lin()/log() ranges or split the sweep")) < 0)
        goto done;
    int err = ini_parse_string(buf, accept_all, NULL);
    if (err != 0) {
        rc = err > 0
                 ? nf_error(NF_EINVAL,
                            "%s:%d: INI syntax error (expected [section], key = value "
                            "or a ; comment)",
                            path, err)
                 : nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
        goto done;
    }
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
        rc = nf_error(x.rc, "sweep file '%s': %s", path, msg);
        goto done;
    }
    if (sw->n_axes == 0) {
        rc = nf_error(NF_EINVAL,
                      "sweep file '%s': no [sweep] section with keys to vary (e.g. "
                      "[sweep] strand.f_f = log(1e-9, 1, 10)); for one case use "
                      "'netfrac run'",
                      path);
        goto done;
    }
    nf_case_default(&sw->base);
    for (int i = 0; i < sw->n_base; i++) {
        rc = nf_case_set(&sw->base, sw->base_sets[i]);
        if (rc < 0) {
            snprintf(msg, sizeof msg, "%s", nf_error_message());
            rc = nf_error(rc, "sweep file '%s': %s", path, msg);
            goto done;
        }
    }
    sw->n_cases = 1;
    for (int a = 0; a < sw->n_axes; a++) {
        if (sw->n_cases > NF_SWEEP_MAX_CASES / sw->axes[a].n) {
            rc = nf_error(NF_EINVAL, "sweep file '%s': more than %d cases", path,
                          NF_SWEEP_MAX_CASES);
            goto done;
        }
        sw->n_cases *= sw->axes[a].n;
    }
    sw->ids = malloc((size_t)sw->n_cases * sizeof *sw->ids);
    if (!sw->ids) {
        rc = nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
        goto done;
    }
    /* every case, up front */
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
            rc = nf_error(rc, "sweep file '%s': case %lld of %lld (%s): %s", path,
                          (long long)i + 1, (long long)sw->n_cases, label, msg);
            goto done;
        }
    }
    char(*sorted)[NF_SWEEP_ID_LEN + 1] = malloc((size_t)sw->n_cases * sizeof *sorted);
    if (!sorted) {
        rc = nf_error(NF_ENOMEM, "reading sweep file '%s': out of memory", path);
        goto done;
    }
    memcpy(sorted, sw->ids, (size_t)sw->n_cases * sizeof *sorted);
    qsort(sorted, (size_t)sw->n_cases, sizeof *sorted, cmp_id);
    sw->n_unique = sw->n_cases > 0;
    for (int64_t i = 1; i < sw->n_cases; i++)
        if (strcmp(sorted[i], sorted[i - 1])) sw->n_unique++;
    free(sorted);
done:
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

/* out = a b; 0 if it does not fit. */
static int join(char *out, size_t size, const char *a, const char *b) {
    return snprintf(out, size, "%s%s", a, b) < (int)size;
}

/* ---- records ------------------------------------------------------------------ */

/* Read a whole file into a NUL-terminated buffer; NULL if unreadable. */
/* The whole file (NUL-terminated), or NULL with errno set. A symbolic link is
 * not followed (ELOOP). */
static char *slurp(const char *path, size_t *size) {
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return NULL;
    FILE *fp = fdopen(fd, "rb");
    if (!fp) {
        int e = errno;
        close(fd);
        errno = e;
        return NULL;
    }
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (cap - n < 4096) {
            size_t nc = cap ? 2 * cap : 65536;
            char *b = realloc(buf, nc + 1);
            if (!b) {
                free(buf);
                fclose(fp);
                return NULL;
            }
            buf = b, cap = nc;
        }
        size_t got = fread(buf + n, 1, cap - n, fp);
        n += got;
        if (got == 0) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    if (size) *size = n;
    return buf;
}

/* The last non-empty line of a log, without the "netfrac: " prefixes. */
static void last_line(const char *path, char *out, size_t size) {
    char *text = slurp(path, NULL);
    out[0] = '\0';
    if (!text) return;
    char *end = text + strlen(text);
    while (end > text && (end[-1] == '\n' || end[-1] == '\r' || end[-1] == ' '))
        *--end = '\0';
    char *start = end;
    while (start > text && start[-1] != '\n' && start[-1] != '\r')
        start--;
    if (!strncmp(start, "netfrac: ", 9)) start += 9;
    snprintf(out, size, "%s", start);
    free(text);
}

/* A value as it would read back: a number when the text is one. */
static int add_value(cJSON *o, const char *name, const char *text) {
    double v;
    if (parse_number(text, &v)) return cJSON_AddNumberToObject(o, name, v) != NULL;
    return cJSON_AddStringToObject(o, name, text) != NULL;
}

/* The record of a finished case: NULL on out of memory. exit_status as from
 * waitpid. */
static cJSON *make_record(const nf_sweep *sw, int64_t index, const char *case_dir,
                          int exit_status, double wall) {
    const char *values[NF_SWEEP_MAX_AXES];
    char path[NF_PATH_MAX], reason[REASON_MAX], outcome[64];
    nf_case c;
    nf_strand *s = NULL;
    nf_strand_info in;
    nf_strand_params sp;
    int oom = 0;
    cJSON *res_root = NULL;
    const cJSON *res = NULL;
    memset(&in, 0, sizeof in);
    in.f_f = in.L_f = in.L0 = in.K1 = in.K2 = in.U_strand = NAN;
    if (nf_sweep_case(sw, index, &c, values) >= 0) {
        nf_case_strand_params(&c, &sp);
        if (nf_strand_create(&sp, &s) >= 0) nf_strand_get_info(s, &in);
        nf_strand_destroy(&s);
    }
    reason[0] = '\0';
    snprintf(outcome, sizeof outcome, "none");
    int status_ok = 0;
    if (WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 0) {
        char *text =
            join(path, sizeof path, case_dir, "/results.json") ? slurp(path, NULL) : NULL;
        res_root = text ? cJSON_Parse(text) : NULL;
        free(text);
        res = cJSON_GetObjectItemCaseSensitive(res_root, NF_RESULTS_BLOCK);
        const cJSON *oc =
            cJSON_GetObjectItemCaseSensitive(res, nf_result_name(NF_RESULT_OUTCOME));
        if (cJSON_IsString(oc)) {
            snprintf(outcome, sizeof outcome, "%s", oc->valuestring);
            const cJSON *m =
                cJSON_GetObjectItemCaseSensitive(res, nf_result_name(NF_RESULT_MESSAGE));
            if (cJSON_IsString(m)) snprintf(reason, sizeof reason, "%s", m->valuestring);
            status_ok = 1;
        } else {
            snprintf(outcome, sizeof outcome, "error");
            snprintf(reason, sizeof reason,
                     "the run exited 0 but its results.json is missing or unreadable");
            res = NULL;
        }
    } else {
        if (join(path, sizeof path, case_dir, "/log.txt"))
            last_line(path, reason, sizeof reason);
        /* a worker ended by a signal, or that caught SIGINT / SIGTERM, wrote its
           checkpoint and exited 128 + the signal (netfrac run) */
        const int code0 = WIFEXITED(exit_status) ? WEXITSTATUS(exit_status) : -1;
        const int signo = WIFSIGNALED(exit_status) ? WTERMSIG(exit_status)
                          : code0 == 128 + SIGINT  ? SIGINT
                          : code0 == 128 + SIGTERM ? SIGTERM
                                                   : 0;
        if (signo) {
            snprintf(outcome, sizeof outcome, "killed");
            char sig[REASON_MAX];
            snprintf(sig, sizeof sig, "killed by signal %d (%s)%s%.300s", signo,
                     strsignal(signo), reason[0] ? "; last output: " : "", reason);
            snprintf(reason, sizeof reason, "%s", sig);
        } else {
            int code = WIFEXITED(exit_status) ? WEXITSTATUS(exit_status) : -1;
            size_t l = strcspn(reason, ":");
            if (code == 3 && reason[l] == ':' && l < sizeof outcome) {
                /* no answer: "<outcome>: <message>" */
                snprintf(outcome, sizeof outcome, "%.*s", (int)l, reason);
                const char *rest = reason + l + 1;
                while (*rest == ' ')
                    rest++;
                memmove(reason, rest, strlen(rest) + 1);
            } else {
                snprintf(outcome, sizeof outcome, "%s",
                         code == 3     ? "no answer"
                         : code == 2   ? "invalid input"
                         : code == 127 ? "exec failed"
                                       : "error");
                if (!strncmp(reason, "error: ", 7))
                    memmove(reason, reason + 7, strlen(reason + 7) + 1);
            }
            if (!reason[0])
                snprintf(reason, sizeof reason, "exit code %d, no message", code);
        }
    }
    cJSON *r = cJSON_CreateObject();
    if (!r) goto oom;
    const nf_sweep_outcome o = {sw->ids[index], status_ok, wall, outcome, reason};
    nf_sweep_record_head(r, &o, &oom);
    for (int a = 0; a < sw->n_axes; a++)
        oom |= !add_value(r, sw->axes[a].key, values[a]);
    nf_sweep_record_tail(r, &c, &in, res, &o, &oom);
    cJSON_Delete(res_root);
    if (oom) {
        cJSON_Delete(r);
        return NULL;
    }
    return r;
oom:
    cJSON_Delete(res_root);
    return NULL;
}

/* Append a CSV cell (RFC 4180 quoting) to a growing buffer. */
typedef struct sbuf {
    char *s;
    size_t n, cap;
    int oom;
} sbuf;

static void sb_put(sbuf *b, const char *text, size_t len) {
    if (b->oom) return;
    if (b->n + len + 1 > b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 1024;
        while (cap < b->n + len + 1)
            cap *= 2;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->oom = 1;
            return;
        }
        b->s = s, b->cap = cap;
    }
    memcpy(b->s + b->n, text, len);
    b->n += len;
    b->s[b->n] = '\0';
}
static void sb_str(sbuf *b, const char *text) {
    sb_put(b, text, strlen(text));
}

static void csv_cell(sbuf *b, const char *text) {
    if (!strpbrk(text, ",\"\n\r")) {
        sb_str(b, text);
        return;
    }
    sb_put(b, "\"", 1);
    for (const char *p = text; *p; p++) {
        if (*p == '"') sb_put(b, "\"", 1);
        sb_put(b, p, 1);
    }
    sb_put(b, "\"", 1);
}

static void csv_item(sbuf *b, const cJSON *it) {
    char num[64];
    if (cJSON_IsNumber(it)) {
        double v = it->valuedouble;
        snprintf(num, sizeof num, "%.15g", v);
        if (strtod(num, NULL) != v) snprintf(num, sizeof num, "%.17g", v);
        sb_str(b, num);
    } else if (cJSON_IsString(it)) {
        csv_cell(b, it->valuestring);
    } else if (cJSON_IsBool(it)) {
        sb_str(b, cJSON_IsTrue(it) ? "true" : "false");
    } /* null, missing: empty */
}

/* The varying keys come after id and status, before NF_COLUMN_LATTICE. */
static void csv_header(const nf_sweep *sw, sbuf *b) {
    for (int j = 0; j < NF_COLUMN_COUNT; j++) {
        for (int a = 0; j == NF_COLUMN_LATTICE && a < sw->n_axes; a++) {
            sb_str(b, ",");
            csv_cell(b, sw->axes[a].key);
        }
        if (j) sb_str(b, ",");
        sb_str(b, nf_sweep_column_name((nf_column_id)j));
    }
    sb_str(b, "\n");
}

static void csv_row(const nf_sweep *sw, const cJSON *r, sbuf *b) {
    for (int j = 0; j < NF_COLUMN_COUNT; j++) {
        for (int a = 0; j == NF_COLUMN_LATTICE && a < sw->n_axes; a++) {
            sb_str(b, ",");
            csv_item(b, cJSON_GetObjectItemCaseSensitive(r, sw->axes[a].key));
        }
        if (j) sb_str(b, ",");
        csv_item(b, cJSON_GetObjectItemCaseSensitive(
                        r, nf_sweep_column_name((nf_column_id)j)));
    }
    sb_str(b, "\n");
}

/* One write() of a whole line (O_APPEND: lines never interleave or tear). */
static int append_line(int fd, const char *path, const char *line, size_t len) {
    ssize_t w;
    do {
        w = write(fd, line, len);
    } while (w < 0 && errno == EINTR);
    if (w < 0 || (size_t)w != len) {
        int e = w < 0 ? errno : ENOSPC;
        return nf_error(NF_EIO, "cannot append to '%s': %s", path, strerror(e));
    }
    return NF_OK;
}

/* ---- resuming ------------------------------------------------------------------- */

typedef struct recorded {
    char (*ids)[NF_SWEEP_ID_LEN + 1]; /* sorted, size n */
    int64_t n, cap;
} recorded;

static int is_recorded(const recorded *r, const char *id) {
    return r->n > 0 && bsearch(id, r->ids, (size_t)r->n, sizeof *r->ids, cmp_id) != NULL;
}

static int record_add(recorded *r, const char *id) {
    if (r->n == r->cap) {
        int64_t cap = r->cap ? 2 * r->cap : 256;
        void *p = realloc(r->ids, (size_t)cap * sizeof *r->ids);
        if (!p) return 0;
        r->ids = p, r->cap = cap;
    }
    snprintf(r->ids[r->n++], NF_SWEEP_ID_LEN + 1, "%s", id);
    return 1;
}

/* The last line of each id in results.jsonl: sorted by id (then by line, the
 * last of an id kept), bsearch by id. */
typedef struct id_line {
    char id[NF_SWEEP_ID_LEN + 1];
    int64_t line;
} id_line;

static int cmp_id_line(const void *a, const void *b) {
    const id_line *x = a, *y = b;
    int c = strcmp(x->id, y->id);
    return c ? c : (x->line > y->line) - (x->line < y->line);
}

static int64_t last_line_of(const id_line *v, int64_t n, const char *id) {
    id_line key;
    snprintf(key.id, sizeof key.id, "%s", id);
    int64_t lo = 0, hi = n; /* the first entry with an id > id */
    while (lo < hi) {
        int64_t mid = lo + (hi - lo) / 2;
        if (strcmp(v[mid].id, key.id) <= 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo > 0 && !strcmp(v[lo - 1].id, id) ? v[lo - 1].line : -1;
}

/* Replace path by text (a temporary file in the same directory, renamed over
 * it: never half-written, and a symbolic link is replaced, not followed). */
static int write_atomic(const char *path, const char *text, size_t len) {
    char tmp[NF_PATH_MAX];
    int fd = join(tmp, sizeof tmp, path, ".XXXXXX") ? mkstemp(tmp)
                                                    : (errno = ENAMETOOLONG, -1);
    if (fd < 0) return nf_error(NF_EIO, "cannot write '%s': %s", path, strerror(errno));
    fchmod(fd, 0644);
    int rc = len ? append_line(fd, tmp, text, len) : NF_OK;
    if (rc >= 0 && fsync(fd) != 0) /* whole after a crash */
        rc = nf_error(NF_EIO, "cannot write '%s': %s", path, strerror(errno));
    if (close(fd) != 0 && rc >= 0) rc = nf_error(NF_EIO, "cannot write '%s'", path);
    if (rc >= 0 && rename(tmp, path) != 0)
        rc = nf_error(NF_EIO, "cannot rename '%s' to '%s': %s", tmp, path,
                      strerror(errno));
    if (rc < 0) {
        unlink(tmp);
        return rc;
    }
    /* the rename itself persists: flush the folder */
    char dir[NF_PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    int dfd = open(slash ? dir : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0 || (fsync(dfd) != 0 && errno != EINVAL))
        rc = nf_error(NF_EIO, "cannot flush the folder of '%s': %s", path,
                      strerror(errno));
    if (dfd >= 0) close(dfd);
    return rc;
}

/* The id of a record line and whether its status is "ok" (0: no id). */
static int record_id(const cJSON *r, const char **id, int *ok) {
    const cJSON *i =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_ID));
    const cJSON *st =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_STATUS));
    if (!cJSON_IsString(i) || strlen(i->valuestring) != NF_SWEEP_ID_LEN) return 0;
    *id = i->valuestring;
    *ok = cJSON_IsString(st) && !strcmp(st->valuestring, "ok");
    return 1;
}

/* Read DIR/results.jsonl, collect the ids recorded ok (rec: skipped on
 * resume) and rebuild DIR/results.csv from it. A case of this sweep whose
 * last line says it failed (and that is not also recorded ok) is run again
 * (*retried counts them); its failure line stays until a later line of the
 * same case supersedes it (the rerun's, appended), and superseded failure
 * lines go here, so that after a sweep that ends (nf_sweep_run calls this
 * again) every case keeps one final line. A torn last line is cut.
 * results.jsonl is rewritten (atomically) only when a line goes. */
static int load_records(const nf_sweep *sw, const char *jsonl, const char *csv,
                        recorded *rec, int64_t *ignored, int64_t *retried) {
    size_t size = 0;
    sbuf out = {0}, kept = {0};
    recorded mine = {0};
    id_line *last = NULL;
    int64_t n_last = 0, cap_last = 0;
    int rc = NF_OK, changed = 0;
    *ignored = *retried = 0;
    char *text = slurp(jsonl, &size);
    if (!text && errno != ENOENT)
        return nf_error(NF_EIO, "cannot read '%s': %s", jsonl, strerror(errno));
    if (text && size > 0 && text[size - 1] != '\n') { /* torn by a kill */
        char *nl = strrchr(text, '\n');
        text[nl ? (size_t)(nl - text + 1) : 0] = '\0';
        changed = 1;
    }
    /* this sweep's ids, sorted */
    for (int64_t i = 0; i < sw->n_cases; i++)
        if (!record_add(&mine, sw->ids[i])) goto oom;
    if (mine.n > 0) qsort(mine.ids, (size_t)mine.n, sizeof *mine.ids, cmp_id);
    /* pass 1: the ids recorded ok, and the last line of every id */
    int64_t lineno = 0;
    for (char *line = text; line && *line; lineno++) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        cJSON *r = line[0] ? cJSON_Parse(line) : NULL;
        const char *id;
        int ok;
        if (record_id(r, &id, &ok)) {
            if (n_last == cap_last) {
                int64_t cap = cap_last ? 2 * cap_last : 256;
                void *p = realloc(last, (size_t)cap * sizeof *last);
                if (!p) {
                    cJSON_Delete(r);
                    goto oom;
                }
                last = p, cap_last = cap;
            }
            snprintf(last[n_last].id, sizeof last[n_last].id, "%s", id);
            last[n_last++].line = lineno;
            if (ok && !record_add(rec, id)) {
                cJSON_Delete(r);
                goto oom;
            }
        }
        cJSON_Delete(r);
        if (nl) *nl = '\n';
        line = nl ? nl + 1 : NULL;
    }
    if (rec->n > 0) qsort(rec->ids, (size_t)rec->n, sizeof *rec->ids, cmp_id);
    if (n_last > 0) qsort(last, (size_t)n_last, sizeof *last, cmp_id_line);
    /* pass 2: the lines kept, and results.csv from them */
    csv_header(sw, &out);
    lineno = 0;
    for (char *line = text; line && *line; lineno++) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        cJSON *r = line[0] ? cJSON_Parse(line) : NULL;
        const char *id;
        int ok, keep = 1;
        if (record_id(r, &id, &ok)) {
            if (!ok && (is_recorded(rec, id) || last_line_of(last, n_last, id) > lineno)) {
                keep = 0; /* a failure superseded by a later line of its case */
            } else {
                if (!ok && is_recorded(&mine, id)) (*retried)++; /* run again */
                csv_row(sw, r, &out);
            }
        } else if (line[0]) {
            (*ignored)++; /* left as it is, not used */
        }
        cJSON_Delete(r);
        if (keep) {
            sb_put(&kept, line, strlen(line));
            sb_put(&kept, "\n", 1);
        } else {
            changed = 1;
        }
        line = nl ? nl + 1 : NULL;
    }
    if (out.oom || kept.oom) goto oom;
    /* results.jsonl first: results.csv is always rebuilt from it */
    if (changed && (rc = write_atomic(jsonl, kept.s ? kept.s : "", kept.n)) < 0)
        goto done;
    rc = write_atomic(csv, out.s, out.n);
    goto done;
oom:
    rc = nf_error(NF_ENOMEM, "reading '%s': out of memory", jsonl);
done:
    free(text);
    free(out.s);
    free(kept.s);
    free(mine.ids);
    free(last);
    return rc;
}

/* ---- workers ------------------------------------------------------------------- */

/* qsort_r order of case indices: by id, then by index. */
static int cmp_index_by_id(const void *a, const void *b, void *ctx) {
    const nf_sweep *sw = ctx;
    int64_t i = *(const int64_t *)a, j = *(const int64_t *)b;
    int c = strcmp(sw->ids[i], sw->ids[j]);
    return c ? c : (i > j) - (i < j);
}

static volatile sig_atomic_t stop_signal;
static void on_stop(int sig) {
    stop_signal = sig;
}

typedef struct worker {
    pid_t pid; /* 0: free */
    int64_t index;
    double t_start;
} worker;

/* Remove the files (not directories) of a case directory but its
 * checkpoint (left by a worker that was stopped, or that failed after
 * writing one: the rerun resumes from it; the case id is the hash of the
 * case, so it is the same case). A file that cannot be removed is an error
 * (it would mix with the rerun). */
static int clear_dir(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return nf_error(NF_EIO, "cannot read '%s': %s", dir, strerror(errno));
    struct dirent *e;
    char p[NF_PATH_MAX];
    int rc = NF_OK;
    while (rc >= 0 && (e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (!strcmp(e->d_name, NF_CHECKPOINT_FILE)) continue;
        if (snprintf(p, sizeof p, "%s/%s", dir, e->d_name) >= (int)sizeof p) continue;
        struct stat st;
        if (lstat(p, &st) == 0 && !S_ISDIR(st.st_mode) && unlink(p) != 0 &&
            errno != ENOENT)
            rc = nf_error(NF_EIO, "cannot remove '%s': %s", p, strerror(errno));
    }
    closedir(d);
    return rc;
}

static int launch(const nf_sweep *sw, const nf_sweep_options *opt, int64_t index,
                  worker *w) {
    char dir[NF_PATH_MAX], ini[NF_PATH_MAX], log[NF_PATH_MAX], threads[64], nthr[32];
    if (snprintf(dir, sizeof dir, "%s/cases/%s", opt->out_dir, sw->ids[index]) >=
        (int)sizeof dir - 16)
        return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
    NF_TRY(nf_io_mkdir_p(dir));
    NF_TRY(clear_dir(dir));
    /* the worker's folder: netfrac run's (its set goes beside input.ini) */
    NF_TRY(nf_io_set_adopt(dir, "run"));
    if (!join(ini, sizeof ini, dir, "/input.ini") ||
        !join(log, sizeof log, dir, "/log.txt"))
        return nf_error(NF_EIO, "output path '%s' too long", dir);
    int inifd = open(ini, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
    FILE *fp = inifd >= 0 ? fdopen(inifd, "w") : NULL;
    if (!fp) {
        int e = errno;
        if (inifd >= 0) close(inifd);
        return nf_error(NF_EIO, "cannot write '%s': %s", ini, strerror(e));
    }
    int rc = nf_sweep_case_ini(sw, index, fp);
    if (fclose(fp) != 0 && rc >= 0)
        rc = nf_error(NF_EIO, "cannot write '%s': %s", ini, strerror(errno));
    if (rc < 0) return rc;
    int logfd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (logfd < 0) return nf_error(NF_EIO, "cannot write '%s': %s", log, strerror(errno));
    int pass_threads = opt->threads_per_case > 0 && !sw->sets_threads;
    snprintf(threads, sizeof threads, "solver.threads=%d", opt->threads_per_case);
    snprintf(nthr, sizeof nthr, "%d", opt->threads_per_case);
    /* --resume only from the checkpoint of a worker stopped earlier (only
       the CHOLMOD backend writes them; PETSc cases refuse --resume) */
    char ckpt[NF_PATH_MAX];
    const int resume = join(ckpt, sizeof ckpt, dir, "/" NF_CHECKPOINT_FILE) &&
                       access(ckpt, F_OK) == 0;
    char *argv[9];
    int na = 0;
    argv[na++] = (char *)opt->program, argv[na++] = "run", argv[na++] = ini;
    argv[na++] = "--out", argv[na++] = dir;
    if (resume) argv[na++] = "--resume";
    if (pass_threads) argv[na++] = "--set", argv[na++] = threads;
    argv[na] = NULL;
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        close(logfd);
        return nf_error(NF_EIO, "cannot start a worker: fork: %s", strerror(errno));
    }
    if (pid == 0) { /* the worker */
#ifdef __linux__
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(128 + SIGTERM); /* the sweep died already */
#endif
        (void)parent;
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, STDIN_FILENO);
        dup2(logfd, STDOUT_FILENO);
        dup2(logfd, STDERR_FILENO);
        if (pass_threads && !getenv("OMP_NUM_THREADS"))
            setenv("OMP_NUM_THREADS", nthr, 1);
        execv(opt->program, argv);
        dprintf(STDERR_FILENO, "netfrac: error: cannot run '%s': %s\n", opt->program,
                strerror(errno));
        _exit(127);
    }
    close(logfd);
    w->pid = pid;
    w->index = index;
    w->t_start = nf_clock();
    return NF_OK;
}

/* Record a finished worker in both files. */
static int finish(const nf_sweep *sw, const nf_sweep_options *opt, const worker *w,
                  int status, int fd_jsonl, int fd_csv, const char *jsonl,
                  const char *csv, int *failed, char *outcome, size_t outcome_size) {
    char dir[NF_PATH_MAX];
    snprintf(dir, sizeof dir, "%s/cases/%s", opt->out_dir, sw->ids[w->index]);
    cJSON *r = make_record(sw, w->index, dir, status, nf_clock() - w->t_start);
    if (!r)
        return nf_error(NF_ENOMEM, "recording case %s: out of memory", sw->ids[w->index]);
    const cJSON *st =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_STATUS));
    const cJSON *oc =
        cJSON_GetObjectItemCaseSensitive(r, nf_sweep_column_name(NF_COLUMN_OUTCOME));
    *failed = !(cJSON_IsString(st) && !strcmp(st->valuestring, "ok"));
    snprintf(outcome, outcome_size, "%s", cJSON_IsString(oc) ? oc->valuestring : "?");
    char *line = cJSON_PrintUnformatted(r);
    sbuf row = {0};
    csv_row(sw, r, &row);
    cJSON_Delete(r);
    int rc = NF_OK;
    if (!line || row.oom) {
        rc = nf_error(NF_ENOMEM, "recording case %s: out of memory", sw->ids[w->index]);
    } else {
        size_t n = strlen(line);
        char *l2 = realloc(line, n + 2);
        if (!l2) {
            rc = nf_error(NF_ENOMEM, "recording case %s: out of memory",
                          sw->ids[w->index]);
        } else {
            line = l2;
            line[n] = '\n', line[n + 1] = '\0';
            rc = append_line(fd_jsonl, jsonl, line, n + 1);
            if (rc >= 0) rc = append_line(fd_csv, csv, row.s, row.n);
        }
    }
    cJSON_free(line);
    free(row.s);
    return rc;
}

/* NF_OK if path does not exist or is a regular file; a symbolic link (or a
 * directory, device, ...) is refused, not followed or replaced. */
static int regular_or_absent(const char *path) {
    struct stat st;
    if (lstat(path, &st) != 0)
        return errno == ENOENT
                   ? NF_OK
                   : nf_error(NF_EIO, "cannot stat '%s': %s", path, strerror(errno));
    if (S_ISLNK(st.st_mode))
        return nf_error(NF_EIO,
                        "'%s' is a symbolic link: a sweep writes its results only to "
                        "regular files and does not follow links; remove the link or "
                        "choose another --out",
                        path);
    if (!S_ISREG(st.st_mode))
        return nf_error(NF_EIO,
                        "'%s' is not a regular file; remove it or choose another --out",
                        path);
    return NF_OK;
}

int nf_sweep_run(const nf_sweep *sw, const nf_sweep_options *opt, nf_sweep_summary *sum) {
    char jsonl[NF_PATH_MAX], csv[NF_PATH_MAX], lock[NF_PATH_MAX], cases[NF_PATH_MAX];
    char outcome[64];
    recorded rec = {0};
    int64_t *queue = NULL, n_queue = 0, next = 0;
    worker *w = NULL;
    int fd_lock = -1, fd_jsonl = -1, fd_csv = -1, rc = NF_OK, running = 0;
    struct sigaction sa, old_int, old_term;
    int handlers = 0;
    double t0 = nf_clock();
    memset(sum, 0, sizeof *sum);
    if (opt->jobs < 1)
        return nf_error(NF_EINVAL, "sweep: jobs = %d (expected >= 1)", opt->jobs);
    /* a relative DIR beginning with '-' would reach the workers as an option
     * (of netfrac or of PETSc): every path below starts "./-..." instead */
    char safe_out[NF_PATH_MAX];
    nf_sweep_options safe_opt = *opt;
    if (opt->out_dir[0] == '-') {
        if (snprintf(safe_out, sizeof safe_out, "./%s", opt->out_dir) >=
            (int)sizeof safe_out)
            return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
        safe_opt.out_dir = safe_out;
        opt = &safe_opt;
    }
    if (snprintf(cases, sizeof cases, "%s/cases", opt->out_dir) >= (int)sizeof cases)
        return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
    if (!join(jsonl, sizeof jsonl, opt->out_dir, "/results.jsonl") ||
        !join(csv, sizeof csv, opt->out_dir, "/results.csv") ||
        !join(lock, sizeof lock, opt->out_dir, "/.sweep.lock"))
        return nf_error(NF_EIO, "output path '%s' too long", opt->out_dir);
    nf_io_set own; /* a folder of other files is refused; the manifest stays */
    NF_TRY(nf_io_set_claim(&own, opt->out_dir, "sweep"));
    NF_TRY(nf_io_mkdir_p(cases));
    if ((rc = regular_or_absent(lock)) < 0) return rc;
    fd_lock = open(lock, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_lock < 0)
        return nf_error(NF_EIO, "cannot create '%s': %s", lock, strerror(errno));
    if (flock(fd_lock, LOCK_EX | LOCK_NB) != 0) {
        close(fd_lock);
        return nf_error(NF_EIO, "another sweep is running in '%s' (lock '%s' is held)",
                        opt->out_dir, lock);
    }
    /* the results are written only to regular files, never through a link */
    if ((rc = regular_or_absent(jsonl)) < 0 || (rc = regular_or_absent(csv)) < 0)
        goto done;
    rc = load_records(sw, jsonl, csv, &rec, &sum->ignored_lines, &sum->retried);
    if (rc < 0) goto done;
    fd_jsonl = open(jsonl, O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    fd_csv = open(csv, O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_jsonl < 0 || fd_csv < 0) {
        rc = nf_error(NF_EIO, "cannot open '%s' for appending: %s",
                      fd_jsonl < 0 ? jsonl : csv, strerror(errno));
        goto done;
    }
    /* the queue: the first occurrence of every id not yet recorded */
    queue = malloc((size_t)sw->n_cases * sizeof *queue);
    w = calloc((size_t)opt->jobs, sizeof *w);
    int64_t *order = malloc((size_t)sw->n_cases * sizeof *order);
    unsigned char *first = calloc((size_t)sw->n_cases, 1);
    if (!queue || !w || !order || !first) {
        free(order), free(first);
        rc = nf_error(NF_ENOMEM, "sweep: out of memory");
        goto done;
    }
    for (int64_t i = 0; i < sw->n_cases; i++)
        order[i] = i;
    qsort_r(order, (size_t)sw->n_cases, sizeof *order, cmp_index_by_id, (void *)sw);
    for (int64_t j = 0; j < sw->n_cases; j++) /* sorted by (id, index) */
        if (j == 0 || strcmp(sw->ids[order[j]], sw->ids[order[j - 1]]))
            first[order[j]] = 1;
    sum->total = sw->n_unique;
    for (int64_t i = 0; i < sw->n_cases; i++) {
        if (!first[i])
            sum->duplicates++;
        else if (is_recorded(&rec, sw->ids[i]))
            sum->skipped++;
        else
            queue[n_queue++] = i;
    }
    free(order), free(first);
    /* stop on SIGINT / SIGTERM: no SA_RESTART, so waitpid() returns EINTR */
    stop_signal = 0;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    handlers = 1;
    nf_sweep_progress pr = {sum->total, sum->skipped, 0, 0, 0.0, -1.0, NULL, NULL};
    if (opt->progress) opt->progress(opt->ctx, &pr);
    while ((next < n_queue || running > 0) && !stop_signal) {
        while (next < n_queue && running < opt->jobs && !stop_signal) {
            int slot = 0;
            while (w[slot].pid)
                slot++;
            rc = launch(sw, opt, queue[next], &w[slot]);
            if (rc < 0) goto done;
            next++, running++;
        }
        int status;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            rc = nf_error(NF_EINTERNAL, "sweep: waitpid: %s", strerror(errno));
            goto done;
        }
        int slot = -1;
        for (int j = 0; j < opt->jobs; j++)
            if (w[j].pid == pid) slot = j;
        if (slot < 0) continue; /* not ours */
        if (stop_signal) {      /* a Ctrl-C reaches the workers too: not a result */
            w[slot].pid = 0;
            running--;
            break;
        }
        int failed = 0;
        rc = finish(sw, opt, &w[slot], status, fd_jsonl, fd_csv, jsonl, csv, &failed,
                    outcome, sizeof outcome);
        w[slot].pid = 0;
        running--;
        if (rc < 0) goto done;
        sum->run++;
        if (failed)
            sum->failed++;
        else
            sum->ok++;
        pr.recorded = sum->skipped + sum->run;
        pr.failed = sum->failed;
        pr.running = running;
        pr.elapsed_s = nf_clock() - t0;
        pr.eta_s = pr.elapsed_s / (double)sum->run * (double)(n_queue - sum->run);
        pr.id = sw->ids[w[slot].index];
        pr.outcome = outcome;
        if (opt->progress) opt->progress(opt->ctx, &pr);
    }
    if (stop_signal) sum->interrupted = 1;
done:
    /* stop the workers still running (interrupt or error); nothing recorded */
    if (w)
        for (int j = 0; j < opt->jobs; j++)
            if (w[j].pid) kill(w[j].pid, SIGTERM);
    if (w)
        for (int j = 0; j < opt->jobs; j++)
            if (w[j].pid) {
                while (waitpid(w[j].pid, NULL, 0) < 0 && errno == EINTR) {
                }
                w[j].pid = 0;
            }
    if (handlers) {
        sigaction(SIGINT, &old_int, NULL);
        sigaction(SIGTERM, &old_term, NULL);
    }
    if (fd_jsonl >= 0) close(fd_jsonl);
    if (fd_csv >= 0) close(fd_csv);
    /* a sweep that ended: the failure lines its reruns superseded go (each
       case one final line), under the lock */
    if (rc >= 0 && !sum->interrupted && sum->retried > 0) {
        recorded again = {0};
        int64_t ign = 0, re = 0;
        rc = load_records(sw, jsonl, csv, &again, &ign, &re);
        free(again.ids);
    }
    if (fd_lock >= 0) close(fd_lock); /* releases the lock */
    free(rec.ids);
    free(queue);
    free(w);
    sum->wall_time_s = nf_clock() - t0;
    return rc;
}
