/* test_decay.c - the post-rupture force-decay protocol (decay.h, methods.md
 * §6) on tiny networks: the energy balance, insensitivity to the spring's
 * stiffness, the nonlocal release against an independent computation (intact
 * minus cut network at the frozen boundary), the relaxation length, the 3D
 * protocol (every strand equivalent to the bridging one cut), bad inputs,
 * and atomic output files. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fault.h"
#include "netfrac/assembly.h"
#include "netfrac/config.h"
#include "netfrac/decay.h"
#include "netfrac/io.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#include "support.h"

/* Stiffness over a decade: the curve F(D) is the network's, the spring only
 * moves D; what differs is the discretisation (trapezoid error ~1e-5) and
 * D - rest = F/k, so the energies agree to well below this. */
#define STIFFNESS_TOL 1e-5
/* Intact - cut vs u(L_c) + area: the trapezoid error (~1e-6 relative at
 * df_max = 0.01) plus the tail below force_tol = 1e-4 f_f (~1e-8). */
#define INDEPENDENT_TOL 2e-5
/* 3D, 8 layers: U_strand + U_nonlocal vs gamma0/M. A finite-size gap of the
 * tiny sample (2D at 8 layers: -6% to +7%; measured here +6.7% for bcc and
 * diamond, -5.8% for simple cubic); cutting only one of bcc's equivalent
 * strands gave -54%. */
#define SUM_3D_TOL 0.1
/* The per-strand energies of thickness 1 and 2 (periodic z): the same state
 * repeated, so equal up to Newton's tolerance and round-off. */
#define THICKNESS_TOL 1e-6

/* The pure-shear test to h_c with its critical state. */
static void critical_state(const nf_case *c, const nf_strand *s, nf_puretest_result *r,
                           nf_state *crit) {
    int rc = nf_puretest_run(c, s, r, NULL, NULL, crit, NULL, NULL);
    if (rc != NF_OK) fail_msg("%s", nf_error_message());
    if (r->outcome != NF_OUTCOME_RUPTURE)
        fail_msg("outcome %d: %s", r->outcome, r->message);
    assert_non_null(crit->net);
}

/* A case's strand, its pure-shear test to h_c and the critical state. */
typedef struct at_hc {
    nf_strand *s;
    nf_strand_info in;
    nf_puretest_result r;
    nf_state crit;
} at_hc;

static void reach_hc(nf_case *c, at_hc *hc) {
    memset(hc, 0, sizeof *hc);
    hc->s = case_law(c);
    nf_strand_get_info(hc->s, &hc->in);
    critical_state(c, hc->s, &hc->r, &hc->crit);
}

static void at_hc_free(at_hc *hc) {
    nf_state_free(&hc->crit);
    nf_strand_destroy(&hc->s);
}

static void decay(const nf_state *crit, int64_t strand, const nf_strand *s,
                  const nf_case *c, nf_decay_result *d, nf_decay_curve *cv) {
    int rc = nf_decay_run(crit, strand, s, c, d, cv);
    if (rc != NF_OK) fail_msg("%s", nf_error_message());
    if (d->end != NF_DECAY_FORCE_TOL) fail_msg("decay end %d: %s", d->end, d->message);
}

/* decay() of the bridging strand of hc. */
static void decay_at(const at_hc *hc, const nf_case *c, nf_decay_result *d,
                     nf_decay_curve *cv) {
    decay(&hc->crit, hc->r.critical_strand, hc->s, c, d, cv);
}

static double rel(double a, double b) {
    return fabs(a - b) / fabs(b);
}

/* The strand energy of the network drops by the area under F(D), the curve
 * starts at the critical state (D = L_c, F = f(L_c)) and ends below the
 * tolerance, D grows, and the critical state is left untouched. */
