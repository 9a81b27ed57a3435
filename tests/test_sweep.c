/* test_sweep.c - sweep files (sweep.h): value lists, lin() and log() ranges
 * and their rejection with a message naming the key and the item; reading a
 * sweep file (base + axes, the product, validation of every case up front);
 * case ids (stable under spelling, name, threads and output keys; different
 * for different physics); the worker's case file reads back to the same id.
 * Running and resuming are checked end to end by tests/cli/sweep*.sh. */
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

#include "netfrac/config.h"
#include "netfrac/status.h"
#include "netfrac/sweep.h"

static void expect_values(const char *text, int64_t n, const char *const *want) {
    char **v = NULL;
    int64_t m = 0;
    int rc = nf_sweep_parse_values("strand.f_f", text, &v, &m);
    if (rc != NF_OK) fprintf(stderr, "'%s': %s\n", text, nf_error_message());
    assert_int_equal(rc, NF_OK);
    assert_int_equal(m, n);
    for (int64_t i = 0; i < n; i++)
        if (want[i]) assert_string_equal(v[i], want[i]);
    nf_sweep_values_free(&v, m);
    assert_null(v);
}

static void test_values(void **state) {
    const char *const list[] = {"triangular", "square", "hexagonal"};
    expect_values("triangular, square ,hexagonal", 3, list);
    const char *const one[] = {"1e-9"};
    expect_values("  1e-9 ", 1, one);
    const char *const lin[] = {"0", "0.25", "0.5", "0.75", "1"};
    expect_values("lin(0, 1, 5)", 5, lin);
    const char *const down[] = {"10", "5", "0"};
    expect_values("lin(10, 0, 3)", 3, down);
    /* printed to 15 digits: clean decades, exact ends */
    const char *const lg[] = {"1e-09",  "1e-08", "1e-07", "1e-06", "1e-05",
                              "0.0001", "0.001", "0.01",  "0.1",   "1"};
    expect_values("log(1e-9, 1, 10)", 10, lg);
    const char *const k[] = {"1",    "10",    "100",
                             "1000", "10000", "3e4"}; /* items kept as written */
    expect_values("log(1, 1e4, 5), 3e4", 6, k);
    const char *const mixed[] = {"0.5", "1", "2", "4", "x"};
    expect_values("0.5, log(1, 4, 3), x", 5, mixed);
    const char *const sp[] = {"1", "3"};
    expect_values("lin (1, 3, 2)", 2, sp);
}

static void expect_bad(const char *text, const char *fragment) {
    char **v = NULL;
    int64_t m = 0;
    assert_int_equal(nf_sweep_parse_values("strand.L_f", text, &v, &m), NF_EINVAL);
    assert_null(v);
    assert_int_equal(m, 0);
    const char *msg = nf_error_message();
    if (!strstr(msg, fragment) || !strstr(msg, "strand.L_f"))
        fprintf(stderr, "'%s': message '%s' lacks '%s'\n", text, msg, fragment);
    assert_non_null(strstr(msg, "strand.L_f")); /* names the key */
    assert_non_null(strstr(msg, fragment));     /* and the bad item */
}

static void test_bad_values(void **state) {
    expect_bad("", "empty item");
    expect_bad("1, , 2", "empty item");
    expect_bad("1,", "empty item");
    expect_bad("lin(1, 2)", "lin(1, 2)");
    expect_bad("lin(1, 2, 3, 4)", "4 arguments");
    expect_bad("lin(1, 2, 1)", "n = '1'");
    expect_bad("lin(1, 2, 2.5)", "n = '2.5'");
    expect_bad("lin(1, 2, 20000)", "n = '20000'");
    expect_bad("lin(1, 1, 3)", "a = b");
    expect_bad("lin(a, 2, 3)", "'a' is not a finite number");
    expect_bad("lin(1, inf, 3)", "'inf' is not a finite number");
    expect_bad("log(0, 1, 3)", "a > 0 and b > 0");
    expect_bad("log(1, -1, 3)", "a > 0 and b > 0");
    expect_bad("lin(1, 2, 3", "unbalanced");
    expect_bad("1, 2)", "unbalanced");
    expect_bad("exp(1, 2, 3)", "exp(1, 2, 3)");
    expect_bad("lin(1, 2, 3)x", "lin(1, 2, 3)x");
    expect_bad("lin(1, 2, 6000), lin(3, 4, 6000)", "more than 10000");
}

