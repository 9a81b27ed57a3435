/* cmd_converge.c - netfrac converge: alpha at doubling sample sizes with the
 * coarse-grained layout, until it stops changing, and its large-sample limit
 * with an error bar (converge.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/converge.h"
#include "netfrac/io.h"
#include "netfrac/petsc_backend.h"
#include "netfrac/plot.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"
#include "runtest.h"

static const char usage_converge[] =
    "usage: netfrac converge [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "                        [--from N] [--to N] [--tol T] [--no-layout-check]\n"
    "                        [--resume]\n"
    "\n"
    "Runs the case with network.coarse = auto at network.layers = N, 2N, 4N, ...\n"
    "(N = --from) until each of the last two doublings changed alpha by at most\n"
    "T of its value, or until the next size would pass --to; then the largest\n"
    "size once more with its coarse layout twice as wide (fine radius and level\n"
    "width doubled, the bands as used), whose change of alpha is the layout's\n"
    "error. From the last three sizes it extrapolates alpha to the large\n"
    "sample: Richardson in 1/h0 with the order fitted to the data when each\n"
    "change is at most 3/4 of the one before and of the same sign, else the\n"
    "largest size's value. The error bar is the larger of the extrapolation's\n"
    "correction and the last change (for changes shrinking more slowly, what\n"
    "their geometric series still holds), plus the layout's error.\n"
    "\n"
    "Writes DIR/converge.json (every size, the limit alpha_limit +-\n"
    "alpha_limit_err, the model, whether it converged, the case),\n"
    "DIR/converge.csv, DIR/converge.png and .svg (alpha against 1/h0), and each\n"
    "size's run in DIR/layers_N/ (the layout check: DIR/layers_N_wide/) as\n"
    "`netfrac run` writes it.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable); network.layers and\n"
    "                            network.coarse are set by converge\n"
    "  --out DIR                 output directory (default: converge; created)\n"
    "  --from N                  first size in layers (default 40, >= 8)\n"
    "  --to N                    largest size in layers (default 2560, <= 65536)\n"
    "  --tol T                   relative change of alpha over a doubling that\n"
    "                            counts as converged (default 0.005)\n"
    "  --no-layout-check         leave the layout check out (its error is then\n"
    "                            not in the error bar: layout_err null)\n"
    "  --resume                  take the sizes already in DIR whose case.ini is\n"
    "                            this size's case from their results.json\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 a result (converged or not: see \"converged\" in\n"
    "converge.json), 1 error, 2 invalid input, 3 a size gave no answer (the\n"
    "sizes before it stay in DIR/layers_N, for --resume).\n";

#define MAX_SIZES 14 /* 8 * 2^13 = 65536 layers */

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

typedef struct size_run {
    long long layers;
    char dir[NF_PATH_MAX];
    int reused;    /* read back from DIR/layers_N (--resume) */
    cJSON *fields; /* size_fields of its run; NULL until run or read */
} size_run;

/* Field id of size z (NAN if missing or null). */
static double field(const size_run *z, nf_result_id id) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(z->fields, nf_result_name(id));
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

typedef struct converge_job {
    const char *dir;
    long long from, to;
    double tol;
    int layout_check, resume;
    const cli_args *a;
    nf_case base; /* the case as given (echoed in converge.json) */
    size_run size[MAX_SIZES];
    int n;
    size_run layout; /* the layout check: the largest size, twice as wide */
    int have_layout;
    nf_converge_limit limit;
    double layout_err;
} converge_job;

