/* main.c - the netfrac command line: argv -> case -> run -> exit code.
 *
 * The only file that prints to the terminal or decides the exit code:
 *   0 a result (files written), 1 an error that is not the input's fault
 *   (I/O, memory, solver, bug), 2 invalid input or usage, 3 the test ran but
 *   gave no answer (no rupture, divergence, no stable minimum; nothing
 *   written). Errors print one line "netfrac: error: <message>" to stderr.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/decay.h"
#include "netfrac/io.h"
#include "netfrac/lattice.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/version.h"

enum { EXIT_RESULT = 0, EXIT_ERROR = 1, EXIT_USAGE = 2, EXIT_NO_ANSWER = 3 };

#define DEFAULT_OUT    "out"
#define DEFAULT_POINTS 201

static const char usage_main[] =
    "usage: netfrac COMMAND [ARGS]\n"
    "\n"
    "Simulates the pure-shear fracture test on a network of nonlinear strands and\n"
    "reports the intrinsic fracture energy gamma0, gamma0/M and alpha = gamma0/(M f_f "
    "L_f).\n"
    "\n"
    "commands:\n"
    "  run [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "                    run the test; results in DIR (default: out)\n"
    "  strand [CASE.ini] [--set section.key=value ...] [--points N]\n"
    "                    tabulate the strand law as CSV (L,f,k,u) on stdout\n"
    "  decay [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "                    post-rupture force decay: local vs nonlocal energy\n"
    "  keys              list every case-file key with default, unit and range\n"
    "\n"
    "options:\n"
    "  -h, --help        this help (netfrac COMMAND --help: help on COMMAND)\n"
    "  --version         print the version\n"
    "\n"
    "Without CASE.ini the built-in default case is used (see examples/default.ini).\n"
    "Exit codes: 0 result, 1 error, 2 invalid input or usage, 3 no answer.\n";

static const char usage_run[] =
    "usage: netfrac run [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "\n"
    "Reads the case (built-in default without CASE.ini), applies the --set\n"
    "overrides in order, loads the notched sample to the critical height h_c at\n"
    "which the first strand reaches L_f, integrates the un-notched twin to h_c and\n"
    "writes DIR/results.json, DIR/case.ini and (output.curves = true)\n"
    "DIR/notched.csv, DIR/unnotched.csv. A run without an answer writes nothing.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable), e.g.\n"
    "                            --set network.layers=8 --set strand.f_f=2\n"
    "  --out DIR                 output directory (default: out; created)\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 result, 1 error, 2 invalid input, 3 the test gave no answer.\n";

static const char usage_strand[] =
    "usage: netfrac strand [CASE.ini] [--set section.key=value ...] [--points N]\n"
    "\n"
    "Prints the strand law of the case as CSV with columns L,f,k,u (length, force,\n"
    "stiffness df/dL, energy from L0) and N rows (default 201) evenly spaced from\n"
    "L0 (stress-free) or just above 0 (prestressed) to the rupture length L_f.\n"
    "\n"
    "  --set section.key=value   override one key (repeatable)\n"
    "  --points N                number of rows, N >= 2\n"
    "  -h, --help                this help\n";

static const char usage_decay[] =
    "usage: netfrac decay [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "\n"
    "Runs the pure-shear test of the case to h_c, then the post-rupture force decay\n"
    "(methods.md §6): with the grip frozen at h_c the bridging strand is replaced by\n"
    "a stiff spring that is lengthened step by step until its force falls below\n"
    "decay.force_tol * f_f. The area under the force-distance curve is the energy\n"
    "released nonlocally (U_nonlocal); U_strand is the local part; their sum is\n"
    "compared with gamma0/M. Writes DIR/decay.csv, DIR/decay.png, DIR/decay.svg,\n"
    "DIR/case.ini and DIR/results.json ([decay] keys: netfrac keys).\n"
    "\n"
    "  --set section.key=value   override one key (repeatable), e.g.\n"
    "                            --set network.layers=10 --set decay.stiffness=100\n"
    "  --out DIR                 output directory (default: out; created)\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 result, 1 error, 2 invalid input, 3 the test or the decay gave\n"
    "no answer.\n";

static const char usage_keys[] =
    "usage: netfrac keys\n"
    "\n"
    "Lists every key of a case file: section.key, type, default, unit, allowed\n"
    "values and meaning.\n";

typedef struct cli_args {
    const char *case_path; /* NULL: built-in default case */
    const char **sets;     /* size n_sets */
    int n_sets;
    const char *out;
    long long points;
    int help;
} cli_args;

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
                      int allow_out, int allow_points, cli_args *a) {
    int only_positional = 0;
    a->case_path = NULL;
    a->n_sets = 0;
    a->out = DEFAULT_OUT;
    a->points = DEFAULT_POINTS;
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
            } else if (allow_points &&
                       ((v = option_value("--points", argc, argv, &i, &missing)) ||
                        missing)) {
                char *end;
                if (missing) return usage_error(cmd, "option '%s' needs a number", arg);
                a->points = strtoll(v, &end, 10);
                if (!v[0] || *end || a->points < 2)
                    return usage_error(cmd, "--points '%s': expected an integer >= 2", v);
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

typedef struct progress_ctx {
    int tty;   /* stderr is a terminal */
    int shown; /* a progress line is on screen */
} progress_ctx;

static void progress(void *ctx, const char *phase, double h_over_h0, double stretch_max) {
    progress_ctx *p = ctx;
    if (!p->tty) return;
    fprintf(stderr, "\r %s  h/h0 = %.4f  max L/L_f = %.4f\033[K", phase, h_over_h0,
            stretch_max);
    p->shown = 1;
}

static void print_summary(const nf_case *c, const nf_strand_info *in,
                          const nf_puretest_result *r, const char *out) {
    const nf_solver_stats *a = &r->notched_stats, *b = &r->unnotched_stats;
    printf("netfrac %s: case '%s' (%s lattice, %lld layers, %s strand)\n", NF_VERSION,
           c->name,
           c->lattice.kind == NF_LATTICE_TRIANGULAR ? "triangular"
           : c->lattice.kind == NF_LATTICE_SQUARE   ? "square"
                                                    : "hexagonal",
           (long long)c->lattice.layers, nf_case_law_name(in->law));
    if (r->outcome != NF_OUTCOME_RUPTURE)
        printf("  outcome            %s: %s\n", nf_outcome_name(r->outcome), r->message);
    printf("  gamma0             %.6g  [force/length]\n", r->gamma0);
    printf("  M                  %.6g  [1/length]\n", r->M);
    printf("  gamma0/M           %.6g  [force*length]\n", r->gamma0_over_M);
    printf("  alpha              %.6g  = gamma0/(M f_f L_f)\n", r->alpha);
    printf("  h_c/h0             %.8g  (relative uncertainty %.2g)\n", r->h_c_over_h0,
           r->h_c_rel_uncertainty);
    printf("  U_strand           %.6g  [force*length]\n", r->U_strand);
    printf("  Lake-Thomas ratio  %.6g  = gamma0/(M U_strand)\n", r->lake_thomas_ratio);
    printf("  nodes, strands     %lld, %lld\n", (long long)r->nodes,
           (long long)r->strands);
    printf("  load steps         %lld\n", (long long)(a->load_steps + b->load_steps));
    printf("  Newton iterations  %lld\n",
           (long long)(a->newton_iterations + b->newton_iterations));
    printf("  factorisations     %lld\n",
           (long long)(a->factorizations + b->factorizations));
    printf("  wall time          %.3g s\n", r->wall_time_s);
    printf("  reference state    %s\n", nf_case_reference_name(in->reference));
    printf("outputs: %s/results.json, %s/case.ini", out, out);
    if (c->write_curves) printf(", %s/notched.csv, %s/unnotched.csv", out, out);
    if (c->write_vtk) printf(", %s/critical.vtu", out);
    printf("\n");
}

static int cmd_run(int argc, char **argv) {
    cli_args a;
    nf_case c;
    nf_strand *s = NULL;
    nf_strand_info info;
    nf_puretest_result r;
    nf_curve notched = {0}, unnotched = {0};
    nf_state critical = {0};
    progress_ctx pc = {isatty(STDERR_FILENO), 0};
    int code = parse_args("run", argc, argv, 1, 1, 0, &a);
    if (code || a.help) {
        if (!code) fputs(usage_run, stdout);
        goto done;
    }
    int rc = load_case(&a, &c);
    if (rc >= 0) rc = make_strand(&c, &s);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    memset(&r, 0, sizeof r);
    rc = nf_puretest_run(&c, s, &r, c.write_curves ? &notched : NULL,
                         c.write_curves ? &unnotched : NULL, c.write_vtk ? &critical : NULL,
                         progress, &pc);
    if (pc.shown) fprintf(stderr, "\r\033[K");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if (r.outcome < 0) {
        fprintf(stderr, "netfrac: %s: %s\n", nf_outcome_name(r.outcome), r.message);
        code = EXIT_NO_ANSWER;
        goto done;
    }
    if (r.outcome == NF_OUTCOME_NONE) {
        fprintf(stderr, "netfrac: error: the test ended without an outcome (a bug)\n");
        code = EXIT_ERROR;
        goto done;
    }
    rc = nf_io_write_run(a.out, &c, s, &r, c.write_curves ? &notched : NULL,
                         c.write_curves ? &unnotched : NULL, c.write_vtk ? &critical : NULL);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    nf_strand_get_info(s, &info);
    print_summary(&c, &info, &r, a.out);
    code = EXIT_RESULT;
done:
    nf_curve_free(&notched);
    nf_curve_free(&unnotched);
    nf_state_free(&critical);
    nf_strand_destroy(&s);
    free(a.sets);
    return code;
}

/* netfrac decay: the pure-shear test to h_c, then the force decay there. */
static int cmd_decay(int argc, char **argv) {
    cli_args a;
    nf_case c;
    nf_strand *s = NULL;
    nf_strand_info in;
    nf_puretest_result r;
    nf_decay_result dr;
    nf_decay_curve curve = {0};
    nf_state critical = {0};
    progress_ctx pc = {isatty(STDERR_FILENO), 0};
    int code = parse_args("decay", argc, argv, 1, 1, 0, &a);
    if (code || a.help) {
        if (!code) fputs(usage_decay, stdout);
        goto done;
    }
    int rc = load_case(&a, &c);
    if (rc >= 0) rc = make_strand(&c, &s);
    if (rc >= 0) rc = nf_puretest_run(&c, s, &r, NULL, NULL, &critical, progress, &pc);
    if (pc.shown) fprintf(stderr, "\r\033[K");
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if (r.outcome != NF_OUTCOME_RUPTURE) {
        fprintf(stderr, "netfrac: %s: %s%s\n", nf_outcome_name(r.outcome), r.message,
                r.outcome > 0 ? " (the decay needs a rupture at h_c)" : "");
        code = EXIT_NO_ANSWER;
        goto done;
    }
    rc = nf_decay_run(&critical, r.critical_strand, s, &c, &dr, &curve);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if (dr.end < 0) {
        fprintf(stderr, "netfrac: decay %s: %s\n", nf_decay_end_name(dr.end), dr.message);
        code = EXIT_NO_ANSWER;
        goto done;
    }
    if ((rc = nf_decay_write(a.out, &c, s, &r, &dr, &curve)) < 0) {
        code = fail(rc);
        goto done;
    }
    nf_strand_get_info(s, &in);
    double fL = in.f_f * in.L_f, U = dr.U_strand + dr.U_nonlocal;
    int n_loop = nf_lattice_n_loop(c.lattice.kind);
    printf("netfrac %s: force decay, case '%s' (%s lattice, %lld layers, %s strand)\n",
           NF_VERSION, c.name, nf_lattice_name(c.lattice.kind), (long long)c.lattice.layers,
           nf_case_law_name(in.law));
    if (dr.end != NF_DECAY_FORCE_TOL) printf("  note               %s\n", dr.message);
    printf("  U_strand           %.6g f_f L_f  (local)\n", dr.U_strand / fL);
    printf("  U_nonlocal         %.6g f_f L_f  (area under the decay)\n", dr.U_nonlocal / fL);
    printf("  U_total            %.6g f_f L_f\n", U / fL);
    printf("  gamma0/M           %.6g f_f L_f  (relative difference %+.3g)\n",
           r.gamma0_over_M / fL, (U - r.gamma0_over_M) / r.gamma0_over_M);
    printf("  end distance       %.6g L_f  (n_loop - 1 = %d)\n", dr.end_distance / in.L_f,
           n_loop - 1);
    printf("  relaxation length  %.6g L_f  (n_loop - 2 = %d)\n",
           dr.relaxation_length / in.L_f, n_loop - 2);
    printf("  energy balance     %.2g  (|network energy drop - area| / area; tol %.0e%s)\n",
           dr.balance_error, NF_DECAY_BALANCE_TOL,
           dr.balance_error <= NF_DECAY_BALANCE_TOL ? "" : ", NOT MET");
    printf("  spring stiffness   %.6g [force/length] = %g x the strand's dF/dL\n",
           dr.k_spring, c.decay.stiffness);
    printf("  steps              %lld (%lld retried), %lld Newton iterations\n",
           (long long)dr.steps, (long long)dr.rejected,
           (long long)dr.stats.newton_iterations);
    printf("  wall time          %.3g s (pure-shear test %.3g s)\n",
           r.wall_time_s + dr.wall_time_s, r.wall_time_s);
    printf("outputs: %s/results.json, %s/decay.csv, %s/decay.png, %s/decay.svg, %s/case.ini\n",
           a.out, a.out, a.out, a.out, a.out);
    code = EXIT_RESULT;
done:
    nf_decay_curve_free(&curve);
    nf_state_free(&critical);
    nf_strand_destroy(&s);
    free(a.sets);
    return code;
}

static int cmd_strand(int argc, char **argv) {
    cli_args a;
    nf_case c;
    nf_strand *s = NULL;
    int code = parse_args("strand", argc, argv, 1, 0, 1, &a);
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
    int code = parse_args("keys", argc, argv, 0, 0, 0, &a);
    if (!code) {
        if (a.help)
            fputs(usage_keys, stdout);
        else
            nf_case_print_keys(stdout);
    }
    free(a.sets);
    return code;
}

int main(int argc, char **argv) {
    int code;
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
    } else if (!strcmp(cmd, "run")) {
        code = cmd_run(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "strand")) {
        code = cmd_strand(argc - 2, argv + 2);
    } else if (!strcmp(cmd, "decay")) {
        code = cmd_decay(argc - 2, argv + 2);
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
    return code;
}
