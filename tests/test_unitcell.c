/* test_unitcell.c - the periodic cell under pure shear (unitcell.h): linear
 * elastic energies, the nominal stress against a central difference of W,
 * the honeycomb's internal relaxation, symmetries and bad input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "netfrac/lattice.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/unitcell.h"

#include "support.h"

#define SQRT3 1.7320508075688772935
/* Closed forms evaluated with the same linear law: round-off only. */
#define TOL_EXACT 1e-12
/* Central difference of W with step H_FD: error ~ H_FD^2 W''' + eps W / H_FD. */
#define H_FD   1e-5
#define TOL_FD 1e-7
/* Small-strain closed forms at strain EPS_SMALL hold to O(EPS_SMALL). */
#define EPS_SMALL 1e-4
#define TOL_SMALL 2e-3

static const nf_lattice_kind KINDS[3] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                         NF_LATTICE_HEXAGONAL};

/* Linear strand, L0 = 1, L_f = 5, f_f = 4: stress-free k = f_f/(L_f - L0) = 1. */
static nf_strand *linear_law(nf_reference ref) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.law = NF_LAW_LINEAR;
    p.reference = ref;
    p.f_f = 4.0;
    p.L_f = 5.0;
    p.stretch_f = 5.0;
    nf_strand *s = NULL;
    if (nf_strand_create(&p, &s) != NF_OK) fail_msg("strand: %s", nf_error_message());
    assert_non_null(s);
    return s;
}

static double k_of(const nf_strand *s) {
    nf_strand_info info;
    nf_strand_get_info(s, &info);
    assert_near(info.L0, 1.0, 1e-14);
    return info.k_lin;
}

static void energy(nf_lattice_kind kind, double angle, const nf_strand *s, double lambda,
                   double *W, double *sn) {
    int rc = nf_unitcell_energy(kind, angle, s, lambda, W, sn);
    if (rc != NF_OK)
        fail_msg("%s at %g deg, lambda %g: %s", nf_lattice_name(kind), angle, lambda,
                 nf_error_message());
}

/* Square, F = diag(1, lambda): only the vertical bond stretches, by
 * (lambda - 1) L0, so W = k (lambda - 1)^2 / 2 exactly, for any lambda. */
static void test_square_exact(void **state) {
    (void)state;
    nf_strand *s = linear_law(NF_REF_STRESS_FREE);
    double k = k_of(s), W, sn;
    const double lambdas[] = {0.8, 0.99, 1.0, 1.001, 1.5, 3.0};
    for (size_t i = 0; i < sizeof lambdas / sizeof lambdas[0]; i++) {
        double l = lambdas[i];
        energy(NF_LATTICE_SQUARE, 0, s, l, &W, &sn);
        assert_near(W, 0.5 * k * (l - 1) * (l - 1), TOL_EXACT);
        assert_near(sn, k * (l - 1), TOL_EXACT);
    }
    nf_strand_destroy(&s);
}

/* Triangular: the two slanted bonds go to L = sqrt(1/4 + 3 lambda^2/4);
 * W = k (L - 1)^2 / (sqrt3/2); small strain W = 9 k eps^2 / (8 sqrt3) at
 * every angle (the lattice is isotropic). */
static void test_triangular_exact(void **state) {
    (void)state;
    nf_strand *s = linear_law(NF_REF_STRESS_FREE);
    double k = k_of(s), W, sn;
    const double lambdas[] = {0.9, 1.0, 1.3, 2.5};
    for (size_t i = 0; i < sizeof lambdas / sizeof lambdas[0]; i++) {
        double l = lambdas[i], L = sqrt(0.25 + 0.75 * l * l);
        energy(NF_LATTICE_TRIANGULAR, 0, s, l, &W, &sn);
        assert_near(W, k * (L - 1) * (L - 1) / (0.5 * SQRT3), TOL_EXACT);
        /* s = 2 k (L - 1) dL/dlambda / A, dL/dlambda = 3 lambda / (4 L) */
        assert_near(sn, 2 * k * (L - 1) * 0.75 * l / L / (0.5 * SQRT3), TOL_EXACT);
    }
    const double angles[] = {0, 17, 33, 45};
    for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
        double e = EPS_SMALL, want = 9 * k * e * e / (8 * SQRT3);
        energy(NF_LATTICE_TRIANGULAR, angles[a], s, 1 + e, &W, &sn);
        assert_near(W / want, 1.0, TOL_SMALL);
    }
    nf_strand_destroy(&s);
}

