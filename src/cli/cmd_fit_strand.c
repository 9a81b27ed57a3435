/* cmd_fit_strand.c - netfrac fit-strand: the m-FJC law fitted to a measured
 * single-strand force-length curve (strandfit.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "netfrac/atomic_file.h"
#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/measured.h"
#include "netfrac/plot.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/strandfit.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"
#include "lab.h"

static const char usage_fit_strand[] =
    "usage: netfrac fit-strand CASE.ini [--set section.key=value ...] [--fit-L0]\n"
    "                          [--out DIR]\n"
    "\n"
    "Fits the m-FJC law (K1, K2, Lx; with --fit-L0 also L0) to a measured\n"
    "single-strand force-length curve by least squares on the force (GSL's\n"
    "Levenberg-Marquardt, several starts). The curve is the case's strand table:\n"
    "strand.law = table, strand.table = CSV of length,force, its units declared by\n"
    "strand.table_length_unit and strand.table_force_unit (factors to the case's\n"
    "units), checked as for a run (monotone, 4+ rows covering L0..L_f). The rows\n"
    "between L0 and L_f are fitted; f_f (default: the last tabulated force) is kept.\n"
    "Writes DIR/fit.json (inputs, parameters with standard errors, residuals),\n"
    "DIR/fit.csv (L, measured f, fitted f, residual / max f), DIR/fit.png/.svg and\n"
    "DIR/case.ini: the case with the fitted m-FJC strand, for run and predict.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --fit-L0                  fit L0 too (stress-free reference only)\n"
    "  --out DIR                 output directory (default: out; created)\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 fitted, 1 error, 2 invalid input, 3 the fit did not converge.\n";

/* fit.json: the case, the table's rows and strand, the fitted parameters
 * with their standard errors and the fit's quality, derived quantities; NULL
 * on out of memory. */
