/* converge_output.c - a size study's records and files (converge.h): each
 * size's fields of the results schema, taken from its run or read back from
 * its folder, the limit of the sizes, and converge.json, converge.csv and
 * converge.png/.svg. */
#define _GNU_SOURCE /* open_memstream */
#include "netfrac/converge.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/io.h"
#include "netfrac/plot.h"
#include "netfrac/status.h"

#include "base/text.h"

/* What converge keeps of each size's run: fields of the results schema
 * (results.h), under their own names in converge.json and converge.csv. */
static const nf_result_id size_fields[] = {NF_RESULT_H0,
                                           NF_RESULT_ALPHA,
                                           NF_RESULT_H_C_OVER_H0,
                                           NF_RESULT_GAMMA0_OVER_M,
                                           NF_RESULT_NODES,
                                           NF_RESULT_LOAD_STEPS,
                                           NF_RESULT_FACTORIZATIONS,
                                           NF_RESULT_COARSE_FINE_RADIUS,
                                           NF_RESULT_COARSE_LEVEL_WIDTH,
                                           NF_RESULT_COARSE_BAND_ALONG,
                                           NF_RESULT_COARSE_BAND_ACROSS,
                                           NF_RESULT_WALL_TIME_S};
#define N_SIZE_FIELDS (int)(sizeof size_fields / sizeof size_fields[0])

/* Field id of size z (NAN if missing or null). */
double nf_converge_field(const nf_converge_size *z, nf_result_id id) {
    const cJSON *v =
        cJSON_GetObjectItemCaseSensitive((const cJSON *)z->fields, nf_result_name(id));
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The fields converge keeps of run r of case c. */
int nf_converge_keep(nf_converge_size *z, const nf_case *c, const nf_puretest_result *r) {
    int oom = 0;
    z->fields = cJSON_CreateObject();
    for (int i = 0; i < N_SIZE_FIELDS; i++)
        nf_results_add(z->fields, size_fields[i], c, r, &oom);
    return oom ? nf_error(NF_ENOMEM, "converge: out of memory") : NF_OK;
}

/* --resume: z from DIR/layers_N/results.json if DIR/layers_N/case.ini is c's
 * echo byte for byte. 1 if taken. */
int nf_converge_read_back(nf_converge_size *z, const nf_case *c) {
    char path[NF_PATH_MAX + 16], *want = NULL;
    size_t n_want = 0, n_have = 0;
    FILE *m = open_memstream(&want, &n_want);
    if (!m) return 0;
    int rc = nf_case_write_ini(c, m);
    fclose(m);
    snprintf(path, sizeof path, "%s/case.ini", z->dir);
    char *have = rc >= 0 ? nf_text_read_file(path, &n_have) : NULL;
    const int same = have && n_have == n_want && memcmp(have, want, n_want) == 0;
    free(have);
    free(want);
    if (!same) return 0;
    snprintf(path, sizeof path, "%s/results.json", z->dir);
    char *text = nf_text_read_file(path, NULL);
    cJSON *root = text ? cJSON_Parse(text) : NULL;
    free(text);
    const cJSON *r = cJSON_GetObjectItemCaseSensitive(root, NF_RESULTS_BLOCK);
    z->fields = cJSON_CreateObject();
    for (int i = 0; z->fields && cJSON_IsObject(r) && i < N_SIZE_FIELDS; i++) {
        const char *name = nf_result_name(size_fields[i]);
        cJSON *v = cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(r, name), 1);
        if (v) cJSON_AddItemToObject((cJSON *)z->fields, name, v);
    }
    const cJSON *outcome =
        cJSON_GetObjectItemCaseSensitive(r, nf_result_name(NF_RESULT_OUTCOME));
    const int taken =
        isfinite(nf_converge_field(z, NF_RESULT_ALPHA)) &&
        nf_converge_field(z, NF_RESULT_H0) > 0.0 && cJSON_IsString(outcome) &&
        strcmp(outcome->valuestring, nf_outcome_name(NF_OUTCOME_RUPTURE)) == 0;
    z->reused = taken;
    if (!taken) cJSON_Delete((cJSON *)z->fields), z->fields = NULL;
    cJSON_Delete(root);
    return taken;
}