/* Honeycomb: relaxing the B shift gives W = k eps^2 / (4 sqrt3) at small
 * strain (isotropic: every angle), below the affine 9 k eps^2 / (8 A). */
static void test_hexagonal_small_strain(void **state) {
    (void)state;
    nf_strand *s = linear_law(NF_REF_STRESS_FREE);
    double k = k_of(s), W, sn, e = EPS_SMALL;
    const double angles[] = {0, 17, 33, 60, 90};
    for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
        energy(NF_LATTICE_HEXAGONAL, angles[a], s, 1 + e, &W, &sn);
        assert_near(W / (k * e * e / (4 * SQRT3)), 1.0, TOL_SMALL);
        assert_near(sn / (k * e / (2 * SQRT3)), 1.0, TOL_SMALL);
    }
    nf_strand_destroy(&s);
}

/* Affine energy of the honeycomb cell (no relaxation), from the law itself. */
static double hex_affine(const nf_strand *s, double angle, double lambda) {
    nf_lattice_cell c;
    nf_lattice_cell_get(NF_LATTICE_HEXAGONAL, 1.0, angle, &c);
    double E = 0;
    for (int b = 0; b < c.n_bonds; b++) {
        double u, L = hypot(c.d[b][0], lambda * c.d[b][1]);
        nf_strand_eval(s, L, NULL, NULL, &u);
        E += u;
    }
    return E / c.area;
}

static void test_hexagonal_relaxation_lowers_energy(void **state) {
    (void)state;
    nf_strand *s = linear_law(NF_REF_STRESS_FREE);
    const double angles[] = {0, 17, 33};
    const double lambdas[] = {0.9, 1.1, 1.5, 3.0};
    for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++)
        for (size_t i = 0; i < sizeof lambdas / sizeof lambdas[0]; i++) {
            double W, sn, Wa = hex_affine(s, angles[a], lambdas[i]);
            energy(NF_LATTICE_HEXAGONAL, angles[a], s, lambdas[i], &W, &sn);
            assert_true(W > 0);
            assert_true(W < 0.99 * Wa); /* 2/3 of it at small strain, 0.96 at 3 */
        }
    nf_strand_destroy(&s);
}

/* s_nominal = dW/dlambda, checked against a central difference, for every
 * lattice, several angles and stretches, both references. */
static void test_stress_vs_central_difference(void **state) {
    (void)state;
    const nf_reference refs[2] = {NF_REF_STRESS_FREE, NF_REF_PRESTRESSED};
    const double angles[] = {0, 17, 33, 75};
    const double lambdas[] = {0.7, 1.0, 1.001, 1.2, 2.0, 4.0};
    for (int r = 0; r < 2; r++) {
        nf_strand *s = linear_law(refs[r]);
        for (int k = 0; k < 3; k++)
            for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++)
                for (size_t i = 0; i < sizeof lambdas / sizeof lambdas[0]; i++) {
                    double l = lambdas[i], W, sn, Wp, Wm;
                    energy(KINDS[k], angles[a], s, l, &W, &sn);
                    energy(KINDS[k], angles[a], s, l + H_FD, &Wp, NULL);
                    energy(KINDS[k], angles[a], s, l - H_FD, &Wm, NULL);
                    double fd = (Wp - Wm) / (2 * H_FD);
                    if (!(fabs(sn - fd) <= TOL_FD * (1 + fabs(fd))))
                        fail_msg("%s, %s, %g deg, lambda %g: s = %.12g, dW/dl = %.12g",
                                 nf_lattice_name(KINDS[k]),
                                 r ? "prestressed" : "stress-free", angles[a], l, sn, fd);
                }
        nf_strand_destroy(&s);
    }
}