static void test_energy_balance(void **st) {
    (void)st;
    nf_case c;
    small_case(&c, NF_LATTICE_TRIANGULAR, 8, 100.0);
    at_hc hc;
    reach_hc(&c, &hc);
    nf_decay_result d;
    nf_decay_curve cv = {0};
    decay_at(&hc, &c, &d, &cv);
    assert_false(hc.crit.net->broken[hc.r.critical_strand]); /* worked on a copy */
    assert_true(d.balance_error < NF_DECAY_BALANCE_TOL);
    assert_true(rel(d.U_net_drop, d.U_nonlocal) < NF_DECAY_BALANCE_TOL);
    assert_true(rel(cv.D[0], hc.in.L_f) < 1e-6); /* h_c located to 1e-8 */
    assert_true(rel(cv.F[0], hc.in.f_f) < 1e-6);
    assert_true(cv.F[cv.n - 1] < c.decay.force_tol * hc.in.f_f);
    for (int64_t k = 1; k < cv.n; k++)
        assert_true(cv.D[k] > cv.D[k - 1]);
    /* U_all - U_net is the spring energy F^2/(2k) */
    for (int64_t k = 0; k < cv.n; k++)
        assert_true(
            fabs(cv.U_all[k] - cv.U_net[k] - 0.5 * cv.F[k] * cv.F[k] / d.k_spring) <=
            1e-9 * hc.in.f_f * hc.in.L_f + 1e-12 * fabs(cv.U_all[k]));
    assert_true(d.U_nonlocal > 0 && d.U_strand > 0);
    assert_true(rel(d.U_strand, hc.in.U_strand) < 1e-15);
    assert_true(d.steps > 20);
    assert_int_equal(d.n_springs, 1); /* 2D: no equivalent strand */
    assert_true(d.D_spread == 0.0);
    assert_true(rel(cv.work[cv.n - 1], d.U_nonlocal) < 1e-15);
    nf_decay_curve_free(&cv);
    at_hc_free(&hc);
}

/* A decade of spring stiffness (100 and 1000 x the strand's dF/dL) gives
 * the same energies and end distance, on a nearly linear and a strongly
 * stiffening strand. */
static void test_stiffness_insensitive(void **st) {
    (void)st;
    const double nonlin[2] = {1.0, 1e4};
    for (int q = 0; q < 2; q++) {
        nf_case c;
        small_case(&c, NF_LATTICE_SQUARE, 8, nonlin[q]);
        at_hc hc;
        reach_hc(&c, &hc);
        nf_decay_result d1, d2;
        c.decay.stiffness = 100.0;
        decay_at(&hc, &c, &d1, NULL);
        c.decay.stiffness = 1000.0;
        decay_at(&hc, &c, &d2, NULL);
        assert_true(fabs(d2.k_spring / d1.k_spring - 10.0) < 1e-12);
        print_message("K2/K1 = %g: U_nonlocal %.9g vs %.9g, end %.9g vs %.9g L_f\n",
                      nonlin[q], d1.U_nonlocal, d2.U_nonlocal, d1.end_distance,
                      d2.end_distance);
        assert_true(rel(d1.U_nonlocal, d2.U_nonlocal) < STIFFNESS_TOL);
        assert_true(rel(d1.end_distance, d2.end_distance) < STIFFNESS_TOL);
        assert_true(rel(d1.U_release_direct, d2.U_release_direct) < STIFFNESS_TOL);
        at_hc_free(&hc);
    }
}

/* Independent of the protocol: the intact network's energy at h_c minus
 * that of the network with the bridging strand removed and relaxed at the
 * same frozen grip equals the strand's own stored energy u(L_c) plus the
 * nonlocal release, the area under the decay (methods.md §6). Every lattice. */