static cJSON *fit_strand_json(const nf_case *c, const nf_strand *table,
                              const nf_strand *fitted, const nf_measured *m, int64_t n,
                              const nf_strandfit_result *r, int fit_L0) {
    nf_strand_info ti, fi;
    nf_strand_get_info(table, &ti);
    nf_strand_get_info(fitted, &fi);
    int oom = 0;
    cJSON *root = nf_io_json_document("fit-strand", c, &oom);
    if (!root) return NULL;
    cJSON *in = cJSON_AddObjectToObject(root, "input");
    nf_io_json_str(in, "table", c->table_path, &oom);
    nf_io_json_num(in, "table_length_unit", c->strand.table_length_unit, &oom);
    nf_io_json_num(in, "table_force_unit", c->strand.table_force_unit, &oom);
    nf_io_json_int(in, "rows", m->n, &oom);
    nf_io_json_int(in, "rows_fitted", n, &oom);
    nf_io_json_num(in, "L0", ti.L0, &oom);
    nf_io_json_num(in, "L_f", ti.L_f, &oom);
    nf_io_json_num(in, "f_f", ti.f_f, &oom);
    nf_io_json_num(in, "U_strand", ti.U_strand, &oom);
    nf_io_json_str(in, "fit_L0", fit_L0 ? "true" : "false", &oom);
    cJSON *f = cJSON_AddObjectToObject(root, "fit");
    nf_io_json_str(f, "law", "mfjc", &oom);
    nf_io_json_str(f, "residual", "(f_fit(L_i) - f_i) / max f", &oom);
    nf_io_json_num(f, "K1", r->K1, &oom);
    nf_io_json_num(f, "K1_sd", r->K1_sd, &oom);
    nf_io_json_num(f, "K2", r->K2, &oom);
    nf_io_json_num(f, "K2_sd", r->K2_sd, &oom);
    nf_io_json_num(f, "Lx", r->Lx, &oom);
    nf_io_json_num(f, "Lx_sd", r->Lx_sd, &oom);
    nf_io_json_num(f, "L0", r->L0, &oom);
    nf_io_json_num(f, "L0_sd", r->L0_sd, &oom);
    nf_io_json_num(f, "K2_over_K1", r->K2 / r->K1, &oom);
    nf_io_json_num(f, "rms_rel", r->rms_rel, &oom);
    nf_io_json_num(f, "max_rel", r->max_rel, &oom);
    nf_io_json_num(f, "r2", r->r2, &oom);
    nf_io_json_int(f, "iterations", r->lsq.iterations, &oom);
    nf_io_json_int(f, "starts", r->starts, &oom);
    nf_io_json_str(f, "converged", r->lsq.reason > 0 ? "true" : "false", &oom);
    nf_io_json_num(f, "U_strand_fit_over_table", fi.U_strand / ti.U_strand, &oom);
    nf_io_json_num(f, "L_f_fit", fi.L_f, &oom);
    nf_io_json_derived(root, fitted, &oom);
    if (oom) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

/* fit-strand's files in dir: fit.json, fit.csv, fit.png/.svg, case.ini. */
static int fit_strand_files(const char *dir, const nf_case *c, const nf_case *fc,
                            const nf_strand *table, const nf_strand *fitted,
                            const nf_measured *m, int64_t i0, int64_t n,
                            const nf_strandfit_result *r, int fit_L0) {
    outset o = {0};
    nf_strand_info fi;
    nf_strand_get_info(fitted, &fi);
    int rc;
    cJSON *root = fit_strand_json(c, table, fitted, m, n, r, fit_L0);
    rc = !root ? nf_error(NF_ENOMEM, "writing fit.json: out of memory") : NF_OK;
    FILE *fp = NULL;
    if (rc == NF_OK) rc = out_begin(&o, dir, "fit-strand");
    if (rc == NF_OK) rc = out_json(&o, "fit.json", root);
    if (rc == NF_OK) rc = out_open(&o, "fit.csv", &fp);
    if (rc == NF_OK) {
        fprintf(fp, "L,f_measured,f_fit,residual_rel\n");
        double fmax = m->y[i0 + n - 1];
        for (int64_t i = i0; i < i0 + n; i++) {
            double ff = nf_strandfit_force(r, fi.reference, m->x[i]);
            fprintf(fp, "%.17g,%.17g,%.17g,%.6e\n", m->x[i], m->y[i], ff,
                    (ff - m->y[i]) / fmax);
        }
        rc = nf_atomic_close(&o.t[o.n - 1], fp);
    }
    if (rc == NF_OK) rc = write_case_ini(&o, fc);
    nf_plot *p = NULL;
    if (rc == NF_OK)
        rc = nf_plot_create("fit-strand: m-FJC fitted to the measured strand",
                            "strand length L", "force f", NF_PLOT_LINEAR, NF_PLOT_LINEAR,
                            &p);
    if (rc == NF_OK)
        rc = nf_plot_series(p, m->x + i0, m->y + i0, n, "measured", 0, NF_PLOT_MARKERS);
    if (rc == NF_OK) {
        double xs[CURVE_ROWS], ys[CURVE_ROWS];
        double a = fmin(m->x[i0], r->L0), b = m->x[i0 + n - 1];
        for (int k = 0; k < CURVE_ROWS; k++) {
            xs[k] = a + (b - a) * k / (CURVE_ROWS - 1.0);
            ys[k] = fmax(0.0, nf_strandfit_force(r, fi.reference, xs[k]));
        }
        rc = nf_plot_series(p, xs, ys, CURVE_ROWS, "m-FJC fit", 1, NF_PLOT_SOLID);
    }
    if (rc == NF_OK) {
        char note[256];
        snprintf(note, sizeof note, "K1 = %.4g, K2 = %.4g, Lx = %.4g, L0 = %.4g", r->K1,
                 r->K2, r->Lx, r->L0);
        rc = nf_plot_note(p, 0.04, 0.70, note);
        snprintf(note, sizeof note, "K2/K1 = %.4g, rms residual %.2g max f",
                 r->K2 / r->K1, r->rms_rel);
        if (rc == NF_OK) rc = nf_plot_note(p, 0.04, 0.63, note);
    }
    if (rc == NF_OK) {
        snprintf(o.plot, sizeof o.plot, "%s/fit", o.dir);
        rc = nf_plot_write(p, o.plot);
    }
    nf_plot_destroy(&p);
    if (rc == NF_OK) rc = out_commit(&o, "fit.json");
    if (rc < 0) out_discard(&o);
    cJSON_Delete(root);
    return rc;
}

int cmd_fit_strand(int argc, char **argv) {
    int fit_L0 = 0;
    const char *dir = "out";
    const cli_opt opts[] = {CLI_OPT_SET, CLI_OPT_TEXT("--out", &dir, NULL),
                            CLI_OPT_FLAG("--fit-L0", &fit_L0), CLI_OPT_END};
    const cli_spec spec = {"fit-strand", usage_fit_strand, opts, 1, CLI_STRICT};
    cli_args a;
    nf_case c, fc;
    nf_strand *table = NULL, *fitted = NULL;
    nf_measured m = {0};
    nf_io_set out = {0}; /* --out, refused or owned before the fit */
    int code = EXIT_RESULT, rc;
    if (!cli_parse(&spec, argc, argv, &a, &code)) goto done;
    if (!a.n_pos) {
        code = usage_error("fit-strand", "missing the case file CASE.ini (strand.law = "
                                         "table with the measured curve)");
        goto done;
    }
    if ((rc = lab_load_case(a.pos[0], &a, &c)) < 0) goto failed;
    if (c.strand.law != NF_LAW_TABLE) {
        nf_error(NF_EINVAL,
                 "strand.law = %s: fit-strand fits a measured curve; give strand.law = "
                 "table and strand.table = the CSV of length,force",
                 nf_case_law_name(c.strand.law));
        rc = NF_EINVAL;
        goto failed;
    }
    if ((rc = make_strand(&c, &table)) < 0) goto failed;
    if ((rc = nf_io_set_claim(&out, dir, "fit-strand")) < 0) goto failed;
    nf_strand_info ti;
    nf_strand_get_info(table, &ti);
    rc = nf_measured_read(c.table_path, "strand.table", "length,force",
                          c.strand.table_length_unit, c.strand.table_force_unit, 4, &m);
    if (rc < 0) goto failed;
    int64_t i0 = 0, n = 0; /* the rows between L0 and L_f */
    while (i0 < m.n && m.x[i0] < ti.L0 * (1 - 1e-12))
        i0++;
    while (i0 + n < m.n && m.x[i0 + n] <= ti.L_f * (1 + 1e-12))
        n++;
    nf_strandfit_result r;
    if ((rc = nf_strandfit_mfjc(m.x + i0, m.y + i0, n, ti.reference, ti.L0, fit_L0, &r)) <
        0)
        goto failed;
    if (r.lsq.reason < 0) {
        code = no_convergence("fit-strand", &r.lsq);
        goto done;
    }
    if ((rc = fitted_case(&c, r.K1, r.K2, r.Lx, r.L0, ti.f_f, &fc)) < 0) goto failed;
    if ((rc = make_strand(&fc, &fitted)) < 0) goto failed;
    rc = fit_strand_files(dir, &c, &fc, table, fitted, &m, i0, n, &r, fit_L0);
    if (rc < 0) goto failed;
    nf_strand_info fi;
    nf_strand_get_info(fitted, &fi);
    printf("netfrac %s fit-strand: %s (%lld rows, %lld between L0 and L_f)\n", NF_VERSION,
           c.table_path, (long long)m.n, (long long)n);
    printf("  K1        %.6g +- %.2g  [force]\n", r.K1, r.K1_sd);
    printf("  K2        %.6g +- %.2g  [force]\n", r.K2, r.K2_sd);
    printf("  Lx        %.6g +- %.2g  [length]\n", r.Lx, r.Lx_sd);
    printf("  L0        %.6g%s  [length]\n", r.L0, fit_L0 ? " (fitted)" : " (fixed)");
    printf("  K2/K1     %.6g\n", r.K2 / r.K1);
    printf("  residual  rms %.3g, max %.3g (of the largest force); R^2 = %.8f\n",
           r.rms_rel, r.max_rel, r.r2);
    printf("  f_f, L_f  %.6g [force], %.6g [length] (table L_f %.6g)\n", fi.f_f, fi.L_f,
           ti.L_f);
    printf("  U_strand  %.6g fitted, %.6g table  [force*length]\n", fi.U_strand,
           ti.U_strand);
    printf("  %lld iterations from the best of %d starts\n", (long long)r.lsq.iterations,
           r.starts);
    printf("outputs: %s/fit.json, %s/fit.csv, %s/fit.{png,svg}, %s/case.ini\n", dir, dir,
           dir, dir);
    goto done;
failed:
    code = fail(rc);
done:
    code = end_out(&out, code);
    nf_measured_free(&m);
    nf_strand_destroy(&table);
    nf_strand_destroy(&fitted);
    cli_args_free(&a);
    return code;
}