/* The reference state carries no energy; stress-free it carries no stress. */
static void test_reference_state(void **state) {
    (void)state;
    nf_strand *sf = linear_law(NF_REF_STRESS_FREE);
    nf_strand *ps = linear_law(NF_REF_PRESTRESSED);
    for (int k = 0; k < 3; k++) {
        double W, sn;
        energy(KINDS[k], 0, sf, 1.0, &W, &sn);
        assert_near(W, 0.0, TOL_EXACT);
        assert_near(sn, 0.0, TOL_EXACT);
        energy(KINDS[k], 21, sf, 1.0, &W, &sn);
        assert_near(W, 0.0, TOL_EXACT);
        assert_near(sn, 0.0, TOL_EXACT);
        energy(KINDS[k], 21, ps, 1.0, &W, &sn);
        assert_near(W, 0.0, TOL_EXACT);
        assert_true(sn > 0); /* the prestress pulls on the grips */
    }
    nf_strand_destroy(&sf);
    nf_strand_destroy(&ps);
}

/* Rotations that map a lattice onto itself leave W unchanged. */
static void test_symmetry(void **state) {
    (void)state;
    nf_strand *s = linear_law(NF_REF_STRESS_FREE);
    struct {
        nf_lattice_kind kind;
        double angle;
    } c[] = {{NF_LATTICE_TRIANGULAR, 60}, {NF_LATTICE_TRIANGULAR, -120},
             {NF_LATTICE_SQUARE, 90},     {NF_LATTICE_HEXAGONAL, 60},
             {NF_LATTICE_HEXAGONAL, 180}, {NF_LATTICE_TRIANGULAR, 360}};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        double W0, s0, W, sn;
        energy(c[i].kind, 0, s, 1.7, &W0, &s0);
        energy(c[i].kind, c[i].angle, s, 1.7, &W, &sn);
        assert_near(W, W0, 1e-12 * W0);
        assert_near(sn, s0, 1e-10 * s0);
    }
    /* mirror symmetry: angle and -angle give the same energy */
    for (int k = 0; k < 3; k++) {
        double Wp, Wm;
        energy(KINDS[k], 23, s, 1.4, &Wp, NULL);
        energy(KINDS[k], -23, s, 1.4, &Wm, NULL);
        assert_near(Wp, Wm, 1e-12 * Wp);
    }
    nf_strand_destroy(&s);
}

/* Tilted 3D cells (nf_lattice_cell_of): stress-free at lambda = 1, s =
 * dW/dlambda by central differences (diamond relaxes its 21 shifts), and a
 * tilt that is a rotation about z, (1 1 0)[0 0 1] = 45 degrees, gives the
 * about-z cell's energy; a cubic symmetry, (1 1 0)[0 0 1] -> (0 1 1)[1 0 0],
 * leaves it unchanged. */
static void tilted_energy(nf_lattice_kind kind, const int pl[3], const int fr[3],
                          const nf_strand *s, double lambda, double *W, double *sn) {
    nf_lattice_params p = {kind, 1.0, 8, 2.0, 0.0, 0.5, 1, NF_Z_PERIODIC,
                           {pl[0], pl[1], pl[2]}, {fr[0], fr[1], fr[2]}};
    nf_lattice_cell cell;
    assert_int_equal(nf_lattice_cell_of(&p, &cell), NF_OK);
    if (nf_unitcell_energy_cell(&cell, s, lambda, W, sn) != NF_OK)
        fail_msg("%s: %s", nf_lattice_name(kind), nf_error_message());
}

