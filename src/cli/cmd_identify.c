/* cmd_identify.c - netfrac identify: the inverse method, the m-FJC strand
 * law from a measured un-notched pure-shear curve (identify.h). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/atomic_file.h"
#include "netfrac/config.h"
#include "netfrac/identify.h"
#include "netfrac/io.h"
#include "netfrac/lattice.h"
#include "netfrac/measured.h"
#include "netfrac/plot.h"
#include "netfrac/puretest.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"
#include "lab.h"

#define CHECK_DH_MAX 0.02 /* load step / h0 of identify --check-sample */

static const char usage_identify[] =
    "usage: netfrac identify CASE.ini CURVE.csv [--set section.key=value ...]\n"
    "                        [--h0 H0] [--w0 W0] [--length-unit X] [--force-unit Y]\n"
    "                        [--model cell|sample] [--check-sample] [--out DIR]\n"
    "\n"
    "The inverse method: finds the m-FJC strand law (K1, K2, Lx) whose simulated\n"
    "un-notched pure-shear response matches a measured one, by least squares on\n"
    "the nominal stress s = F/w0 (GSL's Levenberg-Marquardt, several starts). The\n"
    "simulated response is the periodic unit cell of the lattice (the large-sample\n"
    "limit of the un-notched sample; microseconds per curve). CASE.ini gives the\n"
    "lattice ([network] lattice, angle), the spacing strand.L0 and the strand's\n"
    "rupture force strand.f_f (both required: f_f does not show in the curve but\n"
    "predict and run need it), and the reference state.\n"
    "CURVE.csv: rows h,force of the un-notched sample (header and '#' comments\n"
    "allowed; both increasing; a regular file of at most 64 MiB).\n"
    "\n"
    "  --h0 H0             sample height at rest (default: the first h of the curve)\n"
    "  --w0 W0             sample width (default 1: the force column is already\n"
    "                      per unit width, as s in unnotched.csv of netfrac run)\n"
    "  --length-unit X     factor: curve length unit -> case length unit (default 1)\n"
    "  --force-unit Y      factor: curve force unit -> case force unit (default 1)\n"
    "  --model M           cell (default): fit on the unit cell; sample: then refine\n"
    "                      on the finite un-notched sample of network.layers (the\n"
    "                      measured sample's size; removes the cell's finite-size\n"
    "                      bias of ~0.5/layers; one sample loading per evaluation)\n"
    "  --check-sample      also load the finite un-notched sample of the case\n"
    "                      (network.layers) with the identified law and compare\n"
    "                      (load steps of at most 0.02 h0)\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --out DIR           output directory (default: out; created)\n"
    "  -h, --help          this help\n"
    "\n"
    "Writes DIR/identify.json (inputs, law with standard errors, fit quality),\n"
    "DIR/identify.csv (h, lambda, s measured, s of the cell [, of the sample]),\n"
    "DIR/identify.png/.svg (measured vs simulated) and DIR/case.ini (the case with\n"
    "the identified strand, for predict and run).\n"
    "Exit codes: 0 identified, 1 error, 2 invalid input, 3 no convergence.\n";

/* s of curve c (columns h, s) at h by linear interpolation; NAN outside. */
static double curve_at(const nf_curve *c, double h) {
    for (int64_t i = 0; i + 1 < c->n; i++)
        if (h >= c->h[i] && h <= c->h[i + 1]) {
            double t = (h - c->h[i]) / (c->h[i + 1] - c->h[i]);
            return (1 - t) * c->s[i] + t * c->s[i + 1];
        }
    return NAN;
}

/* What identify reads, finds and writes. */
typedef struct identify_job {
    const char *case_path, *curve_path;
    double h0, w0, lu, fu; /* --h0 (NAN: the curve's first h), --w0, the units */
    int on_sample, check;  /* --model sample, --check-sample */
    nf_case c, fc;         /* the case; the case with the identified strand */
    nf_measured m;         /* the curve: h, force */
    /* per row of the curve: h/h0, s = F/w0, s of the unit cell and of the
       sample with the identified law */
    double *lambda, *s, *s_cell, *s_samp;
    nf_identify_result r, rcell; /* the law; the law on the unit cell */
    nf_strand *law;              /* the identified law */
    /* --check-sample: the sample's curve, its outcome and its distances */
    nf_curve sample;
    int samp_outcome;
    char samp_msg[512];
    double samp_rms, samp_max, samp_vs_cell;
} identify_job;

