/* lab.c - the commands for users with lab data (lab.h; methods.md §8):
 *   fit-strand  m-FJC parameters from a measured strand curve (strandfit.h)
 *   identify    the strand law from a measured pure-shear curve (identify.h)
 *   predict     gamma0 by the scaling law and by Lake-Thomas (predict.h)
 * Files are written to temporary names and renamed only when all of them are
 * complete (io.h), so a failed command leaves no half-written outputs.
 */
#include "lab.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/identify.h"
#include "netfrac/atomic_file.h"
#include "netfrac/io.h"
#include "netfrac/measured.h"
#include "netfrac/plot.h"
#include "netfrac/predict.h"
#include "netfrac/puretest.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/strandfit.h"
#include "netfrac/version.h"

enum { EXIT_RESULT = 0, EXIT_ERROR = 1, EXIT_USAGE = 2, EXIT_NO_ANSWER = 3 };

#define MAX_FILES    6    /* output files of one command (plots aside) */
#define CURVE_ROWS   200  /* rows of a fitted curve in plots */
#define CHECK_DH_MAX 0.02 /* load step / h0 of identify --check-sample */

/* ---- arguments ------------------------------------------------------------ */

typedef struct lab_opt {
    const char *name;   /* "--fit-L0" */
    int takes_value;    /* 1: "--name V" or "--name=V" */
    const char **value; /* where the value goes (takes_value) */
    int *flag;          /* set to 1 (no value) */
} lab_opt;

typedef struct lab_args {
    const char *pos[2]; /* positional arguments */
    int n_pos;
    const char **sets; /* size n_sets */
    int n_sets;
    const char *out;
    int help;
} lab_args;

__attribute__((format(printf, 2, 3))) static int usage_error(const char *cmd,
                                                             const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "netfrac: ");
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nTry 'netfrac %s --help'.\n", cmd);
    return EXIT_USAGE;
}

static int fail(int rc) {
    const char *msg = nf_error_message();
    fprintf(stderr, "netfrac: error: %s\n", msg[0] ? msg : nf_status_name(rc));
    return rc == NF_EINVAL ? EXIT_USAGE : EXIT_ERROR;
}

/* --set, --out, --help, the command's options, up to max_pos positionals. */
static int parse(const char *cmd, int argc, char **argv, const lab_opt *opts, int max_pos,
                 lab_args *a) {
    memset(a, 0, sizeof *a);
    a->out = "out";
    a->sets = malloc(sizeof *a->sets * (size_t)(argc > 0 ? argc : 1));
    if (!a->sets) {
        fprintf(stderr, "netfrac: error: out of memory\n");
        return EXIT_ERROR;
    }
    for (int i = 0; i < argc; i++) {
        const char *arg = argv[i];
        if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) {
            a->help = 1;
            continue;
        }
        if (arg[0] != '-' || !arg[1]) {
            if (a->n_pos >= max_pos)
                return usage_error(cmd, "unexpected argument '%s'", arg);
            a->pos[a->n_pos++] = arg;
            continue;
        }
        const char *eq = strchr(arg, '=');
        size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
        const char *v = NULL;
        int known = 0, value = 0;
        const char **dst = NULL;
        if (len == 5 && !strncmp(arg, "--set", 5)) known = 1, value = 1;
        if (len == 5 && !strncmp(arg, "--out", 5)) known = 1, value = 1, dst = &a->out;
        for (int j = 0; !known && opts && opts[j].name; j++) {
            if (strlen(opts[j].name) != len || strncmp(arg, opts[j].name, len)) continue;
            known = 1, value = opts[j].takes_value, dst = opts[j].value;
            if (!value) {
                if (eq)
                    return usage_error(cmd, "option '%s' takes no value", opts[j].name);
                *opts[j].flag = 1;
            }
        }
        if (!known) return usage_error(cmd, "unknown option '%s'", arg);
        if (!value) continue;
        if (eq)
            v = eq + 1;
        else if (i + 1 < argc)
            v = argv[++i];
        if (!v || !v[0])
            return usage_error(cmd, "option '%.*s' needs a value", (int)len, arg);
        if (dst)
            *dst = v;
        else
            a->sets[a->n_sets++] = v;
    }
    return 0;
}

static int load_case(const char *path, const lab_args *a, nf_case *c) {
    nf_case_default(c);
    if (path) NF_TRY(nf_case_read_file(c, path));
    for (int i = 0; i < a->n_sets; i++)
        NF_TRY(nf_case_set(c, a->sets[i]));
    NF_TRY(nf_case_validate(c));
    if (!nf_lattice_about_z(&c->lattice)) /* the cell and alpha table are about z */
        return nf_error(NF_EINVAL,
                        "network.crack_plane = '%d %d %d', network.crack_front = '%d %d "
                        "%d': the lab commands take the default orientation (0 1 0), "
                        "[0 0 1] and network.angle; a tilted lattice: netfrac run",
                        c->lattice.plane[0], c->lattice.plane[1], c->lattice.plane[2],
                        c->lattice.front[0], c->lattice.front[1], c->lattice.front[2]);
    return NF_OK;
}