static void test_tilted_3d(void **state) {
    (void)state;
    const nf_lattice_kind k3[3] = {NF_LATTICE_SIMPLE_CUBIC, NF_LATTICE_BCC,
                                   NF_LATTICE_DIAMOND};
    const int pl[2][3] = {{1, 1, 1}, {1, 1, 0}}, fr[2][3] = {{1, -1, 0}, {1, -1, 1}};
    nf_strand *s = linear_law(NF_REF_STRESS_FREE);
    for (int k = 0; k < 3; k++) {
        for (int o = 0; o < 2; o++) {
            double W, sn, Wp, Wm;
            tilted_energy(k3[k], pl[o], fr[o], s, 1.0, &W, &sn);
            assert_near(W, 0.0, TOL_EXACT);
            assert_near(sn, 0.0, TOL_EXACT);
            const double l = 1.3;
            tilted_energy(k3[k], pl[o], fr[o], s, l, &W, &sn);
            tilted_energy(k3[k], pl[o], fr[o], s, l + H_FD, &Wp, NULL);
            tilted_energy(k3[k], pl[o], fr[o], s, l - H_FD, &Wm, NULL);
            double fd = (Wp - Wm) / (2 * H_FD);
            if (!(W > 0 && fabs(sn - fd) <= TOL_FD * (1 + fabs(fd))))
                fail_msg("%s tilt %d: W %g, s = %.12g, dW/dl = %.12g",
                         nf_lattice_name(k3[k]), o, W, sn, fd);
        }
        const int p110[3] = {1, 1, 0}, z[3] = {0, 0, 1}, p011[3] = {0, 1, 1},
                  x[3] = {1, 0, 0};
        double Wt, st, Wr, sr, Wc, sc;
        tilted_energy(k3[k], p110, z, s, 1.6, &Wt, &st);
        energy(k3[k], 45.0, s, 1.6, &Wr, &sr);
        tilted_energy(k3[k], p011, x, s, 1.6, &Wc, &sc);
        assert_near(Wt, Wr, 1e-12 * Wr);
        assert_near(st, sr, 1e-10 * sr);
        assert_near(Wc, Wr, 1e-12 * Wr);
    }
    nf_strand_destroy(&s);
}

static void test_bad_input(void **state) {
    (void)state;
    nf_strand *s = linear_law(NF_REF_STRESS_FREE);
    double W = 0, sn = 0;
    assert_int_equal(nf_unitcell_energy(NF_LATTICE_SQUARE, 0, s, 0.0, &W, &sn),
                     NF_EINVAL);
    assert_true(isnan(W) && isnan(sn));
    assert_int_equal(nf_unitcell_energy(NF_LATTICE_SQUARE, 0, s, -1, &W, &sn), NF_EINVAL);
    assert_int_equal(nf_unitcell_energy(NF_LATTICE_SQUARE, 0, s, NAN, &W, &sn),
                     NF_EINVAL);
    assert_int_equal(nf_unitcell_energy(NF_LATTICE_SQUARE, NAN, s, 1.1, &W, &sn),
                     NF_EINVAL);
    assert_int_equal(nf_unitcell_energy((nf_lattice_kind)9, 0, s, 1.1, &W, &sn),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "network.lattice"));
    assert_int_equal(nf_unitcell_energy(NF_LATTICE_SQUARE, 0, NULL, 1.1, &W, &sn),
                     NF_EINVAL);
    /* either output may be NULL */
    assert_int_equal(nf_unitcell_energy(NF_LATTICE_HEXAGONAL, 0, s, 1.1, NULL, NULL),
                     NF_OK);
    nf_strand_destroy(&s);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_square_exact),
        cmocka_unit_test(test_triangular_exact),
        cmocka_unit_test(test_hexagonal_small_strain),
        cmocka_unit_test(test_hexagonal_relaxation_lowers_energy),
        cmocka_unit_test(test_stress_vs_central_difference),
        cmocka_unit_test(test_reference_state),
        cmocka_unit_test(test_symmetry),
        cmocka_unit_test(test_tilted_3d),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
