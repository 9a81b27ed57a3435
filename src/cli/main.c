/* main.c - the netfrac command line: argv -> case -> run -> exit code.
 *
 * The only file that prints to the terminal or decides the exit code:
 *   0 a result (files written), 1 an error that is not the input's fault
 *   (I/O, memory, solver, bug), 2 invalid input or usage, 3 the test ran but
 *   gave no answer (no rupture, divergence, no stable minimum; nothing
 *   written), 4 a sweep completed but some of its cases failed (recorded
 *   with their reasons), 130 / 143 `run` interrupted by SIGINT / SIGTERM
 *   (128 + the signal) after writing its checkpoint. Errors print one line
 *   "netfrac: error: <message>" to stderr.
 */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/decay.h"
#include "netfrac/figures.h"
#include "netfrac/fit.h"
#include "netfrac/io.h"
#include "netfrac/lammps.h"
#include "netfrac/lattice.h"
#include "netfrac/petsc_backend.h"
#include "netfrac/puretest.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/sweep.h"
#include "netfrac/version.h"

#include "commands.h"

enum {
    EXIT_RESULT = 0,
    EXIT_ERROR = 1,
    EXIT_USAGE = 2,
    EXIT_NO_ANSWER = 3,
    EXIT_CASES_FAILED = 4 /* sweep: completed, but some cases failed */
};                        /* and 128 + signal: run interrupted (checkpoint written) */

#define DEFAULT_OUT    "out"
#define DEFAULT_POINTS 201
/* strand --points: at most a million rows (a ~50 MB CSV) */
#define MAX_POINTS 1000000LL
/* sweep --jobs */
#define MAX_JOBS 1024LL

static const char usage_main[] =
    "usage: netfrac COMMAND [ARGS]\n"
    "\n"
    "Simulates the pure-shear fracture test on a network of nonlinear strands and\n"
    "reports the intrinsic fracture energy gamma0, gamma0/M and alpha = gamma0/(M f_f "
    "L_f).\n"
    "\n"
    "commands:\n"
    "  run [CASE.ini] [--set section.key=value ...] [--out DIR] [--resume]\n"
    "                    run the test; results in DIR (default: out)\n"
    "  strand [CASE.ini] [--set section.key=value ...] [--points N]\n"
    "                    tabulate the strand law as CSV (L,f,k,u) on stdout\n"
    "  decay [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "                    post-rupture force decay: local vs nonlocal energy\n"
    "  sweep SWEEP.ini [--out DIR] [--jobs N]\n"
    "                    run many cases in parallel; results.csv/.jsonl; resumable\n"
    "  fit RESULTS [--json] [--plots DIR]\n"
    "                    fit alpha of gamma0/M = alpha f_f L_f per lattice\n"
    "  figures [CASE.ini] [--set ...] [--out DIR]\n"
    "                    run the case and draw its figures (PNG, SVG)\n"
    "  export-lammps [CASE.ini] [--set ...] [--out DIR]\n"
    "                    the network at h_c as LAMMPS data, bond table, input\n"
    "  fit-strand CASE.ini [--fit-L0] [--out DIR]\n"
    "                    fit m-FJC K1, K2, Lx to the case's measured strand table\n"
    "  identify CASE.ini CURVE.csv [--w0 W0] [--check-sample] [--out DIR]\n"
    "                    the strand law from a measured un-notched pure-shear curve\n"
    "  predict [CASE.ini] [--simulate] [--table] [--out DIR]\n"
    "                    gamma0 by the scaling law (measured alpha) and Lake-Thomas\n"
    "  keys [--results]  list every case-file key with default, unit and range\n"
    "                    (--results: every field of the results)\n"
    "\n"
    "options:\n"
    "  -h, --help        this help (netfrac COMMAND --help: help on COMMAND)\n"
    "  --version         print the version\n"
    "\n"
    "Without CASE.ini the built-in default case is used (see examples/default.ini).\n"
    "Exit codes: 0 result, 1 error, 2 invalid input or usage, 3 no answer,\n"
    "4 a sweep completed but some of its cases failed, 130/143 a run interrupted\n"
    "by SIGINT/SIGTERM (its checkpoint written: continue with run --resume).\n";

