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
#include "netfrac/network.h"
#include "netfrac/newton.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/unitcell.h"

#include "support.h"

#define UNIT_TOL   1e-8 /* issue #2: same alpha to 1e-8 relative under unit change */
#define AFFINE_TOL 1e-9 /* Newton tolerance 1e-10 L0 -> positions to ~1e-10 */

static void run_case(nf_case *c, nf_puretest_result *r) {
    nf_strand *s = case_law(c);
    int rc = nf_puretest_run(c, s, r, NULL, NULL, NULL, NULL, NULL);
    if (rc != NF_OK) fail_msg("%s", nf_error_message());
    if (r->outcome != NF_OUTCOME_RUPTURE)
        fail_msg("outcome %d: %s", r->outcome, r->message);
    nf_strand_destroy(&s);
}

/* Newton from x to a converged equilibrium (tolerances 1e-10 L0, 1e-9;
 * at most max_iter iterations): its report. */
static nf_newton_report relax(nf_newton *nw, double *x, double L0, int max_iter) {
    nf_newton_params np = {1e-10 * L0, 1e-9, max_iter, 5, 1e-3 * L0, 0.1 * L0};
    nf_solver_stats stats = {0};
    nf_newton_report rep;
    assert_int_equal(nf_newton_solve(nw, x, &np, &stats, &rep), NF_OK);
    assert_int_equal(rep.reason, NF_NEWTON_CONVERGED);
    return rep;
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
    nf_newton_report rep = relax(nw, x, L0, 30);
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

/* For each of the two kinds, all lengths x1e-6 and forces x1e-9: alpha and
 * h_c/h0 unchanged, gamma0 scaled by gamma_scale (its unit's factor). */
static void check_unit_invariance(const nf_lattice_kind kinds[2], double gamma_scale) {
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
        assert_true(fabs(rb.gamma0 / (ra.gamma0 * gamma_scale) - 1.0) < UNIT_TOL);
    }
}

/* All lengths x1e-6 and forces x1e-9: alpha and h_c/h0 unchanged; gamma0
 * scaled by 1e-9 in 2D (a force), by 1e-9/1e-6 in 3D (force per length). */
static void test_unit_invariance(void **st) {
    (void)st;
    const nf_lattice_kind kinds_2d[] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_HEXAGONAL};
    const nf_lattice_kind kinds_3d[] = {NF_LATTICE_SIMPLE_CUBIC, NF_LATTICE_DIAMOND};
    check_unit_invariance(kinds_2d, 1e-9);
    check_unit_invariance(kinds_3d, 1e-3);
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

/* 3D affine patch test: an un-notched periodic simple cubic or bcc sample
 * (Bravais lattices) at stretch lambda is the affine map (x, lambda y, z),
 * with the analytic energy: simple cubic, the strands along y at lambda L0
 * (the others stay at L0, stress-free); bcc, every strand (|d_y| = L0/sqrt3)
 * at L0 sqrt(2/3 + lambda^2/3). */
static void test_affine_patch_3d(void **st) {
    (void)st;
    const nf_lattice_kind kinds[] = {NF_LATTICE_SIMPLE_CUBIC, NF_LATTICE_BCC};
    for (int k = 0; k < 2; k++) {
        nf_case c;
        small_case(&c, kinds[k], 6, 100.0);
        c.lattice.thickness = 2; /* strands wrap round z (one cell: only bcc's do) */
        nf_strand *law = case_law(&c);
        nf_lattice_params lp = c.lattice;
        lp.notch = 0.0;
        nf_network *net = NULL;
        assert_int_equal(nf_lattice_build(&lp, &net), NF_OK);
        assert_non_null(net->offset);
        nf_system *sys = NULL;
        nf_newton *nw = NULL;
        assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
        assert_int_equal(nf_newton_create(sys, &nw), NF_OK);
        const double lambda = 1.7, L0 = net->L0;
        double *x = malloc(sizeof(double) * sys->n_full);
        memcpy(x, net->X, sizeof(double) * sys->n_full);
        for (int64_t q = 0; q < sys->n_free; q++) { /* start half-way, off in z */
            int64_t cc = sys->free_coord[q];
            if (cc % 3 == 1) x[cc] *= 1.0 + 0.5 * (lambda - 1.0);
            if (cc % 3 == 2) x[cc] += 0.01 * L0 * sin((double)cc);
        }
        nf_system_apply_grip(sys, lambda * net->h0, x);
        nf_newton_report rep = relax(nw, x, L0, 60);
        for (int64_t i = 0; i < net->n_nodes; i++) {
            assert_true(fabs(x[3 * i] - net->X[3 * i]) < AFFINE_TOL * L0);
            assert_true(fabs(x[3 * i + 1] - lambda * net->X[3 * i + 1]) <
                        AFFINE_TOL * L0);
            assert_true(fabs(x[3 * i + 2] - net->X[3 * i + 2]) < AFFINE_TOL * L0);
        }
        int64_t loaded = 0; /* strands with a y component (all, in bcc) */
        for (int64_t s = 0; s < net->n_strands; s++) {
            double v[3];
            nf_network_strand_vector(net, net->X, s, v);
            loaded += fabs(v[1]) > 0.1 * L0;
        }
        double La = kinds[k] == NF_LATTICE_BCC ? L0 * sqrt(2.0 / 3 + lambda * lambda / 3)
                                               : lambda * L0;
        double u;
        nf_strand_eval(law, La, NULL, NULL, &u);
        double want = (double)loaded * u;
        if (kinds[k] == NF_LATTICE_BCC) assert_int_equal(loaded, net->n_strands);
        assert_true(fabs(rep.energy - want) <= 1e-12 * rep.energy);
        free(x);
        nf_newton_destroy(&nw);
        nf_system_destroy(&sys);
        nf_network_destroy(&net);
        nf_strand_destroy(&law);
    }
}