/* Write text to a fresh file in dir. */
static void write_file(const char *path, const char *text) {
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static void test_read(void **state) {
    char dir[] = "/tmp/nf_test_sweep_XXXXXX", path[128];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/s.ini", dir);
    write_file(path, "[case]\nname = base\n[network]\nlayers = 6\n"
                     "[sweep]\nnetwork.lattice = triangular, square\n"
                     "strand.f_f = log(1e-9, 1, 3)\nstrand.nonlinearity = 100, 1e2\n");
    nf_sweep *sw = NULL;
    assert_int_equal(nf_sweep_read(path, &sw), NF_OK);
    assert_int_equal(sw->n_axes, 3);
    assert_int_equal(sw->n_cases, 12);
    assert_int_equal(sw->n_unique, 6); /* nonlinearity 100 and 1e2 are one case */
    assert_int_equal(sw->base.lattice.layers, 6);
    /* the first axis varies slowest */
    nf_case c;
    const char *v[NF_SWEEP_MAX_AXES];
    assert_int_equal(nf_sweep_case(sw, 0, &c, v), NF_OK);
    assert_string_equal(v[0], "triangular");
    assert_string_equal(v[1], "1e-09");
    assert_int_equal(c.lattice.kind, NF_LATTICE_TRIANGULAR);
    assert_true(c.strand.f_f == 1e-9);
    assert_int_equal(nf_sweep_case(sw, 11, &c, v), NF_OK);
    assert_string_equal(v[0], "square");
    assert_string_equal(v[1], "1");
    assert_string_equal(v[2], "1e2");
    assert_int_equal(c.lattice.layers, 6);
    assert_string_equal(c.name, "base");
    assert_string_equal(sw->ids[0], sw->ids[1]); /* 100 vs 1e2 */
    assert_string_not_equal(sw->ids[0], sw->ids[2]);
    assert_int_equal(nf_sweep_case(sw, 12, &c, v), NF_EINVAL);

    /* the worker's case file reads back to the same case */
    char ini[128];
    snprintf(ini, sizeof ini, "%s/input.ini", dir);
    for (int64_t i = 0; i < sw->n_cases; i++) {
        FILE *fp = fopen(ini, "w");
        assert_int_equal(nf_sweep_case_ini(sw, i, fp), NF_OK);
        fclose(fp);
        nf_case back;
        char id[NF_SWEEP_ID_LEN + 1];
        nf_case_default(&back);
        assert_int_equal(nf_case_read_file(&back, ini), NF_OK);
        assert_int_equal(nf_case_validate(&back), NF_OK);
        assert_int_equal(nf_sweep_case_id(&back, id), NF_OK);
        assert_string_equal(id, sw->ids[i]);
    }
    nf_sweep_destroy(&sw);
    assert_null(sw);
    unlink(ini);

    /* a bad value anywhere in the product is found before anything runs */
    write_file(path, "[sweep]\nnetwork.lattice = square, triangular\n"
                     "strand.stretch_f = 6, 0.5\n");
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_null(sw);
    assert_non_null(strstr(nf_error_message(), "strand.stretch_f = '0.5'"));
    assert_non_null(strstr(nf_error_message(), "case 2 of 4"));
    write_file(path, "[sweep]\nstrand.nope = 1, 2\n");
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "strand.nope"));
    write_file(path, "[network]\nlayers = 6\n");
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "no [sweep] section"));
    write_file(path, "[sweep]\nlayers = 6, 8\n");
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "section.key"));
    write_file(path, "[sweep]\nnetwork.layers = 6, 8\nnetwork.layers = 10\n");
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "second time"));
    write_file(path, "[network]\nlayers = 3\n[sweep]\nnetwork.angle = 0, 30\n");
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "network.layers = '3'"));
    assert_int_equal(nf_sweep_read("/nonexistent/sweep.ini", &sw), NF_EIO);
    unlink(path);
    rmdir(dir);
}