static int make_strand(nf_case *c, nf_strand **s) {
    nf_strand_params sp;
    nf_strand_info in;
    nf_case_strand_params(c, &sp);
    NF_TRY(nf_strand_create(&sp, s));
    nf_strand_get_info(*s, &in);
    c->lattice.L0 = in.L0;
    return NF_OK;
}

/* A positive finite number from an option, or a usage error. */
static int number_opt(const char *cmd, const char *name, const char *text, double *v) {
    char *end;
    if (!text) return 0;
    *v = strtod(text, &end);
    if (end == text || *end || !isfinite(*v) || !(*v > 0))
        return usage_error(cmd, "%s '%s': expected a positive number", name, text);
    return 0;
}

/* ---- outputs -------------------------------------------------------------- */

/* The files of one command, written into the staging folder of an output
 * set (io.h) and swapped into --out together. */
typedef struct outset {
    const char *dir; /* the staging folder */
    nf_atomic_file t[MAX_FILES];
    int n;
    char plot[NF_PATH_MAX]; /* plot base path written (PNG, SVG) or "" */
    nf_io_set set;
} outset;

/* Claim out for command and stage its files (o->dir: the staging folder). */
static int out_begin(outset *o, const char *out, const char *command) {
    NF_TRY(nf_io_set_claim(&o->set, out, command));
    int rc = nf_io_set_stage(&o->set);
    if (rc < 0) {
        nf_io_set_end(&o->set, 1);
        return rc;
    }
    o->dir = o->set.stage;
    return NF_OK;
}

/* A command that ends without its result removes the previous set in out
 * (io.h), so that no earlier result stands for it. Returns code. */
static int end_out(nf_io_set *out, int code) {
    int rc = nf_io_set_end(out, code == 0 || code == 2); /* 2: input refused */
    if (rc < 0 && code == 0) return fail(rc);
    if (rc < 0) fprintf(stderr, "netfrac: error: %s\n", nf_error_message());
    return code;
}

static int out_open(outset *o, const char *name, FILE **fp) {
    if (o->n >= MAX_FILES) return nf_error(NF_EINTERNAL, "too many output files");
    NF_TRY(nf_atomic_open(o->dir, name, &o->t[o->n], fp));
    o->n++;
    return NF_OK;
}

static int out_json(outset *o, const char *name, cJSON *root) {
    char *text = root ? cJSON_Print(root) : NULL;
    if (!text) return nf_error(NF_ENOMEM, "writing %s: out of memory", name);
    FILE *fp;
    int rc = out_open(o, name, &fp);
    if (rc == NF_OK) {
        fprintf(fp, "%s\n", text);
        rc = nf_atomic_close(&o->t[o->n - 1], fp);
    }
    cJSON_free(text);
    return rc;
}

/* Rename every file into place in the staging folder, then swap the set in
 * (main_file last); on failure nothing of it stays. */
static int out_commit(outset *o, const char *main_file) {
    int rc = NF_OK;
    for (int i = 0; i < o->n && rc >= 0; i++)
        rc = nf_atomic_commit(&o->t[i]);
    if (rc >= 0) rc = nf_io_set_commit(&o->set, main_file);
    o->n = 0, o->plot[0] = '\0'; /* in the set, or gone with the staging folder */
    int rc2 = nf_io_set_end(&o->set, 1);
    return rc < 0 ? rc : rc2;
}

static void out_discard(outset *o) {
    for (int j = 0; j < o->n; j++)
        nf_atomic_discard(&o->t[j]);
    o->n = 0;
    if (o->plot[0]) { /* the plot renames its own files: remove them */
        char p[NF_PATH_MAX + 8];
        snprintf(p, sizeof p, "%s.png", o->plot);
        unlink(p);
        snprintf(p, sizeof p, "%s.svg", o->plot);
        unlink(p);
        o->plot[0] = '\0';
    }
    nf_io_set_end(&o->set, 1); /* the staging folder goes */
}

/* The case with its strand replaced by the m-FJC law (K1, K2, Lx, L0, f_f),
 * as INI text to a temp file name (and the law created, to check it). */
static int fitted_case(const nf_case *c, double K1, double K2, double Lx, double L0,
                       double f_f, nf_case *out) {
    char kv[128];
    *out = *c;
    NF_TRY(nf_case_set(out, "strand.law=mfjc"));
    NF_TRY(nf_case_set(out, "strand.table="));
    const char *names[] = {"K1", "K2", "Lx", "L0", "f_f"};
    const double vals[] = {K1, K2, Lx, L0, f_f};
    for (int i = 0; i < 5; i++) {
        snprintf(kv, sizeof kv, "strand.%s=%.17g", names[i], vals[i]);
        NF_TRY(nf_case_set(out, kv));
    }
    return NF_OK;
}

static int write_case_ini(outset *o, const nf_case *c) {
    FILE *fp;
    NF_TRY(out_open(o, "case.ini", &fp));
    int rc = nf_case_write_ini(c, fp);
    int rc2 = nf_atomic_close(&o->t[o->n - 1], fp);
    return rc < 0 ? rc : rc2;
}

/* ---- fit-strand ----------------------------------------------------------- */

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

