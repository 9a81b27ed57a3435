/* cmd_decay.c - netfrac decay: the pure-shear test to h_c, then the force
 * decay there. */
#include <stdio.h>

#include "netfrac/config.h"
#include "netfrac/decay.h"
#include "netfrac/io.h"
#include "netfrac/lattice.h"
#include "netfrac/petsc_backend.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/version.h"

#include "args.h"
#include "commands.h"
#include "runtest.h"

static const char usage_decay[] =
    "usage: netfrac decay [CASE.ini] [--set section.key=value ...] [--out DIR]\n"
    "\n"
    "Runs the pure-shear test of the case to h_c, then the post-rupture force decay\n"
    "(methods.md §6): with the grip frozen at h_c the bridging strand is replaced by\n"
    "a stiff spring that is lengthened step by step until its force falls below\n"
    "decay.force_tol * f_f. The area under the force-distance curve is the energy\n"
    "released nonlocally (U_nonlocal); U_strand is the local part; their sum is\n"
    "compared with gamma0/M. In 3D every strand equivalent to the bridging one (same\n"
    "stretch at h_c: its images along the crack front) gets its own spring, all\n"
    "lengthened together, and the energies are per strand. Writes DIR/decay.csv,\n"
    "DIR/decay.png, DIR/decay.svg,\n"
    "DIR/case.ini and DIR/results.json ([decay] keys: netfrac keys).\n"
    "\n"
    "  --set section.key=value   override one key (repeatable), e.g.\n"
    "                            --set network.layers=10 --set decay.stiffness=100\n"
    "  --out DIR                 output directory (default: out; created)\n"
    "  -h, --help                this help\n"
    "\n"
    "Exit codes: 0 result, 1 error, 2 invalid input, 3 the test or the decay gave\n"
    "no answer.\n";

/* The decay's summary on stdout; its files are in dir. */
static void print_decay(const nf_case *c, const nf_strand *s, const nf_puretest_result *r,
                        const nf_decay_result *dr, const char *dir) {
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    double fL = in.f_f * in.L_f, U = dr->U_strand + dr->U_nonlocal;
    int n_loop = nf_lattice_n_loop(c->lattice.kind);
    printf("netfrac %s: force decay, case '%s' (%s lattice, %lld layers, %s strand)\n",
           NF_VERSION, c->name, nf_lattice_name(c->lattice.kind),
           (long long)c->lattice.layers, nf_case_law_name(in.law));
    if (dr->end != NF_DECAY_FORCE_TOL) printf("  note               %s\n", dr->message);
    printf("  springs            %lld  (the bridging strand and its equivalents, cut "
           "together; energies per strand)\n",
           (long long)dr->n_springs);
    if (dr->n_springs > 1)
        printf("  spread             %.3g L_f  (largest |D_q - D| over the decay)\n",
               dr->D_spread / in.L_f);
    printf("  U_strand           %.6g f_f L_f  (local)\n", dr->U_strand / fL);
    printf("  U_nonlocal         %.6g f_f L_f  (area under the decay)\n",
           dr->U_nonlocal / fL);
    printf("  U_total            %.6g f_f L_f\n", U / fL);
    printf("  gamma0/M           %.6g f_f L_f  (relative difference %+.3g)\n",
           r->gamma0_over_M / fL, (U - r->gamma0_over_M) / r->gamma0_over_M);
    printf("  end distance       %.6g L_f  (n_loop - 1 = %d)\n",
           dr->end_distance / in.L_f, n_loop - 1);
    printf("  relaxation length  %.6g L_f  (n_loop - 2 = %d)\n",
           dr->relaxation_length / in.L_f, n_loop - 2);
    printf(
        "  energy balance     %.2g  (|network energy drop - area| / area; tol %.0e%s)\n",
        dr->balance_error, NF_DECAY_BALANCE_TOL,
        dr->balance_error <= NF_DECAY_BALANCE_TOL ? "" : ", NOT MET");
    printf("  spring stiffness   %.6g [force/length] = %g x the strand's dF/dL\n",
           dr->k_spring, c->decay.stiffness);
    printf("  steps              %lld (%lld retried), %lld Newton iterations\n",
           (long long)dr->steps, (long long)dr->rejected,
           (long long)dr->stats.newton_iterations);
    printf("  wall time          %.3g s (pure-shear test %.3g s)\n",
           r->wall_time_s + dr->wall_time_s, r->wall_time_s);
    printf("outputs: %s/results.json, %s/decay.csv, %s/decay.png, %s/decay.svg, "
           "%s/case.ini\n",
           dir, dir, dir, dir, dir);
}

int cmd_decay(int argc, char **argv) {
    const char *dir = "out";
    const cli_opt opts[] = {CLI_OPT_SET, CLI_OPT_OUT(&dir), CLI_OPT_END};
    const cli_spec spec = {"decay", usage_decay, opts, 1, CLI_CASE};
    test_run t = {0};
    nf_decay_result dr;
    nf_decay_curve curve = {0};
    progress_ctx pc = progress_start(nf_petsc_rank() != 0);
    int code = EXIT_RESULT;
    if (!cli_parse(&spec, argc, argv, &t.a, &code)) goto done;
    int rc = test_open(&t);
    if (rc >= 0 && nf_petsc_rank() == 0) rc = nf_io_set_claim(&t.out, dir, "decay");
    if (rc >= 0)
        rc = nf_puretest_run(&t.c, t.s, &t.r, NULL, NULL, &t.critical, progress, &pc);
    progress_end(&pc);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if (t.r.outcome != NF_OUTCOME_RUPTURE) {
        fprintf(stderr, "netfrac: %s: %s%s\n", nf_outcome_name(t.r.outcome), t.r.message,
                t.r.outcome > 0 ? " (the decay needs a rupture at h_c)" : "");
        code = EXIT_NO_ANSWER;
        goto done;
    }
    rc = nf_decay_run(&t.critical, t.r.critical_strand, t.s, &t.c, &dr, &curve);
    if (rc < 0) {
        code = fail(rc);
        goto done;
    }
    if (dr.end < 0) {
        fprintf(stderr, "netfrac: decay %s: %s\n", nf_decay_end_name(dr.end), dr.message);
        code = EXIT_NO_ANSWER;
        goto done;
    }
    if ((rc = nf_decay_write(dir, &t.c, t.s, &t.r, &dr, &curve)) < 0) {
        code = fail(rc);
        goto done;
    }
    print_decay(&t.c, t.s, &t.r, &dr, dir);
    code = EXIT_RESULT;
done:
    nf_decay_curve_free(&curve);
    code = test_close(&t, code);
    return code;
}
