/* decay_output.c - the files of `netfrac decay` (io.h): results.json,
 * case.ini, decay.csv and the figure decay.png/.svg, written as one set. */
#include "netfrac/io.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/atomic_file.h"
#include "netfrac/decay.h"
#include "netfrac/lattice.h"
#include "netfrac/plot.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

#define STRAND_POINTS 201 /* the strand's own curve in the figure */

/* ---- results -------------------------------------------------------------------- */

/* The results document; NULL on out of memory. */
static cJSON *results_json(const nf_case *c, const nf_strand *law,
                           const nf_puretest_result *pt, const nf_decay_result *r) {
    int oom = 0;
    nf_strand_info in;
    nf_strand_get_info(law, &in);
    const double fL = in.f_f * in.L_f;
    const int n_loop = nf_lattice_n_loop(c->lattice.kind);
    cJSON *root = nf_io_json_document("decay", c, &oom);
    if (!root) return NULL;
    nf_io_json_derived(root, law, &oom);

    nf_field_writer w = nf_fields_open(root, &nf_decay_block, &oom);
    const double U_total = r->U_strand + r->U_nonlocal;
#define F(id) NF_DECAY_RESULT_##id
    nf_fields_num(&w, F(U_STRAND), r->U_strand);
    nf_fields_num(&w, F(U_NONLOCAL), r->U_nonlocal);
    nf_fields_num(&w, F(U_TOTAL), U_total);
    nf_fields_int(&w, F(N_SPRINGS), r->n_springs);
    nf_fields_num(&w, F(EQUIVALENT_TOL_OVER_LF), NF_DECAY_EQUIVALENT_TOL);
    nf_fields_num(&w, F(DISTANCE_SPREAD_OVER_LF), r->D_spread / in.L_f);
    nf_fields_run(&w, F(GAMMA0_OVER_M), c, pt);
    nf_fields_num(&w, F(RELATIVE_DIFFERENCE),
                  (U_total - pt->gamma0_over_M) / pt->gamma0_over_M);
    nf_fields_num(&w, F(U_STRAND_OVER_FL), r->U_strand / fL);
    nf_fields_num(&w, F(U_NONLOCAL_OVER_FL), r->U_nonlocal / fL);
    nf_fields_num(&w, F(U_TOTAL_OVER_FL), U_total / fL);
    nf_fields_run(&w, F(ALPHA), c, pt);
    nf_fields_num(&w, F(END_DISTANCE_OVER_LF), r->end_distance / in.L_f);
    nf_fields_num(&w, F(RELAXATION_LENGTH_OVER_LF), r->relaxation_length / in.L_f);
    nf_fields_int(&w, F(N_LOOP), n_loop);
    nf_fields_int(&w, F(N_LOOP_MINUS_2), n_loop - 2);
    nf_fields_str(&w, F(END), nf_decay_end_name(r->end));
    nf_fields_int(&w, F(END_CODE), r->end);
    nf_fields_str(&w, F(MESSAGE), r->message);
    nf_fields_num(&w, F(SPRING_STIFFNESS), r->k_spring);
    nf_fields_num(&w, F(SPRING_STIFFNESS_OVER_STRAND), c->decay.stiffness);
    nf_fields_num(&w, F(STRAND_STIFFNESS), r->k_strand);
    nf_fields_num(&w, F(ENERGY_BALANCE_ERROR), r->balance_error);
    nf_fields_num(&w, F(ENERGY_BALANCE_TOL), NF_DECAY_BALANCE_TOL);
    nf_fields_bool(&w, F(ENERGY_BALANCE_OK), r->balance_error <= NF_DECAY_BALANCE_TOL);
    nf_fields_num(&w, F(NETWORK_ENERGY_DROP), r->U_net_drop);
    nf_fields_num(&w, F(U_INTACT), r->U_intact);
    nf_fields_num(&w, F(U_CUT), r->U_cut);
    nf_fields_num(&w, F(U_RELEASE_DIRECT), r->U_release_direct);
    nf_fields_num(&w, F(U_STRAND_AT_H_C), r->u_start);
    nf_fields_num(&w, F(L_START_OVER_LF), r->L_start / in.L_f);
    nf_fields_num(&w, F(F_START_OVER_FF), r->f_start / in.f_f);
    nf_fields_num(&w, F(DISTANCE_LAST_OVER_LF), r->D_last / in.L_f);
    nf_fields_num(&w, F(FORCE_LAST_OVER_FF), r->F_last / in.f_f);
    nf_fields_num(&w, F(STRETCH_MAX_OTHER), r->stretch_max_other);
    nf_fields_int(&w, F(STEPS), r->steps);
    nf_fields_int(&w, F(REJECTED_STEPS), r->rejected);
    nf_fields_int(&w, F(NEWTON_ITERATIONS), r->stats.newton_iterations);
    nf_fields_int(&w, F(FACTORIZATIONS), r->stats.factorizations);
    nf_fields_num(&w, F(DECAY_WALL_TIME_S), r->wall_time_s);
    const char *solver = nf_fields_take(&w, F(DECAY_SOLVER), NF_RESULT_OBJECT);
    if (solver && w.obj) nf_results_add_solver(w.obj, solver, &r->stats, 1, &oom);
    nf_fields_int(&w, F(CRITICAL_STRAND), r->strand);
    /* the pure-shear test of the same case */
    static const int puretest[] = {
        F(GAMMA0), F(M),       F(H_C_OVER_H0),         F(LAKE_THOMAS_RATIO),
        F(NODES),  F(STRANDS), F(PURETEST_WALL_TIME_S)};
    for (size_t j = 0; j < sizeof puretest / sizeof *puretest; j++)
        nf_fields_run(&w, puretest[j], c, pt);
#undef F
    nf_io_json_str(root, "reference_state", nf_case_reference_name(in.reference), &oom);
    if (oom) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

/* The figure: the strand's own f(L) from L0 to L_f (the local part) and the
 * decay F(D) from L_start on (the nonlocal part), each shaded, in units of
 * f_f and L_f; the legend carries both energies, their sum and gamma0/M (an
 * entry without data). Rendered to BASE.png and BASE.svg. */
static int write_figure(const char *base, const nf_case *c, const nf_strand *law,
                        const nf_puretest_result *pt, const nf_decay_result *r,
                        const nf_decay_curve *cv) {
    nf_strand_info in;
    nf_strand_get_info(law, &in);
    const double fL = in.f_f * in.L_f;
    const int n_loop = nf_lattice_n_loop(c->lattice.kind);
    const int64_t ns = STRAND_POINTS, n = cv->n;
    int64_t cap = ns > n ? ns : n;
    double *x = malloc((size_t)cap * sizeof *x), *y = malloc((size_t)cap * sizeof *y);
    double *z = calloc((size_t)cap, sizeof *z);
    nf_plot *p = NULL;
    char title[256], label[256], ends[64] = "";
    int rc = NF_OK;
    if (!x || !y || !z) {
        rc = nf_error(NF_ENOMEM, "out of memory drawing the decay figure");
        goto done;
    }
    if (in.law == NF_LAW_MFJC)
        snprintf(title, sizeof title, "Force decay: %s, K#d2#u/K#d1#u = %g, %lld layers",
                 nf_lattice_name(c->lattice.kind), in.K2 / in.K1,
                 (long long)c->lattice.layers);
    else
        snprintf(title, sizeof title, "Force decay: %s, %s strand, %lld layers",
                 nf_lattice_name(c->lattice.kind), nf_case_law_name(in.law),
                 (long long)c->lattice.layers);
    if ((rc = nf_plot_create(
             title, "strand length, then distance between the broken ends / L#df#u",
             "force / f#df#u", NF_PLOT_LINEAR, NF_PLOT_LINEAR, &p)) < 0)
        goto done;
    /* the local part */
    for (int64_t k = 0; k < ns; k++) {
        double L = in.L0 + (in.L_f - in.L0) * (double)k / (double)(ns - 1), f;
        nf_strand_eval(law, L, &f, NULL, NULL);
        x[k] = L / in.L_f, y[k] = f / in.f_f;
    }
    snprintf(label, sizeof label, "local, the strand: U#dstrand#u = %.4g f#df#u L#df#u",
             r->U_strand / fL);
    if ((rc = nf_plot_area(p, x, z, y, ns, label, 0)) < 0) goto done;
    if ((rc = nf_plot_series(p, x, y, ns, NULL, 0, NF_PLOT_SOLID)) < 0) goto done;
    /* the nonlocal part */
    for (int64_t k = 0; k < n; k++)
        x[k] = cv->D[k] / in.L_f, y[k] = cv->F[k] / in.f_f;
    if (isfinite(r->end_distance))
        snprintf(ends, sizeof ends, ", ends at %.3g L#df#u", r->end_distance / in.L_f);
    if (r->n_springs > 1) /* energies per strand of the equivalent strands cut */
        snprintf(label, sizeof label,
                 "nonlocal, %lld strands: U#dnonlocal#u = %.4g f#df#u L#df#u each%s",
                 (long long)r->n_springs, r->U_nonlocal / fL, ends);
    else
        snprintf(label, sizeof label,
                 "nonlocal, the decay: U#dnonlocal#u = %.4g f#df#u L#df#u%s",
                 r->U_nonlocal / fL, ends);
    if ((rc = nf_plot_area(p, x, z, y, n, label, 1)) < 0) goto done;
    if ((rc = nf_plot_series(p, x, y, n, NULL, 1, NF_PLOT_SOLID)) < 0) goto done;
    /* the sum against gamma0/M: a legend entry only */
    double nan2[2] = {NAN, NAN};
    snprintf(label, sizeof label,
             "sum %.4g f#df#u L#df#u;  pure shear #gG#d0#u/M = %.4g f#df#u L#df#u",
             (r->U_strand + r->U_nonlocal) / fL, pt->gamma0_over_M / fL);
    if ((rc = nf_plot_series(p, nan2, nan2, 1, label, 6, NF_PLOT_MARKERS)) < 0) goto done;
    /* the paper's end point */
    double vx[2] = {n_loop - 1.0, n_loop - 1.0}, vy[2] = {0.0, 1.0};
    snprintf(label, sizeof label, "(n#dloop#u - 1) L#df#u, n#dloop#u = %d", n_loop);
    if ((rc = nf_plot_series(p, vx, vy, 2, label, 6, NF_PLOT_DASHED)) < 0) goto done;
    double xmax = fmax(x[n - 1], n_loop - 1.0);
    nf_plot_xrange(p, 0.0, 1.05 * xmax);
    nf_plot_yrange(p, 0.0,
                   1.5 * fmax(1.0, r->f_start / in.f_f)); /* room for the legend */
    rc = nf_plot_write(p, base);
done:
    nf_plot_destroy(&p);
    free(x), free(y), free(z);
    return rc;
}

enum { W_CSV, W_CASE, W_PNG, W_SVG, W_RESULTS, W_COUNT };

static int write_files(const char *dir, const nf_case *c, const nf_strand *law,
                       const nf_puretest_result *pt, const nf_decay_result *r,
                       const nf_decay_curve *cv) {
    nf_atomic_file *f = calloc(W_COUNT, sizeof *f);
    char base[NF_PATH_MAX] = "";
    char *text = NULL;
    cJSON *root = NULL;
    FILE *fp = NULL;
    int rc;
    if (!f) return nf_error(NF_ENOMEM, "writing the decay results: out of memory");
    if (!cv || cv->n < 2) {
        rc = nf_error(NF_EINVAL, "writing the decay results: no decay curve");
        goto done;
    }
    if ((rc = nf_io_mkdir_p(dir)) < 0) goto done;
    root = results_json(c, law, pt, r);
    text = root ? cJSON_Print(root) : NULL;
    if (!text) {
        rc = nf_error(NF_ENOMEM, "writing results.json: out of memory");
        goto done;
    }
    /* decay.csv */
    if ((rc = nf_atomic_open(dir, "decay.csv", &f[W_CSV], &fp)) < 0) goto done;
    fprintf(fp, "distance,force,U_network,U_with_spring,rest,stretch_max_other,work,"
                "distance_spread\n");
    for (int64_t k = 0; k < cv->n; k++)
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", cv->D[k],
                cv->F[k], cv->U_net[k], cv->U_all[k], cv->rest[k], cv->stretch_max[k],
                cv->work[k], cv->spread[k]);
    rc = nf_atomic_close(&f[W_CSV], fp);
    if (rc < 0) goto done;
    /* case.ini */
    if ((rc = nf_atomic_open(dir, "case.ini", &f[W_CASE], &fp)) < 0) goto done;
    rc = nf_case_write_ini(c, fp);
    int rc2 = nf_atomic_close(&f[W_CASE], fp);
    if (rc >= 0) rc = rc2;
    if (rc < 0) goto done;
    /* the figure: rendered (by plot.c, itself atomically) under a reserved
       temporary base name, renamed with the others */
    if (snprintf(base, sizeof base, "%s/.decay.XXXXXX", dir) >= (int)sizeof base) {
        rc = nf_error(NF_EIO, "output path '%s/decay.png' too long", dir);
        goto done;
    }
    int fd = mkstemp(base);
    if (fd < 0) {
        rc = nf_error(NF_EIO, "cannot create a temporary in '%s': %s", dir,
                      strerror(errno));
        base[0] = '\0';
        goto done;
    }
    close(fd);
    static const char *const ext[2] = {"png", "svg"};
    for (int e = 0; e < 2; e++) {
        nf_atomic_file *t = &f[W_PNG + e];
        snprintf(t->tmp, sizeof t->tmp, "%s.%s", base, ext[e]);
        snprintf(t->final, sizeof t->final, "%s/decay.%s", dir, ext[e]);
    }
    if ((rc = write_figure(base, c, law, pt, r, cv)) < 0) goto done;
    /* results.json */
    if ((rc = nf_atomic_open(dir, "results.json", &f[W_RESULTS], &fp)) < 0) goto done;
    fputs(text, fp);
    fputc('\n', fp);
    if ((rc = nf_atomic_close(&f[W_RESULTS], fp)) < 0) goto done;
    for (int i = 0; i < W_COUNT; i++) /* results.json last */
        if ((rc = nf_atomic_commit(&f[i])) < 0) goto done;
done:
    if (rc < 0)
        for (int i = 0; i < W_COUNT; i++)
            nf_atomic_discard(&f[i]);
    if (base[0]) unlink(base);
    free(f);
    cJSON_free(text);
    cJSON_Delete(root);
    return rc;
}

typedef struct decay_files {
    const nf_case *c;
    const nf_strand *law;
    const nf_puretest_result *pt;
    const nf_decay_result *r;
    const nf_decay_curve *cv;
} decay_files;

static int write_set(const char *stage, void *ctx) {
    const decay_files *x = ctx;
    return write_files(stage, x->c, x->law, x->pt, x->r, x->cv);
}

/* The files as one output set of command decay (io.h). */
int nf_decay_write(const char *dir, const nf_case *c, const nf_strand *law,
                   const nf_puretest_result *pt, const nf_decay_result *r,
                   const nf_decay_curve *cv) {
    if (!cv || cv->n < 2)
        return nf_error(NF_EINVAL, "writing the decay results: no decay curve");
    decay_files x = {c, law, pt, r, cv};
    return nf_io_write_set(dir, "decay", "results.json", write_set, &x);
}
