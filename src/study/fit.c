/* fit.c - alpha of gamma0/M = alpha f_f L_f by least squares, per lattice,
 * and alpha against n_loop - 2 (fit.h; methods.md §7).
 *
 * Method. Two-pass sums (means first, then deviations) so that data spanning
 * many decades lose no digits; logarithms for the log-space fits. Reading:
 * a JSON-lines file is one record per line (lines that are not JSON objects
 * are counted and skipped); a CSV file has a header naming the columns and
 * RFC 4180 quoting; a single results.json (of `netfrac run`) gives one case.
 */
#include "netfrac/fit.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/lattice.h"
#include "netfrac/results.h"
#include "netfrac/status.h"

#define FLAT_LOG_X 1e-12 /* ln x spread below this: x does not vary */

int nf_fit_alpha(const double *x, const double *y, int64_t n, nf_fit_result *r) {
    memset(r, 0, sizeof *r);
    r->n = n;
    if (n < 1) return nf_error(NF_EINVAL, "fit: no points");
    for (int64_t i = 0; i < n; i++)
        if (!(isfinite(x[i]) && isfinite(y[i]) && x[i] > 0 && y[i] > 0))
            return nf_error(
                NF_EINVAL,
                "fit: point %lld (x = %g, y = %g): expected finite x > 0, y > 0",
                (long long)i, x[i], y[i]);
    double mlx = 0, mly = 0, mlr = 0, my = 0, mr = 0;
    for (int64_t i = 0; i < n; i++) {
        mlx += log(x[i]), mly += log(y[i]), mlr += log(y[i] / x[i]);
        my += y[i], mr += y[i] / x[i];
    }
    mlx /= (double)n, mly /= (double)n, mlr /= (double)n, my /= (double)n,
        mr /= (double)n;
    r->alpha = exp(mlr); /* ln alpha = mean ln(y/x) */
    double sxx = 0, sxy = 0, ss_log = 0, ss_res = 0, vx = 0, cxy = 0, ss_tot_y = 0;
    double ss_ls = 0, vr = 0, maxdev = 0;
    for (int64_t i = 0; i < n; i++) {
        sxx += x[i] * x[i], sxy += x[i] * y[i];
    }
    r->alpha_ls = sxy / sxx; /* through the origin */
    for (int64_t i = 0; i < n; i++) {
        double lx = log(x[i]) - mlx, ly = log(y[i]) - mly;
        double res = log(y[i] / x[i]) - mlr; /* slope-1 residual */
        ss_log += ly * ly, ss_res += res * res;
        vx += lx * lx, cxy += lx * ly;
        ss_tot_y += (y[i] - my) * (y[i] - my);
        ss_ls += (y[i] - r->alpha_ls * x[i]) * (y[i] - r->alpha_ls * x[i]);
        double ratio = y[i] / x[i];
        vr += (ratio - mr) * (ratio - mr);
        double dev = fabs(ratio / r->alpha - 1.0);
        if (dev > maxdev) maxdev = dev;
    }
    r->ratio_mean = mr;
    r->ratio_sd = n > 1 ? sqrt(vr / (double)(n - 1)) : 0.0;
    r->max_rel_dev = maxdev;
    r->r2 = ss_log > 0 ? 1.0 - ss_res / ss_log : NAN;
    r->r2_ls = ss_tot_y > 0 ? 1.0 - ss_ls / ss_tot_y : NAN;
    if (vx > FLAT_LOG_X * FLAT_LOG_X * (double)n) {
        r->slope_log = cxy / vx;
        r->intercept_log = mly - r->slope_log * mlx;
        double ss_slope = 0;
        for (int64_t i = 0; i < n; i++) {
            double e = log(y[i]) - r->intercept_log - r->slope_log * log(x[i]);
            ss_slope += e * e;
        }
        r->r2_slope = ss_log > 0 ? 1.0 - ss_slope / ss_log : NAN;
    } else {
        r->slope_log = r->intercept_log = r->r2_slope = NAN;
    }
    return NF_OK;
}

