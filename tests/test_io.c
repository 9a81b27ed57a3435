/* test_io.c - result files: results.json parses back with every required
 * name, the curves and strand CSVs have their headers and rows, no temporary
 * file survives, and every failure (unwritable directory, or a failure
 * injected at each file step) returns NF_EIO and leaves nothing (io.h).
 * Output sets: a folder of other files is refused; a second run replaces the
 * first as a set, and a failure at any step of it leaves the first set whole
 * or no set, never a mix; a run without an answer removes the previous set;
 * a swap killed half-way and its staging folder are cleaned by the next run;
 * a manifest naming a path outside its folder is refused. */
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

#include "base/fault.h"
#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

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
        if (!strcmp(e->d_name, NF_IO_MANIFEST)) continue; /* counted apart */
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
        if (remove(path) != 0) { /* a staging folder */
            empty_dir(path);
            rmdir(path);
        }
    }
    closedir(d);
}

/* 1 if dir holds the netfrac manifest. */
static int has_manifest(const char *dir) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, NF_IO_MANIFEST);
    return access(path, F_OK) == 0;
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

/* An empty regular file at path. */
static void touch(const char *path) {
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fclose(fp);
}

/* ---- results.json --------------------------------------------------------------- */

static void test_write_run(void **state) {
    fixture *f = *state;
    char path[256];
    int hidden;
    assert_int_equal(
        nf_io_write_run(f->dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL),
        NF_OK);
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

    /* a second run without curves replaces the set: the first run's curves
       go (one run's files in a folder), still no temporaries */
    f->r.gamma0 = 2.5;
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                     NF_OK);
    assert_int_equal(count_entries(f->dir, &hidden), 2);
    assert_int_equal(hidden, 0);
    snprintf(path, sizeof path, "%s/notched.csv", f->dir);
    assert_true(access(path, F_OK) != 0);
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
    touch(file);
    snprintf(dir, sizeof dir, "%s/out", file); /* a directory under a file */
    nf_error_clear();
    assert_int_equal(
        nf_io_write_run(dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL),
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
            nf_io_write_run(dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL),
            NF_EIO);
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
        int rc =
            nf_io_write_run(f->dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL);
        if (rc == NF_OK) break;
        assert_int_equal(rc, NF_EIO);
        assert_int_equal(count_entries(f->dir, NULL), 0); /* nothing, not even temps */
        failures++;
    }
    nf__io_fail_at = 0;
    assert_true(k < 100);
    assert_true(failures >= 12); /* 4 files x (create, close, rename), and the set */
    assert_int_equal(count_entries(f->dir, NULL), 4);
    assert_true(has_manifest(f->dir));
}

/* ---- output sets ---------------------------------------------------------------- */

/* gamma0 in DIR/results.json, or NAN without one. */
static double results_gamma0(const char *dir) {
    char path[512];
    snprintf(path, sizeof path, "%s/results.json", dir);
    char *text = slurp(path);
    if (!text) return NAN;
    cJSON *root = cJSON_Parse(text);
    free(text);
    cJSON *g = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(root, "results"), "gamma0");
    double v = cJSON_IsNumber(g) ? g->valuedouble : NAN;
    cJSON_Delete(root);
    return v;
}

static int exists_in(const char *dir, const char *name) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, F_OK) == 0;
}

/* A folder of someone else's files is refused, naming --out and a file. */
static void test_set_foreign(void **state) {
    fixture *f = *state;
    char path[512];
    snprintf(path, sizeof path, "%s/thesis.tex", f->dir);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("precious\n", fp);
    fclose(fp);
    nf_error_clear();
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                     NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "--out"));
    assert_non_null(strstr(nf_error_message(), "thesis.tex"));
    assert_int_equal(count_entries(f->dir, NULL), 1); /* nothing written */
    assert_false(has_manifest(f->dir));
    char *text = slurp(path);
    assert_string_equal(text, "precious\n");
    free(text);
    /* an empty or missing folder is taken */
    unlink(path);
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                     NF_OK);
    assert_true(has_manifest(f->dir));
}

/* A second set replaces the first; a failure at each of its steps leaves
 * the first set whole or no set, never the new results.json beside the old
 * curves, and no staging folder. */
static void test_set_replace(void **state) {
    fixture *f = *state;
    int k, hidden, kept = 0, gone = 0;
    for (k = 1; k < 200; k++) {
        empty_dir(f->dir);
        f->r.gamma0 = 1.25;
        assert_int_equal(
            nf_io_write_run(f->dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL),
            NF_OK);
        f->r.gamma0 = 2.5;
        nf__io_fail_at = k;
        int rc = nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL);
        nf__io_fail_at = 0;
        int n = count_entries(f->dir, &hidden);
        assert_int_equal(hidden, 0); /* no temporary, no staging folder */
        assert_true(has_manifest(f->dir) == (n > 0)); /* no set: no manifest alone */
        if (rc == NF_OK) break;
        assert_int_equal(rc, NF_EIO);
        if (n == 4) { /* the first set, whole */
            assert_true(results_gamma0(f->dir) == 1.25);
            assert_true(exists_in(f->dir, "notched.csv"));
            kept++;
        } else {
            if (n != 0) fail_msg("failure at file step %d left %d files", k, n);
            gone++;
        }
    }
    assert_true(k < 200);
    assert_true(kept > 0 && gone > 0); /* both before and during the swap */
    assert_int_equal(count_entries(f->dir, NULL), 2); /* the second set */
    assert_true(results_gamma0(f->dir) == 2.5);
    assert_false(exists_in(f->dir, "notched.csv"));
}