/* The case of one run: the given case and --set keys, then converge's own. */
static int size_case(const converge_job *j, long long layers, const size_run *wide,
                     nf_case *c) {
    char extra[6][96];
    int n = 0;
    snprintf(extra[n++], sizeof extra[0], "network.coarse=auto");
    snprintf(extra[n++], sizeof extra[0], "network.layers=%lld", layers);
    if (wide) { /* the layout that size used, twice as wide */
        snprintf(extra[n++], sizeof extra[0], "network.coarse_fine_radius=%.17g",
                 2.0 * field(wide, NF_RESULT_COARSE_FINE_RADIUS));
        snprintf(extra[n++], sizeof extra[0], "network.coarse_level_width=%.17g",
                 2.0 * field(wide, NF_RESULT_COARSE_LEVEL_WIDTH));
        snprintf(extra[n++], sizeof extra[0], "network.coarse_band_along=%.17g",
                 field(wide, NF_RESULT_COARSE_BAND_ALONG));
        snprintf(extra[n++], sizeof extra[0], "network.coarse_band_across=%.17g",
                 field(wide, NF_RESULT_COARSE_BAND_ACROSS));
    }
    const char **sets = malloc(sizeof *sets * (size_t)(j->a->n_sets + n));
    if (!sets) return nf_error(NF_ENOMEM, "converge: out of memory");
    for (int i = 0; i < j->a->n_sets; i++)
        sets[i] = j->a->sets[i];
    for (int i = 0; i < n; i++)
        sets[j->a->n_sets + i] = extra[i];
    cli_args b = *j->a;
    b.sets = sets, b.n_sets = j->a->n_sets + n;
    int rc = load_case(j->a->pos[0], &b, c);
    free(sets);
    return rc;
}

/* The fields converge keeps of run r of case c. */
static int keep(size_run *z, const nf_case *c, const nf_puretest_result *r) {
    int oom = 0;
    z->fields = cJSON_CreateObject();
    for (int i = 0; i < N_SIZE_FIELDS; i++)
        nf_results_add(z->fields, size_fields[i], c, r, &oom);
    return oom ? nf_error(NF_ENOMEM, "converge: out of memory") : NF_OK;
}

/* --resume: z from DIR/layers_N/results.json if DIR/layers_N/case.ini is c's
 * echo byte for byte. 1 if taken. */
static int read_back(size_run *z, const nf_case *c) {
    char path[NF_PATH_MAX + 16], *want = NULL, *have = NULL;
    size_t n_want = 0;
    int taken = 0;
    FILE *m = open_memstream(&want, &n_want);
    if (!m) return 0;
    int rc = nf_case_write_ini(c, m);
    fclose(m);
    snprintf(path, sizeof path, "%s/case.ini", z->dir);
    long n_have = 0;
    FILE *fp = rc >= 0 ? fopen(path, "rb") : NULL;
    if (fp && fseek(fp, 0, SEEK_END) == 0 && (n_have = ftell(fp)) >= 0 &&
        (size_t)n_have == n_want && fseek(fp, 0, SEEK_SET) == 0 &&
        (have = malloc((size_t)n_have + 1)) &&
        fread(have, 1, (size_t)n_have, fp) == (size_t)n_have &&
        memcmp(have, want, n_want) == 0) {
        fclose(fp);
        fp = NULL;
        snprintf(path, sizeof path, "%s/results.json", z->dir);
        cJSON *root = NULL;
        char *text = NULL;
        FILE *jf = fopen(path, "rb");
        long n_text = -1;
        if (jf && fseek(jf, 0, SEEK_END) == 0 && (n_text = ftell(jf)) > 0 &&
            fseek(jf, 0, SEEK_SET) == 0 && (text = malloc((size_t)n_text + 1)) &&
            fread(text, 1, (size_t)n_text, jf) == (size_t)n_text) {
            text[n_text] = '\0';
            root = cJSON_Parse(text);
        }
        if (jf) fclose(jf);
        free(text);
        const cJSON *r = cJSON_GetObjectItemCaseSensitive(root, NF_RESULTS_BLOCK);
        z->fields = cJSON_CreateObject();
        for (int i = 0; z->fields && cJSON_IsObject(r) && i < N_SIZE_FIELDS; i++) {
            const char *name = nf_result_name(size_fields[i]);
            cJSON *v = cJSON_Duplicate(cJSON_GetObjectItemCaseSensitive(r, name), 1);
            if (v) cJSON_AddItemToObject(z->fields, name, v);
        }
        const cJSON *outcome = cJSON_GetObjectItemCaseSensitive(r, "outcome");
        taken = z->reused =
            isfinite(field(z, NF_RESULT_ALPHA)) && field(z, NF_RESULT_H0) > 0.0 &&
            cJSON_IsString(outcome) &&
            strcmp(outcome->valuestring, nf_outcome_name(NF_OUTCOME_RUPTURE)) == 0;
        if (!taken) cJSON_Delete(z->fields), z->fields = NULL;
        cJSON_Delete(root);
    }
    if (fp) fclose(fp);
    free(have);
    free(want);
    return taken;
}

