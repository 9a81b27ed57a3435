/* test_converge.c - the large-sample limit of alpha (converge.h) on series
 * with known limits: alpha = A + c h0^-p, sampled at doubling h0, gives A
 * and p back (Richardson is exact for them); an oscillating or a growing
 * series is not extrapolated; the convergence test and the error bar. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>

#include "netfrac/converge.h"
#include "netfrac/status.h"

#define LIMIT 0.7

/* alpha at h0 = 10, 20, 40, ... for alpha = LIMIT + c h0^-p. */
static void power_series(double c, double p, int n, double *h0, double *alpha) {
    for (int i = 0; i < n; i++) {
        h0[i] = 10.0 * pow(2.0, i);
        alpha[i] = LIMIT + c * pow(h0[i], -p);
    }
}

static void test_richardson_exact(void **state) {
    (void)state;
    const double orders[] = {0.5, 1.0, 2.0};
    for (int k = 0; k < 3; k++)
        for (int sign = -1; sign <= 1; sign += 2) {
            double h0[4], alpha[4];
            power_series(sign * 0.3, orders[k], 4, h0, alpha);
            nf_converge_limit L;
            assert_int_equal(nf_converge_limit_of(h0, alpha, 4, 1e-3, 0.0, &L), NF_OK);
            assert_int_equal(L.model, NF_CONVERGE_RICHARDSON);
            assert_true(fabs(L.alpha_limit - LIMIT) <= 1e-13);
            assert_true(fabs(L.order - orders[k]) <= 1e-10);
            /* the error bar is the larger of the correction made and the last
               change: it covers the limit */
            const double err = fmax(fabs(LIMIT - alpha[3]), fabs(alpha[3] - alpha[2]));
            assert_true(fabs(L.alpha_limit_err - err) <= 1e-13);
            assert_true(L.alpha_limit_err >= fabs(LIMIT - alpha[3]) - 1e-15);
            assert_true(L.extrapolation_err == L.alpha_limit_err);
        }
}

/* Converged: each of the last two doublings within tol. */
static void test_convergence_test(void **state) {
    (void)state;
    double h0[3], alpha[3];
    power_series(0.3, 1.0, 3, h0, alpha);
    const double change = (alpha[2] - alpha[1]) / alpha[2];
    const double before = (alpha[1] - alpha[0]) / alpha[1]; /* the larger one */
    nf_converge_limit L;
    assert_int_equal(nf_converge_limit_of(h0, alpha, 3, 1.01 * fabs(before), 0.0, &L),
                     NF_OK);
    assert_int_equal(L.converged, 1);
    assert_true(fabs(L.last_change - change) <= 1e-15);
    assert_true(fabs(L.previous_change - before) <= 1e-15);
    assert_int_equal(nf_converge_limit_of(h0, alpha, 3, 0.99 * fabs(before), 0.0, &L),
                     NF_OK);
    assert_int_equal(L.converged, 0); /* the last change alone would pass */
    assert_true(fabs(change) < 0.99 * fabs(before));
    /* two sizes are never converged, however small the change */
    const double flat[] = {0.7, 0.7};
    assert_int_equal(nf_converge_limit_of(h0, flat, 2, 0.5, 0.0, &L), NF_OK);
    assert_int_equal(L.converged, 0);
}

/* An oscillating series (ratio of changes < 0) and a growing one (> 1) are
 * not in the asymptotic range: the last value, with the last change as its
 * error. */
static void test_not_extrapolated(void **state) {
    (void)state;
    const double h0[] = {10.0, 20.0, 40.0};
    const double oscillating[] = {0.70, 0.72, 0.71}, growing[] = {0.70, 0.71, 0.73};
    const double *series[] = {oscillating, growing};
    for (int k = 0; k < 2; k++) {
        nf_converge_limit L;
        assert_int_equal(nf_converge_limit_of(h0, series[k], 3, 1e-3, 0.0, &L), NF_OK);
        assert_int_equal(L.model, NF_CONVERGE_LAST);
        assert_true(L.alpha_limit == series[k][2]);
        assert_true(fabs(L.alpha_limit_err - fabs(series[k][2] - series[k][1])) <= 1e-15);
        assert_true(isnan(L.order));
    }
    /* contracting too slowly (r = 0.9): the last value, with what the
       geometric series of the changes still holds as its error */
    const double slow[] = {0.70, 0.71, 0.719};
    nf_converge_limit S;
    assert_int_equal(nf_converge_limit_of(h0, slow, 3, 1e-3, 0.0, &S), NF_OK);
    assert_int_equal(S.model, NF_CONVERGE_LAST);
    assert_true(S.alpha_limit == 0.719);
    assert_true(fabs(S.alpha_limit_err - 0.009 * 0.9 / 0.1) <= 1e-12);
    /* sizes that do not double alike: no Richardson either */
    const double h0_uneven[] = {10.0, 20.0, 60.0}, alpha[] = {0.8, 0.75, 0.72};
    nf_converge_limit L;
    assert_int_equal(nf_converge_limit_of(h0_uneven, alpha, 3, 1e-3, 0.0, &L), NF_OK);
    assert_int_equal(L.model, NF_CONVERGE_LAST);
}

/* Two sizes: the last value; one: no limit. The layout's error adds. */
static void test_few_sizes_and_layout(void **state) {
    (void)state;
    const double h0[] = {10.0, 20.0}, alpha[] = {0.74, 0.72};
    nf_converge_limit L;
    assert_int_equal(nf_converge_limit_of(h0, alpha, 2, 1e-3, 0.005, &L), NF_OK);
    assert_int_equal(L.model, NF_CONVERGE_LAST);
    assert_true(L.alpha_limit == 0.72);
    assert_true(fabs(L.alpha_limit_err - (0.02 + 0.005)) <= 1e-15);
    assert_true(fabs(L.extrapolation_err - 0.02) <= 1e-15);
    assert_int_equal(nf_converge_limit_of(h0, alpha, 1, 1e-3, 0.0, &L), NF_OK);
    assert_int_equal(L.model, NF_CONVERGE_NONE);
    assert_true(isnan(L.alpha_limit) && isnan(L.alpha_limit_err));
    assert_int_equal(L.converged, 0);
}

static void test_bad_input(void **state) {
    (void)state;
    const double h0[] = {10.0, 10.0}, alpha[] = {0.7, 0.7}, bad[] = {0.7, NAN};
    const double h0_ok[] = {10.0, 20.0};
    nf_converge_limit L;
    assert_int_equal(nf_converge_limit_of(h0, alpha, 2, 1e-3, 0.0, &L), NF_EINVAL);
    assert_int_equal(nf_converge_limit_of(h0_ok, bad, 2, 1e-3, 0.0, &L), NF_EINVAL);
    assert_int_equal(nf_converge_limit_of(h0_ok, alpha, 2, 0.0, 0.0, &L), NF_EINVAL);
    assert_int_equal(nf_converge_limit_of(h0_ok, alpha, 2, 1e-3, -1.0, &L), NF_EINVAL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_richardson_exact),
        cmocka_unit_test(test_convergence_test),
        cmocka_unit_test(test_not_extrapolated),
        cmocka_unit_test(test_few_sizes_and_layout),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