/* ---- reading ------------------------------------------------------------------ */

void nf_fit_data_free(nf_fit_data *d) {
    if (!d) return;
    free(d->p);
    memset(d, 0, sizeof *d);
}

static int push(nf_fit_data *d, int64_t *cap, const nf_fit_point *p) {
    if (d->n == *cap) {
        int64_t c = *cap ? 2 * *cap : 64;
        nf_fit_point *q = realloc(d->p, (size_t)c * sizeof *q);
        if (!q) return nf_error(NF_ENOMEM, "reading results: out of memory");
        d->p = q, *cap = c;
    }
    d->p[d->n++] = *p;
    return NF_OK;
}

/* A usable case: positive finite x, y and outcome rupture. */
static int usable(const nf_fit_point *p, const char *outcome) {
    return outcome && !strcmp(outcome, "rupture") && p->lattice[0] && isfinite(p->f_f) &&
           isfinite(p->L_f) && isfinite(p->gamma0_over_M) && p->f_f > 0 && p->L_f > 0 &&
           p->gamma0_over_M > 0;
}

static double jnum(const cJSON *o, const char *name) {
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, name);
    return cJSON_IsNumber(it) ? it->valuedouble : NAN;
}
static const char *jstr(const cJSON *o, const char *name) {
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, name);
    return cJSON_IsString(it) ? it->valuestring : NULL;
}

static int n_loop_of(const char *lattice) {
    int kind = nf_lattice_by_name(lattice);
    return kind < 0 ? 0 : nf_lattice_n_loop((nf_lattice_kind)kind);
}

/* The name of a sweep's column, of a run's result (results.h). */
static const char *column_name(nf_column_id j) {
    return nf_sweep_column_name(j);
}
static const char *result_name(nf_result_id id) {
    return nf_result_name(id);
}

/* A point from a sweep record (flat object). */
static void from_record(const cJSON *r, nf_fit_point *p) {
    memset(p, 0, sizeof *p);
    const char *s = jstr(r, column_name(NF_COLUMN_ID));
    snprintf(p->id, sizeof p->id, "%s", s ? s : "");
    s = jstr(r, column_name(NF_COLUMN_LATTICE));
    snprintf(p->lattice, sizeof p->lattice, "%s", s ? s : "");
    double nl = jnum(r, column_name(NF_COLUMN_N_LOOP));
    p->n_loop = isfinite(nl) ? (int)nl : n_loop_of(p->lattice);
    p->f_f = jnum(r, column_name(NF_COLUMN_F_F));
    p->L_f = jnum(r, column_name(NF_COLUMN_L_F));
    p->gamma0_over_M = jnum(r, column_name(NF_COLUMN_GAMMA0_OVER_M));
    if (!isfinite(p->gamma0_over_M))
        p->gamma0_over_M =
            jnum(r, column_name(NF_COLUMN_GAMMA0)) / jnum(r, column_name(NF_COLUMN_M));
    p->U_strand = jnum(r, column_name(NF_COLUMN_U_STRAND));
    p->lake_thomas_ratio = jnum(r, column_name(NF_COLUMN_LAKE_THOMAS_RATIO));
    p->K2_over_K1 = jnum(r, column_name(NF_COLUMN_K2_OVER_K1));
}

