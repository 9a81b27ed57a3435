/* cmd_fit.c - netfrac fit: alpha of gamma0/M = alpha f_f L_f per lattice,
 * from a sweep's results. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/figures.h"
#include "netfrac/fit.h"
#include "netfrac/io.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/sweep.h"

#include "args.h"
#include "commands.h"

static const char usage_fit[] =
    "usage: netfrac fit RESULTS [--json] [--plots DIR]\n"
    "\n"
    "Fits gamma0/M = alpha f_f L_f per lattice to a results table of `netfrac\n"
    "sweep` (results.jsonl or results.csv; a results.json of `netfrac run` also\n"
    "works), using the cases whose outcome is a rupture: alpha from the mean of\n"
    "ln(gamma0/M / (f_f L_f)) (least squares in log space, slope 1), alpha_ls by\n"
    "least squares through the origin, the free log-log slope as a check, the\n"
    "spread (standard deviation of gamma0/(M f_f L_f)), R^2, the largest\n"
    "relative deviation, and the Lake-Thomas ratio gamma0/(M U_strand); then\n"
    "alpha = c (n_loop - 2) over the 2D lattices, and every case.\n"
    "\n"
    "  --json        print a JSON object keyed by lattice instead (alpha, r2, n,\n"
    "                max_rel_dev, ..., the loop fit and the cases of each)\n"
    "  --plots DIR   also draw DIR/collapse.{png,svg} and DIR/alpha_loop.{png,svg}\n"
    "  -h, --help    this help\n"
    "\n"
    "Exit codes: 0 fitted, 1 error, 2 usage or unreadable table, 3 no usable case.\n";

/* fit --json: per lattice its fit, the loop fit and its cases (a case's
 * fields are named as the sweep's columns, results.h); NULL on out of memory. */
