/* test_identify.c - the inverse method recovers the m-FJC law of a pure-shear
 * curve made by netfrac itself (the unit cell), exactly without noise and
 * within a few standard errors with 1% noise, on the three 2D lattices; bad
 * input is refused with the key named. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "netfrac/identify.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

/* Noise-free: GSL's forward-difference Jacobian and xtol leave ~1e-8. */
#define TOL_EXACT 1e-6
/* 1% noise: within N_SD standard errors, errors below MAX_SD_REL. */
#define N_SD       4.0
#define MAX_SD_REL 0.05
#define NPTS       30

static const double K1 = 0.02, K2 = 2.0, Lx = 0.8, L0 = 0.25, F_F = 1.0;

static double gauss(uint64_t *st) {
    *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
    double u1 = ((*st >> 11) + 0.5) / 9007199254740992.0;
    *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
    double u2 = ((*st >> 11) + 0.5) / 9007199254740992.0;
    return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

/* s(lambda) of the true law on the unit cell, lambda from 1 to lambda_max,
 * with relative noise rel (kept increasing). */
static void make_curve(nf_lattice_kind kind, double lmax, double rel, uint64_t seed,
                       double lam[NPTS], double s[NPTS]) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.K1 = K1, p.K2 = K2, p.Lx = Lx, p.L0 = L0, p.f_f = F_F;
    nf_strand *law = NULL;
    assert_int_equal(nf_strand_create(&p, &law), NF_OK);
    for (int i = 0; i < NPTS; i++) {
        lam[i] = 1 + (lmax - 1) * i / (NPTS - 1.0);
        assert_int_equal(nf_identify_cell_stress(kind, 0.0, law, lam[i], &s[i]), NF_OK);
        if (i > 0) s[i] *= 1 + rel * gauss(&seed);
        if (i > 0 && s[i] <= s[i - 1]) s[i] = s[i - 1] * (1 + 1e-9);
    }
    nf_strand_destroy(&law);
}

static void check(nf_lattice_kind kind, double lmax) {
    double lam[NPTS], s[NPTS];
    for (int noisy = 0; noisy < 2; noisy++) {
        make_curve(kind, lmax, noisy ? 0.01 : 0.0, 11, lam, s);
        nf_identify_input in = {kind, 0.0, NF_REF_STRESS_FREE, L0, F_F, lam, s, NPTS};
        nf_identify_result r;
        assert_int_equal(nf_identify_mfjc(&in, &r), NF_OK);
        print_message("%s, %s: K1 %.5g+-%.2g K2 %.5g+-%.2g Lx %.5g+-%.2g rms %.2g "
                      "(%d starts, %lld it)\n",
                      nf_lattice_name(kind), noisy ? "1% noise" : "exact", r.K1, r.K1_sd,
                      r.K2, r.K2_sd, r.Lx, r.Lx_sd, r.rms_rel, r.starts,
                      (long long)r.lsq.iterations);
        assert_true(r.lsq.reason > 0);
        if (!noisy) {
            assert_true(fabs(r.K1 / K1 - 1) < TOL_EXACT);
            assert_true(fabs(r.K2 / K2 - 1) < TOL_EXACT);
            assert_true(fabs(r.Lx / Lx - 1) < TOL_EXACT);
            continue;
        }
        assert_true(fabs(r.K1 - K1) < N_SD * r.K1_sd && r.K1_sd < MAX_SD_REL * K1);
        assert_true(fabs(r.K2 - K2) < N_SD * r.K2_sd && r.K2_sd < MAX_SD_REL * K2);
        assert_true(fabs(r.Lx - Lx) < N_SD * r.Lx_sd && r.Lx_sd < MAX_SD_REL * Lx);
        assert_true(r.rms_rel < 0.01);
    }
}

/* lambda_max: far enough for the curve to reach the stretching regime of the
 * law (f ~ K2/2; L_f = 5.7 L0), as a test run to near rupture would; a curve
 * that stops before it leaves K2 free (triangular at lambda 4: K2 +- 70%;
 * the honeycomb, whose strands first rotate, at 5.0: +- 18%, at 6.5: +- 1.2%). */
static void test_triangular(void **state) {
    check(NF_LATTICE_TRIANGULAR, 6.2);
}
static void test_square(void **state) {
    check(NF_LATTICE_SQUARE, 5.4);
}
static void test_hexagonal(void **state) {
    check(NF_LATTICE_HEXAGONAL, 6.5);
}

static void test_rejects(void **state) {
    double lam[NPTS], s[NPTS];
    make_curve(NF_LATTICE_TRIANGULAR, 3.0, 0.0, 1, lam, s);
    nf_identify_result r;
    nf_identify_input in = {
        NF_LATTICE_TRIANGULAR, 0, NF_REF_STRESS_FREE, L0, F_F, lam, s, 3};
    assert_int_equal(nf_identify_mfjc(&in, &r), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "at least 4"));
    in.n = NPTS, in.L0 = -1;
    assert_int_equal(nf_identify_mfjc(&in, &r), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "strand.L0 = -1"));
    in.L0 = L0, in.f_f = 0;
    assert_int_equal(nf_identify_mfjc(&in, &r), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "strand.f_f = 0"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_triangular),
        cmocka_unit_test(test_square),
        cmocka_unit_test(test_hexagonal),
        cmocka_unit_test(test_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