static void identify_job_free(identify_job *j) {
    nf_curve_free(&j->sample);
    nf_measured_free(&j->m);
    nf_strand_destroy(&j->law);
    free(j->lambda), free(j->s), free(j->s_cell), free(j->s_samp);
}

/* The curve, as lambda = h/h0 and s = F/w0. */
static int read_curve(identify_job *j) {
    const nf_measured *m = &j->m;
    NF_TRY(nf_measured_read(j->curve_path, "curve", "h,force", j->lu, j->fu, 4, &j->m));
    if (isnan(j->h0)) j->h0 = m->x[0];
    j->lambda = malloc((size_t)m->n * sizeof *j->lambda);
    j->s = malloc((size_t)m->n * sizeof *j->s);
    j->s_cell = malloc((size_t)m->n * sizeof *j->s_cell);
    j->s_samp = malloc((size_t)m->n * sizeof *j->s_samp);
    if (!j->lambda || !j->s || !j->s_cell || !j->s_samp)
        return nf_error(NF_ENOMEM, "identify: out of memory");
    for (int64_t i = 0; i < m->n; i++) {
        j->lambda[i] = m->x[i] / j->h0, j->s[i] = m->y[i] / j->w0, j->s_samp[i] = NAN;
        if (!(j->lambda[i] >= 1 - 1e-12))
            return nf_error(NF_EINVAL,
                            "curve = %s: line %lld: h = %.15g is below h0 = %.15g; the "
                            "curve must start at the rest height (give --h0)",
                            j->curve_path, (long long)m->line[i], m->x[i] / j->lu,
                            j->h0 / j->lu);
    }
    return NF_OK;
}

/* K1, K2, Lx on the unit cell, refined on the sample with --model sample
 * (NF_OK with j->r.lsq.reason < 0: no convergence). */
static int fit_law(identify_job *j) {
    const nf_case *c = &j->c;
    nf_identify_input in = {c->lattice.kind,
                            c->lattice.angle,
                            c->strand.reference,
                            c->strand.L0,
                            c->strand.f_f,
                            j->lambda,
                            j->s,
                            j->m.n};
    NF_TRY(nf_identify_mfjc(&in, &j->r));
    j->rcell = j->r;
    if (j->on_sample && j->r.lsq.reason > 0)
        NF_TRY(nf_identify_refine_sample(&in, &j->c, &j->r));
    return NF_OK;
}

/* The case with the identified law, and the unit cell's s with it. */
static int identified_law(identify_job *j) {
    const nf_case *c = &j->c;
    NF_TRY(
        fitted_case(c, j->r.K1, j->r.K2, j->r.Lx, c->strand.L0, c->strand.f_f, &j->fc));
    NF_TRY(make_strand(&j->fc, &j->law));
    for (int64_t i = 0; i < j->m.n; i++)
        NF_TRY(nf_identify_cell_stress(c->lattice.kind, c->lattice.angle, j->law,
                                       j->lambda[i], &j->s_cell[i]));
    return NF_OK;
}

/* --check-sample: the finite un-notched sample loaded with the identified
 * law, compared with the curve and the cell. */
static int check_sample(identify_job *j) {
    const int64_t n = j->m.n;
    double smax = j->s[n - 1], lmax = j->lambda[n - 1];
    j->samp_rms = j->samp_max = j->samp_vs_cell = NAN;
    /* load steps fine enough that the sample's curve, interpolated
     * linearly between them, is compared and not its polygon (on a copy:
     * case.ini keeps the user's solver keys) */
    nf_case cc = j->fc;
    cc.solver.dh_max = fmin(cc.solver.dh_max, CHECK_DH_MAX);
    NF_TRY(nf_puretest_unnotched(&cc, j->law, lmax, &j->sample, &j->samp_outcome,
                                 j->samp_msg, sizeof j->samp_msg));
    if (j->samp_outcome > 0) {
        double ss = 0, sc = 0, mx = 0;
        double hs0 = j->sample.h[0];
        for (int64_t i = 0; i < n; i++) {
            double v = j->s_samp[i] = curve_at(&j->sample, j->lambda[i] * hs0);
            ss += (v - j->s[i]) * (v - j->s[i]);
            sc += (v - j->s_cell[i]) * (v - j->s_cell[i]);
            mx = fmax(mx, fabs(v - j->s[i]));
        }
        j->samp_rms = sqrt(ss / (double)n) / smax;
        j->samp_max = mx / smax;
        j->samp_vs_cell = sqrt(sc / (double)n) / smax;
    }
    return NF_OK;
}