/* One results.json of `netfrac run`. */
static int from_run(const cJSON *root, nf_fit_data *d, int64_t *cap) {
    const cJSON *rs = cJSON_GetObjectItemCaseSensitive(root, NF_RESULTS_BLOCK);
    const cJSON *der = cJSON_GetObjectItemCaseSensitive(root, "derived");
    const cJSON *cs = cJSON_GetObjectItemCaseSensitive(root, "case");
    const cJSON *net = cJSON_GetObjectItemCaseSensitive(cs, "network");
    const cJSON *cn = cJSON_GetObjectItemCaseSensitive(cs, "case");
    nf_fit_point p;
    memset(&p, 0, sizeof p);
    const char *s = jstr(cn, "name");
    snprintf(p.id, sizeof p.id, "%s", s ? s : "run");
    s = jstr(net, "lattice");
    snprintf(p.lattice, sizeof p.lattice, "%s", s ? s : "");
    p.n_loop = n_loop_of(p.lattice);
    p.f_f = jnum(der, "f_f"), p.L_f = jnum(der, "L_f");
    p.gamma0_over_M = jnum(rs, result_name(NF_RESULT_GAMMA0_OVER_M));
    p.U_strand = jnum(rs, result_name(NF_RESULT_U_STRAND));
    p.lake_thomas_ratio = jnum(rs, result_name(NF_RESULT_LAKE_THOMAS_RATIO));
    p.K2_over_K1 = jnum(der, "K2") / jnum(der, "K1");
    if (!usable(&p, jstr(rs, result_name(NF_RESULT_OUTCOME)))) {
        d->excluded++;
        return NF_OK;
    }
    return push(d, cap, &p);
}

/* Split one CSV record (RFC 4180; no newlines inside fields) in place. */
static int csv_split(char *line, char **cells, int max) {
    int n = 0;
    char *p = line;
    for (;;) {
        char *out = p, *start = p;
        if (*p == '"') {
            p++;
            for (;;) {
                if (*p == '\0') break;
                if (*p == '"') {
                    if (p[1] == '"') {
                        *out++ = '"', p += 2;
                        continue;
                    }
                    p++;
                    break;
                }
                *out++ = *p++;
            }
            while (*p && *p != ',')
                p++;
        } else {
            while (*p && *p != ',')
                out++, p++;
        }
        int last = *p != ',';
        *out = '\0';
        if (n < max) cells[n++] = start;
        if (last) break;
        p++;
    }
    return n;
}

static double cnum(char **cells, int n, const int *col, int c) {
    if (col[c] < 0 || col[c] >= n || !cells[col[c]][0]) return NAN;
    char *end;
    double v = strtod(cells[col[c]], &end);
    return *end ? NAN : v;
}

static int read_csv(char *text, const char *path, nf_fit_data *d, int64_t *cap) {
    enum { MAXC = 256 };
    char *cells[MAXC];
    int col[NF_COLUMN_COUNT]; /* of each column of results.h, or -1 */
    char *line = text, *nl = strchr(line, '\n');
    if (nl) *nl = '\0';
    if (nl && nl > line && nl[-1] == '\r') nl[-1] = '\0';
    int nh = csv_split(line, cells, MAXC);
    for (int c = 0; c < NF_COLUMN_COUNT; c++) {
        col[c] = -1;
        for (int j = 0; j < nh; j++)
            if (!strcmp(cells[j], column_name((nf_column_id)c))) col[c] = j;
    }
    if (col[NF_COLUMN_LATTICE] < 0 || col[NF_COLUMN_F_F] < 0 || col[NF_COLUMN_L_F] < 0 ||
        (col[NF_COLUMN_GAMMA0_OVER_M] < 0 &&
         (col[NF_COLUMN_GAMMA0] < 0 || col[NF_COLUMN_M] < 0)))
        return nf_error(NF_EINVAL,
                        "'%s': a CSV results table needs the columns %s, %s, %s and %s "
                        "(or %s and %s)",
                        path, column_name(NF_COLUMN_LATTICE), column_name(NF_COLUMN_F_F),
                        column_name(NF_COLUMN_L_F), column_name(NF_COLUMN_GAMMA0_OVER_M),
                        column_name(NF_COLUMN_GAMMA0), column_name(NF_COLUMN_M));
    for (line = nl ? nl + 1 : NULL; line && *line; line = nl ? nl + 1 : NULL) {
        nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        if (nl && nl > line && nl[-1] == '\r') nl[-1] = '\0';
        if (!line[0]) continue;
        int n = csv_split(line, cells, MAXC);
        if (n != nh) {
            d->bad_lines++;
            continue;
        }
        nf_fit_point p;
        memset(&p, 0, sizeof p);
        const int id = col[NF_COLUMN_ID], out = col[NF_COLUMN_OUTCOME];
        snprintf(p.id, sizeof p.id, "%s", id >= 0 ? cells[id] : "");
        snprintf(p.lattice, sizeof p.lattice, "%s", cells[col[NF_COLUMN_LATTICE]]);
        double nlp = cnum(cells, n, col, NF_COLUMN_N_LOOP);
        p.n_loop = isfinite(nlp) ? (int)nlp : n_loop_of(p.lattice);
        p.f_f = cnum(cells, n, col, NF_COLUMN_F_F);
        p.L_f = cnum(cells, n, col, NF_COLUMN_L_F);
        p.gamma0_over_M = cnum(cells, n, col, NF_COLUMN_GAMMA0_OVER_M);
        if (!isfinite(p.gamma0_over_M))
            p.gamma0_over_M =
                cnum(cells, n, col, NF_COLUMN_GAMMA0) / cnum(cells, n, col, NF_COLUMN_M);
        p.U_strand = cnum(cells, n, col, NF_COLUMN_U_STRAND);
        p.lake_thomas_ratio = cnum(cells, n, col, NF_COLUMN_LAKE_THOMAS_RATIO);
        p.K2_over_K1 = cnum(cells, n, col, NF_COLUMN_K2_OVER_K1);
        /* a table without outcomes: every row is a rupture */
        const char *outcome = out >= 0 ? cells[out] : "rupture";
        if (!usable(&p, outcome)) {
            d->excluded++;
            continue;
        }
        NF_TRY(push(d, cap, &p));
    }
    return NF_OK;
}

