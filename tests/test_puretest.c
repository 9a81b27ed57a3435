/* test_puretest.c - physics of the pure-shear test on small samples: the
 * affine patch test, unit invariance, finite sample vs unit cell, h_c
 * tolerance, size convergence, all three lattices, both references. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/assembly.h"
#include "netfrac/config.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/unitcell.h"

#define UNIT_TOL   1e-8 /* issue #2: same alpha to 1e-8 relative under unit change */
#define AFFINE_TOL 1e-9 /* Newton tolerance 1e-10 L0 -> positions to ~1e-10 */

static void small_case(nf_case *c, nf_lattice_kind kind, int64_t layers, double nonlin) {
    nf_case_default(c);
    c->lattice.kind = kind;
    c->lattice.layers = layers;
    c->strand.nonlinearity = nonlin;
    c->solver.threads = 1;
}

static nf_strand *case_law(nf_case *c) {
    nf_strand_params p;
    assert_int_equal(nf_case_strand_params(c, &p), NF_OK);
    nf_strand *s = NULL;
    int rc = nf_strand_create(&p, &s);
    if (rc != NF_OK) fail_msg("%s", nf_error_message());
    nf_strand_info info;
    nf_strand_get_info(s, &info);
    c->lattice.L0 = info.L0;
    return s;
}

static void run_case(nf_case *c, nf_puretest_result *r) {
    nf_strand *s = case_law(c);
    int rc = nf_puretest_run(c, s, r, NULL, NULL, NULL, NULL, NULL);
    if (rc != NF_OK) fail_msg("%s", nf_error_message());
    if (r->outcome != NF_OUTCOME_RUPTURE)
        fail_msg("outcome %d: %s", r->outcome, r->message);
    nf_strand_destroy(&s);
}

/* Un-notched triangular sample: the equilibrium at stretch lambda is the
 * affine map, and its energy is the analytic one: horizontal strands keep
 * L0, the inclined ones have L0 sqrt(1/4 + 3/4 lambda^2). */
static void test_affine_patch(void **st) {
    (void)st;
    nf_case c;
    small_case(&c, NF_LATTICE_TRIANGULAR, 6, 100.0);
    nf_strand *law = case_law(&c);
    nf_lattice_params lp = c.lattice;
    lp.notch = 0.0;
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&lp, &net), NF_OK);
    nf_system *sys = NULL;
    nf_newton *nw = NULL;
    assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
    assert_int_equal(nf_newton_create(sys, &nw), NF_OK);
    const double lambda = 1.7, L0 = net->L0;
    double *x = malloc(sizeof(double) * sys->n_full);
    memcpy(x, net->X, sizeof(double) * sys->n_full);
    for (int64_t k = 0; k < sys->n_free; k++) { /* start half-way */
        int64_t cc = sys->free_coord[k];
        if (cc % 2) x[cc] *= 1.0 + 0.5 * (lambda - 1.0);
    }
    nf_system_apply_grip(sys, lambda * net->h0, x);
    nf_newton_params np = {1e-10 * L0, 1e-9, 30, 5, 1e-3 * L0, 0.1 * L0};
    nf_solver_stats stats = {0};
    nf_newton_report rep;
    assert_int_equal(nf_newton_solve(nw, x, &np, &stats, &rep), NF_OK);
    assert_int_equal(rep.reason, NF_NEWTON_CONVERGED);
    for (int64_t i = 0; i < net->n_nodes; i++) {
        assert_true(fabs(x[2 * i] - net->X[2 * i]) < AFFINE_TOL * L0);
        assert_true(fabs(x[2 * i + 1] - lambda * net->X[2 * i + 1]) < AFFINE_TOL * L0);
    }
    int64_t inclined = 0;
    for (int64_t s = 0; s < net->n_strands; s++) {
        const int64_t *e = net->ends + 2 * s;
        if (fabs(net->X[2 * e[0] + 1] - net->X[2 * e[1] + 1]) > 0.1 * L0) inclined++;
    }
    double u;
    nf_strand_eval(law, L0 * sqrt(0.25 + 0.75 * lambda * lambda), NULL, NULL, &u);
    assert_true(fabs(rep.energy - (double)inclined * u) <= 1e-12 * rep.energy);
    /* reactions balance: the grip pulls as hard as the clamp holds */
    double top = 0, bottom = 0;
    for (int64_t i = 0; i < net->n_nodes; i++) {
        if (net->role[i] & NF_NODE_TOP) top += sys->g[2 * i + 1];
        if (net->role[i] & NF_NODE_BOTTOM) bottom += sys->g[2 * i + 1];
    }
    assert_true(top > 0);
    assert_true(fabs(top + bottom) <= 1e-10 * top);
    free(x);
    nf_newton_destroy(&nw);
    nf_system_destroy(&sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
}