static void json_size(cJSON *arr, const nf_converge_size *z, int *oom) {
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(arr, o)) {
        cJSON_Delete(o);
        *oom = 1;
        return;
    }
    nf_io_json_int(o, "layers", z->layers, oom);
    const char *slash = strrchr(z->dir, '/');
    nf_io_json_str(o, "dir", slash ? slash + 1 : z->dir, oom);
    for (const cJSON *v = z->fields ? ((const cJSON *)z->fields)->child : NULL; v;
         v = v->next) {
        cJSON *d = cJSON_Duplicate(v, 1);
        if (!d || !cJSON_AddItemToObject(o, v->string, d)) cJSON_Delete(d), *oom = 1;
    }
    if (!cJSON_AddBoolToObject(o, "reused", z->reused)) *oom = 1;
}

/* converge.json: the case, the settings, every size, the limit. (A NULL
 * object, out of memory, makes every add to it set oom.) */
static int write_json(const nf_converge_study *j, const nf_case *base, FILE *fp) {
    int oom = 0;
    cJSON *root = nf_io_json_document("converge", base, &oom);
    if (!root) oom = 1;
    cJSON *set = cJSON_AddObjectToObject(root, "converge");
    nf_io_json_int(set, "from", j->from, &oom);
    nf_io_json_int(set, "to", j->to, &oom);
    nf_io_json_num(set, "tol", j->tol, &oom);
    if (!cJSON_AddBoolToObject(set, "layout_check", j->layout_check)) oom = 1;
    /* the keys converge sets on the case above, for every size */
    nf_io_json_str(set, "network.coarse", "auto", &oom);
    nf_io_json_str(set, "network.layers", "each size's layers", &oom);
    cJSON *sizes = cJSON_AddArrayToObject(root, "sizes");
    for (int i = 0; i < j->n; i++)
        json_size(sizes, &j->size[i], &oom);
    if (j->have_layout)
        json_size(cJSON_AddArrayToObject(root, "layout_check"), &j->layout, &oom);
    cJSON *lim = cJSON_AddObjectToObject(root, "limit");
    const nf_converge_limit *L = &j->limit;
    nf_io_json_num(lim, "alpha_limit", L->alpha_limit, &oom);
    nf_io_json_num(lim, "alpha_limit_err", L->alpha_limit_err, &oom);
    nf_io_json_num(lim, "extrapolation_err", L->extrapolation_err, &oom);
    nf_io_json_num(lim, "layout_err", j->have_layout ? j->layout_err : NAN, &oom);
    nf_io_json_str(lim, "model", nf_converge_model_name(L->model), &oom);
    nf_io_json_num(lim, "order", L->order, &oom);
    nf_io_json_num(lim, "previous_change", L->previous_change, &oom);
    nf_io_json_num(lim, "last_change", L->last_change, &oom);
    if (!cJSON_AddBoolToObject(lim, "converged", L->converged)) oom = 1;
    char *text = oom ? NULL : cJSON_Print(root);
    cJSON_Delete(root);
    if (!text) return nf_error(NF_ENOMEM, "writing converge.json: out of memory");
    fputs(text, fp);
    fputc('\n', fp);
    free(text);
    return NF_OK;
}

static void write_csv(const nf_converge_study *j, FILE *fp) {
    fprintf(fp, "layers");
    for (int k = 0; k < N_SIZE_FIELDS; k++)
        fprintf(fp, ",%s", nf_result_name(size_fields[k]));
    fputc('\n', fp);
    for (int i = 0; i < j->n; i++) {
        fprintf(fp, "%lld", j->size[i].layers);
        for (int k = 0; k < N_SIZE_FIELDS; k++)
            fprintf(fp, ",%.17g", nf_converge_field(&j->size[i], size_fields[k]));
        fputc('\n', fp);
    }
}

/* alpha against 1/h0 (log scale, the sizes evenly spaced), the limit as a
 * dashed line in its shaded error band. */