static void test_against_cut_network(void **st) {
    (void)st;
    const nf_lattice_kind kinds[3] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                      NF_LATTICE_HEXAGONAL};
    for (int q = 0; q < 3; q++) {
        nf_case c;
        small_case(&c, kinds[q], 8, 100.0);
        c.decay.force_tol = 1e-4; /* a small tail */
        c.decay.df_max = 0.01;    /* a fine curve: trapezoid error ~1e-6 */
        at_hc hc;
        reach_hc(&c, &hc);
        const int64_t b = hc.r.critical_strand;
        nf_decay_result d;
        decay(&hc.crit, b, hc.s, &c, &d, NULL);

        /* intact at h_c */
        nf_network *net = NULL;
        assert_int_equal(nf_network_copy(hc.crit.net, &net), NF_OK);
        nf_system *sys = NULL;
        nf_newton *nw = NULL;
        assert_int_equal(nf_system_create(net, hc.s, 1, &sys), NF_OK);
        assert_int_equal(nf_newton_create(sys, &nw), NF_OK);
        double *x = malloc(sizeof(double) * (size_t)sys->n_full);
        memcpy(x, hc.crit.x, sizeof(double) * (size_t)sys->n_full);
        nf_system_apply_grip(sys, hc.crit.h, x);
        double U_intact, u_strand;
        nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U_intact);
        nf_strand_eval(hc.s, sys->L_strand[b], NULL, NULL, &u_strand);
        /* cut, relaxed from the critical positions */
        net->broken[b] = 1;
        nf_newton_params np = {1e-10 * net->L0, 1e-9,         200, 5,
                               1e-3 * net->L0,  0.1 * net->L0};
        nf_solver_stats stats = {0};
        nf_newton_report rep;
        assert_int_equal(nf_newton_solve(nw, x, &np, &stats, &rep), NF_OK);
        assert_int_equal(rep.reason, NF_NEWTON_CONVERGED);
        double U_cut = rep.energy;
        double release = U_intact - U_cut - u_strand;
        print_message("%s: U_intact - U_cut = %.9g = u(L_c) %.9g + %.9g; area %.9g\n",
                      nf_lattice_name(kinds[q]), U_intact - U_cut, u_strand, release,
                      d.U_nonlocal);
        assert_true(rel(u_strand, d.u_start) < 1e-12);
        assert_true(rel(U_intact, d.U_intact) < 1e-12);
        assert_true(rel(d.U_nonlocal, release) < INDEPENDENT_TOL);
        assert_true(rel(d.U_release_direct, release) < INDEPENDENT_TOL);
        free(x);
        nf_newton_destroy(&nw);
        nf_system_destroy(&sys);
        nf_network_destroy(&net);
        at_hc_free(&hc);
    }
}

/* The broken ends move apart by a positive relaxation length of the order
 * of (n_loop - 2) L_f, ordered by n_loop (tiny samples: below the paper's
 * values, which are for large samples). */
static void test_relaxation_length(void **st) {
    (void)st;
    const nf_lattice_kind kinds[3] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                      NF_LATTICE_HEXAGONAL};
    double prev = 0.0;
    for (int q = 0; q < 3; q++) {
        nf_case c;
        small_case(&c, kinds[q], 10, 100.0);
        at_hc hc;
        reach_hc(&c, &hc);
        nf_decay_result d;
        decay_at(&hc, &c, &d, NULL);
        const double n2 = nf_lattice_n_loop(kinds[q]) - 2.0,
                     ell = d.relaxation_length / hc.in.L_f;
        print_message("%s: relaxation length %.4g L_f, n_loop - 2 = %g\n",
                      nf_lattice_name(kinds[q]), ell, n2);
        assert_true(ell > 0.4 * n2 && ell < 1.5 * n2);
        assert_true(fabs(d.end_distance - hc.in.L_f - d.relaxation_length) <
                    1e-12 * hc.in.L_f);
        assert_true(ell > prev);
        prev = ell;
        at_hc_free(&hc);
    }
}

/* 3D, periodic z: the bridging strand's equivalents (bcc: the mirror pair
 * d = (1/2, -1/2, +-1/2) a of each cell along z; simple cubic and diamond:
 * one per cell) are all cut and lengthened together. Their count doubles
 * from thickness 1 to 2 while the per-strand energies stay; they stay
 * equivalent (spread ~ round-off); the energy balance holds and the full
 * relaxation agrees with the area; U_strand + U_nonlocal matches gamma0/M
 * within SUM_3D_TOL. */
