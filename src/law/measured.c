/* measured.c - read a measured two-column curve (measured.h; methods.md §8).
 *
 * Lines are read whole (getline), '#' starts a comment, the first non-blank,
 * non-comment line that is not two numbers is taken as a header; every later
 * line must be "x,y" with both finite. Strict increase of both columns is
 * checked row by row so the message names the offending line and value.
 */
#include "netfrac/measured.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

/* Open path for reading (*fd) if it is a regular file of at most
 * NF_MEASURED_MAX_BYTES; NF_OK or the error recorded. Opened non-blocking so a
 * FIFO is refused instead of waiting for a writer. */
static int open_checked(const char *path, const char *key, int *fd) {
    *fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (*fd < 0)
        return nf_error(NF_EIO, "%s = %s: cannot open (%s)", key, path, strerror(errno));
    struct stat st;
    int rc = NF_OK;
    if (fstat(*fd, &st) != 0)
        rc = nf_error(NF_EIO, "%s = %s: cannot stat (%s)", key, path, strerror(errno));
    else if (!S_ISREG(st.st_mode))
        rc = nf_error(NF_EINVAL, "%s = %s: not a regular file (a CSV file is needed)",
                      key, path);
    else if ((long long)st.st_size > NF_MEASURED_MAX_BYTES)
        rc = nf_error(
            NF_EINVAL,
            "%s = %s: %lld bytes, larger than the limit of %lld bytes (%lld MiB)", key,
            path, (long long)st.st_size, NF_MEASURED_MAX_BYTES,
            NF_MEASURED_MAX_BYTES >> 20);
    if (rc < 0) {
        close(*fd);
        *fd = -1;
        return rc;
    }
    int flags = fcntl(*fd, F_GETFL);
    if (flags >= 0) fcntl(*fd, F_SETFL, flags & ~O_NONBLOCK);
    return NF_OK;
}

int nf_measured_check_file(const char *path, const char *key) {
    int fd;
    NF_TRY(open_checked(path, key, &fd));
    close(fd);
    return NF_OK;
}

int nf_measured_read(const char *path, const char *key, const char *cols, double x_unit,
                     double y_unit, int64_t n_min, nf_measured *m) {
    memset(m, 0, sizeof *m);
    int fd;
    NF_TRY(open_checked(path, key, &fd));
    FILE *fp = fdopen(fd, "r");
    if (!fp) {
        int e = errno;
        close(fd);
        return nf_error(NF_ENOMEM, "%s = %s: cannot open (%s)", key, path, strerror(e));
    }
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
    long long bytes = 0;
    int seen = 0;
    ssize_t len;
    while ((len = getline(&buf, &cap, fp)) >= 0) {
        line++;
        bytes += len;
        if (bytes > NF_MEASURED_MAX_BYTES) { /* grew while being read */
            rc = nf_error(NF_EINVAL,
                          "%s = %s: larger than the limit of %lld bytes (%lld MiB)", key,
                          path, NF_MEASURED_MAX_BYTES, NF_MEASURED_MAX_BYTES >> 20);
            goto done;
        }
        if (strlen(buf) != (size_t)len) {
            rc = nf_error(NF_EINVAL, "%s = %s: line %lld: NUL byte (not a text file)",
                          key, path, (long long)line);
            goto done;
        }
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