static int cmd_fit_strand_files(const char *dir, const nf_case *c, const nf_case *fc,
                                const nf_strand *table, const nf_strand *fitted,
                                const nf_measured *m, int64_t i0, int64_t n,
                                const nf_strandfit_result *r, int fit_L0) {
    outset o = {0};
    nf_strand_info ti, fi;
    nf_strand_get_info(table, &ti);
    nf_strand_get_info(fitted, &fi);
    int oom = 0, rc;
    cJSON *root = cJSON_CreateObject();
    nf_io_json_str(root, "netfrac", NF_VERSION, &oom);
    nf_io_json_str(root, "command", "fit-strand", &oom);
    cJSON *cj = nf_case_to_json(c);
    if (!cj || !cJSON_AddItemToObject(root, "case", cj)) oom = 1;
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
    rc = oom ? nf_error(NF_ENOMEM, "writing fit.json: out of memory") : NF_OK;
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

int nf_cli_fit_strand(int argc, char **argv) {
    int fit_L0 = 0;
    const lab_opt opts[] = {{"--fit-L0", 0, NULL, &fit_L0}, {NULL, 0, NULL, NULL}};
    lab_args a;
    nf_case c, fc;
    nf_strand *table = NULL, *fitted = NULL;
    nf_measured m = {0};
    nf_io_set out = {0}; /* --out, refused or owned before the fit */
    int code = parse("fit-strand", argc, argv, opts, 1, &a), rc;
    if (code || a.help) {
        if (!code && a.help) fputs(usage_fit_strand, stdout);
        goto done;
    }
    if (!a.n_pos) {
        code = usage_error("fit-strand", "missing the case file CASE.ini (strand.law = "
                                         "table with the measured curve)");
        goto done;
    }
    if ((rc = load_case(a.pos[0], &a, &c)) < 0) goto failed;
    if (c.strand.law != NF_LAW_TABLE) {
        nf_error(NF_EINVAL,
                 "strand.law = %s: fit-strand fits a measured curve; give strand.law = "
                 "table and strand.table = the CSV of length,force",
                 nf_case_law_name(c.strand.law));
        rc = NF_EINVAL;
        goto failed;
    }
    if ((rc = make_strand(&c, &table)) < 0) goto failed;
    if ((rc = nf_io_set_claim(&out, a.out, "fit-strand")) < 0) goto failed;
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
        fprintf(stderr,
                "netfrac: fit-strand: the least-squares fit did not converge (%s after "
                "%lld iterations); nothing written\n",
                r.lsq.reason == NF_LSQ_MAX_ITER ? "iteration limit" : "no progress",
                (long long)r.lsq.iterations);
        code = EXIT_NO_ANSWER;
        goto done;
    }
    if ((rc = fitted_case(&c, r.K1, r.K2, r.Lx, r.L0, ti.f_f, &fc)) < 0) goto failed;
    if ((rc = make_strand(&fc, &fitted)) < 0) goto failed;
    rc = cmd_fit_strand_files(a.out, &c, &fc, table, fitted, &m, i0, n, &r, fit_L0);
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
    printf("outputs: %s/fit.json, %s/fit.csv, %s/fit.{png,svg}, %s/case.ini\n", a.out,
           a.out, a.out, a.out);
    goto done;
failed:
    code = fail(rc);
done:
    code = end_out(&out, code);
    nf_measured_free(&m);
    nf_strand_destroy(&table);
    nf_strand_destroy(&fitted);
    free(a.sets);
    return code;
}

/* ---- identify ------------------------------------------------------------- */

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