/* identify.json: the case, the inputs, the law with its standard errors and
 * the fit's quality, the sample check, derived quantities; NULL on out of
 * memory. */
static cJSON *identify_json(const identify_job *j) {
    int oom = 0;
    cJSON *root = nf_io_json_document("identify", &j->c, &oom);
    if (!root) return NULL;
    nf_field_writer w = nf_fields_open(root, &nf_identify_input_block, &oom);
#define F(id) NF_IDENTIFY_INPUT_##id
    nf_fields_str(&w, F(CURVE), j->curve_path);
    nf_fields_int(&w, F(ROWS), j->m.n);
    nf_fields_num(&w, F(H0), j->h0);
    nf_fields_num(&w, F(W0), j->w0);
    nf_fields_num(&w, F(LENGTH_UNIT), j->lu);
    nf_fields_num(&w, F(FORCE_UNIT), j->fu);
    nf_fields_num(&w, F(LAMBDA_MAX), j->lambda[j->m.n - 1]);
    nf_fields_str(&w, F(MODEL),
                  j->on_sample ? "finite un-notched sample (network.layers), from the "
                                 "unit cell's law"
                               : "periodic unit cell (unitcell.h)");
#undef F
    w = nf_fields_open(root, &nf_identify_block, &oom);
#define F(id) NF_IDENTIFY_##id
    nf_fields_str(&w, F(LAW), "mfjc");
    nf_fields_str(&w, F(RESIDUAL), "(s_cell(lambda_i) - s_i) / max s");
    nf_fields_num(&w, F(K1), j->r.K1);
    nf_fields_num(&w, F(K1_SD), j->r.K1_sd);
    nf_fields_num(&w, F(K2), j->r.K2);
    nf_fields_num(&w, F(K2_SD), j->r.K2_sd);
    nf_fields_num(&w, F(LX), j->r.Lx);
    nf_fields_num(&w, F(LX_SD), j->r.Lx_sd);
    nf_fields_num(&w, F(K2_OVER_K1), j->r.K2 / j->r.K1);
    nf_fields_num(&w, F(RMS_REL), j->r.rms_rel);
    nf_fields_num(&w, F(MAX_REL), j->r.max_rel);
    nf_fields_num(&w, F(R2), j->r.r2);
    nf_fields_int(&w, F(ITERATIONS), j->r.lsq.iterations);
    nf_fields_int(&w, F(STARTS), j->r.starts);
#undef F
    if (j->on_sample) {
        w = nf_fields_open(root, &nf_identify_cell_block, &oom);
        nf_fields_num(&w, NF_IDENTIFY_CELL_K1, j->rcell.K1);
        nf_fields_num(&w, NF_IDENTIFY_CELL_K2, j->rcell.K2);
        nf_fields_num(&w, NF_IDENTIFY_CELL_LX, j->rcell.Lx);
        nf_fields_num(&w, NF_IDENTIFY_CELL_RMS_REL, j->rcell.rms_rel);
    }
    if (j->check) {
        w = nf_fields_open(root, &nf_identify_check_block, &oom);
#define F(id) NF_IDENTIFY_CHECK_##id
        nf_fields_int(&w, F(LAYERS), j->c.lattice.layers);
        nf_fields_str(&w, F(OUTCOME), j->samp_outcome > 0 ? "reached" : "no answer");
        nf_fields_str(&w, F(MESSAGE), j->samp_msg);
        nf_fields_num(&w, F(RMS_REL_VS_MEASURED), j->samp_rms);
        nf_fields_num(&w, F(MAX_REL_VS_MEASURED), j->samp_max);
        nf_fields_num(&w, F(RMS_REL_VS_CELL), j->samp_vs_cell);
#undef F
    }
    nf_io_json_derived(root, j->law, &oom);
    if (oom) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

/* The curves of identify.png/.svg: measured, the unit cell's with the
 * identified law and (--check-sample) the sample's; the law in a note. */
static int identify_plot(const identify_job *j, nf_plot *p) {
    const nf_case *c = &j->c;
    const int64_t n = j->m.n;
    NF_TRY(nf_plot_series(p, j->lambda, j->s, n, "measured", 0, NF_PLOT_MARKERS));
    double xs[CURVE_ROWS], ys[CURVE_ROWS];
    double l1 = j->lambda[0], l2 = j->lambda[n - 1];
    for (int k = 0; k < CURVE_ROWS; k++) {
        xs[k] = l1 + (l2 - l1) * k / (CURVE_ROWS - 1.0);
        NF_TRY(nf_identify_cell_stress(c->lattice.kind, c->lattice.angle, j->law, xs[k],
                                       &ys[k]));
    }
    NF_TRY(nf_plot_series(p, xs, ys, CURVE_ROWS, "unit cell, identified law", 1,
                          NF_PLOT_SOLID));
    if (j->check && j->samp_outcome > 0) {
        const nf_curve *sample = &j->sample;
        double *hs = malloc((size_t)sample->n * sizeof *hs);
        if (!hs) return nf_error(NF_ENOMEM, "identify: out of memory");
        for (int64_t k = 0; k < sample->n; k++)
            hs[k] = sample->h[k] / sample->h[0];
        char label[96];
        snprintf(label, sizeof label, "finite sample, %lld layers",
                 (long long)c->lattice.layers);
        int rc = nf_plot_series(p, hs, sample->s, sample->n, label, 2, NF_PLOT_DASHED);
        free(hs);
        NF_TRY(rc);
    }
    char note[256];
    snprintf(note, sizeof note, "K1 = %.4g, K2 = %.4g, Lx = %.4g (K2/K1 = %.4g)", j->r.K1,
             j->r.K2, j->r.Lx, j->r.K2 / j->r.K1);
    NF_TRY(nf_plot_note(p, 0.04, 0.70, note));
    snprintf(note, sizeof note, "rms residual %.2g of max s", j->r.rms_rel);
    return nf_plot_note(p, 0.04, 0.63, note);
}

/* identify's files, one set in dir: identify.json (root), identify.csv,
 * case.ini, identify.png/.svg. On failure the caller discards o. */
static int identify_files(const identify_job *j, outset *o, const char *dir,
                          cJSON *root) {
    const nf_measured *m = &j->m;
    FILE *fp = NULL;
    NF_TRY(out_begin(o, dir, "identify"));
    NF_TRY(out_json(o, "identify.json", root));
    NF_TRY(out_open(o, "identify.csv", &fp));
    fprintf(fp, "h,lambda,s_measured,s_cell,s_sample\n");
    for (int64_t i = 0; i < m->n; i++)
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", m->x[i], j->lambda[i], j->s[i],
                j->s_cell[i], j->s_samp[i]);
    NF_TRY(nf_atomic_close(&o->t[o->n - 1], fp));
    NF_TRY(write_case_ini(o, &j->fc));
    nf_plot *p = NULL;
    int rc = nf_plot_create("identify: measured vs simulated un-notched pure shear",
                            "stretch h/h#d0#u", "nominal stress s = F/w#d0#u",
                            NF_PLOT_LINEAR, NF_PLOT_LINEAR, &p);
    if (rc >= 0) rc = identify_plot(j, p);
    if (rc >= 0) {
        snprintf(o->plot, sizeof o->plot, "%s/identify", o->dir);
        rc = nf_plot_write(p, o->plot);
    }
    nf_plot_destroy(&p);
    return rc < 0 ? rc : out_commit(o, "identify.json");
}