static cJSON *fit_json(const nf_fit_data *d, const nf_fit_lattice *lat, int n_lat,
                       const nf_fit_loop *loop) {
    int oom = 0;
    cJSON *root = cJSON_CreateObject();
    for (int j = 0; root && j < n_lat; j++) {
        const nf_fit_lattice *L = &lat[j];
        const nf_fit_result *f = &L->fit;
        nf_field_writer w = nf_fields_begin(cJSON_AddObjectToObject(root, L->lattice),
                                            &nf_fit_block, &oom);
#define F(id) NF_FIT_##id
        nf_fields_num(&w, F(ALPHA), f->alpha);
        nf_fields_num(&w, F(R2), f->r2);
        nf_fields_int(&w, F(N), f->n);
        nf_fields_num(&w, F(MAX_REL_DEV), f->max_rel_dev);
        nf_fields_num(&w, F(ALPHA_LS), f->alpha_ls);
        nf_fields_num(&w, F(R2_LS), f->r2_ls);
        nf_fields_num(&w, F(SLOPE_LOG), f->slope_log);
        nf_fields_num(&w, F(R2_SLOPE), f->r2_slope);
        nf_fields_num(&w, F(RATIO_MEAN), f->ratio_mean);
        nf_fields_num(&w, F(RATIO_SD), f->ratio_sd);
        nf_fields_int(&w, F(N_LOOP), L->n_loop);
        nf_fields_num(&w, F(ALPHA_OVER_N_LOOP_MINUS_2),
                      L->n_loop > 2 ? f->alpha / (L->n_loop - 2.0) : NAN);
        nf_fields_num(&w, F(LOOP_FIT_C), loop->c);
        nf_fields_num(&w, F(LOOP_FIT_R2), loop->r2);
        nf_fields_num(&w, F(LAKE_THOMAS_RATIO_MIN), L->lt_min);
        nf_fields_num(&w, F(LAKE_THOMAS_RATIO_MEAN), L->lt_mean);
        nf_fields_num(&w, F(LAKE_THOMAS_RATIO_MAX), L->lt_max);
        nf_fields_num(&w, F(K2_OVER_K1_MIN), L->K2_over_K1_min);
        nf_fields_num(&w, F(K2_OVER_K1_MAX), L->K2_over_K1_max);
        const char *name = nf_fields_take(&w, F(CASES), NF_RESULT_ARRAY);
        cJSON *cases = name && w.obj ? cJSON_AddArrayToObject(w.obj, name) : NULL;
        if (!cases) oom = 1;
#undef F
        for (int64_t i = 0; cases && i < d->n; i++) {
            const nf_fit_point *p = &d->p[i];
            if (strcmp(p->lattice, L->lattice)) continue;
            cJSON *c = cJSON_CreateObject();
            if (!c || !cJSON_AddItemToArray(cases, c)) {
                cJSON_Delete(c);
                oom = 1;
                break;
            }
            nf_field_writer wc = nf_fields_begin(c, &nf_fit_case_block, &oom);
#define F(id) NF_FIT_CASE_##id
            nf_fields_str(&wc, F(ID), p->id);
            nf_fields_num(&wc, F(F_F), p->f_f);
            nf_fields_num(&wc, F(L_F), p->L_f);
            nf_fields_num(&wc, F(K2_OVER_K1), p->K2_over_K1);
            nf_fields_num(&wc, F(GAMMA0_OVER_M), p->gamma0_over_M);
            nf_fields_num(&wc, F(ALPHA), p->gamma0_over_M / (p->f_f * p->L_f));
            nf_fields_num(&wc, F(LAKE_THOMAS_RATIO), p->lake_thomas_ratio);
#undef F
        }
    }
    if (oom) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

/* fit's tables on stdout: per lattice, the loop fit, per case. */
static void print_fit(const char *path, const nf_fit_data *d, const nf_fit_lattice *lat,
                      int n_lat, const nf_fit_loop *loop) {
    printf("netfrac fit: %s: %lld cases used", path, (long long)d->n);
    if (d->excluded)
        printf(", %lld without a rupture result left out", (long long)d->excluded);
    printf("\n\ngamma0/M = alpha f_f L_f per lattice (alpha: least squares in log "
           "space, "
           "slope 1)\n");
    printf("%-11s %6s %5s %10s %10s %10s %9s %8s %11s  %s\n", "lattice", "n_loop", "n",
           "alpha", "spread_sd", "alpha_ls", "R^2", "slope", "max_rel_dev",
           "Lake-Thomas ratio min/mean/max");
    for (int j = 0; j < n_lat; j++) {
        const nf_fit_lattice *L = &lat[j];
        const nf_fit_result *f = &L->fit;
        printf("%-11s %6d %5lld %10.5g %10.3g %10.5g %9.6f %8.5f %11.3g  %.4g / %.4g / "
               "%.4g\n",
               L->lattice, L->n_loop, (long long)f->n, f->alpha, f->ratio_sd, f->alpha_ls,
               f->r2, f->slope_log, f->max_rel_dev, L->lt_min, L->lt_mean, L->lt_max);
    }
    if (loop->n > 0) {
        printf("\nalpha = c (n_loop - 2) through the origin over %lld 2D lattices: c = "
               "%.5g, R^2 = %.5f\n",
               (long long)loop->n, loop->c, loop->r2);
        for (int j = 0; j < n_lat; j++)
            if (lat[j].n_loop > 2)
                printf("  %-11s alpha/(n_loop - 2) = %.5g\n", lat[j].lattice,
                       lat[j].fit.alpha / (lat[j].n_loop - 2.0));
    }
    printf("\nper case:\n%-16s %-11s %11s %11s %9s %12s %10s %10s\n", "id", "lattice",
           "f_f", "L_f", "K2/K1", "gamma0/M", "alpha", "LT_ratio");
    for (int64_t i = 0; i < d->n; i++) {
        const nf_fit_point *p = &d->p[i];
        printf("%-16s %-11s %11.4g %11.4g %9.4g %12.6g %10.6g %10.5g\n", p->id,
               p->lattice, p->f_f, p->L_f, p->K2_over_K1, p->gamma0_over_M,
               p->gamma0_over_M / (p->f_f * p->L_f), p->lake_thomas_ratio);
    }
}

/* fit --plots: the figures, one output set in dir. */
static int fit_plots(const char *dir, const nf_fit_data *d, const nf_fit_lattice *lat,
                     int n_lat, const nf_fit_loop *loop) {
    char fig[NF_PATH_MAX];
    nf_io_set ps;
    int rc = nf_io_set_claim(&ps, dir, "fit");
    if (rc >= 0) rc = nf_io_set_stage(&ps);
    if (rc >= 0 && snprintf(fig, sizeof fig, "%s/collapse", ps.stage) < (int)sizeof fig)
        rc = nf_figure_collapse(d, lat, n_lat, fig);
    if (rc >= 0 && snprintf(fig, sizeof fig, "%s/alpha_loop", ps.stage) < (int)sizeof fig)
        rc = nf_figure_alpha_loop(lat, n_lat, loop, fig);
    if (rc >= 0) rc = nf_io_set_commit(&ps, NULL);
    if (ps.dir[0]) {
        int rc2 = nf_io_set_end(&ps, rc >= 0);
        if (rc >= 0) rc = rc2;
    }
    return rc;
}

int cmd_fit(int argc, char **argv) {
    const char *plots = NULL;
    int json = 0, code = EXIT_RESULT;
    const cli_opt opts[] = {CLI_OPT_FLAG("--json", &json),
                            CLI_OPT_TEXT("--plots", &plots, "--plots needs a directory"),
                            CLI_OPT_END};
    const cli_spec spec = {"fit", usage_fit, opts, 1, CLI_HELP_AT_ONCE};
    cli_args a;
    nf_fit_data d = {0};
    nf_fit_lattice *lat = NULL;
    int n_lat = 0;
    nf_fit_loop loop;
    if (!cli_parse(&spec, argc, argv, &a, &code)) goto done;
    const char *path = a.pos[0];
    if (!path) {
        code = usage_error("fit", "missing the results table RESULTS");
        goto done;
    }
    int rc = nf_fit_read(path, &d);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if (d.n == 0) {
        fprintf(stderr,
                "netfrac: fit: '%s' has no usable case (%lld records without a rupture "
                "result, %lld unreadable lines)\n",
                path, (long long)d.excluded, (long long)d.bad_lines);
        code = EXIT_NO_ANSWER;
        goto done;
    }
    rc = nf_fit_by_lattice(&d, &lat, &n_lat, &loop);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if (json) {
        cJSON *root = fit_json(&d, lat, n_lat, &loop);
        char *text = root ? cJSON_Print(root) : NULL;
        if (!text) {
            cJSON_Delete(root);
            code = out_of_memory();
            goto done;
        }
        printf("%s\n", text);
        cJSON_free(text);
        cJSON_Delete(root);
    } else {
        print_fit(path, &d, lat, n_lat, &loop);
    }
    if (plots) {
        if ((rc = fit_plots(plots, &d, lat, n_lat, &loop)) < 0) {
            code = fail(rc);
            goto done;
        }
        fprintf(json ? stderr : stdout,
                "figures: %s/collapse.{png,svg}, %s/alpha_loop.{png,svg}\n", plots,
                plots);
    }
    code = EXIT_RESULT;
done:
    free(lat);
    nf_fit_data_free(&d);
    cli_args_free(&a);
    return code;
}
