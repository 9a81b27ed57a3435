/* test_io.c - result files: results.json parses back with every required
 * name, the curves and strand CSVs have their headers and rows, no temporary
 * file survives, and every failure (unwritable directory, or a failure
 * injected at each file step) returns NF_EIO and leaves nothing (io.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <cjson/cJSON.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

extern int nf__io_fail_at; /* io.c: make the k-th file step fail */

/* ---- helpers ------------------------------------------------------------------- */

typedef struct fixture {
    char dir[64]; /* fresh temporary directory */
    nf_case c;
    nf_strand *s;
    nf_puretest_result r;
    nf_curve notched, unnotched;
} fixture;

static int count_entries(const char *dir, int *hidden) {
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (hidden) *hidden = 0;
    if (!d) return -1;
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        n++;
        if (hidden && e->d_name[0] == '.') (*hidden)++;
    }
    closedir(d);
    return n;
}

static void empty_dir(const char *dir) {
    DIR *d = opendir(dir);
    struct dirent *e;
    char path[512];
    if (!d) return;
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        remove(path);
    }
    closedir(d);
}

static char *slurp(const char *path) {
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, fp) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    if (buf) buf[n] = '\0';
    fclose(fp);
    return buf;
}

static int setup(void **state) {
    fixture *f = calloc(1, sizeof *f);
    nf_strand_params p;
    if (!f) return -1;
    snprintf(f->dir, sizeof f->dir, "/tmp/nf_test_io_XXXXXX");
    if (!mkdtemp(f->dir)) return -1;
    nf_case_default(&f->c);
    if (nf_case_set(&f->c, "strand.law=linear") < 0) return -1;
    nf_case_strand_params(&f->c, &p);
    if (nf_strand_create(&p, &f->s) < 0) return -1;
    nf_strand_info in;
    nf_strand_get_info(f->s, &in);
    f->c.lattice.L0 = in.L0;

    nf_puretest_result *r = &f->r;
    r->outcome = NF_OUTCOME_RUPTURE;
    snprintf(r->message, sizeof r->message, "h_c located");
    r->nodes = 100, r->strands = 270, r->dofs = 160, r->notched_strands = 4;
    r->h0 = 1.5, r->w0 = 3.0, r->M = 2.0, r->M_counted = 2.0;
    r->h_c = 3.0, r->h_c_over_h0 = 2.0, r->h_c_rel_uncertainty = 1e-9;
    r->critical_strand = 17, r->critical_x = 1.5, r->critical_y = NAN;
    r->gamma0 = 1.25, r->gamma0_integrated = 1.2501, r->gamma0_cell = NAN;
    r->U_strand = 0.4, r->gamma0_over_M = 0.625, r->alpha = 0.625;
    r->lake_thomas_ratio = 1.5625;
    r->notched_stats.load_steps = 10, r->unnotched_stats.load_steps = 5;
    r->notched_stats.newton_iterations = 30, r->unnotched_stats.newton_iterations = 12;
    r->notched_stats.factorizations = 31, r->unnotched_stats.factorizations = 13;
    r->wall_time_s = 0.5;
    for (int i = 0; i < 4; i++) {
        double h = 1.5 + 0.5 * i;
        if (nf_curve_push(&f->notched, h, 0.1 * i, 0.1 * i / 3.0, 0.2 + 0.2 * i) < 0 ||
            nf_curve_push(&f->unnotched, h, 0.2 * i, 0.2 * i / 3.0, 0.2 + 0.1 * i) < 0)
            return -1;
    }
    *state = f;
    return 0;
}

static int teardown(void **state) {
    fixture *f = *state;
    nf__io_fail_at = 0;
    empty_dir(f->dir);
    rmdir(f->dir);
    nf_strand_destroy(&f->s);
    nf_curve_free(&f->notched);
    nf_curve_free(&f->unnotched);
    free(f);
    return 0;
}

static cJSON *need(cJSON *o, const char *name) {
    cJSON *it = cJSON_GetObjectItemCaseSensitive(o, name);
    if (!it) print_error("results.json lacks '%s'\n", name);
    assert_non_null(it);
    return it;
}

/* ---- results.json --------------------------------------------------------------- */

