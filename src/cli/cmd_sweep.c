/* cmd_sweep.c - netfrac sweep: many cases run by worker processes, each one
 * `netfrac run`, recorded as they finish; resumable. */
#include <math.h>
#include <stdio.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/status.h"
#include "netfrac/sweep.h"

#include "args.h"
#include "commands.h"

/* sweep --jobs */
#define MAX_JOBS 1024LL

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

/* sweep --list: the cases, their id and values. */
static void print_cases(const nf_sweep *sw) {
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
}

/* The summary of a sweep into out; returns its exit code. */
static int print_sweep_summary(const nf_sweep_summary *sum, const char *out) {
    char wall[32];
    fmt_duration(sum->wall_time_s, wall, sizeof wall);
    printf(
        "netfrac sweep: %lld cases: %lld recorded earlier, %lld run now (%lld ok, %lld "
        "failed) in %s (%.1f s)\n",
        (long long)sum->total, (long long)sum->skipped, (long long)sum->run,
        (long long)sum->ok, (long long)sum->failed, wall, sum->wall_time_s);
    if (sum->retried)
        printf("netfrac sweep: %lld cases recorded as failed earlier were run again\n",
               (long long)sum->retried);
    if (sum->ignored_lines)
        printf("netfrac sweep: %lld unreadable lines in %s/results.jsonl were ignored\n",
               (long long)sum->ignored_lines, out);
    printf("results: %s/results.csv, %s/results.jsonl\n", out, out);
    if (sum->failed)
        printf(
            "failed cases: see the outcome and reason columns, and %s/cases/ID/log.txt\n",
            out);
    if (sum->interrupted) {
        fprintf(stderr,
                "netfrac: sweep interrupted: %lld of %lld cases recorded; rerun the same "
                "command to resume\n",
                (long long)(sum->skipped + sum->run), (long long)sum->total);
        return EXIT_ERROR;
    }
    if (sum->failed) {
        fprintf(stderr, "netfrac: sweep: %lld of %lld cases failed (exit code %d)\n",
                (long long)sum->failed, (long long)sum->total, EXIT_CASES_FAILED);
        return EXIT_CASES_FAILED;
    }
    return EXIT_RESULT;
}

int cmd_sweep(int argc, char **argv) {
    const char *out = "sweep_out";
    long long jobs = 0;
    int list = 0, code = EXIT_RESULT;
    const cli_opt opts[] = {
        CLI_OPT_FLAG("--list", &list),
        CLI_OPT_TEXT("--out", &out, "--out needs a directory"),
        CLI_OPT_INT("--jobs", &jobs, 1, MAX_JOBS, "--jobs needs a number"), CLI_OPT_END};
    const cli_spec spec = {"sweep", usage_sweep, opts, 1, CLI_HELP_AT_ONCE};
    cli_args a;
    nf_sweep *sw = NULL;
    if (!cli_parse(&spec, argc, argv, &a, &code)) goto done;
    const char *path = a.pos[0];
    if (!path) {
        code = usage_error("sweep", "missing the sweep file SWEEP.ini");
        goto done;
    }
    int rc = nf_sweep_read(path, &sw);
    if (rc < 0 || list) {
        if (list && rc >= 0) print_cases(sw);
        code = rc < 0 ? fail(rc) : EXIT_RESULT;
        goto done;
    }
    char exe[NF_PATH_MAX];
    if ((rc = self_path(exe, sizeof exe)) < 0) {
        code = fail(rc);
        goto done;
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
    code = rc < 0 ? fail(rc) : print_sweep_summary(&sum, out);
done:
    nf_sweep_destroy(&sw);
    cli_args_free(&a);
    return code;
}