static const char usage_strand[] =
    "usage: netfrac strand [CASE.ini] [--set section.key=value ...] [--points N]\n"
    "\n"
    "Prints the strand law of the case as CSV with columns L,f,k,u (length, force,\n"
    "stiffness df/dL, energy from L0) and N rows (default 201) evenly spaced from\n"
    "L0 (stress-free) or just above 0 (prestressed) to the rupture length L_f.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --points N                number of rows, 2 <= N <= 1000000\n"
    "  -h, --help                this help\n";

static const char usage_keys[] =
    "usage: netfrac keys [--results]\n"
    "\n"
    "Lists every key of a case file: section.key, type, default, unit, allowed\n"
    "values and meaning.\n"
    "\n"
    "  --results   list instead the fields of the results: results.json's\n"
    "              \"results\" (netfrac run), its solver counters, and the columns\n"
    "              of a sweep's results.jsonl / results.csv, each with its type,\n"
    "              unit, meaning and where it is taken from (Markdown tables, as\n"
    "              in doc/usage.md)\n";

typedef struct cli_args {
    const char *case_path; /* NULL: built-in default case */
    const char **sets;     /* size n_sets */
    int n_sets;
    const char *out;
    long long points;
    int resume;  /* run --resume */
    int results; /* keys --results */
    int help;
} cli_args;

/* parse_args: options a command takes besides --set and --out */
enum { OPT_POINTS = 1, OPT_RESUME = 2, OPT_RESULTS = 4 };

__attribute__((format(printf, 2, 3))) static int usage_error(const char *cmd,
                                                             const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "netfrac: ");
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\nTry 'netfrac %s%s--help'.\n", cmd ? cmd : "", cmd ? " " : "");
    return EXIT_USAGE;
}

/* An integer option in [lo, hi] (decimal, nothing after it, no overflow):
 * 0 and *v set, or a usage error naming the option, the value and the range. */
static int int_opt(const char *cmd, const char *name, const char *text, long long lo,
                   long long hi, long long *v) {
    char *end;
    errno = 0;
    long long n = strtoll(text, &end, 10);
    /* digits only, with an optional '-': strtoll also skips leading blanks and
       takes a '+' (' 5', '+5' were accepted) */
    int plain = text[0] == '-' ? text[1] >= '0' && text[1] <= '9'
                               : text[0] >= '0' && text[0] <= '9';
    if (!plain || *end || errno == ERANGE || n < lo || n > hi)
        return usage_error(cmd, "%s '%s': expected an integer in [%lld, %lld]", name,
                           text, lo, hi);
    *v = n;
    return 0;
}

/* Option value: "--opt=value" or "--opt value". NULL if not this option. */
static const char *option_value(const char *opt, int argc, char **argv, int *i,
                                int *missing) {
    size_t n = strlen(opt);
    const char *arg = argv[*i];
    *missing = 0;
    if (strncmp(arg, opt, n) != 0) return NULL;
    if (arg[n] == '=') return arg + n + 1;
    if (arg[n] != '\0') return NULL;
    if (*i + 1 >= argc) {
        *missing = 1;
        return NULL;
    }
    return argv[++*i];
}

/* Parse the arguments after the command. allow_out / allow_points select
 * the options the command takes. Returns 0 or an exit code. */