static void test_write_run(void **state) {
    fixture *f = *state;
    char path[256];
    int hidden;
    assert_int_equal(
        nf_io_write_run(f->dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL), NF_OK);
    assert_int_equal(count_entries(f->dir, &hidden), 4); /* json, ini, 2 csv */
    assert_int_equal(hidden, 0);                         /* no temporaries left */

    snprintf(path, sizeof path, "%s/results.json", f->dir);
    char *text = slurp(path);
    assert_non_null(text);
    cJSON *root = cJSON_Parse(text);
    free(text);
    assert_non_null(root);
    assert_true(cJSON_IsString(need(root, "netfrac")));
    assert_string_equal(need(root, "reference_state")->valuestring, "stress-free");

    cJSON *c = need(root, "case");
    assert_string_equal(need(need(c, "strand"), "law")->valuestring, "linear");
    assert_true(cJSON_IsNull(need(need(c, "strand"), "nonlinearity")));
    need(need(c, "network"), "layers");
    need(need(c, "solver"), "hc_tol");
    need(need(c, "output"), "curves");

    cJSON *d = need(root, "derived");
    static const char *const derived[] = {"law",   "reference", "f_f",  "L_f",
                                          "L0",    "K1",        "K2",   "Lx",
                                          "k_lin", "k0",        "f_L0", "U_strand"};
    for (size_t i = 0; i < sizeof derived / sizeof derived[0]; i++)
        need(d, derived[i]);
    assert_string_equal(need(d, "law")->valuestring, "linear");
    assert_true(cJSON_IsNull(need(d, "K1"))); /* NAN -> null */

    cJSON *r = need(root, "results");
    static const char *const results[] = {"gamma0",
                                          "M",
                                          "gamma0_over_M",
                                          "alpha",
                                          "h_c_over_h0",
                                          "U_strand",
                                          "lake_thomas_ratio",
                                          "nodes",
                                          "strands",
                                          "load_steps",
                                          "newton_iterations",
                                          "factorizations",
                                          "wall_time_s",
                                          "outcome",
                                          "h_c",
                                          "h0",
                                          "w0",
                                          "M_counted",
                                          "gamma0_integrated",
                                          "gamma0_cell",
                                          "dofs",
                                          "notched_strands",
                                          "h_c_rel_uncertainty",
                                          "critical_strand",
                                          "critical_x",
                                          "critical_y",
                                          "message",
                                          "solver"};
    for (size_t i = 0; i < sizeof results / sizeof results[0]; i++)
        need(r, results[i]);
    assert_true(need(r, "gamma0")->valuedouble == 1.25);
    assert_true(need(r, "alpha")->valuedouble == 0.625);
    assert_string_equal(need(r, "outcome")->valuestring,
                        nf_outcome_name(NF_OUTCOME_RUPTURE));
    assert_int_equal((int)need(r, "load_steps")->valuedouble, 15); /* both samples */
    assert_int_equal((int)need(r, "newton_iterations")->valuedouble, 42);
    assert_int_equal((int)need(r, "factorizations")->valuedouble, 44);
    assert_true(cJSON_IsNull(need(r, "critical_y")));
    assert_true(cJSON_IsNull(need(r, "gamma0_cell")));
    cJSON *sv = need(r, "solver");
    assert_int_equal((int)need(need(sv, "notched"), "load_steps")->valuedouble, 10);
    assert_int_equal((int)need(need(sv, "unnotched"), "newton_iterations")->valuedouble,
                     12);
    need(need(sv, "notched"), "t_factor");
    cJSON_Delete(root);

    /* curves: header and one row per state, %.17g round trip */
    snprintf(path, sizeof path, "%s/notched.csv", f->dir);
    text = slurp(path);
    assert_non_null(text);
    assert_true(!strncmp(text, "h,force,stretch_max\n", 20));
    int lines = 0;
    for (char *p = text; *p; p++)
        lines += *p == '\n';
    assert_int_equal(lines, 1 + (int)f->notched.n);
    double h, force, smax;
    assert_int_equal(sscanf(text + 20, "%lf,%lf,%lf", &h, &force, &smax), 3);
    assert_true(h == f->notched.h[0] && smax == f->notched.stretch_max[0]);
    free(text);
    snprintf(path, sizeof path, "%s/unnotched.csv", f->dir);
    text = slurp(path);
    assert_non_null(text);
    assert_true(!strncmp(text, "h,s\n", 4));
    free(text);

    /* the echoed case.ini reads back */
    nf_case back;
    nf_case_default(&back);
    snprintf(path, sizeof path, "%s/case.ini", f->dir);
    assert_int_equal(nf_case_read_file(&back, path), NF_OK);
    assert_int_equal(back.strand.law, NF_LAW_LINEAR);
    assert_int_equal(nf_case_validate(&back), NF_OK);

    /* a second run replaces the files, still no temporaries; the curves it
       does not write are gone (one run's files in the folder) */
    f->r.gamma0 = 2.5;
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL), NF_OK);
    assert_int_equal(count_entries(f->dir, &hidden), 2);
    assert_int_equal(hidden, 0);
}

static void test_without_curves(void **state) {
    fixture *f = *state;
    char sub[128];
    snprintf(sub, sizeof sub, "%s/a/b", f->dir); /* created with parents */
    assert_int_equal(nf_io_write_run(sub, &f->c, f->s, &f->r, NULL, NULL, NULL), NF_OK);
    assert_int_equal(count_entries(sub, NULL), 2); /* results.json, case.ini */
    empty_dir(sub);
    rmdir(sub);
    snprintf(sub, sizeof sub, "%s/a", f->dir);
    rmdir(sub);
}

