/* test_fit.c - the alpha fit (fit.h): exact recovery from exact synthetic
 * data over 18 decades, recovery within a justified tolerance from noisy
 * data, the through-origin and log-space fits and R^2 on known cases, the
 * loop fit alpha = c (n_loop - 2), and reading JSON-lines and CSV tables. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/fit.h"
#include "netfrac/status.h"

#define EXACT_TOL 1e-13 /* exact data: round-off of logs and sums over ~100 points */
#define N_NOISY   2000  /* cases in the noisy test */
#define SIGMA     0.05  /* log-normal noise: 5 % scatter of gamma0/M */
/* ln alpha is a mean of N_NOISY residuals of sd SIGMA: its standard error is
 * SIGMA/sqrt(N_NOISY) = 1.1e-3; 5 standard errors make a deterministic
 * seed's failure a bug, not bad luck (p < 1e-6). */
#define NOISY_TOL (5.0 * SIGMA / 44.72135955)

/* Deterministic uniform (0, 1): a 64-bit LCG (Knuth's MMIX constants). */
static double uniform(uint64_t *s) {
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
}
/* Standard normal by Box-Muller. */
static double normal(uint64_t *s) {
    double u = uniform(s), v = uniform(s);
    return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

static void test_exact(void **state) {
    enum { N = 91 };
    double x[N], y[N];
    const double alpha = 0.4881417;
    for (int i = 0; i < N; i++) { /* f_f L_f from 1e-18 to 1: the SPEC ranges */
        x[i] = pow(10.0, -18.0 + 18.0 * i / (N - 1.0));
        y[i] = alpha * x[i];
    }
    nf_fit_result r;
    assert_int_equal(nf_fit_alpha(x, y, N, &r), NF_OK);
    assert_int_equal(r.n, N);
    assert_true(fabs(r.alpha / alpha - 1) < EXACT_TOL);
    assert_true(fabs(r.alpha_ls / alpha - 1) < EXACT_TOL);
    assert_true(fabs(r.slope_log - 1) < EXACT_TOL);
    assert_true(fabs(r.intercept_log - log(alpha)) < 1e-11); /* |ln x| up to 41 */
    assert_true(fabs(r.r2 - 1) < EXACT_TOL);
    assert_true(fabs(r.r2_slope - 1) < EXACT_TOL);
    assert_true(r.max_rel_dev < EXACT_TOL);
    assert_true(r.ratio_sd < EXACT_TOL * alpha);
}

static void test_noisy(void **state) {
    double *x = malloc(N_NOISY * sizeof *x), *y = malloc(N_NOISY * sizeof *y);
    uint64_t seed = 20250101;
    const double alpha = 1.137756;
    for (int i = 0; i < N_NOISY; i++) {
        x[i] = pow(10.0, -18.0 * uniform(&seed));
        y[i] = alpha * x[i] * exp(SIGMA * normal(&seed));
    }
    nf_fit_result r;
    assert_int_equal(nf_fit_alpha(x, y, N_NOISY, &r), NF_OK);
    assert_true(fabs(log(r.alpha / alpha)) < NOISY_TOL);
    /* the slope over 18 decades: standard error SIGMA / (sd(ln x) sqrt(N)),
     * sd(ln x) = 18 ln 10 / sqrt(12) = 12: 1e-4; 5 of them */
    assert_true(fabs(r.slope_log - 1) < 5e-4);
    assert_true(r.r2 > 0.9999 && r.r2 < 1);
    /* the spread of the ratio is the noise: sd of exp(SIGMA z) ~ SIGMA */
    assert_true(fabs(r.ratio_sd / (alpha * SIGMA) - 1) < 0.1);
    /* the largest of 2000 |z| is about 3.5 sd */
    assert_true(r.max_rel_dev > 2.5 * SIGMA && r.max_rel_dev < 6 * SIGMA);
    free(x), free(y);
}

static void test_known(void **state) {
    /* y = 2x at x = 1, y = 4.4x at x = 2: through the origin
     * alpha_ls = (2 + 8.8 * 2)/(1 + 4) = 3.92; log space: sqrt(2 * 4.4) */
    double x[2] = {1, 2}, y[2] = {2, 8.8};
    nf_fit_result r;
    assert_int_equal(nf_fit_alpha(x, y, 2, &r), NF_OK);
    assert_true(fabs(r.alpha_ls - 3.92) < 1e-14);
    assert_true(fabs(r.alpha - sqrt(2.0 * 4.4)) < 1e-14);
    assert_true(fabs(r.max_rel_dev - (4.4 / sqrt(8.8) - 1)) < 1e-14);
    /* x that does not vary: no slope, R^2 of the log model is 0 */
    double xf[3] = {1, 1, 1}, yf[3] = {1, 2, 4};
    assert_int_equal(nf_fit_alpha(xf, yf, 3, &r), NF_OK);
    assert_true(isnan(r.slope_log));
    assert_true(fabs(r.r2) < 1e-14);
    assert_true(fabs(r.alpha - 2.0) < 1e-14);
    /* one point */
    assert_int_equal(nf_fit_alpha(x, y, 1, &r), NF_OK);
    assert_true(r.alpha == 2.0 && r.ratio_sd == 0.0 && isnan(r.r2));
    /* bad input */
    double bad[2] = {1, -1};
    assert_int_equal(nf_fit_alpha(bad, y, 2, &r), NF_EINVAL);
    assert_int_equal(nf_fit_alpha(x, y, 0, &r), NF_EINVAL);
}

/* A table of three lattices with alpha = c (n_loop - 2) exactly, in both
 * formats; one failed record that must be left out. */
static void write_tables(const char *jsonl, const char *csv) {
    FILE *j = fopen(jsonl, "w"), *c = fopen(csv, "w");
    assert_non_null(j);
    assert_non_null(c);
    const char *lat[3] = {"triangular", "square", "hexagonal"};
    const int nl[3] = {3, 4, 6};
    fprintf(c, "id,status,strand.f_f,lattice,n_loop,f_f,L_f,gamma0_over_M,U_strand,"
               "lake_thomas_ratio,K2_over_K1,outcome,reason\n");
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 4; i++) {
            double ff = pow(10.0, -9.0 + 3.0 * i), Lf = 2.0, a = 0.25 * (nl[k] - 2);
            double g = a * ff * Lf, U = 0.1 * ff * Lf;
            fprintf(j,
                    "{\"id\":\"%d%d\",\"status\":\"ok\",\"lattice\":\"%s\",\"n_loop\":%d,"
                    "\"f_f\":%.17g,\"L_f\":2,\"gamma0_over_M\":%.17g,\"U_strand\":%.17g,"
                    "\"lake_thomas_ratio\":%.17g,\"K2_over_K1\":100,\"outcome\":"
                    "\"rupture\"}\n",
                    k, i, lat[k], nl[k], ff, g, U, g / U);
            fprintf(
                c,
                "%d%d,ok,%g,%s,%d,%.17g,2,%.17g,%.17g,%.17g,100,rupture,\"ok, fine\"\n",
                k, i, ff, lat[k], nl[k], ff, g, U, g / U);
        }
    fprintf(j,
            "{\"id\":\"x\",\"status\":\"failed\",\"lattice\":\"square\",\"n_loop\":4,"
            "\"f_f\":1,\"L_f\":2,\"gamma0_over_M\":null,\"outcome\":\"no rupture\"}\n");
    fprintf(j, "not json\n");
    fprintf(c, "x,failed,1,square,4,1,2,,,,100,no rupture,\"no strand reached L_f, "
               "\"\"x\"\"\"\n");
    fclose(j), fclose(c);
}