static int write_plot(const nf_converge_study *j, const char *path) {
    double x[NF_CONVERGE_MAX_SIZES], y[NF_CONVERGE_MAX_SIZES];
    nf_plot *p = NULL;
    int rc = nf_plot_create("alpha at doubling sizes", "1/h#d0#u [1/length]",
                            "#ga = #gG#d0#u/(M f#df#u L#df#u)", NF_PLOT_LOG,
                            NF_PLOT_LINEAR, &p);
    for (int i = 0; rc >= 0 && i < j->n; i++)
        x[i] = 1.0 / nf_converge_field(&j->size[i], NF_RESULT_H0),
        y[i] = nf_converge_field(&j->size[i], NF_RESULT_ALPHA);
    const nf_converge_limit *L = &j->limit;
    if (rc >= 0 && j->n > 0 && isfinite(L->alpha_limit)) {
        double xe[2] = {0.7 * x[j->n - 1], 1.4 * x[0]};
        double lo[2] = {L->alpha_limit - L->alpha_limit_err,
                        L->alpha_limit - L->alpha_limit_err};
        double hi[2] = {L->alpha_limit + L->alpha_limit_err,
                        L->alpha_limit + L->alpha_limit_err};
        double yl[2] = {L->alpha_limit, L->alpha_limit};
        char label[128];
        snprintf(label, sizeof label, "limit %.4f +- %.2g (%s)", L->alpha_limit,
                 L->alpha_limit_err, nf_converge_model_name(L->model));
        rc = nf_plot_area(p, xe, lo, hi, 2, NULL, 1);
        if (rc >= 0) rc = nf_plot_series(p, xe, yl, 2, label, 1, NF_PLOT_DASHED);
        if (rc >= 0) nf_plot_xrange(p, xe[0], xe[1]);
        /* room above the band for the legend */
        double ymin = hi[0], ymax = hi[0];
        for (int i = 0; i < j->n; i++)
            ymin = fmin(ymin, fmin(y[i], lo[0])), ymax = fmax(ymax, y[i]);
        const double span = ymax > ymin ? ymax - ymin : fmax(fabs(ymax), 1e-3);
        if (rc >= 0) nf_plot_yrange(p, ymin - 0.05 * span, ymax + 0.3 * span);
    }
    if (rc >= 0) rc = nf_plot_series(p, x, y, j->n, "coarse = auto", 0, NF_PLOT_SOLID);
    if (rc >= 0) rc = nf_plot_series(p, x, y, j->n, NULL, 0, NF_PLOT_MARKERS);
    if (rc >= 0) rc = nf_plot_write(p, path);
    nf_plot_destroy(&p);
    return rc;
}

int nf_converge_write(const char *stage, const nf_case *base,
                      const nf_converge_study *j) {
    char path[NF_PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/converge.json", stage);
    FILE *fp = fopen(path, "w");
    if (!fp) return nf_error(NF_EIO, "cannot write %s", path);
    int rc = write_json(j, base, fp);
    if (fclose(fp) != 0 && rc >= 0) rc = nf_error(NF_EIO, "cannot write %s", path);
    if (rc < 0) return rc;
    snprintf(path, sizeof path, "%s/converge.csv", stage);
    fp = fopen(path, "w");
    if (!fp) return nf_error(NF_EIO, "cannot write %s", path);
    write_csv(j, fp);
    if (fclose(fp) != 0) return nf_error(NF_EIO, "cannot write %s", path);
    snprintf(path, sizeof path, "%s/converge", stage);
    return write_plot(j, path);
}

/* The limit of the sizes so far, with the layout's error once measured. */
int nf_converge_update(nf_converge_study *j) {
    double h0[NF_CONVERGE_MAX_SIZES], alpha[NF_CONVERGE_MAX_SIZES];
    for (int i = 0; i < j->n; i++)
        h0[i] = nf_converge_field(&j->size[i], NF_RESULT_H0),
        alpha[i] = nf_converge_field(&j->size[i], NF_RESULT_ALPHA);
    return nf_converge_limit_of(h0, alpha, j->n, j->tol,
                                j->have_layout ? j->layout_err : 0.0, &j->limit);
}

void nf_converge_study_free(nf_converge_study *s) {
    for (int i = 0; i < NF_CONVERGE_MAX_SIZES; i++)
        cJSON_Delete((cJSON *)s->size[i].fields), s->size[i].fields = NULL;
    cJSON_Delete((cJSON *)s->layout.fields), s->layout.fields = NULL;
}