/* One size: its case, its run (or, with --resume, its earlier one), its
 * files in z->dir. Returns 0 or an exit code. */
static int run_size(converge_job *j, size_run *z, const size_run *wide) {
    nf_case c;
    nf_strand *s = NULL;
    nf_puretest_result r;
    nf_curve notched = {0}, unnotched = {0};
    int rc = size_case(j, z->layers, wide, &c), code = EXIT_RESULT;
    if (rc < 0) return fail(rc);
    if (j->resume && read_back(z, &c)) {
        fprintf(stderr, "netfrac converge: %lld layers%s: taken from %s\n", z->layers,
                wide ? " (layout twice as wide)" : "", z->dir);
        return EXIT_RESULT;
    }
    if ((rc = make_strand(&c, &s)) < 0) return fail(rc);
    code = run_test(&c, s, &r, c.write_curves ? &notched : NULL,
                    c.write_curves ? &unnotched : NULL, NULL, NULL);
    if (code == EXIT_RESULT && r.outcome != NF_OUTCOME_RUPTURE) {
        /* a prestressed sample broken at h0: no alpha to converge */
        fprintf(stderr, "netfrac converge: %lld layers%s: %s: %s\n", z->layers,
                wide ? " (layout twice as wide)" : "", nf_outcome_name(r.outcome),
                r.message);
        code = EXIT_NO_ANSWER;
    }
    if (code == EXIT_RESULT) {
        rc = nf_io_write_run(z->dir, &c, s, &r, c.write_curves ? &notched : NULL,
                             c.write_curves ? &unnotched : NULL, NULL);
        if (rc >= 0) rc = keep(z, &c, &r);
        if (rc < 0) code = fail(rc);
    }
    nf_curve_free(&notched);
    nf_curve_free(&unnotched);
    nf_strand_destroy(&s);
    return code;
}

static void json_size(cJSON *arr, const size_run *z, int *oom) {
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(arr, o)) {
        cJSON_Delete(o);
        *oom = 1;
        return;
    }
    nf_io_json_int(o, "layers", z->layers, oom);
    const char *slash = strrchr(z->dir, '/');
    nf_io_json_str(o, "dir", slash ? slash + 1 : z->dir, oom);
    for (const cJSON *v = z->fields ? z->fields->child : NULL; v; v = v->next) {
        cJSON *d = cJSON_Duplicate(v, 1);
        if (!d || !cJSON_AddItemToObject(o, v->string, d)) cJSON_Delete(d), *oom = 1;
    }
    if (!cJSON_AddBoolToObject(o, "reused", z->reused)) *oom = 1;
}

/* converge.json: the case, the settings, every size, the limit. (A NULL
 * object, out of memory, makes every add to it set oom.) */
