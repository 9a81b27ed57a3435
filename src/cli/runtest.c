/* runtest.c - the pure-shear test as the commands run it (runtest.h). */
#include "runtest.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/clock.h"
#include "netfrac/lattice.h"
#include "netfrac/petsc_backend.h"
#include "netfrac/status.h"
#include "netfrac/version.h"

#include "args.h"

enum { PROGRESS_LOG_INTERVAL_S = 60 }; /* between two plain lines in a log */

progress_ctx progress_start(int quiet) {
    progress_ctx p = {0};
    if (quiet) return p;
    p.tty = isatty(STDERR_FILENO);
    p.log = !p.tty;
    p.t0 = p.t_last = nf_clock();
    return p;
}

void progress(void *ctx, const char *phase, double h_over_h0, double stretch_max) {
    progress_ctx *p = ctx;
    if (p->tty) {
        fprintf(stderr, "\r %s  h/h0 = %.4f  max L/L_f = %.4f\033[K", phase, h_over_h0,
                stretch_max);
        p->shown = 1;
    } else if (p->log) {
        const double t = nf_clock();
        if (t - p->t_last < PROGRESS_LOG_INTERVAL_S) return;
        p->t_last = t;
        fprintf(stderr, "netfrac: %.0f s: %s  h/h0 = %.6f  max L/L_f = %.6f\n", t - p->t0,
                phase, h_over_h0, stretch_max);
        fflush(stderr);
    }
}

void progress_end(const progress_ctx *p) {
    if (p->shown) fprintf(stderr, "\r\033[K");
}

int test_open(test_run *t) {
    int rc = load_case(t->a.pos[0], &t->a, &t->c);
    if (rc >= 0) rc = make_strand(&t->c, &t->s);
    return rc;
}

int test_close(test_run *t, int code) {
    code = end_out(&t->out, code);
    nf_curve_free(&t->notched);
    nf_curve_free(&t->unnotched);
    nf_state_free(&t->critical);
    nf_strand_destroy(&t->s);
    cli_args_free(&t->a);
    return code;
}

void print_summary(const nf_case *c, const nf_strand_info *in,
                   const nf_puretest_result *r, const char *out) {
    const nf_solver_stats *a = &r->notched_stats, *b = &r->unnotched_stats;
    printf("netfrac %s: case '%s' (%s lattice, %lld layers, %s strand)\n", NF_VERSION,
           c->name, nf_lattice_name(c->lattice.kind), (long long)c->lattice.layers,
           nf_case_law_name(in->law));
    if (nf_lattice_dim(c->lattice.kind) == 3) {
        nf_lattice_params lp = c->lattice;
        lp.L0 = in->L0;
        printf("  3D sample          crack plane (%d %d %d), front [%d %d %d], angle %g; "
               "%lld period(s) of %.6g along z, z faces %s\n",
               lp.plane[0], lp.plane[1], lp.plane[2], lp.front[0], lp.front[1],
               lp.front[2], lp.angle, (long long)lp.thickness, nf_lattice_z_period(&lp),
               lp.z_faces == NF_Z_FREE ? "free" : "periodic");
    }
    if (r->outcome != NF_OUTCOME_RUPTURE)
        printf("  outcome            %s: %s\n", nf_outcome_name(r->outcome), r->message);
    printf("  gamma0             %.6g  [force/length]\n", r->gamma0);
    printf("  M                  %.6g  [1/length%s]\n", r->M, r->t0 > 0 ? "^2" : "");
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

int run_test(nf_case *c, nf_strand *s, nf_puretest_result *r, nf_curve *notched,
             nf_curve *unnotched, nf_state *critical, nf_checkpoint *ck) {
    /* with MPI every rank runs the same test; rank 0 alone speaks */
    const int quiet = nf_petsc_rank() != 0;
    progress_ctx pc = progress_start(quiet);
    memset(r, 0, sizeof *r);
    int rc = nf_puretest_run_checkpointed(c, s, r, notched, unnotched, critical, progress,
                                          &pc, ck);
    progress_end(&pc);
    if (rc < 0) return quiet ? (rc == NF_EINVAL ? EXIT_USAGE : EXIT_ERROR) : fail(rc);
    if (r->outcome < 0) {
        if (!quiet)
            fprintf(stderr, "netfrac: %s: %s\n", nf_outcome_name(r->outcome), r->message);
        return EXIT_NO_ANSWER;
    }
    if (r->outcome == NF_OUTCOME_NONE) {
        fprintf(stderr, "netfrac: error: the test ended without an outcome (a bug)\n");
        return EXIT_ERROR;
    }
    return 0;
}

int run_critical(const char *cmd, nf_case *c, nf_strand *s, nf_puretest_result *r,
                 nf_curve *notched, nf_curve *unnotched, nf_state *critical) {
    int code = run_test(c, s, r, notched, unnotched, critical, NULL);
    if (code) return code;
    if (r->outcome != NF_OUTCOME_RUPTURE || !critical->net) {
        fprintf(stderr, "netfrac: %s: no critical state to %s (%s)\n", cmd,
                !strcmp(cmd, "figures") ? "draw" : "export", nf_outcome_name(r->outcome));
        return EXIT_NO_ANSWER;
    }
    return 0;
}