/* 3D finite periodic slab against the unit cell: bcc and diamond (the
 * diamond cell relaxes its 21 internal shifts) agree to round-off, since the
 * un-notched periodic slab deforms homogeneously; simple cubic has one node
 * column more than cells along x, so gamma0 = gamma0_cell (1 + a/w0). */
static void test_sample_vs_cell_3d(void **st) {
    (void)st;
    const nf_lattice_kind kinds[] = {NF_LATTICE_SIMPLE_CUBIC, NF_LATTICE_BCC,
                                     NF_LATTICE_DIAMOND};
    for (int k = 0; k < 3; k++) {
        nf_case c;
        small_case(&c, kinds[k], 8, 100.0);
        nf_puretest_result r;
        run_case(&c, &r);
        double a = nf_lattice_cube_edge(kinds[k], c.lattice.L0);
        double want = kinds[k] == NF_LATTICE_SIMPLE_CUBIC ? 1.0 + a / r.w0 : 1.0;
        if (!(fabs(r.gamma0 / r.gamma0_cell / want - 1.0) < 1e-8))
            fail_msg("%s: gamma0 %.12g, cell %.12g", nf_lattice_name(kinds[k]), r.gamma0,
                     r.gamma0_cell);
        assert_true(fabs(r.gamma0_integrated / r.gamma0 - 1.0) < 2e-2);
    }
}

static void set_tilt(nf_case *c, const int pl[3], const int fr[3]) {
    for (int q = 0; q < 3; q++)
        c->lattice.plane[q] = pl[q], c->lattice.front[q] = fr[q];
}

/* Tilted 3D samples: orientations related by a cubic symmetry ((1 1 0)[0 0 1]
 * and (0 1 1)[1 0 0]) give the same test to round-off; the finite periodic
 * slab approaches the tilted unit cell (the gap halves from 12 to 24
 * layers: measured 5.1 % and 2.2 %, boundary layers at the grips); units do
 * not matter (diamond, (1 1 1)[1 -1 0]). */
static void test_tilted_3d(void **st) {
    (void)st;
    const int p110[3] = {1, 1, 0}, z[3] = {0, 0, 1}, p011[3] = {0, 1, 1},
              x[3] = {1, 0, 0};
    nf_case a, b;
    nf_puretest_result ra, rb, r24;
    small_case(&a, NF_LATTICE_BCC, 12, 1.0);
    b = a;
    set_tilt(&a, p110, z);
    set_tilt(&b, p011, x);
    run_case(&a, &ra);
    run_case(&b, &rb);
    assert_true(fabs(rb.alpha / ra.alpha - 1.0) < 1e-9);
    assert_true(fabs(rb.h_c_over_h0 / ra.h_c_over_h0 - 1.0) < 1e-9);
    assert_true(fabs(ra.M / ra.M_counted - 1.0) < 0.1);
    a.lattice.layers = 24;
    run_case(&a, &r24);
    double gap12 = fabs(ra.gamma0 / ra.gamma0_cell - 1.0),
           gap24 = fabs(r24.gamma0 / r24.gamma0_cell - 1.0);
    if (!(gap24 < 0.6 * gap12 && gap24 < 0.05))
        fail_msg("sample vs cell: %g at 12 layers, %g at 24", gap12, gap24);

    /* (1 0 0)[0 0 1] is the default orientation turned by -90 degrees: the
     * tilt's crack plane, M and grips (one atomic layer) give its answer */
    const int p100[3] = {1, 0, 0};
    small_case(&a, NF_LATTICE_BCC, 12, 1.0);
    b = a;
    set_tilt(&b, p100, z);
    run_case(&a, &ra);
    run_case(&b, &rb);
    assert_true(fabs(rb.alpha / ra.alpha - 1.0) < 1e-9);
    assert_true(fabs(rb.h_c_over_h0 / ra.h_c_over_h0 - 1.0) < 1e-9);
    assert_true(fabs(rb.M / ra.M - 1.0) < 1e-12);

    const int p111[3] = {1, 1, 1}, f110[3] = {1, -1, 0};
    small_case(&a, NF_LATTICE_DIAMOND, 8, 100.0);
    set_tilt(&a, p111, f110);
    b = a;
    b.strand.L_f *= 1e-6;
    b.strand.f_f *= 1e-9;
    run_case(&a, &ra);
    run_case(&b, &rb);
    assert_true(fabs(rb.alpha / ra.alpha - 1.0) < UNIT_TOL);
    assert_true(fabs(rb.h_c_over_h0 / ra.h_c_over_h0 - 1.0) < UNIT_TOL);
}