static void test_3d_equivalents(void **st) {
    (void)st;
    const nf_lattice_kind kinds[3] = {NF_LATTICE_BCC, NF_LATTICE_SIMPLE_CUBIC,
                                      NF_LATTICE_DIAMOND};
    const int64_t per_cell[3] = {2, 1, 1};
    for (int q = 0; q < 3; q++) {
        nf_decay_result d[2];
        double g_over_M[2];
        for (int64_t t = 1; t <= 2; t++) {
            nf_case c;
            small_case(&c, kinds[q], 8, 100.0);
            c.lattice.thickness = t;
            c.lattice.z_faces = NF_Z_PERIODIC;
            c.decay.force_tol = 1e-4; /* a small tail */
            c.decay.df_max = 0.01;    /* a fine curve */
            at_hc hc;
            reach_hc(&c, &hc);
            nf_decay_result *e = &d[t - 1];
            decay_at(&hc, &c, e, NULL);
            g_over_M[t - 1] = hc.r.gamma0_over_M;
            const double U = e->U_strand + e->U_nonlocal;
            print_message("%s, thickness %lld: %lld springs, U_strand %.6g + U_nonlocal "
                          "%.6g = %.6g f_f L_f vs gamma0/M %.6g (%+.3g); relaxation "
                          "%.4g L_f\n",
                          nf_lattice_name(kinds[q]), (long long)t,
                          (long long)e->n_springs, e->U_strand / (hc.in.f_f * hc.in.L_f),
                          e->U_nonlocal / (hc.in.f_f * hc.in.L_f),
                          U / (hc.in.f_f * hc.in.L_f),
                          hc.r.gamma0_over_M / (hc.in.f_f * hc.in.L_f),
                          (U - hc.r.gamma0_over_M) / hc.r.gamma0_over_M,
                          e->relaxation_length / hc.in.L_f);
            assert_int_equal(e->n_springs, per_cell[q] * t);
            assert_true(e->D_spread < 1e-9 * hc.in.L_f);
            assert_true(e->balance_error < NF_DECAY_BALANCE_TOL);
            assert_true(rel(e->U_release_direct, e->U_nonlocal) < INDEPENDENT_TOL);
            assert_true(rel(U, hc.r.gamma0_over_M) < SUM_3D_TOL);
            assert_true(e->relaxation_length > 0);
            at_hc_free(&hc);
        }
        assert_true(rel(g_over_M[1], g_over_M[0]) < THICKNESS_TOL);
        assert_true(rel(d[1].U_nonlocal, d[0].U_nonlocal) < THICKNESS_TOL);
        assert_true(rel(d[1].end_distance, d[0].end_distance) < THICKNESS_TOL);
    }
}

/* Bad inputs are NF_EINVAL with a message naming the problem; a spring too
 * soft for a positive rest length is refused. A terminal distance reached
 * first is an outcome. */