int nf_cli_identify(int argc, char **argv) {
    const char *h0_text = NULL, *w0_text = NULL, *lu_text = NULL, *fu_text = NULL;
    const char *model = "cell";
    int check = 0;
    const lab_opt opts[] = {{"--h0", 1, &h0_text, NULL},
                            {"--w0", 1, &w0_text, NULL},
                            {"--length-unit", 1, &lu_text, NULL},
                            {"--force-unit", 1, &fu_text, NULL},
                            {"--check-sample", 0, NULL, &check},
                            {"--model", 1, &model, NULL},
                            {NULL, 0, NULL, NULL}};
    lab_args a;
    nf_case c, fc;
    nf_strand *law = NULL;
    nf_measured m = {0};
    nf_curve sample = {0};
    double *lambda = NULL, *s = NULL, *s_cell = NULL, *s_samp = NULL;
    cJSON *root = NULL;
    nf_plot *p = NULL;
    outset o = {0};
    nf_io_set out = {0}; /* --out, refused or owned before the fit */
    int code = parse("identify", argc, argv, opts, 2, &a), rc = NF_OK;
    if (code || a.help) {
        if (!code && a.help) fputs(usage_identify, stdout);
        goto done;
    }
    if (a.n_pos < 2) {
        code = usage_error("identify", "need the case file and the measured curve: "
                                       "netfrac identify CASE.ini CURVE.csv");
        goto done;
    }
    double h0 = NAN, w0 = 1, lu = 1, fu = 1;
    if ((code = number_opt("identify", "--h0", h0_text, &h0)) ||
        (code = number_opt("identify", "--w0", w0_text, &w0)) ||
        (code = number_opt("identify", "--length-unit", lu_text, &lu)) ||
        (code = number_opt("identify", "--force-unit", fu_text, &fu)))
        goto done;
    int on_sample = !strcmp(model, "sample");
    if (!on_sample && strcmp(model, "cell")) {
        code = usage_error("identify", "--model '%s': allowed cell, sample", model);
        goto done;
    }
    if ((rc = load_case(a.pos[0], &a, &c)) < 0) goto failed;
    if ((rc = nf_io_set_claim(&out, a.out, "identify")) < 0) goto failed;
    if (!nf_case_is_given(&c, "strand.L0") || !nf_case_is_given(&c, "strand.f_f")) {
        rc = nf_error(NF_EINVAL,
                      "strand.%s = (not given): identify needs strand.L0 (the lattice "
                      "spacing of the tested network) and strand.f_f (the measured "
                      "rupture force of one strand) in %s",
                      !nf_case_is_given(&c, "strand.L0") ? "L0" : "f_f", a.pos[0]);
        goto failed;
    }
    if ((rc = nf_measured_read(a.pos[1], "curve", "h,force", lu, fu, 4, &m)) < 0)
        goto failed;
    if (isnan(h0)) h0 = m.x[0];
    lambda = malloc((size_t)m.n * sizeof *lambda);
    s = malloc((size_t)m.n * sizeof *s);
    s_cell = malloc((size_t)m.n * sizeof *s_cell);
    s_samp = malloc((size_t)m.n * sizeof *s_samp);
    if (!lambda || !s || !s_cell || !s_samp) {
        rc = nf_error(NF_ENOMEM, "identify: out of memory");
        goto failed;
    }
    for (int64_t i = 0; i < m.n; i++) {
        lambda[i] = m.x[i] / h0, s[i] = m.y[i] / w0, s_samp[i] = NAN;
        if (!(lambda[i] >= 1 - 1e-12)) {
            rc = nf_error(NF_EINVAL,
                          "curve = %s: line %lld: h = %.15g is below h0 = %.15g; the "
                          "curve must start at the rest height (give --h0)",
                          a.pos[1], (long long)m.line[i], m.x[i] / lu, h0 / lu);
            goto failed;
        }
    }
    nf_identify_input in = {c.lattice.kind,
                            c.lattice.angle,
                            c.strand.reference,
                            c.strand.L0,
                            c.strand.f_f,
                            lambda,
                            s,
                            m.n};
    nf_identify_result r;
    if ((rc = nf_identify_mfjc(&in, &r)) < 0) goto failed;
    nf_identify_result rcell = r;
    if (on_sample && r.lsq.reason > 0 &&
        (rc = nf_identify_refine_sample(&in, &c, &r)) < 0)
        goto failed;
    if (r.lsq.reason < 0) {
        fprintf(stderr,
                "netfrac: identify: the least-squares fit did not converge (%s after "
                "%lld iterations); nothing written\n",
                r.lsq.reason == NF_LSQ_MAX_ITER ? "iteration limit" : "no progress",
                (long long)r.lsq.iterations);
        code = EXIT_NO_ANSWER;
        goto done;
    }
    if ((rc = fitted_case(&c, r.K1, r.K2, r.Lx, c.strand.L0, c.strand.f_f, &fc)) < 0 ||
        (rc = make_strand(&fc, &law)) < 0)
        goto failed;
    for (int64_t i = 0; i < m.n; i++)
        if ((rc = nf_identify_cell_stress(c.lattice.kind, c.lattice.angle, law, lambda[i],
                                          &s_cell[i])) < 0)
            goto failed;
    double samp_rms = NAN, samp_max = NAN, samp_vs_cell = NAN, smax = s[m.n - 1];
    int samp_outcome = 0;
    char samp_msg[512] = "";
    if (check) {
        double lmax = lambda[m.n - 1];
        /* load steps fine enough that the sample's curve, interpolated
         * linearly between them, is compared and not its polygon (on a copy:
         * case.ini keeps the user's solver keys) */
        nf_case cc = fc;
        cc.solver.dh_max = fmin(cc.solver.dh_max, CHECK_DH_MAX);
        rc = nf_puretest_unnotched(&cc, law, lmax, &sample, &samp_outcome, samp_msg,
                                   sizeof samp_msg);
        if (rc < 0) goto failed;
        if (samp_outcome > 0) {
            double ss = 0, sc = 0, mx = 0;
            double hs0 = sample.h[0];
            for (int64_t i = 0; i < m.n; i++) {
                s_samp[i] = curve_at(&sample, lambda[i] * hs0);
                ss += (s_samp[i] - s[i]) * (s_samp[i] - s[i]);
                sc += (s_samp[i] - s_cell[i]) * (s_samp[i] - s_cell[i]);
                mx = fmax(mx, fabs(s_samp[i] - s[i]));
            }
            samp_rms = sqrt(ss / (double)m.n) / smax;
            samp_max = mx / smax;
            samp_vs_cell = sqrt(sc / (double)m.n) / smax;
        }
    }
    /* outputs */
    int oom = 0;
    root = cJSON_CreateObject();
    nf_io_json_str(root, "netfrac", NF_VERSION, &oom);
    nf_io_json_str(root, "command", "identify", &oom);
    cJSON *cj = nf_case_to_json(&c);
    if (!cj || !cJSON_AddItemToObject(root, "case", cj)) oom = 1;
    cJSON *ji = cJSON_AddObjectToObject(root, "input");
    nf_io_json_str(ji, "curve", a.pos[1], &oom);
    nf_io_json_int(ji, "rows", m.n, &oom);
    nf_io_json_num(ji, "h0", h0, &oom);
    nf_io_json_num(ji, "w0", w0, &oom);
    nf_io_json_num(ji, "length_unit", lu, &oom);
    nf_io_json_num(ji, "force_unit", fu, &oom);
    nf_io_json_num(ji, "lambda_max", lambda[m.n - 1], &oom);
    nf_io_json_str(ji, "model",
                   on_sample ? "finite un-notched sample (network.layers), from the unit "
                               "cell's law"
                             : "periodic unit cell (unitcell.h)",
                   &oom);
    cJSON *jf = cJSON_AddObjectToObject(root, "identified");
    nf_io_json_str(jf, "law", "mfjc", &oom);
    nf_io_json_str(jf, "residual", "(s_cell(lambda_i) - s_i) / max s", &oom);
    nf_io_json_num(jf, "K1", r.K1, &oom);
    nf_io_json_num(jf, "K1_sd", r.K1_sd, &oom);
    nf_io_json_num(jf, "K2", r.K2, &oom);
    nf_io_json_num(jf, "K2_sd", r.K2_sd, &oom);
    nf_io_json_num(jf, "Lx", r.Lx, &oom);
    nf_io_json_num(jf, "Lx_sd", r.Lx_sd, &oom);
    nf_io_json_num(jf, "K2_over_K1", r.K2 / r.K1, &oom);
    nf_io_json_num(jf, "rms_rel", r.rms_rel, &oom);
    nf_io_json_num(jf, "max_rel", r.max_rel, &oom);
    nf_io_json_num(jf, "r2", r.r2, &oom);
    nf_io_json_int(jf, "iterations", r.lsq.iterations, &oom);
    nf_io_json_int(jf, "starts", r.starts, &oom);
    if (on_sample) {
        cJSON *jc = cJSON_AddObjectToObject(root, "identified_on_unit_cell");
        nf_io_json_num(jc, "K1", rcell.K1, &oom);
        nf_io_json_num(jc, "K2", rcell.K2, &oom);
        nf_io_json_num(jc, "Lx", rcell.Lx, &oom);
        nf_io_json_num(jc, "rms_rel", rcell.rms_rel, &oom);
    }
    if (check) {
        cJSON *js = cJSON_AddObjectToObject(root, "sample_check");
        nf_io_json_int(js, "layers", c.lattice.layers, &oom);
        nf_io_json_str(js, "outcome", samp_outcome > 0 ? "reached" : "no answer", &oom);
        nf_io_json_str(js, "message", samp_msg, &oom);
        nf_io_json_num(js, "rms_rel_vs_measured", samp_rms, &oom);
        nf_io_json_num(js, "max_rel_vs_measured", samp_max, &oom);
        nf_io_json_num(js, "rms_rel_vs_cell", samp_vs_cell, &oom);
    }
    nf_io_json_derived(root, law, &oom);
    if (oom) {
        rc = nf_error(NF_ENOMEM, "writing identify.json: out of memory");
        goto failed;
    }
    FILE *fp = NULL;
    if ((rc = out_begin(&o, a.out, "identify")) < 0 ||
        (rc = out_json(&o, "identify.json", root)) < 0 ||
        (rc = out_open(&o, "identify.csv", &fp)) < 0)
        goto failed;
    fprintf(fp, "h,lambda,s_measured,s_cell,s_sample\n");
    for (int64_t i = 0; i < m.n; i++)
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", m.x[i], lambda[i], s[i], s_cell[i],
                s_samp[i]);
    if ((rc = nf_atomic_close(&o.t[o.n - 1], fp)) < 0 ||
        (rc = write_case_ini(&o, &fc)) < 0)
        goto failed;
    if ((rc = nf_plot_create("identify: measured vs simulated un-notched pure shear",
                             "stretch h/h#d0#u", "nominal stress s = F/w#d0#u",
                             NF_PLOT_LINEAR, NF_PLOT_LINEAR, &p)) < 0 ||
        (rc = nf_plot_series(p, lambda, s, m.n, "measured", 0, NF_PLOT_MARKERS)) < 0)
        goto failed;
    {
        double xs[CURVE_ROWS], ys[CURVE_ROWS];
        double l1 = lambda[0], l2 = lambda[m.n - 1];
        for (int k = 0; k < CURVE_ROWS; k++) {
            xs[k] = l1 + (l2 - l1) * k / (CURVE_ROWS - 1.0);
            if ((rc = nf_identify_cell_stress(c.lattice.kind, c.lattice.angle, law, xs[k],
                                              &ys[k])) < 0)
                goto failed;
        }
        if ((rc = nf_plot_series(p, xs, ys, CURVE_ROWS, "unit cell, identified law", 1,
                                 NF_PLOT_SOLID)) < 0)
            goto failed;
    }
    if (check && samp_outcome > 0) {
        double *xs = malloc((size_t)sample.n * sizeof *xs);
        if (!xs) {
            rc = nf_error(NF_ENOMEM, "identify: out of memory");
            goto failed;
        }
        for (int64_t k = 0; k < sample.n; k++)
            xs[k] = sample.h[k] / sample.h[0];
        char label[96];
        snprintf(label, sizeof label, "finite sample, %lld layers",
                 (long long)c.lattice.layers);
        rc = nf_plot_series(p, xs, sample.s, sample.n, label, 2, NF_PLOT_DASHED);
        free(xs);
        if (rc < 0) goto failed;
    }
    {
        char note[256];
        snprintf(note, sizeof note, "K1 = %.4g, K2 = %.4g, Lx = %.4g (K2/K1 = %.4g)",
                 r.K1, r.K2, r.Lx, r.K2 / r.K1);
        if ((rc = nf_plot_note(p, 0.04, 0.70, note)) < 0) goto failed;
        snprintf(note, sizeof note, "rms residual %.2g of max s", r.rms_rel);
        if ((rc = nf_plot_note(p, 0.04, 0.63, note)) < 0) goto failed;
    }
    snprintf(o.plot, sizeof o.plot, "%s/identify", o.dir);
    if ((rc = nf_plot_write(p, o.plot)) < 0 || (rc = out_commit(&o, "identify.json")) < 0)
        goto failed;
    printf("netfrac %s identify: %s on the %s lattice (L0 = %.6g), %lld points to h/h0 = "
           "%.4g\n",
           NF_VERSION, a.pos[1], nf_lattice_name(c.lattice.kind), c.strand.L0,
           (long long)m.n, lambda[m.n - 1]);
    if (on_sample)
        printf("  model     the finite un-notched sample, %lld layers (on the unit cell: "
               "K1 %.6g, K2 %.6g, Lx %.6g)\n",
               (long long)c.lattice.layers, rcell.K1, rcell.K2, rcell.Lx);
    else
        printf("  model     periodic unit cell (large-sample limit of the un-notched "
               "sample)\n");
    printf("  K1        %.6g +- %.2g  [force]\n", r.K1, r.K1_sd);
    printf("  K2        %.6g +- %.2g  [force]\n", r.K2, r.K2_sd);
    printf("  Lx        %.6g +- %.2g  [length]\n", r.Lx, r.Lx_sd);
    printf("  K2/K1     %.6g\n", r.K2 / r.K1);
    printf("  residual  rms %.3g, max %.3g (of the largest s); R^2 = %.8f\n", r.rms_rel,
           r.max_rel, r.r2);
    if (check && samp_outcome > 0)
        printf("  sample    %lld layers: rms %.3g vs measured, %.3g vs the cell (of max "
               "s)\n",
               (long long)c.lattice.layers, samp_rms, samp_vs_cell);
    else if (check)
        printf("  sample    %lld layers: no answer (%s)\n", (long long)c.lattice.layers,
               samp_msg);
    printf("  %lld iterations from the best of %d starts\n", (long long)r.lsq.iterations,
           r.starts);
    printf("outputs: %s/identify.json, %s/identify.csv, %s/identify.{png,svg}, "
           "%s/case.ini\n",
           a.out, a.out, a.out, a.out);
    goto done;