/* All lengths x1e-6 and forces x1e-9: alpha and h_c/h0 unchanged. */
static void test_unit_invariance(void **st) {
    (void)st;
    const nf_lattice_kind kinds[] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_HEXAGONAL};
    for (int k = 0; k < 2; k++) {
        nf_case a, b;
        small_case(&a, kinds[k], 8, 100.0);
        b = a;
        b.strand.L_f *= 1e-6;
        b.strand.f_f *= 1e-9;
        nf_puretest_result ra, rb;
        run_case(&a, &ra);
        run_case(&b, &rb);
        assert_true(fabs(rb.alpha / ra.alpha - 1.0) < UNIT_TOL);
        assert_true(fabs(rb.h_c_over_h0 / ra.h_c_over_h0 - 1.0) < UNIT_TOL);
        assert_true(fabs(rb.gamma0 / (ra.gamma0 * 1e-9) - 1.0) < UNIT_TOL);
    }
}

/* h_c is located to the stated tolerance, and a tighter tolerance moves it
 * by less than the looser one promised. */
static void test_hc_tolerance(void **st) {
    (void)st;
    nf_case c;
    small_case(&c, NF_LATTICE_TRIANGULAR, 8, 1e4);
    c.solver.hc_tol = 1e-6;
    nf_puretest_result r1, r2;
    run_case(&c, &r1);
    assert_true(r1.h_c_rel_uncertainty <= 1e-6);
    c.solver.hc_tol = 1e-10;
    run_case(&c, &r2);
    assert_true(r2.h_c_rel_uncertainty <= 1e-10);
    assert_true(fabs(r1.h_c / r2.h_c - 1.0) <= 1e-6);
    /* the critical strand is a bridging strand at the crack tip */
    assert_true(r2.critical_x > 0.4 * r2.w0 && r2.critical_x < 0.6 * r2.w0);
    assert_true(fabs(r2.critical_y - 0.5 * r2.h0) < 2.0 * c.lattice.L0);
}

/* Finite sample vs periodic unit cell: the relative gap shrinks with size
 * (edge strands), and the trapezoid check agrees with the energy route. */
static void test_sample_vs_cell(void **st) {
    (void)st;
    const nf_lattice_kind kinds[] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                     NF_LATTICE_HEXAGONAL};
    for (int k = 0; k < 3; k++) {
        double gap[2];
        const int64_t layers[2] = {8, 24};
        for (int j = 0; j < 2; j++) {
            nf_case c;
            small_case(&c, kinds[k], layers[j], 100.0);
            nf_puretest_result r;
            run_case(&c, &r);
            gap[j] = fabs(r.gamma0 / r.gamma0_cell - 1.0);
            assert_true(fabs(r.gamma0_integrated / r.gamma0 - 1.0) < 2e-2);
            assert_true(r.alpha > 0 && r.lake_thomas_ratio > 1.0);
        }
        print_message(
            "%s: |gamma0/gamma0_cell - 1| = %.3g (8 layers), %.3g (24 layers)\n",
            nf_lattice_name(kinds[k]), gap[0], gap[1]);
        assert_true(gap[1] < gap[0] || gap[1] < 1e-6);
        assert_true(gap[1] < 0.1);
    }
}

/* Prestressed reference: strands at L0 carry force; the test still runs. */
static void test_prestressed(void **st) {
    (void)st;
    nf_case c;
    small_case(&c, NF_LATTICE_TRIANGULAR, 8, 100.0);
    c.strand.reference = NF_REF_PRESTRESSED;
    nf_puretest_result r;
    run_case(&c, &r);
    assert_true(r.h_c_over_h0 > 1.0 && r.alpha > 0);
}

/* Size convergence: alpha of the triangular lattice settles as the sample
 * grows (8 -> 16 -> 32 layers: each change smaller than the one before). */
static void test_size_convergence(void **st) {
    (void)st;
    double alpha[3];
    const int64_t layers[3] = {8, 16, 32};
    for (int j = 0; j < 3; j++) {
        nf_case c;
        small_case(&c, NF_LATTICE_TRIANGULAR, layers[j], 1.0);
        nf_puretest_result r;
        run_case(&c, &r);
        alpha[j] = r.alpha;
    }
    print_message("alpha = %.6f, %.6f, %.6f at 8, 16, 32 layers\n", alpha[0], alpha[1],
                  alpha[2]);
    assert_true(fabs(alpha[2] - alpha[1]) < 0.75 * fabs(alpha[1] - alpha[0]));
    assert_true(fabs(alpha[2] / alpha[1] - 1.0) < 0.05);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_affine_patch), cmocka_unit_test(test_unit_invariance),
        cmocka_unit_test(test_hc_tolerance), cmocka_unit_test(test_sample_vs_cell),
        cmocka_unit_test(test_prestressed),  cmocka_unit_test(test_size_convergence),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