int nf_fit_read(const char *path, nf_fit_data *d) {
    memset(d, 0, sizeof *d);
    int64_t cap = 0;
    int rc = NF_OK;
    FILE *fp = fopen(path, "rb");
    if (!fp) return nf_error(NF_EIO, "cannot open '%s': %s", path, strerror(errno));
    char *text = NULL;
    size_t n = 0, size = 0;
    for (;;) {
        if (size - n < 65536) {
            size_t ns = size ? 2 * size : 1 << 20;
            char *t = realloc(text, ns + 1);
            if (!t) {
                fclose(fp);
                free(text);
                return nf_error(NF_ENOMEM, "reading '%s': out of memory", path);
            }
            text = t, size = ns;
        }
        size_t got = fread(text + n, 1, size - n, fp);
        n += got;
        if (got == 0) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(text);
        return nf_error(NF_EIO, "cannot read '%s': %s", path, strerror(errno));
    }
    text[n] = '\0';
    const char *p = text;
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
        p++;
    if (*p == '{') {
        cJSON *whole = cJSON_Parse(p);
        if (whole && cJSON_GetObjectItemCaseSensitive(whole, NF_RESULTS_BLOCK)) {
            rc = from_run(whole, d, &cap);
            cJSON_Delete(whole);
            goto done;
        }
        cJSON_Delete(whole);
        for (char *line = text, *nl; line && *line; line = nl ? nl + 1 : NULL) {
            nl = strchr(line, '\n');
            if (nl) *nl = '\0';
            const char *q = line;
            while (*q == ' ' || *q == '\t' || *q == '\r')
                q++;
            if (!*q) continue;
            cJSON *r = cJSON_Parse(q);
            if (!cJSON_IsObject(r)) {
                d->bad_lines++;
                cJSON_Delete(r);
                continue;
            }
            nf_fit_point pt;
            from_record(r, &pt);
            const char *outcome = jstr(r, column_name(NF_COLUMN_OUTCOME));
            if (usable(&pt, outcome))
                rc = push(d, &cap, &pt);
            else
                d->excluded++;
            cJSON_Delete(r);
            if (rc < 0) goto done;
        }
    } else if (*p) {
        rc = read_csv(text, path, d, &cap);
    }
done:
    free(text);
    if (rc < 0) nf_fit_data_free(d);
    return rc;
}

