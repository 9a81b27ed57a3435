/* test_strandfit.c - the m-FJC fit recovers the parameters of a curve made by
 * netfrac's own law, exactly without noise and within a few standard errors
 * with 1% noise; L0 is recovered when asked; bad input is refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "netfrac/status.h"
#include "netfrac/strand.h"
#include "netfrac/strandfit.h"

/* Noise-free data: the fit must reach round-off of the law (1e-9 relative
 * leaves room for GSL's finite-difference Jacobian and its stopping test). */
#define TOL_EXACT 1e-6
/* With 1% noise: within 4 standard errors, and the errors themselves small. */
#define N_SD 4.0

#define NPTS 40

/* Deterministic standard normal numbers (LCG + Box-Muller). */
static double gauss(uint64_t *st) {
    *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
    double u1 = ((*st >> 11) + 0.5) / 9007199254740992.0;
    *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
    double u2 = ((*st >> 11) + 0.5) / 9007199254740992.0;
    return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

/* A curve of the m-FJC K1 = 0.02, K2 = 2, Lx = 8, L0 = 2 (K2/K1 = 100) from
 * L0 to f = 1, evenly in length, with relative noise rel on the force. */
static void make_curve(double L[NPTS], double f[NPTS], double rel, uint64_t seed) {
    const double K1 = 0.02, K2 = 2.0, Lx = 8.0, L0 = 2.0;
    double Lmax = L0 + nf_mfjc_extension(1.0, K1, K2, Lx);
    for (int i = 0; i < NPTS; i++) {
        L[i] = L0 + (Lmax - L0) * i / (NPTS - 1.0);
        nf_mfjc_force(L[i] - L0, K1, K2, Lx, &f[i], NULL, NULL);
        if (i > 0) f[i] *= 1 + rel * gauss(&seed);
        if (i > 0 && f[i] <= f[i - 1]) f[i] = f[i - 1] * (1 + 1e-9);
    }
}

static void test_exact(void **state) {
    double L[NPTS], f[NPTS];
    make_curve(L, f, 0.0, 1);
    nf_strandfit_result r;
    assert_int_equal(nf_strandfit_mfjc(L, f, NPTS, NF_REF_STRESS_FREE, 2.0, 0, &r),
                     NF_OK);
    print_message("exact: K1 %.10g K2 %.10g Lx %.10g rms %.2e (%d starts, %lld it)\n",
                  r.K1, r.K2, r.Lx, r.rms_rel, r.starts, (long long)r.lsq.iterations);
    assert_true(r.lsq.reason > 0);
    assert_true(fabs(r.K1 / 0.02 - 1) < TOL_EXACT);
    assert_true(fabs(r.K2 / 2.0 - 1) < TOL_EXACT);
    assert_true(fabs(r.Lx / 8.0 - 1) < TOL_EXACT);
    assert_true(r.rms_rel < 1e-9 && r.r2 > 1 - 1e-12);
}

static void test_noise(void **state) {
    double L[NPTS], f[NPTS];
    make_curve(L, f, 0.01, 7);
    for (int fit_L0 = 0; fit_L0 < 2; fit_L0++) {
        nf_strandfit_result r;
        double L0_start = fit_L0 ? 1.8 : 2.0; /* a wrong start when L0 is fitted */
        assert_int_equal(
            nf_strandfit_mfjc(L, f, NPTS, NF_REF_STRESS_FREE, L0_start, fit_L0, &r),
            NF_OK);
        print_message("1%% noise, fit_L0 %d: K1 %.4g+-%.2g K2 %.4g+-%.2g Lx %.4g+-%.2g "
                      "L0 %.4g+-%.2g rms %.3g\n",
                      fit_L0, r.K1, r.K1_sd, r.K2, r.K2_sd, r.Lx, r.Lx_sd, r.L0, r.L0_sd,
                      r.rms_rel);
        assert_true(r.lsq.reason > 0);
        assert_true(fabs(r.K1 - 0.02) < N_SD * r.K1_sd && r.K1_sd < 0.1 * r.K1);
        assert_true(fabs(r.K2 - 2.0) < N_SD * r.K2_sd && r.K2_sd < 0.1 * r.K2);
        assert_true(fabs(r.Lx - 8.0) < N_SD * r.Lx_sd && r.Lx_sd < 0.1 * r.Lx);
        if (fit_L0) assert_true(fabs(r.L0 - 2.0) < N_SD * r.L0_sd);
        assert_true(r.rms_rel < 0.01);
    }
}

static void test_rejects(void **state) {
    double L[NPTS], f[NPTS];
    make_curve(L, f, 0.0, 1);
    nf_strandfit_result r;
    assert_int_equal(nf_strandfit_mfjc(L, f, 3, NF_REF_STRESS_FREE, 2.0, 0, &r),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "at least 4"));
    assert_int_equal(nf_strandfit_mfjc(L, f, NPTS, NF_REF_STRESS_FREE, 1e9, 0, &r),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "strand.L0 = 1000000000"));
    assert_int_equal(nf_strandfit_mfjc(L, f, NPTS, NF_REF_PRESTRESSED, 2.0, 1, &r),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "--fit-L0"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact),
        cmocka_unit_test(test_noise),
        cmocka_unit_test(test_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
