/* cmd_run.c - netfrac run: the pure-shear test of one case, with checkpoints. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/petsc_backend.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#include "args.h"
#include "commands.h"
#include "runtest.h"

static const char usage_run[] =
    "usage: netfrac run [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "                   [--resume]\n"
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
    "  --resume                  continue from DIR/checkpoint.bin (if there is\n"
    "                            none: start from the beginning)\n"
    "  -h, --help                this help\n"
    "\n"
    "Checkpoints (solver.backend = cholmod): while the samples load, the run\n"
    "writes DIR/checkpoint.bin every solver.checkpoint_every seconds (default 60;\n"
    "0: only on a signal) and on SIGTERM or SIGINT (then it stops at the next load\n"
    "step and exits 143 or 130). The same command with --resume continues\n"
    "from it and gives the result of an uninterrupted run (bit for bit with the\n"
    "same solver.threads); a checkpoint of another case or size, or a truncated or\n"
    "corrupt one, is refused (exit 2). A run that ends removes its checkpoint.\n"
    "\n"
    "With --set solver.backend=petsc under mpirun/srun the equilibria are solved\n"
    "by PETSc over the ranks; PETSc's options (-ksp_*, -pc_*, -mat_*, -mg_*,\n"
    "-log_view, ...) after the case file go to PETSc (doc/cluster.md).\n"
    "\n"
    "Exit codes: 0 result, 1 error, 2 invalid input, 3 the test gave no answer,\n"
    "130 interrupted by SIGINT, 143 by SIGTERM (checkpoint written).\n";

/* run: SIGTERM / SIGINT ask the test to write its checkpoint and stop at the
 * next load step; a second signal ends the process at once (the default). */
static volatile sig_atomic_t stop_signal;

static void on_stop_signal(int sig) {
    stop_signal = sig;
    signal(sig, SIG_DFL);
}

/* NF_TEST_STOP_AFTER_STEPS=N (a hidden test hook): interrupt the run, as
 * SIGTERM would, once the samples have taken N load steps. */
static int64_t test_stop_after_steps(void) {
    const char *v = getenv("NF_TEST_STOP_AFTER_STEPS");
    char *end;
    long long n = v ? strtoll(v, &end, 10) : 0;
    return v && v[0] && !*end && n > 0 ? (int64_t)n : 0;
}

/* Checkpoints of the run of c into dir (CHOLMOD: one process): ck filled,
 * SIGTERM / SIGINT caught. Returns 0 or an exit code. */
static int arm_checkpoints(nf_checkpoint *ck, const nf_case *c, const char *dir,
                           int resume) {
    ck->dir = dir;
    ck->every_s = c->solver.checkpoint_every;
    ck->resume = resume;
    ck->stop = &stop_signal;
    ck->stop_after_steps = test_stop_after_steps();
    int rc = nf_case_hash(c, &ck->case_hash);
    if (rc < 0) return fail(rc);
    stop_signal = 0;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = SA_RESTART; /* the writes of the results go on */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
    if (resume) {
        char path[NF_PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", dir, NF_CHECKPOINT_FILE);
        if (access(path, F_OK) != 0 && errno == ENOENT)
            fprintf(stderr, "netfrac: --resume: no %s: starting from the beginning\n",
                    path);
    }
    return 0;
}

int cmd_run(int argc, char **argv) {
    const char *dir = "out";
    int resume = 0;
    const cli_opt opts[] = {CLI_OPT_SET, CLI_OPT_OUT(&dir),
                            CLI_OPT_FLAG("--resume", &resume), CLI_OPT_END};
    const cli_spec spec = {"run", usage_run, opts, 1, CLI_CASE};
    test_run t = {0};
    nf_strand_info info;
    nf_checkpoint ck = {0};
    int checkpoints = 0, code = EXIT_RESULT;
    if (!cli_parse(&spec, argc, argv, &t.a, &code)) goto done;
    int rc = load_case(t.a.pos[0], &t.a, &t.c);
    if (rc >= 0 && nf_petsc_size() > 1 && t.c.solver.backend != NF_BACKEND_PETSC)
        rc = nf_error(NF_EINVAL,
                      "%d MPI ranks with solver.backend = cholmod: every rank "
                      "would solve the whole case; set solver.backend = petsc",
                      nf_petsc_size());
    if (rc >= 0 && resume && t.c.solver.backend != NF_BACKEND_CHOLMOD)
        rc = nf_error(NF_EINVAL, "--resume: checkpoints need solver.backend = cholmod");
    if (rc >= 0) rc = make_strand(&t.c, &t.s);
    /* checkpoints (CHOLMOD: one process) go to the output directory */
    checkpoints = rc >= 0 && t.c.solver.backend == NF_BACKEND_CHOLMOD;
    /* the output folder is refused or owned before the run (rank 0 writes) */
    if (rc >= 0 && nf_petsc_rank() == 0) rc = nf_io_set_claim(&t.out, dir, "run");
    if (rc < 0) {
        code =
            nf_petsc_rank() == 0 ? fail(rc) : (rc == NF_EINVAL ? EXIT_USAGE : EXIT_ERROR);
        goto done;
    }
    if (checkpoints && (code = arm_checkpoints(&ck, &t.c, dir, resume))) goto done;
    code = run_test(&t.c, t.s, &t.r, t.c.write_curves ? &t.notched : NULL,
                    t.c.write_curves ? &t.unnotched : NULL,
                    t.c.write_vtk ? &t.critical : NULL, checkpoints ? &ck : NULL);
    if (ck.resumed) {
        fprintf(stderr,
                "netfrac: resumed from %s/%s (%s at h/h0 = %.9g, written with %lld "
                "thread(s))\n",
                dir, NF_CHECKPOINT_FILE, ck.resumed_phase, ck.resumed_h_over_h0,
                (long long)ck.resumed_threads);
    }
    if (code == EXIT_NO_ANSWER && t.r.outcome == NF_OUTCOME_INTERRUPTED) {
        /* run_test printed the message; the checkpoint stays */
        code = 128 + (stop_signal == SIGINT ? SIGINT : SIGTERM);
        goto done;
    }
    if (code == EXIT_RESULT && nf_petsc_rank() == 0) { /* rank 0 writes the outputs */
        rc = nf_io_write_run(dir, &t.c, t.s, &t.r, t.c.write_curves ? &t.notched : NULL,
                             t.c.write_curves ? &t.unnotched : NULL,
                             t.c.write_vtk ? &t.critical : NULL);
        if (rc < 0) {
            code = fail(rc);
            goto done;
        }
        nf_strand_get_info(t.s, &info);
        print_summary(&t.c, &info, &t.r, dir);
    }
    /* a run that ended (a result or none) leaves no checkpoint; after an error
       the last one stays, to resume from */
    if (checkpoints && (code == EXIT_RESULT || code == EXIT_NO_ANSWER) &&
        (rc = nf_checkpoint_remove(dir)) < 0)
        code = fail(rc);
done:
    if (checkpoints) {
        signal(SIGTERM, SIG_DFL);
        signal(SIGINT, SIG_DFL);
    }
    code = test_close(&t, code);
    return code;
}