static void check_table(const char *path, int64_t bad_lines) {
    nf_fit_data d;
    nf_fit_lattice *lat = NULL;
    int n = 0;
    nf_fit_loop loop;
    assert_int_equal(nf_fit_read(path, &d), NF_OK);
    assert_int_equal(d.n, 12);
    assert_int_equal(d.excluded, 1);
    assert_int_equal(d.bad_lines, bad_lines);
    assert_int_equal(nf_fit_by_lattice(&d, &lat, &n, &loop), NF_OK);
    assert_int_equal(n, 3);
    assert_string_equal(lat[0].lattice, "triangular");
    assert_string_equal(lat[2].lattice, "hexagonal");
    for (int k = 0; k < 3; k++) {
        double a = 0.25 * (lat[k].n_loop - 2);
        assert_int_equal(lat[k].fit.n, 4);
        assert_true(fabs(lat[k].fit.alpha / a - 1) < EXACT_TOL);
        assert_true(fabs(lat[k].lt_mean / (a / 0.1) - 1) < EXACT_TOL);
    }
    assert_int_equal(loop.n, 3);
    assert_true(fabs(loop.c - 0.25) < EXACT_TOL);
    assert_true(fabs(loop.r2 - 1) < EXACT_TOL);
    free(lat);
    nf_fit_data_free(&d);
}

static void test_read(void **state) {
    char dir[] = "/tmp/nf_test_fit_XXXXXX", jsonl[128], csv[128];
    assert_non_null(mkdtemp(dir));
    snprintf(jsonl, sizeof jsonl, "%s/results.jsonl", dir);
    snprintf(csv, sizeof csv, "%s/results.csv", dir);
    write_tables(jsonl, csv);
    check_table(jsonl, 1);
    check_table(csv, 0);
    nf_fit_data d;
    assert_int_equal(nf_fit_read("/nonexistent/results.jsonl", &d), NF_EIO);
    FILE *fp = fopen(csv, "w");
    fprintf(fp, "a,b\n1,2\n");
    fclose(fp);
    assert_int_equal(nf_fit_read(csv, &d), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "lattice"));
    unlink(jsonl), unlink(csv), rmdir(dir);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact),
        cmocka_unit_test(test_noisy),
        cmocka_unit_test(test_known),
        cmocka_unit_test(test_read),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