failed:
    out_discard(&o);
    code = fail(rc);
done:
    code = end_out(&out, code);
    nf_plot_destroy(&p);
    cJSON_Delete(root);
    nf_curve_free(&sample);
    nf_measured_free(&m);
    nf_strand_destroy(&law);
    free(lambda), free(s), free(s_cell), free(s_samp);
    free(a.sets);
    return code;
}

/* ---- predict -------------------------------------------------------------- */

static const char usage_predict[] =
    "usage: netfrac predict [CASE.ini] [--set section.key=value ...] [--M M]\n"
    "                       [--simulate] [--out DIR] [--table]\n"
    "\n"
    "Predicts the intrinsic fracture energy of the case's network from its strand\n"
    "and lattice, side by side:\n"
    "  scaling law   gamma0 = alpha M f_f L_f, alpha of the lattice at the strand's\n"
    "                K2/K1 from netfrac's measured runs (interpolated in\n"
    "                log10 K2/K1; with its spread over sample sizes);\n"
    "  Lake-Thomas   gamma0_LT = M U_strand, U_strand = int_L0^L_f f dL.\n"
    "M is the lattice's closed form (spacing strand.L0) unless --M gives it (e.g.\n"
    "a measured areal density of chains). alpha was measured with\n"
    "L_f/L0 = 6 and Lx/L_f = 0.5; the output says where the strand differs.\n"
    "With --simulate the case's pure-shear test is also run (as netfrac run).\n"
    "Writes DIR/predict.json (every input, both predictions, the alpha used and\n"
    "its provenance, the simulation) and DIR/case.ini.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --M M                     strands crossing the crack plane per unit length\n"
    "                            (default: the lattice's closed form)\n"
    "  --simulate                also run the full pure-shear simulation\n"
    "  --table                   print the table of alpha with its provenance\n"
    "  --out DIR                 output directory (default: out; created)\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 result, 1 error, 2 invalid input, 3 the simulation gave no answer.\n";