/* ---- failures leave nothing -------------------------------------------------------- */

static void test_unwritable(void **state) {
    fixture *f = *state;
    char file[128], dir[160];
    snprintf(file, sizeof file, "%s/plainfile", f->dir);
    FILE *fp = fopen(file, "w");
    assert_non_null(fp);
    fclose(fp);
    snprintf(dir, sizeof dir, "%s/out", file); /* a directory under a file */
    nf_error_clear();
    assert_int_equal(nf_io_write_run(dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL),
                     NF_EIO);
    assert_non_null(strstr(nf_error_message(), file));
    assert_int_equal(count_entries(f->dir, NULL), 1); /* only plainfile */
    /* the output directory names an existing file */
    assert_int_equal(nf_io_write_run(file, &f->c, f->s, &f->r, NULL, NULL, NULL), NF_EIO);
    assert_non_null(strstr(nf_error_message(), file));
    remove(file);

    if (geteuid() != 0) { /* root ignores permissions */
        snprintf(dir, sizeof dir, "%s/ro", f->dir);
        assert_int_equal(mkdir(dir, 0500), 0);
        assert_int_equal(
            nf_io_write_run(dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL), NF_EIO);
        assert_non_null(strstr(nf_error_message(), dir));
        assert_int_equal(count_entries(dir, NULL), 0);
        rmdir(dir);
    }
}

/* Make each file step (create, close, rename) fail in turn. */
static void test_injected_failures(void **state) {
    fixture *f = *state;
    int k, failures = 0;
    for (k = 1; k < 100; k++) {
        empty_dir(f->dir);
        nf__io_fail_at = k;
        int rc = nf_io_write_run(f->dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL);
        if (rc == NF_OK) break;
        assert_int_equal(rc, NF_EIO);
        assert_int_equal(count_entries(f->dir, NULL), 0); /* nothing, not even temps */
        failures++;
    }
    nf__io_fail_at = 0;
    assert_true(k < 100);
    assert_int_equal(failures, 12); /* 4 files x (create, close, rename) */
    assert_int_equal(count_entries(f->dir, NULL), 4);
}

/* ---- the strand table -----------------------------------------------------------------
 */

static void test_strand_csv(void **state) {
    fixture *f = *state;
    nf_strand_info in;
    char *text = NULL;
    size_t len = 0;
    nf_strand_get_info(f->s, &in);
    FILE *fp = open_memstream(&text, &len);
    assert_int_equal(nf_io_write_strand_csv(f->s, 5, fp), NF_OK);
    fclose(fp);
    assert_true(!strncmp(text, "L,f,k,u\n", 8));
    char *p = text + 8;
    double L[5], force[5], k, u;
    for (int i = 0; i < 5; i++) {
        assert_int_equal(sscanf(p, "%lf,%lf,%lf,%lf", &L[i], &force[i], &k, &u), 4);
        p = strchr(p, '\n') + 1;
        if (i) assert_true(L[i] > L[i - 1] && force[i] >= force[i - 1]);
    }
    assert_true(*p == '\0');
    assert_true(L[0] == in.L0);  /* stress-free: from L0 */
    assert_true(L[4] == in.L_f); /* to L_f */
    assert_true(force[0] == 0.0);
    free(text);

    fp = open_memstream(&text, &len);
    assert_int_equal(nf_io_write_strand_csv(f->s, 1, fp), NF_EINVAL);
    fclose(fp);
    free(text);
}

static void test_mkdir_p(void **state) {
    fixture *f = *state;
    char dir[160];
    struct stat st;
    snprintf(dir, sizeof dir, "%s/x/y/z", f->dir);
    assert_int_equal(nf_io_mkdir_p(dir), NF_OK);
    assert_int_equal(stat(dir, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    assert_int_equal(nf_io_mkdir_p(dir), NF_OK); /* exists: fine */
    rmdir(dir);
    snprintf(dir, sizeof dir, "%s/x/y", f->dir);
    rmdir(dir);
    snprintf(dir, sizeof dir, "%s/x", f->dir);
    rmdir(dir);
    assert_int_equal(nf_io_mkdir_p(""), NF_EINVAL);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_write_run, setup, teardown),
        cmocka_unit_test_setup_teardown(test_without_curves, setup, teardown),
        cmocka_unit_test_setup_teardown(test_unwritable, setup, teardown),
        cmocka_unit_test_setup_teardown(test_injected_failures, setup, teardown),
        cmocka_unit_test_setup_teardown(test_strand_csv, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mkdir_p, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