/* identify's summary on stdout; its files are in dir. */
static void print_identify(const identify_job *j, const char *dir) {
    const nf_case *c = &j->c;
    const nf_identify_result *r = &j->r;
    printf("netfrac %s identify: %s on the %s lattice (L0 = %.6g), %lld points to h/h0 = "
           "%.4g\n",
           NF_VERSION, j->curve_path, nf_lattice_name(c->lattice.kind), c->strand.L0,
           (long long)j->m.n, j->lambda[j->m.n - 1]);
    if (j->on_sample)
        printf("  model     the finite un-notched sample, %lld layers (on the unit cell: "
               "K1 %.6g, K2 %.6g, Lx %.6g)\n",
               (long long)c->lattice.layers, j->rcell.K1, j->rcell.K2, j->rcell.Lx);
    else
        printf("  model     periodic unit cell (large-sample limit of the un-notched "
               "sample)\n");
    printf("  K1        %.6g +- %.2g  [force]\n", r->K1, r->K1_sd);
    printf("  K2        %.6g +- %.2g  [force]\n", r->K2, r->K2_sd);
    printf("  Lx        %.6g +- %.2g  [length]\n", r->Lx, r->Lx_sd);
    printf("  K2/K1     %.6g\n", r->K2 / r->K1);
    printf("  residual  rms %.3g, max %.3g (of the largest s); R^2 = %.8f\n", r->rms_rel,
           r->max_rel, r->r2);
    if (j->check && j->samp_outcome > 0)
        printf("  sample    %lld layers: rms %.3g vs measured, %.3g vs the cell (of max "
               "s)\n",
               (long long)c->lattice.layers, j->samp_rms, j->samp_vs_cell);
    else if (j->check)
        printf("  sample    %lld layers: no answer (%s)\n", (long long)c->lattice.layers,
               j->samp_msg);
    printf("  %lld iterations from the best of %d starts\n", (long long)r->lsq.iterations,
           r->starts);
    printf("outputs: %s/identify.json, %s/identify.csv, %s/identify.{png,svg}, "
           "%s/case.ini\n",
           dir, dir, dir, dir);
}