static void test_bad_input(void **st) {
    (void)st;
    nf_case c;
    small_case(&c, NF_LATTICE_TRIANGULAR, 6, 100.0);
    at_hc hc;
    reach_hc(&c, &hc);
    nf_state none = {0};
    nf_decay_result d;
    assert_int_equal(nf_decay_run(&none, 0, hc.s, &c, &d, NULL), NF_EINVAL);
    assert_int_equal(nf_decay_run(&hc.crit, -1, hc.s, &c, &d, NULL), NF_EINVAL);
    assert_int_equal(nf_decay_run(&hc.crit, hc.crit.net->n_strands, hc.s, &c, &d, NULL),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "bridging strand"));
    int64_t notched = -1;
    for (int64_t k = 0; k < hc.crit.net->n_strands && notched < 0; k++)
        if (hc.crit.net->broken[k]) notched = k;
    assert_true(notched >= 0);
    assert_int_equal(nf_decay_run(&hc.crit, notched, hc.s, &c, &d, NULL), NF_EINVAL);
    nf_case bad = c;
    bad.decay.stiffness = 0.1;
    assert_int_equal(nf_decay_run(&hc.crit, hc.r.critical_strand, hc.s, &bad, &d, NULL),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "decay.stiffness"));
    bad = c;
    bad.decay.df_max = 0.9;
    assert_int_equal(nf_decay_run(&hc.crit, hc.r.critical_strand, hc.s, &bad, &d, NULL),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "decay.df_max"));
    assert_non_null(strstr(nf_error_message(), "<= 0.5"));
    /* the case keys */
    assert_int_equal(nf_case_set(&bad, "decay.force_tol=2"), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "decay.force_tol"));
    assert_int_equal(nf_case_set(&bad, "decay.step_min=1"), NF_OK);
    assert_int_equal(nf_case_validate(&bad), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "decay.step_max"));
    /* terminal distance first: an outcome with a curve */
    bad = c;
    bad.decay.max_distance = 1.2;
    assert_int_equal(nf_decay_run(&hc.crit, hc.r.critical_strand, hc.s, &bad, &d, NULL),
                     NF_OK);
    assert_int_equal(d.end, NF_DECAY_MAX_DISTANCE);
    assert_true(isnan(d.end_distance) && d.D_last >= 1.2 * c.strand.L_f);
    assert_non_null(strstr(d.message, "max_distance"));
    at_hc_free(&hc);
}

/* Count the entries of dir (dot files included, . and .. not). */
static int count_entries(const char *dir, int *hidden) {
    DIR *dp = opendir(dir);
    int n = 0;
    *hidden = 0;
    if (!dp) return -1;
    for (struct dirent *e; (e = readdir(dp));) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (!strcmp(e->d_name, NF_IO_MANIFEST)) continue; /* the set's manifest */
        n++;
        if (e->d_name[0] == '.') (*hidden)++;
    }
    closedir(dp);
    return n;
}

/* nf_decay_write: every file, no temporaries; a failure at any file step
 * (create, close, rename) leaves the directory empty. */
static void test_write_atomic(void **st) {
    (void)st;
    nf_case c;
    small_case(&c, NF_LATTICE_TRIANGULAR, 6, 100.0);
    at_hc hc;
    reach_hc(&c, &hc);
    nf_decay_result d;
    nf_decay_curve cv = {0};
    decay_at(&hc, &c, &d, &cv);
    char dir[] = "/tmp/nf_test_decay_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[512];
    int hidden, n;
    for (int k = 1;; k++) {
        nf__io_fail_at = k;
        int rc = nf_decay_write(dir, &c, hc.s, &hc.r, &d, &cv);
        int left = nf__io_fail_at;
        nf__io_fail_at = 0;
        n = count_entries(dir, &hidden);
        if (rc == NF_OK) {
            assert_true(left > 0); /* every step was tried */
            break;
        }
        assert_int_equal(rc, NF_EIO);
        if (n != 0 || hidden) fail_msg("failure at file step %d left %d files", k, n);
        assert_true(k < 50);
    }
    assert_int_equal(n, 5);
    assert_int_equal(hidden, 0);
    static const char *const names[] = {"decay.csv", "decay.png", "decay.svg", "case.ini",
                                        "results.json"};
    for (int i = 0; i < 5; i++) {
        struct stat sb;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        assert_int_equal(stat(path, &sb), 0);
        assert_true(sb.st_size > 0);
        unlink(path);
    }
    snprintf(path, sizeof path, "%s/%s", dir, NF_IO_MANIFEST);
    assert_int_equal(unlink(path), 0); /* the set is listed */
    rmdir(dir);
    nf_decay_curve_free(&cv);
    at_hc_free(&hc);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_balance),
        cmocka_unit_test(test_stiffness_insensitive),
        cmocka_unit_test(test_against_cut_network),
        cmocka_unit_test(test_relaxation_length),
        cmocka_unit_test(test_3d_equivalents),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_write_atomic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
