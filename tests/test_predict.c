/* test_predict.c - the scaling-law prediction: alpha from the table at its
 * rows, interpolated in log10 K2/K1 between them, the nearest row outside,
 * the range for a law without K2/K1; gamma0 = alpha M f_f L_f and
 * Lake-Thomas M U_strand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "netfrac/lattice.h"
#include "netfrac/predict.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#define TOL 1e-12 /* plain arithmetic on the table */

static nf_strand *mfjc(double ratio) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.f_f = 2.0, p.L_f = 3.0, p.nonlinearity = ratio, p.Lx_over_Lf = 0.5,
    p.stretch_f = 6.0;
    nf_strand *s = NULL;
    assert_int_equal(nf_strand_create(&p, &s), NF_OK);
    return s;
}

static void test_rows_and_interpolation(void **state) {
    int n;
    const nf_alpha_row *t = nf_predict_alpha_table(&n);
    assert_true(n >= 9);
    for (int i = 0; i < n; i++) { /* at a row: that row */
        nf_strand *s = mfjc(t[i].K2_over_K1);
        nf_prediction p;
        assert_int_equal(nf_predict_gamma0(t[i].kind, 0.0, s, NAN, &p), NF_OK);
        assert_true(fabs(p.K2_over_K1 / t[i].K2_over_K1 - 1) < 1e-9);
        assert_true(fabs(p.alpha - t[i].alpha) < 1e-9 &&
                    p.basis == NF_ALPHA_INTERPOLATED);
        double M = nf_lattice_M(t[i].kind, 0.5, 0.0);
        nf_strand_info in;
        nf_strand_get_info(s, &in);
        assert_true(fabs(p.M / M - 1) < TOL);
        assert_true(fabs(p.gamma0 / (p.alpha * M * 2.0 * 3.0) - 1) < TOL);
        assert_true(fabs(p.gamma0_LT / (M * in.U_strand) - 1) < TOL);
        assert_true(p.gamma0_lo < p.gamma0 && p.gamma0 < p.gamma0_hi);
        nf_strand_destroy(&s);
    }
    /* K2/K1 = 1000: halfway in log10 between the rows 100 and 1e4 */
    nf_strand *s = mfjc(1000.0);
    nf_prediction p;
    assert_int_equal(nf_predict_gamma0(NF_LATTICE_SQUARE, 0.0, s, NAN, &p), NF_OK);
    assert_true(fabs(p.alpha - 0.5 * (t[4].alpha + t[5].alpha)) < 1e-9);
    nf_strand_destroy(&s);
    /* outside the table: the nearest row, said so */
    s = mfjc(3e4);
    assert_int_equal(nf_predict_gamma0(NF_LATTICE_SQUARE, 0.0, s, NAN, &p), NF_OK);
    assert_true(p.alpha == t[5].alpha && p.basis == NF_ALPHA_NEAREST);
    nf_strand_destroy(&s);
}

static void test_no_nonlinearity(void **state) {
    nf_strand_params q;
    nf_strand_params_init(&q);
    q.law = NF_LAW_LINEAR, q.f_f = 1.0, q.L_f = 6.0, q.stretch_f = 6.0;
    nf_strand *s = NULL;
    assert_int_equal(nf_strand_create(&q, &s), NF_OK);
    nf_prediction p;
    assert_int_equal(nf_predict_gamma0(NF_LATTICE_TRIANGULAR, 0.0, s, NAN, &p), NF_OK);
    assert_true(isnan(p.K2_over_K1) && p.basis == NF_ALPHA_RANGE);
    assert_true(p.alpha > 0.70957 && p.alpha < 0.82849 && p.alpha_spread > 0.05);
    nf_strand_destroy(&s);
}

/* A measured M replaces the lattice's closed form; a bad one is refused. */
static void test_given_M(void **state) {
    nf_strand *s = mfjc(100.0);
    nf_prediction p, pm;
    assert_int_equal(nf_predict_gamma0(NF_LATTICE_SQUARE, 0.0, s, NAN, &p), NF_OK);
    assert_int_equal(nf_predict_gamma0(NF_LATTICE_SQUARE, 0.0, s, 7.0, &pm), NF_OK);
    assert_true(pm.M_given && !p.M_given && pm.M == 7.0);
    assert_true(fabs(pm.gamma0 / p.gamma0 - 7.0 / p.M) < TOL);
    assert_int_equal(nf_predict_gamma0(NF_LATTICE_SQUARE, 0.0, s, -1.0, &pm), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "--M = -1"));
    nf_strand_destroy(&s);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rows_and_interpolation),
        cmocka_unit_test(test_no_nonlinearity),
        cmocka_unit_test(test_given_M),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