/* The file is terminated before it is checked for an embedded NUL (the check
 * once read the unterminated buffer: with clang every sweep file was refused
 * once the heap held old data, and ASan saw a heap over-read). */
static void test_read_text(void **state) {
    (void)state;
    char dir[] = "/tmp/nf_test_sweep_XXXXXX", path[128];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/s.ini", dir);
    nf_sweep *sw = NULL;
    /* reading the same good file again and again reuses dirty heap memory */
    write_file(path, "[network]\nlayers = 6\n[sweep]\nstrand.f_f = 1e-3, 1e-2\n");
    for (int k = 0; k < 4; k++) {
        void *dirt = malloc((1 << 20) + 1);
        assert_non_null(dirt);
        memset(dirt, 'x', (1 << 20) + 1);
        free(dirt);
        int rc = nf_sweep_read(path, &sw);
        if (rc != NF_OK) fprintf(stderr, "read %d: %s\n", k, nf_error_message());
        assert_int_equal(rc, NF_OK);
        assert_int_equal(sw->n_cases, 2);
        nf_sweep_destroy(&sw);
    }
    /* an embedded NUL byte: refused, with its offset */
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fwrite("[sweep]\nstrand.f_f = 1\0, 2\n", 1, 28, fp);
    fclose(fp);
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_null(sw);
    assert_non_null(strstr(nf_error_message(), "NUL byte at offset 22"));
    /* one byte over the limit: refused as too large */
    fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs("[sweep]\nstrand.f_f = 1, 2\n", fp);
    for (long i = (long)strlen("[sweep]\nstrand.f_f = 1, 2\n"); i < (1 << 20) + 1; i++)
        fputc(i % 64 ? ' ' : '\n', fp);
    fclose(fp);
    assert_int_equal(nf_sweep_read(path, &sw), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "larger than 1048576 bytes"));
    unlink(path);
    rmdir(dir);
}

static void test_ids(void **state) {
    nf_case a, b;
    char ia[NF_SWEEP_ID_LEN + 1], ib[NF_SWEEP_ID_LEN + 1];
    nf_case_default(&a);
    assert_int_equal(nf_sweep_case_id(&a, ia), NF_OK);
    assert_int_equal((int)strlen(ia), NF_SWEEP_ID_LEN);
    /* same physics, other spelling or bookkeeping: same id */
    b = a;
    assert_int_equal(nf_case_set(&b, "strand.f_f=1.0"), NF_OK);
    assert_int_equal(nf_case_set(&b, "case.name=other"), NF_OK);
    assert_int_equal(nf_case_set(&b, "solver.threads=3"), NF_OK);
    assert_int_equal(nf_case_set(&b, "output.curves=false"), NF_OK);
    assert_int_equal(nf_sweep_case_id(&b, ib), NF_OK);
    assert_string_equal(ia, ib);
    /* other physics or numerics: another id */
    const char *const changes[] = {"strand.f_f=2", "network.layers=41", "network.angle=1",
                                   "solver.hc_tol=1e-7", "strand.reference=prestressed"};
    for (int k = 0; k < 5; k++) {
        b = a;
        assert_int_equal(nf_case_set(&b, changes[k]), NF_OK);
        assert_int_equal(nf_sweep_case_id(&b, ib), NF_OK);
        assert_string_not_equal(ia, ib);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values), cmocka_unit_test(test_bad_values),
        cmocka_unit_test(test_read),   cmocka_unit_test(test_read_text),
        cmocka_unit_test(test_ids),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
