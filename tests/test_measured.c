/* test_measured.c - the measured-curve reader: header, comments and blank
 * lines skipped, units applied, line numbers kept; bad files refused with
 * the key, the file, the line and the value named. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "netfrac/measured.h"
#include "netfrac/status.h"

/* Write text to a fresh temporary file; returns its path (static buffer). */
static const char *temp_file(const char *text) {
    static char path[64];
    snprintf(path, sizeof path, "/tmp/nf_test_measured_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    return path;
}

static void test_reads(void **state) {
    const char *p = temp_file("# a comment\n\nh_mm, force_N\n1, 0\n1.5,2 # note\n\n"
                              "2 ,3\n3, 5\n");
    nf_measured m;
    assert_int_equal(nf_measured_read(p, "curve", "h,force", 1e-3, 10.0, 4, &m), NF_OK);
    assert_int_equal(m.n, 4);
    assert_true(m.x[1] == 1.5e-3 && m.y[1] == 20.0 && m.y[3] == 50.0);
    assert_true(m.line[0] == 4 && m.line[2] == 7);
    nf_measured_free(&m);
    assert_null(m.x);
    unlink(p);
}

static void expect(const char *text, int code, const char *what) {
    const char *p = temp_file(text);
    nf_measured m;
    assert_int_equal(nf_measured_read(p, "strand.table", "length,force", 1, 1, 4, &m),
                     code);
    assert_int_equal(m.n, 0);
    const char *msg = nf_error_message();
    if (!strstr(msg, "strand.table = /tmp/nf_test_measured_") || !strstr(msg, what))
        fail_msg("message \"%s\" lacks \"%s\"", msg, what);
    unlink(p);
}

static void test_rejects(void **state) {
    expect("L,f\n1,0\n2,1\n2,2\n3,3\n", NF_EINVAL,
           "line 4: length 2 is not greater than 2 (line 3); lengths must increase");
    expect("L,f\n1,0\n2,1\n3,0.5\n4,3\n", NF_EINVAL,
           "line 4: force 0.5 is not greater than 1 (line 3); forces must increase");
    expect("L,f\n1,0\n2,1\nthree,2\n4,3\n", NF_EINVAL,
           "line 4: cannot read \"three,2\" as length,force");
    expect("L,f\n1,0\n2,nan\n3,2\n4,3\n", NF_EINVAL, "line 3: cannot read");
    expect("L,f\n1,0\n2,1\n3,2\n", NF_EINVAL, "3 data rows; at least 4 are needed");
    nf_measured m;
    assert_int_equal(
        nf_measured_read("/nonexistent/x.csv", "curve", "h,force", 1, 1, 4, &m), NF_EIO);
    assert_non_null(
        strstr(nf_error_message(), "curve = /nonexistent/x.csv: cannot open"));
}

/* Refused before anything is read: a device, a pipe, a directory and a file
 * over NF_MEASURED_MAX_BYTES; a NUL byte is refused with its line. */
static void test_limits(void **state) {
    (void)state;
    nf_measured m;
    assert_int_equal(
        nf_measured_read("/dev/zero", "strand.table", "length,force", 1, 1, 4, &m),
        NF_EINVAL);
    assert_non_null(
        strstr(nf_error_message(), "strand.table = /dev/zero: not a regular file"));
    assert_int_equal(nf_measured_check_file("/dev/zero", "strand.table"), NF_EINVAL);
    assert_int_equal(nf_measured_read("/tmp", "curve", "h,force", 1, 1, 4, &m),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "curve = /tmp: not a regular file"));

    char fifo[] = "/tmp/nf_test_measured_fifo_XXXXXX";
    assert_non_null(mkdtemp(fifo));
    char fifo_path[96];
    snprintf(fifo_path, sizeof fifo_path, "%s/f.csv", fifo);
    assert_int_equal(mkfifo(fifo_path, 0600), 0);
    assert_int_equal(
        nf_measured_read(fifo_path, "strand.table", "length,force", 1, 1, 4, &m),
        NF_EINVAL); /* and does not wait for a writer */
    assert_non_null(strstr(nf_error_message(), "not a regular file"));
    unlink(fifo_path);
    rmdir(fifo);

    /* one byte over the limit (sparse: nothing is written) */
    const char *p = temp_file("L,f\n1,0\n2,1\n3,2\n4,3\n");
    assert_int_equal(truncate(p, NF_MEASURED_MAX_BYTES + 1), 0);
    assert_int_equal(nf_measured_read(p, "strand.table", "length,force", 1, 1, 4, &m),
                     NF_EINVAL);
    assert_int_equal(m.n, 0);
    if (!strstr(nf_error_message(),
                "67108865 bytes, larger than the limit of 67108864 bytes (64 MiB)"))
        fail_msg("message \"%s\"", nf_error_message());
    assert_int_equal(nf_measured_check_file(p, "strand.table"), NF_EINVAL);
    /* exactly at the limit the file is read (here: refused later for its content) */
    assert_int_equal(truncate(p, NF_MEASURED_MAX_BYTES), 0);
    assert_int_equal(nf_measured_check_file(p, "strand.table"), NF_OK);
    unlink(p);

    /* a NUL byte cuts no line silently: "2,1\0junk" is refused at line 3 */
    char path[64];
    snprintf(path, sizeof path, "/tmp/nf_test_measured_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    static const char nul[] = "L,f\n1,0\n2,1\0junk\n3,2\n4,3\n";
    assert_int_equal(write(fd, nul, sizeof nul - 1), (ssize_t)(sizeof nul - 1));
    close(fd);
    assert_int_equal(nf_measured_read(path, "strand.table", "length,force", 1, 1, 4, &m),
                     NF_EINVAL);
    assert_int_equal(m.n, 0);
    assert_non_null(strstr(nf_error_message(), "line 3: NUL byte"));
    unlink(path);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reads),
        cmocka_unit_test(test_rejects),
        cmocka_unit_test(test_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