int cmd_identify(int argc, char **argv) {
    const char *h0_text = NULL, *w0_text = NULL, *lu_text = NULL, *fu_text = NULL;
    const char *model = "cell", *dir = "out";
    identify_job j = {0};
    const cli_opt opts[] = {CLI_OPT_SET,
                            CLI_OPT_TEXT("--out", &dir, NULL),
                            CLI_OPT_TEXT("--h0", &h0_text, NULL),
                            CLI_OPT_TEXT("--w0", &w0_text, NULL),
                            CLI_OPT_TEXT("--length-unit", &lu_text, NULL),
                            CLI_OPT_TEXT("--force-unit", &fu_text, NULL),
                            CLI_OPT_FLAG("--check-sample", &j.check),
                            CLI_OPT_TEXT("--model", &model, NULL),
                            CLI_OPT_END};
    const cli_spec spec = {"identify", usage_identify, opts, 2, CLI_STRICT};
    lab_run l = {0};
    int code = EXIT_RESULT, rc = NF_OK;
    if (!cli_parse(&spec, argc, argv, &l.a, &code)) goto done;
    if (l.a.n_pos < 2) {
        code = usage_error("identify", "need the case file and the measured curve: "
                                       "netfrac identify CASE.ini CURVE.csv");
        goto done;
    }
    j.case_path = l.a.pos[0], j.curve_path = l.a.pos[1];
    j.h0 = NAN, j.w0 = 1, j.lu = 1, j.fu = 1;
    if ((code = number_opt("identify", "--h0", h0_text, &j.h0)) ||
        (code = number_opt("identify", "--w0", w0_text, &j.w0)) ||
        (code = number_opt("identify", "--length-unit", lu_text, &j.lu)) ||
        (code = number_opt("identify", "--force-unit", fu_text, &j.fu)))
        goto done;
    j.on_sample = !strcmp(model, "sample");
    if (!j.on_sample && strcmp(model, "cell")) {
        code = usage_error("identify", "--model '%s': allowed cell, sample", model);
        goto done;
    }
    if ((rc = lab_load_case(j.case_path, &l.a, &j.c)) < 0) goto failed;
    if ((rc = nf_io_set_claim(&l.out, dir, "identify")) < 0) goto failed;
    if (!nf_case_is_given(&j.c, "strand.L0") || !nf_case_is_given(&j.c, "strand.f_f")) {
        rc = nf_error(NF_EINVAL,
                      "strand.%s = (not given): identify needs strand.L0 (the lattice "
                      "spacing of the tested network) and strand.f_f (the measured "
                      "rupture force of one strand) in %s",
                      !nf_case_is_given(&j.c, "strand.L0") ? "L0" : "f_f", j.case_path);
        goto failed;
    }
    if ((rc = read_curve(&j)) < 0 || (rc = fit_law(&j)) < 0) goto failed;
    if (j.r.lsq.reason < 0) {
        code = no_convergence("identify", &j.r.lsq);
        goto done;
    }
    if ((rc = identified_law(&j)) < 0 || (j.check && (rc = check_sample(&j)) < 0))
        goto failed;
    if (!(l.root = identify_json(&j))) {
        rc = nf_error(NF_ENOMEM, "writing identify.json: out of memory");
        goto failed;
    }
    if ((rc = identify_files(&j, &l.o, dir, l.root)) < 0) goto failed;
    print_identify(&j, dir);
    goto done;
failed:
    code = lab_fail(&l, rc);
done:
    code = lab_close(&l, code);
    identify_job_free(&j);
    return code;
}