/* Periodic z faces stand for an infinitely thick sample: the answer does
 * not depend on the thickness, and a slab with free faces approaches it as
 * it thickens (its free faces are softer: gamma0 below the cell's by a
 * surface term ~ 1/thickness). */
static void test_periodic_vs_free(void **st) {
    (void)st;
    const int64_t t[2] = {2, 6};
    nf_puretest_result per[2], fr[2];
    for (int j = 0; j < 2; j++) {
        nf_case c;
        small_case(&c, NF_LATTICE_BCC, 6, 100.0);
        c.lattice.thickness = t[j];
        run_case(&c, &per[j]);
        c.lattice.z_faces = NF_Z_FREE;
        run_case(&c, &fr[j]);
    }
    assert_true(fabs(per[1].h_c_over_h0 / per[0].h_c_over_h0 - 1.0) < 1e-8);
    assert_true(fabs(per[1].alpha / per[0].alpha - 1.0) < 1e-8);
    double dh[2], dg[2];
    for (int j = 0; j < 2; j++) {
        dh[j] = fabs(fr[j].h_c_over_h0 / per[0].h_c_over_h0 - 1.0);
        dg[j] = fabs(fr[j].gamma0 / fr[j].gamma0_cell - 1.0);
    }
    print_message("free vs periodic: |dh_c|/h_c %.3g -> %.3g, |gamma0/cell - 1| %.3g -> "
                  "%.3g (thickness 2 -> 6)\n",
                  dh[0], dh[1], dg[0], dg[1]);
    assert_true(dh[1] < dh[0] && dg[1] < dg[0]);
    assert_true(dg[1] < 0.6 * dg[0]); /* ~ 1/thickness */
    assert_true(fabs(fr[1].alpha / per[0].alpha - 1.0) < 0.02);
}

/* An independent route: the periodic simple cubic slab is the square
 * lattice. By the mirror symmetry z -> -z about every node plane the z
 * displacements vanish, the strands along z stay at L0 (no force), and the
 * x-y strands form the square lattice of the same spacing: alpha and h_c/h0
 * agree with the 2D square lattice to the solver tolerance. */
static void test_simple_cubic_is_square(void **st) {
    (void)st;
    nf_case a, b;
    small_case(&a, NF_LATTICE_SIMPLE_CUBIC, 12, 100.0);
    small_case(&b, NF_LATTICE_SQUARE, 12, 100.0);
    nf_puretest_result ra, rb;
    run_case(&a, &ra);
    run_case(&b, &rb);
    assert_true(fabs(ra.h_c_over_h0 / rb.h_c_over_h0 - 1.0) < 1e-7);
    assert_true(fabs(ra.alpha / rb.alpha - 1.0) < 1e-7);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_affine_patch),
        cmocka_unit_test(test_unit_invariance),
        cmocka_unit_test(test_hc_tolerance),
        cmocka_unit_test(test_sample_vs_cell),
        cmocka_unit_test(test_prestressed),
        cmocka_unit_test(test_size_convergence),
        cmocka_unit_test(test_affine_patch_3d),
        cmocka_unit_test(test_sample_vs_cell_3d),
        cmocka_unit_test(test_periodic_vs_free),
        cmocka_unit_test(test_tilted_3d),
        cmocka_unit_test(test_simple_cubic_is_square),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