static int parse_args(const char *cmd, int argc, char **argv, int allow_case,
                      int allow_out, int opts, cli_args *a) {
    int only_positional = 0;
    a->case_path = NULL;
    a->n_sets = 0;
    a->out = DEFAULT_OUT;
    a->points = DEFAULT_POINTS;
    a->resume = 0;
    a->results = 0;
    a->help = 0;
    a->sets = malloc(sizeof *a->sets * (size_t)(argc > 0 ? argc : 1));
    if (!a->sets) {
        fprintf(stderr, "netfrac: error: out of memory\n");
        return EXIT_ERROR;
    }
    for (int i = 0; i < argc; i++) {
        const char *arg = argv[i], *v;
        int missing = 0;
        if (!only_positional && arg[0] == '-' && arg[1] != '\0') {
            if (!strcmp(arg, "--")) {
                only_positional = 1;
            } else if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) {
                a->help = 1;
            } else if (allow_case &&
                       ((v = option_value("--set", argc, argv, &i, &missing)) ||
                        missing)) {
                if (missing) return usage_error(cmd, "option '%s' needs a value", arg);
                a->sets[a->n_sets++] = v;
            } else if (allow_out &&
                       ((v = option_value("--out", argc, argv, &i, &missing)) ||
                        missing)) {
                if (missing || !v[0])
                    return usage_error(cmd, "option '%s' needs a directory", arg);
                a->out = v;
            } else if ((opts & OPT_RESUME) && !strcmp(arg, "--resume")) {
                a->resume = 1;
            } else if ((opts & OPT_RESULTS) && !strcmp(arg, "--results")) {
                a->results = 1;
            } else if ((opts & OPT_POINTS) &&
                       ((v = option_value("--points", argc, argv, &i, &missing)) ||
                        missing)) {
                if (missing) return usage_error(cmd, "option '%s' needs a number", arg);
                int bad = int_opt(cmd, "--points", v, 2, MAX_POINTS, &a->points);
                if (bad) return bad;
            } else {
                fprintf(stderr, "netfrac: unknown option '%s' for 'netfrac %s'\n", arg,
                        cmd);
                fprintf(stderr, "Try 'netfrac %s --help'.\n", cmd);
                return EXIT_USAGE;
            }
            continue;
        }
        if (!allow_case || a->case_path)
            return usage_error(cmd, "unexpected argument '%s'", arg);
        a->case_path = arg;
    }
    return 0;
}

/* Print the recorded error; exit code by status. */
static int fail(int rc) {
    const char *msg = nf_error_message();
    fprintf(stderr, "netfrac: error: %s\n", msg[0] ? msg : nf_status_name(rc));
    return rc == NF_EINVAL ? EXIT_USAGE : EXIT_ERROR;
}

/* Defaults, then the case file, then the overrides in order; validated. */
static int load_case(const cli_args *a, nf_case *c) {
    nf_case_default(c);
    if (a->case_path) NF_TRY(nf_case_read_file(c, a->case_path));
    for (int i = 0; i < a->n_sets; i++)
        NF_TRY(nf_case_set(c, a->sets[i]));
    return nf_case_validate(c);
}

static int make_strand(nf_case *c, nf_strand **s) {
    nf_strand_params sp;
    nf_strand_info info;
    nf_case_strand_params(c, &sp);
    NF_TRY(nf_strand_create(&sp, s));
    nf_strand_get_info(*s, &info);
    c->lattice.L0 = info.L0; /* the lattice spacing is the strand's L0 */
    return NF_OK;
}

static int cmd_strand(int argc, char **argv) {
    cli_args a;
    nf_case c;
    nf_strand *s = NULL;
    int code = parse_args("strand", argc, argv, 1, 0, OPT_POINTS, &a);
    if (code || a.help) {
        if (!code) fputs(usage_strand, stdout);
        goto done;
    }
    int rc = load_case(&a, &c);
    if (rc >= 0) rc = make_strand(&c, &s);
    if (rc >= 0) rc = nf_io_write_strand_csv(s, (int64_t)a.points, stdout);
    code = rc < 0 ? fail(rc) : EXIT_RESULT;
done:
    nf_strand_destroy(&s);
    free(a.sets);
    return code;
}

