/* measured.c - read a measured two-column curve (measured.h; methods.md §8).
 *
 * Lines are read whole (getline), '#' starts a comment, the first non-blank,
 * non-comment line that is not two numbers is taken as a header; every later
 * line must be "x,y" with both finite. Strict increase of both columns is
 * checked row by row so the message names the offending line and value.
 */
#include "netfrac/measured.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"

/* Strip a '#' comment and surrounding blanks in place; returns the start. */
static char *trim(char *line) {
    char *hash = strchr(line, '#');
    if (hash) *hash = '\0';
    while (*line == ' ' || *line == '\t')
        line++;
    size_t len = strlen(line);
    while (len > 0 && strchr(" \t\r\n", line[len - 1]))
        line[--len] = '\0';
    return line;
}

/* Parse "a, b" as two finite numbers. */
static int parse_pair(const char *text, double *a, double *b) {
    char *end;
    *a = strtod(text, &end);
    if (end == text) return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != ',') return 0;
    const char *p = end + 1;
    *b = strtod(p, &end);
    if (end == p) return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    return *end == '\0' && isfinite(*a) && isfinite(*b);
}

void nf_measured_free(nf_measured *m) {
    if (!m) return;
    free(m->x);
    free(m->y);
    free(m->line);
    m->x = m->y = NULL;
    m->line = NULL;
    m->n = 0;
}

int nf_measured_read(const char *path, const char *key, const char *cols, double x_unit,
                     double y_unit, int64_t n_min, nf_measured *m) {
    memset(m, 0, sizeof *m);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return nf_error(NF_EIO, "%s = %s: cannot open (%s)", key, path, strerror(errno));
    char xname[64] = "x", yname[64] = "y";
    const char *comma = strchr(cols, ',');
    if (comma && (size_t)(comma - cols) < sizeof xname) {
        snprintf(xname, sizeof xname, "%.*s", (int)(comma - cols), cols);
        snprintf(yname, sizeof yname, "%s", comma + 1);
    }
    int rc = NF_OK;
    char *buf = NULL;
    size_t cap = 0;
    int64_t line = 0, nmax = 0;
    int seen = 0;
    while (getline(&buf, &cap, fp) >= 0) {
        line++;
        char *text = trim(buf);
        if (*text == '\0') continue;
        double a, b;
        if (!parse_pair(text, &a, &b)) {
            if (!seen) { /* a header */
                seen = 1;
                continue;
            }
            rc = nf_error(NF_EINVAL,
                          "%s = %s: line %lld: cannot read \"%.60s\" as %s (two finite "
                          "numbers)",
                          key, path, (long long)line, text, cols);
            goto done;
        }
        seen = 1;
        int64_t k = m->n;
        if (k > 0 && !(a * x_unit > m->x[k - 1])) {
            rc = nf_error(NF_EINVAL,
                          "%s = %s: line %lld: %s %.15g is not greater than %.15g (line "
                          "%lld); %ss must increase strictly",
                          key, path, (long long)line, xname, a, m->x[k - 1] / x_unit,
                          (long long)m->line[k - 1], xname);
            goto done;
        }
        if (k > 0 && !(b * y_unit > m->y[k - 1])) {
            rc = nf_error(NF_EINVAL,
                          "%s = %s: line %lld: %s %.15g is not greater than %.15g (line "
                          "%lld); %ss must increase strictly (a monotonic curve)",
                          key, path, (long long)line, yname, b, m->y[k - 1] / y_unit,
                          (long long)m->line[k - 1], yname);
            goto done;
        }
        if (k == nmax) {
            int64_t nn = nmax ? 2 * nmax : 64;
            double *x = realloc(m->x, (size_t)nn * sizeof *x);
            if (x) m->x = x;
            double *y = x ? realloc(m->y, (size_t)nn * sizeof *y) : NULL;
            if (y) m->y = y;
            int64_t *l = y ? realloc(m->line, (size_t)nn * sizeof *l) : NULL;
            if (!l) {
                rc = nf_error(NF_ENOMEM, "%s = %s: out of memory at line %lld", key, path,
                              (long long)line);
                goto done;
            }
            m->line = l, nmax = nn;
        }
        m->x[k] = a * x_unit;
        m->y[k] = b * y_unit;
        m->line[k] = line;
        m->n = k + 1;
    }
    if (ferror(fp)) {
        rc = nf_error(NF_EIO, "%s = %s: read error (%s)", key, path, strerror(errno));
        goto done;
    }
    if (m->n < n_min)
        rc = nf_error(NF_EINVAL, "%s = %s: %lld data rows; at least %lld are needed", key,
                      path, (long long)m->n, (long long)n_min);
done:
    free(buf);
    fclose(fp);
    if (rc < 0) nf_measured_free(m);
    return rc;
}