static int write_json(const converge_job *j, FILE *fp) {
    int oom = 0;
    cJSON *root = nf_io_json_document("converge", &j->base, &oom);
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

static void write_csv(const converge_job *j, FILE *fp) {
    fprintf(fp, "layers");
    for (int k = 0; k < N_SIZE_FIELDS; k++)
        fprintf(fp, ",%s", nf_result_name(size_fields[k]));
    fputc('\n', fp);
    for (int i = 0; i < j->n; i++) {
        fprintf(fp, "%lld", j->size[i].layers);
        for (int k = 0; k < N_SIZE_FIELDS; k++)
            fprintf(fp, ",%.17g", field(&j->size[i], size_fields[k]));
        fputc('\n', fp);
    }
}

/* alpha against 1/h0 (log scale, the sizes evenly spaced), the limit as a
 * dashed line in its shaded error band. */
static int write_plot(const converge_job *j, const char *path) {
    double x[MAX_SIZES], y[MAX_SIZES];
    nf_plot *p = NULL;
    int rc = nf_plot_create("alpha at doubling sizes", "1/h#d0#u [1/length]",
                            "#ga = #gG#d0#u/(M f#df#u L#df#u)", NF_PLOT_LOG,
                            NF_PLOT_LINEAR, &p);
    for (int i = 0; rc >= 0 && i < j->n; i++)
        x[i] = 1.0 / field(&j->size[i], NF_RESULT_H0),
        y[i] = field(&j->size[i], NF_RESULT_ALPHA);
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

static int write_files(const char *stage, void *ctx) {
    const converge_job *j = ctx;
    char path[NF_PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/converge.json", stage);
    FILE *fp = fopen(path, "w");
    if (!fp) return nf_error(NF_EIO, "cannot write %s", path);
    int rc = write_json(j, fp);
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
static int update_limit(converge_job *j) {
    double h0[MAX_SIZES], alpha[MAX_SIZES];
    for (int i = 0; i < j->n; i++)
        h0[i] = field(&j->size[i], NF_RESULT_H0),
        alpha[i] = field(&j->size[i], NF_RESULT_ALPHA);
    return nf_converge_limit_of(h0, alpha, j->n, j->tol,
                                j->have_layout ? j->layout_err : 0.0, &j->limit);
}

/* The sizes, doubling from --from, until converged with three sizes or past
 * --to; then the layout check. Returns 0 or an exit code. */
static int run_sizes(converge_job *j) {
    int code = EXIT_RESULT;
    for (long long layers = j->from; layers <= j->to && j->n < MAX_SIZES; layers *= 2) {
        size_run *z = &j->size[j->n];
        memset(z, 0, sizeof *z);
        z->layers = layers;
        if (snprintf(z->dir, sizeof z->dir, "%s/layers_%lld", j->dir, layers) >=
            (int)sizeof z->dir)
            return fail(nf_error(NF_EINVAL, "--out '%s': the path is too long", j->dir));
        if ((code = run_size(j, z, NULL)) != EXIT_RESULT) return code;
        j->n++;
        if (update_limit(j) < 0) { /* a run's alpha or h0 not finite: a bug */
            fail(NF_EINTERNAL);
            return EXIT_ERROR;
        }
        fprintf(stderr, "netfrac converge: %lld layers: alpha %.6f", layers,
                field(z, NF_RESULT_ALPHA));
        if (j->n > 1)
            fprintf(stderr, " (%+.2f %% over the doubling)",
                    100.0 * j->limit.last_change);
        const double t = field(z, NF_RESULT_WALL_TIME_S);
        fprintf(stderr, ", %.0f nodes, %.0f factorisations, %.3g s",
                field(z, NF_RESULT_NODES), field(z, NF_RESULT_FACTORIZATIONS), t);
        if (j->limit.converged && j->n >= 3) {
            fputc('\n', stderr);
            break;
        }
        /* the next doubling's time, if it costs what the last one did more */
        const double t_prev =
            j->n > 1 ? field(&j->size[j->n - 2], NF_RESULT_WALL_TIME_S) : NAN;
        if (2 * layers <= j->to && t_prev > 0 && t > 0)
            fprintf(stderr, "; next, %lld layers: about %.2g s", 2 * layers,
                    t * t / t_prev);
        fputc('\n', stderr);
    }
    if (j->layout_check && j->n > 0) {
        const size_run *big = &j->size[j->n - 1];
        j->layout.layers = big->layers;
        if (snprintf(j->layout.dir, sizeof j->layout.dir, "%s/layers_%lld_wide", j->dir,
                     big->layers) >= (int)sizeof j->layout.dir)
            return fail(nf_error(NF_EINVAL, "--out '%s': the path is too long", j->dir));
        code = run_size(j, &j->layout, big);
        if (code == EXIT_NO_ANSWER) { /* the sizes stand; the layout's error unknown */
            fprintf(stderr, "netfrac converge: the layout check gave no answer: "
                            "layout_err is null, not in the error bar\n");
            return EXIT_RESULT;
        }
        if (code != EXIT_RESULT) return code;
        j->have_layout = 1;
        j->layout_err =
            fabs(field(&j->layout, NF_RESULT_ALPHA) - field(big, NF_RESULT_ALPHA));
        if (update_limit(j) < 0) { /* a run's alpha or h0 not finite: a bug */
            fail(NF_EINTERNAL);
            return EXIT_ERROR;
        }
    }
    return EXIT_RESULT;
}

int cmd_converge(int argc, char **argv) {
    const char *dir = "converge", *tol_text = NULL;
    long long from = 40, to = 2560;
    int no_layout_check = 0, resume = 0, code = EXIT_RESULT;
    const cli_opt opts[] = {CLI_OPT_SET,
                            CLI_OPT_OUT(&dir),
                            CLI_OPT_INT("--from", &from, 8, 65536, NULL),
                            CLI_OPT_INT("--to", &to, 8, 65536, NULL),
                            CLI_OPT_TEXT("--tol", &tol_text, NULL),
                            CLI_OPT_FLAG("--no-layout-check", &no_layout_check),
                            CLI_OPT_FLAG("--resume", &resume),
                            CLI_OPT_END};
    const cli_spec spec = {"converge", usage_converge, opts, 1, CLI_CASE};
    cli_args a;
    nf_io_set out = {0};
    converge_job *j = calloc(1, sizeof *j);
    if (!j) return out_of_memory();
    if (!cli_parse(&spec, argc, argv, &a, &code)) goto done;
    j->dir = dir, j->from = from, j->to = to, j->tol = 0.005, j->a = &a;
    j->layout_check = !no_layout_check, j->resume = resume;
    if ((code = number_opt("converge", "--tol", tol_text, &j->tol))) goto done;
    if (to < 4 * from) {
        code = usage_error("converge",
                           "--to %lld is below 4 x --from %lld: converging takes three "
                           "sizes at least (--from, twice, four times)",
                           to, from);
        goto done;
    }
    if (strlen(dir) > NF_PATH_MAX - 32) {
        code = usage_error("converge", "--out '%.40s...': the path is too long", dir);
        goto done;
    }
    if (!(j->tol < 1.0)) {
        code = usage_error("converge", "--tol %g: expected a relative change below 1",
                           j->tol);
        goto done;
    }
    int rc = load_case(a.pos[0], &a, &j->base);
    if (rc >= 0 && nf_petsc_size() > 1)
        rc = nf_error(NF_EINVAL,
                      "converge runs in one process (%d MPI ranks): run it "
                      "without mpirun",
                      nf_petsc_size());
    /* the first size's case, validated before anything is written (converge
       sets network.coarse and network.layers) */
    nf_case first;
    if (rc >= 0) rc = size_case(j, from, NULL, &first);
    if (rc >= 0) rc = nf_io_set_claim(&out, dir, "converge");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if ((code = run_sizes(j)) != EXIT_RESULT) goto done;
    rc = nf_io_set_stage(&out);
    if (rc >= 0) rc = write_files(out.stage, j);
    if (rc >= 0) rc = nf_io_set_commit(&out, "converge.json");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    const nf_converge_limit *L = &j->limit;
    printf("netfrac %s: converge, %d sizes from %lld layers\n", NF_VERSION, j->n, from);
    for (int i = 0; i < j->n; i++)
        printf("  %6lld layers  alpha %.6f  h_c/h0 %.6f  %.0f nodes\n", j->size[i].layers,
               field(&j->size[i], NF_RESULT_ALPHA),
               field(&j->size[i], NF_RESULT_H_C_OVER_H0),
               field(&j->size[i], NF_RESULT_NODES));
    if (j->have_layout)
        printf("  layout twice as wide at %lld layers: alpha %.6f\n", j->layout.layers,
               field(&j->layout, NF_RESULT_ALPHA));
    printf("  alpha_limit        %.6f +- %.2g  (%s%s)\n", L->alpha_limit,
           L->alpha_limit_err, nf_converge_model_name(L->model),
           L->converged ? "" : "; NOT converged to --tol");
    printf("outputs: %s/converge.json, %s/converge.csv, %s/converge.png, "
           "%s/converge.svg\n",
           dir, dir, dir, dir);
    if (!L->converged)
        fprintf(stderr,
                "netfrac converge: not converged: the last two doublings changed alpha "
                "by %.2g %% and %.2g %%, --tol is %.2g %% for each: raise --to\n",
                100.0 * fabs(L->previous_change), 100.0 * fabs(L->last_change),
                100.0 * j->tol);
done:
    code = end_out(&out, code);
    cli_args_free(&a);
    for (int i = 0; i < MAX_SIZES; i++)
        cJSON_Delete(j->size[i].fields);
    cJSON_Delete(j->layout.fields);
    free(j);
    return code;
}