static void print_alpha_table(void) {
    int n;
    const nf_alpha_row *t = nf_predict_alpha_table(&n);
    printf("alpha = gamma0/(M f_f L_f) measured by netfrac (m-FJC, stress-free, L_f/L0 = "
           "%g, Lx/L_f = %g, angle 0)\n",
           NF_PREDICT_TABLE_STRETCH_F, NF_PREDICT_TABLE_LX_OVER_LF);
    printf("%-11s %8s %9s %9s %7s  %s\n", "lattice", "K2/K1", "alpha", "spread", "layers",
           "source");
    for (int i = 0; i < n; i++)
        printf("%-11s %8g %9.5f %9.5f %7lld  %s\n", nf_lattice_name(t[i].kind),
               t[i].K2_over_K1, t[i].alpha, t[i].spread, (long long)t[i].layers,
               t[i].source);
}

int nf_cli_predict(int argc, char **argv) {
    int simulate = 0, table = 0;
    const char *M_text = NULL;
    const lab_opt opts[] = {{"--simulate", 0, NULL, &simulate},
                            {"--M", 1, &M_text, NULL},
                            {"--table", 0, NULL, &table},
                            {NULL, 0, NULL, NULL}};
    lab_args a;
    nf_case c;
    nf_strand *law = NULL;
    nf_puretest_result res;
    cJSON *root = NULL;
    outset o = {0};
    nf_io_set out = {0}; /* --out, refused or owned before the prediction */
    int code = parse("predict", argc, argv, opts, 1, &a), rc = NF_OK;
    if (code || a.help || table) {
        if (!code && a.help) fputs(usage_predict, stdout);
        if (!code && !a.help) print_alpha_table();
        goto done;
    }
    if ((rc = load_case(a.n_pos ? a.pos[0] : NULL, &a, &c)) < 0 ||
        (rc = make_strand(&c, &law)) < 0 ||
        (rc = nf_io_set_claim(&out, a.out, "predict")) < 0)
        goto failed;
    nf_prediction pr;
    double M = NAN;
    if ((code = number_opt("predict", "--M", M_text, &M))) goto done;
    if ((rc = nf_predict_gamma0(c.lattice.kind, c.lattice.angle, law, M, &pr)) < 0)
        goto failed;
    nf_strand_info in;
    nf_strand_get_info(law, &in);
    double stretch_f = in.L_f / in.L0;
    double lx_ratio = in.law == NF_LAW_MFJC ? in.Lx / in.L_f : NAN;
    int differs = fabs(stretch_f / NF_PREDICT_TABLE_STRETCH_F - 1) > 0.05 ||
                  (in.law == NF_LAW_MFJC &&
                   fabs(lx_ratio / NF_PREDICT_TABLE_LX_OVER_LF - 1) > 0.05) ||
                  in.reference != NF_REF_STRESS_FREE || fmod(c.lattice.angle, 360) != 0;
    memset(&res, 0, sizeof res);
    if (simulate) {
        rc = nf_puretest_run(&c, law, &res, NULL, NULL, NULL, NULL, NULL);
        if (rc < 0) goto failed;
        if (res.outcome < 0) {
            fprintf(stderr, "netfrac: predict --simulate: %s: %s\n",
                    nf_outcome_name(res.outcome), res.message);
            code = EXIT_NO_ANSWER;
            goto done;
        }
    }
    int oom = 0;
    root = cJSON_CreateObject();
    nf_io_json_str(root, "netfrac", NF_VERSION, &oom);
    nf_io_json_str(root, "command", "predict", &oom);
    cJSON *cj = nf_case_to_json(&c);
    if (!cj || !cJSON_AddItemToObject(root, "case", cj)) oom = 1;
    nf_io_json_derived(root, law, &oom);
    cJSON *jp = cJSON_AddObjectToObject(root, "prediction");
    nf_io_json_str(jp, "lattice", nf_lattice_name(c.lattice.kind), &oom);
    nf_io_json_num(jp, "M", pr.M, &oom);
    nf_io_json_str(jp, "M_source", pr.M_given ? "--M" : "lattice closed form", &oom);
    nf_io_json_num(jp, "K2_over_K1", pr.K2_over_K1, &oom);
    nf_io_json_num(jp, "alpha", pr.alpha, &oom);
    nf_io_json_num(jp, "alpha_spread", pr.alpha_spread, &oom);
    nf_io_json_str(jp, "alpha_basis", nf_predict_basis_name(pr.basis), &oom);
    nf_io_json_str(jp, "alpha_source", "src/study/predict.c table; methods.md §8", &oom);
    nf_io_json_num(jp, "table_stretch_f", NF_PREDICT_TABLE_STRETCH_F, &oom);
    nf_io_json_num(jp, "table_Lx_over_Lf", NF_PREDICT_TABLE_LX_OVER_LF, &oom);
    nf_io_json_num(jp, "strand_stretch_f", stretch_f, &oom);
    nf_io_json_num(jp, "strand_Lx_over_Lf", lx_ratio, &oom);
    nf_io_json_str(jp, "outside_table_conditions", differs ? "true" : "false", &oom);
    nf_io_json_num(jp, "gamma0", pr.gamma0, &oom);
    nf_io_json_num(jp, "gamma0_lo", pr.gamma0_lo, &oom);
    nf_io_json_num(jp, "gamma0_hi", pr.gamma0_hi, &oom);
    nf_io_json_num(jp, "gamma0_lake_thomas", pr.gamma0_LT, &oom);
    nf_io_json_num(jp, "ratio_to_lake_thomas", pr.ratio_to_LT, &oom);
    if (simulate) {
        /* the run's results (results.h), with the sample's layers */
        static const nf_result_id before[] = {NF_RESULT_GAMMA0, NF_RESULT_ALPHA,
                                              NF_RESULT_H_C_OVER_H0,
                                              NF_RESULT_LAKE_THOMAS_RATIO};
        static const nf_result_id after[] = {NF_RESULT_NODES, NF_RESULT_WALL_TIME_S,
                                             NF_RESULT_OUTCOME};
        cJSON *js = cJSON_AddObjectToObject(root, "simulation");
        for (size_t j = 0; j < sizeof before / sizeof *before; j++)
            nf_results_add(js, before[j], &c, &res, &oom);
        nf_io_json_int(js, "layers", c.lattice.layers, &oom);
        for (size_t j = 0; j < sizeof after / sizeof *after; j++)
            nf_results_add(js, after[j], &c, &res, &oom);
        nf_io_json_num(js, "gamma0_over_predicted", res.gamma0 / pr.gamma0, &oom);
    }
    if (oom) {
        rc = nf_error(NF_ENOMEM, "writing predict.json: out of memory");
        goto failed;
    }
    if ((rc = out_begin(&o, a.out, "predict")) < 0 ||
        (rc = out_json(&o, "predict.json", root)) < 0 ||
        (rc = write_case_ini(&o, &c)) < 0 || (rc = out_commit(&o, "predict.json")) < 0)
        goto failed;
    printf("netfrac %s predict: case '%s' (%s lattice, %s strand)\n", NF_VERSION, c.name,
           nf_lattice_name(c.lattice.kind), nf_case_law_name(in.law));
    printf("  f_f, L_f, L0       %.6g [force], %.6g, %.6g [length]\n", pr.f_f, pr.L_f,
           pr.L0);
    printf("  M                  %.6g  [1/length%s] (%s)\n", pr.M,
           nf_lattice_dim(c.lattice.kind) == 3 ? "^2" : "",
           pr.M_given ? "given by --M" : "the lattice's closed form at L0");
    printf("  U_strand           %.6g  [force*length]\n", pr.U_strand);
    if (isnan(pr.K2_over_K1))
        printf("  alpha              %.4g +- %.2g  (no K2/K1 for law = %s: the middle of "
               "the lattice's range over K2/K1 = 1..1e4)\n",
               pr.alpha, pr.alpha_spread, nf_case_law_name(in.law));
    else
        printf("  alpha              %.4g +- %.2g  (K2/K1 = %.4g, %s)\n", pr.alpha,
               pr.alpha_spread, pr.K2_over_K1,
               pr.basis == NF_ALPHA_NEAREST ? "outside 1..1e4: the nearest tabulated"
                                            : "interpolated in log10 K2/K1");
    printf(
        "  gamma0 scaling     %.6g  (%.6g .. %.6g)  = alpha M f_f L_f [force/length]\n",
        pr.gamma0, pr.gamma0_lo, pr.gamma0_hi);
    printf("  gamma0 Lake-Thomas %.6g  = M U_strand  [force/length]\n", pr.gamma0_LT);
    printf("  scaling / LT       %.4g\n", pr.ratio_to_LT);
    if (differs)
        printf("  note               alpha was measured at L_f/L0 = %g, Lx/L_f = %g, "
               "stress-free, angle 0; this strand has L_f/L0 = %.4g, Lx/L_f = %.4g, %s, "
               "angle %g: run --simulate to check\n",
               NF_PREDICT_TABLE_STRETCH_F, NF_PREDICT_TABLE_LX_OVER_LF, stretch_f,
               lx_ratio, nf_case_reference_name(in.reference), c.lattice.angle);
    if (simulate)
        printf(
            "  gamma0 simulated   %.6g  (alpha %.4g, h_c/h0 %.6g, %lld layers, %.3g s): "
            "%.4g x the scaling law\n",
            res.gamma0, res.alpha, res.h_c_over_h0, (long long)c.lattice.layers,
            res.wall_time_s, res.gamma0 / pr.gamma0);
    printf("outputs: %s/predict.json, %s/case.ini\n", a.out, a.out);
    goto done;
failed:
    out_discard(&o);
    code = fail(rc);
done:
    code = end_out(&out, code);
    cJSON_Delete(root);
    nf_strand_destroy(&law);
    free(a.sets);
    return code;
}
