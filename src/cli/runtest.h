/* runtest.h - the pure-shear test as the commands run it (private to cli/):
 * the progress line on stderr, the messages of a test without an answer and
 * the summary of a run on stdout (run, decay, figures, export-lammps). */
#ifndef NETFRAC_CLI_RUNTEST_H
#define NETFRAC_CLI_RUNTEST_H

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

#include "args.h"

/* What a command that runs the test holds: its arguments, the case (its file
 * and --set keys), its strand, the result, the load curves, the critical
 * state and its output folder; each command fills what it asks for.
 * Zero-initialise, parse into a, then test_open. */
typedef struct test_run {
    cli_args a;
    nf_case c;
    nf_strand *s;
    nf_puretest_result r;
    nf_curve notched, unnotched;
    nf_state critical;
    nf_io_set out; /* claimed by the command */
} test_run;

/* The case of t->a.pos[0] with t->a's --set keys, then its strand; the
 * status of the first that fails. */
int test_open(test_run *t);
/* The end of the command: its output folder ended by end_out (code: the exit
 * code so far), then what t holds freed; returns end_out's exit code. */
int test_close(test_run *t, int code);

/* The progress line: on a terminal one line rewritten in place; into a log
 * file (a batch job, a sweep's run) a plain line at most once a minute, so a
 * long run shows where it is without filling the log. */
typedef struct progress_ctx {
    int tty;       /* stderr is a terminal */
    int log;       /* stderr is a file or pipe: timed plain lines */
    int shown;     /* a progress line is on screen */
    double t0;     /* nf_clock() at the start [s] */
    double t_last; /* when the last plain line was written [s] */
} progress_ctx;

/* quiet: no progress at all (an MPI rank other than 0). */
progress_ctx progress_start(int quiet);
/* An nf_progress_fn; ctx is a progress_ctx. */
void progress(void *ctx, const char *phase, double h_over_h0, double stretch_max);
/* Clear the line on the terminal, if one is shown. */
void progress_end(const progress_ctx *p);

/* Run the pure-shear test with the progress line; prints the outcome when
 * there is no answer. Returns 0 or an exit code. */
int run_test(nf_case *c, nf_strand *s, nf_puretest_result *r, nf_curve *notched,
             nf_curve *unnotched, nf_state *critical, nf_checkpoint *ck);
/* run_test with the critical state (for figures and the export: cmd names
 * the command). */
int run_critical(const char *cmd, nf_case *c, nf_strand *s, nf_puretest_result *r,
                 nf_curve *notched, nf_curve *unnotched, nf_state *critical);
/* A run's summary on stdout; its files are in out. */
void print_summary(const nf_case *c, const nf_strand_info *in,
                   const nf_puretest_result *r, const char *out);

#endif