static int cmd_keys(int argc, char **argv) {
    cli_args a;
    int code = parse_args("keys", argc, argv, 0, 0, OPT_RESULTS, &a);
    if (!code) {
        if (a.help)
            fputs(usage_keys, stdout);
        else if (a.results)
            nf_results_print(stdout);
        else
            nf_case_print_keys(stdout);
    }
    free(a.sets);
    return code;
}

/* ---- sweep, fit, figures, export-lammps -------------------------------------- */

static const char usage_sweep[] =
    "usage: netfrac sweep SWEEP.ini [--out DIR] [--jobs N] [--list]\n"
    "\n"
    "Runs every case of a sweep file: a case file (the usual sections and keys)\n"
    "plus a [sweep] section whose keys are case keys written section.key, each\n"
    "with a list of values separated by commas, lin(a, b, n) or log(a, b, n):\n"
    "\n"
    "    [network]\n"
    "    layers = 16\n"
    "    [sweep]\n"
    "    network.lattice = triangular, square, hexagonal\n"
    "    strand.f_f = log(1e-9, 1, 4)\n"
    "\n"
    "The cases are the cartesian product of the values; every case is checked\n"
    "before anything runs. N worker processes run `netfrac run` on the cases,\n"
    "and each finished case is appended at once to DIR/results.csv and\n"
    "DIR/results.jsonl (its varying keys, gamma0, M, gamma0/M, alpha, h_c/h0,\n"
    "U_strand, the Lake-Thomas ratio, f_f, L_f, the lattice, n_loop, the wall\n"
    "time and the outcome or the reason it failed); each case's own outputs are\n"
    "in DIR/cases/ID. A failed case is recorded and the sweep goes on.\n"
    "Rerunning the same command resumes: cases recorded ok in DIR/results.jsonl\n"
    "are skipped (a case is known by a hash of all its keys); cases recorded as\n"
    "failed are run again, their old lines replaced (one line per case).\n"
    "\n"
    "  --out DIR     results directory (default: sweep_out; created)\n"
    "  --jobs N      worker processes (default: the number of cores)\n"
    "  --list        print the cases (id and values) and exit\n"
    "  -h, --help    this help\n"
    "\n"
    "Exit codes: 0 the sweep completed and every case is ok, 1 error or\n"
    "interrupted (rerun to resume), 2 invalid sweep file or usage, 4 the sweep\n"
    "completed but some cases failed (see the summary and the results).\n";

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