/* ---- per lattice ---------------------------------------------------------------- */

int nf_fit_by_lattice(const nf_fit_data *d, nf_fit_lattice **out, int *n_out,
                      nf_fit_loop *loop) {
    *out = NULL, *n_out = 0;
    memset(loop, 0, sizeof *loop);
    loop->c = loop->r2 = NAN;
    if (d->n == 0) return NF_OK;
    nf_fit_lattice *L = calloc((size_t)d->n, sizeof *L);
    double *x = malloc((size_t)d->n * sizeof *x), *y = malloc((size_t)d->n * sizeof *y);
    int nl = 0, rc = NF_OK;
    if (!L || !x || !y) {
        rc = nf_error(NF_ENOMEM, "fit: out of memory");
        goto fail;
    }
    for (int64_t i = 0; i < d->n; i++) { /* lattices in order of appearance */
        int j = 0;
        while (j < nl && strcmp(L[j].lattice, d->p[i].lattice))
            j++;
        if (j == nl) {
            snprintf(L[nl].lattice, sizeof L[nl].lattice, "%s", d->p[i].lattice);
            L[nl].n_loop = d->p[i].n_loop;
            nl++;
        }
    }
    for (int j = 0; j < nl; j++) {
        int64_t m = 0, nlt = 0;
        double lt_sum = 0;
        nf_fit_lattice *f = &L[j];
        f->lt_min = f->K2_over_K1_min = INFINITY;
        f->lt_max = f->K2_over_K1_max = -INFINITY;
        for (int64_t i = 0; i < d->n; i++) {
            const nf_fit_point *p = &d->p[i];
            if (strcmp(p->lattice, f->lattice)) continue;
            x[m] = p->f_f * p->L_f, y[m] = p->gamma0_over_M, m++;
            if (isfinite(p->lake_thomas_ratio)) {
                lt_sum += p->lake_thomas_ratio, nlt++;
                f->lt_min = fmin(f->lt_min, p->lake_thomas_ratio);
                f->lt_max = fmax(f->lt_max, p->lake_thomas_ratio);
            }
            if (isfinite(p->K2_over_K1)) {
                f->K2_over_K1_min = fmin(f->K2_over_K1_min, p->K2_over_K1);
                f->K2_over_K1_max = fmax(f->K2_over_K1_max, p->K2_over_K1);
            }
        }
        f->lt_mean = nlt ? lt_sum / (double)nlt : NAN;
        if (!nlt) f->lt_min = f->lt_max = NAN;
        if (!isfinite(f->K2_over_K1_min)) f->K2_over_K1_min = f->K2_over_K1_max = NAN;
        rc = nf_fit_alpha(x, y, m, &f->fit);
        if (rc < 0) goto fail;
    }
    /* alpha = c (n_loop - 2) over the 2D lattices */
    double sam = 0, smm = 0, sa = 0;
    int64_t k = 0;
    for (int j = 0; j < nl; j++) {
        int nloop = L[j].n_loop;
        if (nloop != 3 && nloop != 4 && nloop != 6) continue;
        double mm = nloop - 2.0, a = L[j].fit.alpha;
        sam += a * mm, smm += mm * mm, sa += a, k++;
    }
    loop->n = k;
    if (k > 0) {
        loop->c = sam / smm;
        double ma = sa / (double)k, ss_res = 0, ss_tot = 0;
        for (int j = 0; j < nl; j++) {
            int nloop = L[j].n_loop;
            if (nloop != 3 && nloop != 4 && nloop != 6) continue;
            double e = L[j].fit.alpha - loop->c * (nloop - 2.0);
            ss_res += e * e;
            ss_tot += (L[j].fit.alpha - ma) * (L[j].fit.alpha - ma);
        }
        loop->r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : NAN;
    }
    free(x), free(y);
    *out = L, *n_out = nl;
    return NF_OK;
fail:
    free(L), free(x), free(y);
    return rc;
}