/* A run that ends without an answer removes the previous set (its
 * results.json first); a folder it made is removed with it. */
static void test_set_no_answer(void **state) {
    fixture *f = *state;
    nf_io_set set;
    assert_int_equal(
        nf_io_write_run(f->dir, &f->c, f->s, &f->r, &f->notched, &f->unnotched, NULL),
        NF_OK);
    assert_int_equal(nf_io_set_claim(&set, f->dir, "run"), NF_OK);
    assert_int_equal(nf_io_set_end(&set, 0), NF_OK);
    assert_int_equal(count_entries(f->dir, NULL), 0);
    assert_false(has_manifest(f->dir)); /* nothing else was there */
    /* kept beside a file that is not the set's (a checkpoint) */
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                     NF_OK);
    assert_int_equal(nf_io_set_claim(&set, f->dir, "run"), NF_OK);
    char path[512];
    snprintf(path, sizeof path, "%s/checkpoint.bin", f->dir);
    touch(path);
    assert_int_equal(nf_io_set_end(&set, 0), NF_OK);
    assert_int_equal(count_entries(f->dir, NULL), 1);
    assert_false(exists_in(f->dir, "results.json"));
    assert_true(has_manifest(f->dir)); /* the folder stays netfrac's */
    /* a missing folder claimed and ended without a set is removed */
    char sub[160];
    snprintf(sub, sizeof sub, "%s/new", f->dir);
    assert_int_equal(nf_io_set_claim(&set, sub, "run"), NF_OK);
    assert_true(has_manifest(sub));
    assert_int_equal(nf_io_set_end(&set, 0), NF_OK);
    assert_true(access(sub, F_OK) != 0);
}

/* What a swap killed half-way leaves (a manifest of both sets, state
 * replacing; a staging folder) is cleaned by the next run into the folder. */
static void test_set_killed(void **state) {
    fixture *f = *state;
    char path[512];
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                     NF_OK);
    snprintf(path, sizeof path, "%s/%s", f->dir, NF_IO_MANIFEST);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp,
            "%s\ncommand run\nstate replacing\nmain results.json\n"
            "file results.json\nfile case.ini\nfile notched.csv\n",
            NF_IO_MANIFEST_HEADER);
    fclose(fp);
    snprintf(path, sizeof path, "%s/notched.csv", f->dir);
    fp = fopen(path, "w");
    fclose(fp);
    snprintf(path, sizeof path, "%s/%sabc123", f->dir, NF_IO_STAGE_PREFIX);
    assert_int_equal(mkdir(path, 0755), 0);
    snprintf(path, sizeof path, "%s/%sabc123/critical.vtu", f->dir, NF_IO_STAGE_PREFIX);
    fp = fopen(path, "w");
    fclose(fp);
    unlink(strcat(strcpy(path, f->dir), "/results.json")); /* killed before it */
    f->r.gamma0 = 3.0;
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                     NF_OK);
    int hidden;
    assert_int_equal(count_entries(f->dir, &hidden), 2);
    assert_int_equal(hidden, 0);
    assert_true(results_gamma0(f->dir) == 3.0);
    char *text = slurp(strcat(strcpy(path, f->dir), "/" NF_IO_MANIFEST));
    assert_non_null(strstr(text, "state complete\n"));
    assert_null(strstr(text, "notched.csv"));
    free(text);
}

/* A manifest that names a path (or is not a manifest) is refused, and
 * nothing outside the folder is removed. */
static void test_set_bad_manifest(void **state) {
    fixture *f = *state;
    char path[512], victim[512];
    snprintf(victim, sizeof victim, "%s.victim", f->dir);
    touch(victim);
    static const char *const bodies[] = {"file ../x.victim\n", "file /etc/passwd\n",
                                         "main .netfrac\n", "rm -rf\n"};
    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/%s", f->dir, NF_IO_MANIFEST);
        FILE *fp = fopen(path, "w");
        assert_non_null(fp);
        fprintf(fp, "%s\ncommand run\n%s", NF_IO_MANIFEST_HEADER, bodies[i]);
        fclose(fp);
        nf_error_clear();
        assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                         NF_EINVAL);
        assert_non_null(strstr(nf_error_message(), "not a netfrac manifest"));
        assert_int_equal(count_entries(f->dir, NULL), 0);
    }
    assert_int_equal(access(victim, F_OK), 0);
    unlink(victim);
    unlink(path);
    /* a symbolic link in place of the manifest */
    assert_int_equal(symlink("/etc/hostname", path), 0);
    assert_int_equal(nf_io_write_run(f->dir, &f->c, f->s, &f->r, NULL, NULL, NULL),
                     NF_EINVAL);
    unlink(path);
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
        cmocka_unit_test_setup_teardown(test_set_foreign, setup, teardown),
        cmocka_unit_test_setup_teardown(test_set_replace, setup, teardown),
        cmocka_unit_test_setup_teardown(test_set_no_answer, setup, teardown),
        cmocka_unit_test_setup_teardown(test_set_killed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_set_bad_manifest, setup, teardown),
        cmocka_unit_test_setup_teardown(test_strand_csv, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mkdir_p, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