static void fmt_duration(double s, char *buf, size_t n) {
    if (!(s >= 0) || !isfinite(s))
        snprintf(buf, n, "?");
    else if (s < 60)
        snprintf(buf, n, "%.0fs", s);
    else if (s < 3600)
        snprintf(buf, n, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
    else
        snprintf(buf, n, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

typedef struct sweep_view {
    int tty;   /* stderr is a terminal: one progress line, rewritten */
    int shown; /* it is on screen */
} sweep_view;

static void sweep_progress(void *ctx, const nf_sweep_progress *p) {
    sweep_view *v = ctx;
    char el[32], eta[32];
    fmt_duration(p->elapsed_s, el, sizeof el);
    fmt_duration(p->eta_s, eta, sizeof eta);
    if (v->tty) {
        fprintf(stderr,
                "\r sweep: %lld/%lld done (%lld failed), %lld running, %s elapsed, ETA "
                "%s\033[K",
                (long long)p->recorded, (long long)p->total, (long long)p->failed,
                (long long)p->running, el, p->eta_s < 0 ? "?" : eta);
        v->shown = 1;
    } else if (p->id) {
        fprintf(stderr, "netfrac sweep: [%lld/%lld] %s %s (%s elapsed, ETA %s)\n",
                (long long)p->recorded, (long long)p->total, p->id, p->outcome, el, eta);
    }
}

/* The running executable, for the workers. */
static int self_path(char *buf, size_t n) {
    ssize_t len = readlink("/proc/self/exe", buf, n - 1);
    if (len <= 0 || (size_t)len >= n - 1)
        return nf_error(NF_EIO, "cannot find the netfrac executable (/proc/self/exe)");
    buf[len] = '\0';
    return NF_OK;
}

static int cmd_sweep(int argc, char **argv) {
    const char *path = NULL, *out = "sweep_out";
    long jobs = 0;
    int list = 0, code = EXIT_RESULT;
    nf_sweep *sw = NULL;
    for (int i = 0; i < argc; i++) {
        const char *v;
        int missing = 0;
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            fputs(usage_sweep, stdout);
            return EXIT_RESULT;
        } else if (!strcmp(argv[i], "--list")) {
            list = 1;
        } else if ((v = option_value("--out", argc, argv, &i, &missing)) || missing) {
            if (missing || !v[0]) return usage_error("sweep", "--out needs a directory");
            out = v;
        } else if ((v = option_value("--jobs", argc, argv, &i, &missing)) || missing) {
            if (missing) return usage_error("sweep", "--jobs needs a number");
            long long n;
            int bad = int_opt("sweep", "--jobs", v, 1, MAX_JOBS, &n);
            if (bad) return bad;
            jobs = (long)n;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return usage_error("sweep", "unknown option '%s'", argv[i]);
        } else if (path) {
            return usage_error("sweep", "unexpected argument '%s'", argv[i]);
        } else {
            path = argv[i];
        }
    }
    if (!path) return usage_error("sweep", "missing the sweep file SWEEP.ini");
    int rc = nf_sweep_read(path, &sw);
    if (rc < 0) return fail(rc);
    if (list) {
        printf("id");
        for (int a = 0; a < sw->n_axes; a++)
            printf("  %s", sw->axes[a].key);
        printf("\n");
        for (int64_t i = 0; i < sw->n_cases; i++) {
            nf_case c;
            const char *values[NF_SWEEP_MAX_AXES];
            nf_sweep_case(sw, i, &c, values);
            printf("%s", sw->ids[i]);
            for (int a = 0; a < sw->n_axes; a++)
                printf("  %s", values[a]);
            printf("\n");
        }
        nf_sweep_destroy(&sw);
        return EXIT_RESULT;
    }
    char exe[NF_PATH_MAX];
    if ((rc = self_path(exe, sizeof exe)) < 0) {
        nf_sweep_destroy(&sw);
        return fail(rc);
    }
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    if (cores < 1) cores = 1;
    nf_sweep_options o = {out, exe, (int)(jobs > 0 ? jobs : cores), 0, sweep_progress,
                          NULL};
    o.threads_per_case = (int)(cores / o.jobs > 0 ? cores / o.jobs : 1);
    sweep_view view = {isatty(STDERR_FILENO), 0};
    o.ctx = &view;
    printf("netfrac sweep: %s: %lld cases", path, (long long)sw->n_unique);
    if (sw->n_cases > sw->n_unique)
        printf(" (%lld duplicates in the product)",
               (long long)(sw->n_cases - sw->n_unique));
    printf(" over %d keys, %d workers -> %s\n", sw->n_axes, o.jobs, out);
    fflush(stdout);
    nf_sweep_summary sum;
    rc = nf_sweep_run(sw, &o, &sum);
    if (view.shown) fprintf(stderr, "\r\033[K");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    char wall[32];
    fmt_duration(sum.wall_time_s, wall, sizeof wall);
    printf(
        "netfrac sweep: %lld cases: %lld recorded earlier, %lld run now (%lld ok, %lld "
        "failed) in %s (%.1f s)\n",
        (long long)sum.total, (long long)sum.skipped, (long long)sum.run,
        (long long)sum.ok, (long long)sum.failed, wall, sum.wall_time_s);
    if (sum.retried)
        printf("netfrac sweep: %lld cases recorded as failed earlier were run again\n",
               (long long)sum.retried);
    if (sum.ignored_lines)
        printf("netfrac sweep: %lld unreadable lines in %s/results.jsonl were ignored\n",
               (long long)sum.ignored_lines, out);
    printf("results: %s/results.csv, %s/results.jsonl\n", out, out);
    if (sum.failed)
        printf(
            "failed cases: see the outcome and reason columns, and %s/cases/ID/log.txt\n",
            out);
    if (sum.interrupted) {
        fprintf(stderr,
                "netfrac: sweep interrupted: %lld of %lld cases recorded; rerun the same "
                "command to resume\n",
                (long long)(sum.skipped + sum.run), (long long)sum.total);
        code = EXIT_ERROR;
    } else if (sum.failed) {
        fprintf(stderr, "netfrac: sweep: %lld of %lld cases failed (exit code %d)\n",
                (long long)sum.failed, (long long)sum.total, EXIT_CASES_FAILED);
        code = EXIT_CASES_FAILED;
    }
done:
    nf_sweep_destroy(&sw);
    return code;
}

/* fit --json: per lattice its fit, the loop fit and its cases (a case's
 * fields are named as the sweep's columns, results.h); NULL on out of memory. */
static cJSON *fit_json(const nf_fit_data *d, const nf_fit_lattice *lat, int n_lat,
                       const nf_fit_loop *loop) {
    int oom = 0;
    cJSON *root = cJSON_CreateObject();
    for (int j = 0; root && j < n_lat; j++) {
        const nf_fit_lattice *L = &lat[j];
        const nf_fit_result *f = &L->fit;
        cJSON *o = cJSON_AddObjectToObject(root, L->lattice);
        if (!o) oom = 1;
        nf_io_json_num(o, "alpha", f->alpha, &oom);
        nf_io_json_num(o, "r2", f->r2, &oom);
        nf_io_json_int(o, "n", f->n, &oom);
        nf_io_json_num(o, "max_rel_dev", f->max_rel_dev, &oom);
        nf_io_json_num(o, "alpha_ls", f->alpha_ls, &oom);
        nf_io_json_num(o, "r2_ls", f->r2_ls, &oom);
        nf_io_json_num(o, "slope_log", f->slope_log, &oom);
        nf_io_json_num(o, "r2_slope", f->r2_slope, &oom);
        nf_io_json_num(o, "ratio_mean", f->ratio_mean, &oom);
        nf_io_json_num(o, "ratio_sd", f->ratio_sd, &oom);
        nf_io_json_int(o, nf_sweep_column_name(NF_COLUMN_N_LOOP), L->n_loop, &oom);
        nf_io_json_num(o, "alpha_over_n_loop_minus_2",
                       L->n_loop > 2 ? f->alpha / (L->n_loop - 2.0) : NAN, &oom);
        nf_io_json_num(o, "loop_fit_c", loop->c, &oom);
        nf_io_json_num(o, "loop_fit_r2", loop->r2, &oom);
        nf_io_json_num(o, "lake_thomas_ratio_min", L->lt_min, &oom);
        nf_io_json_num(o, "lake_thomas_ratio_mean", L->lt_mean, &oom);
        nf_io_json_num(o, "lake_thomas_ratio_max", L->lt_max, &oom);
        nf_io_json_num(o, "K2_over_K1_min", L->K2_over_K1_min, &oom);
        nf_io_json_num(o, "K2_over_K1_max", L->K2_over_K1_max, &oom);
        cJSON *cases = cJSON_AddArrayToObject(o, "cases");
        if (!cases) oom = 1;
        for (int64_t i = 0; cases && i < d->n; i++) {
            const nf_fit_point *p = &d->p[i];
            if (strcmp(p->lattice, L->lattice)) continue;
            cJSON *c = cJSON_CreateObject();
            if (!c || !cJSON_AddItemToArray(cases, c)) {
                cJSON_Delete(c);
                oom = 1;
                break;
            }
            nf_io_json_str(c, nf_sweep_column_name(NF_COLUMN_ID), p->id, &oom);
            nf_io_json_num(c, nf_sweep_column_name(NF_COLUMN_F_F), p->f_f, &oom);
            nf_io_json_num(c, nf_sweep_column_name(NF_COLUMN_L_F), p->L_f, &oom);
            nf_io_json_num(c, nf_sweep_column_name(NF_COLUMN_K2_OVER_K1), p->K2_over_K1,
                           &oom);
            nf_io_json_num(c, nf_result_name(NF_RESULT_GAMMA0_OVER_M), p->gamma0_over_M,
                           &oom);
            nf_io_json_num(c, nf_result_name(NF_RESULT_ALPHA),
                           p->gamma0_over_M / (p->f_f * p->L_f), &oom);
            nf_io_json_num(c, nf_result_name(NF_RESULT_LAKE_THOMAS_RATIO),
                           p->lake_thomas_ratio, &oom);
        }
    }
    if (oom) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

static int cmd_fit(int argc, char **argv) {
    const char *path = NULL, *plots = NULL;
    int json = 0, code = EXIT_RESULT;
    for (int i = 0; i < argc; i++) {
        const char *v;
        int missing = 0;
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            fputs(usage_fit, stdout);
            return EXIT_RESULT;
        } else if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if ((v = option_value("--plots", argc, argv, &i, &missing)) || missing) {
            if (missing || !v[0]) return usage_error("fit", "--plots needs a directory");
            plots = v;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return usage_error("fit", "unknown option '%s'", argv[i]);
        } else if (path) {
            return usage_error("fit", "unexpected argument '%s'", argv[i]);
        } else {
            path = argv[i];
        }
    }
    if (!path) return usage_error("fit", "missing the results table RESULTS");
    nf_fit_data d;
    nf_fit_lattice *lat = NULL;
    int n_lat = 0;
    nf_fit_loop loop;
    int rc = nf_fit_read(path, &d);
    if (rc < 0) return fail(rc);
    if (d.n == 0) {
        fprintf(stderr,
                "netfrac: fit: '%s' has no usable case (%lld records without a rupture "
                "result, %lld unreadable lines)\n",
                path, (long long)d.excluded, (long long)d.bad_lines);
        nf_fit_data_free(&d);
        return EXIT_NO_ANSWER;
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
            fprintf(stderr, "netfrac: error: out of memory\n");
            code = EXIT_ERROR;
            goto done;
        }
        printf("%s\n", text);
        cJSON_free(text);
        cJSON_Delete(root);
    } else {
        printf("netfrac fit: %s: %lld cases used", path, (long long)d.n);
        if (d.excluded)
            printf(", %lld without a rupture result left out", (long long)d.excluded);
        printf("\n\ngamma0/M = alpha f_f L_f per lattice (alpha: least squares in log "
               "space, "
               "slope 1)\n");
        printf("%-11s %6s %5s %10s %10s %10s %9s %8s %11s  %s\n", "lattice", "n_loop",
               "n", "alpha", "spread_sd", "alpha_ls", "R^2", "slope", "max_rel_dev",
               "Lake-Thomas ratio min/mean/max");
        for (int j = 0; j < n_lat; j++) {
            const nf_fit_lattice *L = &lat[j];
            const nf_fit_result *f = &L->fit;
            printf(
                "%-11s %6d %5lld %10.5g %10.3g %10.5g %9.6f %8.5f %11.3g  %.4g / %.4g / "
                "%.4g\n",
                L->lattice, L->n_loop, (long long)f->n, f->alpha, f->ratio_sd,
                f->alpha_ls, f->r2, f->slope_log, f->max_rel_dev, L->lt_min, L->lt_mean,
                L->lt_max);
        }
        if (loop.n > 0) {
            printf(
                "\nalpha = c (n_loop - 2) through the origin over %lld 2D lattices: c = "
                "%.5g, R^2 = %.5f\n",
                (long long)loop.n, loop.c, loop.r2);
            for (int j = 0; j < n_lat; j++)
                if (lat[j].n_loop > 2)
                    printf("  %-11s alpha/(n_loop - 2) = %.5g\n", lat[j].lattice,
                           lat[j].fit.alpha / (lat[j].n_loop - 2.0));
        }
        printf("\nper case:\n%-16s %-11s %11s %11s %9s %12s %10s %10s\n", "id", "lattice",
               "f_f", "L_f", "K2/K1", "gamma0/M", "alpha", "LT_ratio");
        for (int64_t i = 0; i < d.n; i++) {
            const nf_fit_point *p = &d.p[i];
            printf("%-16s %-11s %11.4g %11.4g %9.4g %12.6g %10.6g %10.5g\n", p->id,
                   p->lattice, p->f_f, p->L_f, p->K2_over_K1, p->gamma0_over_M,
                   p->gamma0_over_M / (p->f_f * p->L_f), p->lake_thomas_ratio);
        }
    }
    if (plots) {
        char fig[NF_PATH_MAX];
        nf_io_set ps; /* the figures: one set in DIR */
        rc = nf_io_set_claim(&ps, plots, "fit");
        if (rc >= 0) rc = nf_io_set_stage(&ps);
        if (rc >= 0 && snprintf(fig, sizeof fig, "%s/collapse", ps.stage) < (int)sizeof fig)
            rc = nf_figure_collapse(&d, lat, n_lat, fig);
        if (rc >= 0 &&
            snprintf(fig, sizeof fig, "%s/alpha_loop", ps.stage) < (int)sizeof fig)
            rc = nf_figure_alpha_loop(lat, n_lat, &loop, fig);
        if (rc >= 0) rc = nf_io_set_commit(&ps, NULL);
        if (ps.dir[0]) {
            int rc2 = nf_io_set_end(&ps, rc >= 0);
            if (rc >= 0) rc = rc2;
        }
        if (rc < 0) {
            code = fail(rc);
            goto done;
        }
        fprintf(json ? stderr : stdout,
                "figures: %s/collapse.{png,svg}, %s/alpha_loop.{png,svg}\n", plots,
                plots);
    }
done:
    free(lat);
    nf_fit_data_free(&d);
    return code;
}

int main(int argc, char **argv) {
    int code;
    nf_petsc_take_options(&argc, argv); /* -ksp_*, -pc_*, -mat_*, ... for PETSc */
    if (argc < 2) {
        fputs(usage_main, stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || !strcmp(cmd, "help")) {
        fputs(usage_main, stdout);
        code = EXIT_RESULT;
    } else if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) {
        printf("netfrac %s\n", NF_VERSION);
        code = EXIT_RESULT;
    } else if (nf_petsc_size() > 1 && strcmp(cmd, "run") != 0) {
        /* every rank would write the same files */
        if (nf_petsc_rank() == 0)
            fprintf(stderr,
                    "netfrac: '%s' runs in one process; of the commands only 'run' "
                    "spreads over MPI ranks (solver.backend = petsc)\n",
                    cmd);
        code = EXIT_USAGE;
    } else if (!strcmp(cmd, "run")) {
        code = cmd_run(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "strand")) {
        code = cmd_strand(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "decay")) {
        code = cmd_decay(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "sweep")) {
        code = cmd_sweep(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "fit")) {
        code = cmd_fit(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "figures")) {
        code = cmd_figures(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "export-lammps")) {
        code = cmd_export_lammps(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "fit-strand")) {
        code = cmd_fit_strand(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "identify")) {
        code = cmd_identify(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "predict")) {
        code = cmd_predict(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "keys")) {
        code = cmd_keys(argc - 2, argv + 2);
    } else {
        fprintf(stderr, "netfrac: unknown command '%s'\nTry 'netfrac --help'.\n", cmd);
        return EXIT_USAGE;
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "netfrac: error: cannot write to standard output\n");
        if (code == EXIT_RESULT) code = EXIT_ERROR;
    }
    nf_petsc_finalize();
    return code;
}
