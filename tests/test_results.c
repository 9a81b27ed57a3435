/* test_results.c - the results schema (results.h) against a real run: the
 * "results" block of a small run's results.json has exactly the table's
 * fields, in its order, each of the table's type, every number finite where
 * the table does not say it may be null, each value the one of the struct it
 * is taken from; a 3D result adds t0 and section; the solver counters and
 * decay's subset; a sweep's record reads its run columns back unchanged; and
 * the tables themselves (names unique, every row with unit, meaning, source). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <cjson/cJSON.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/io.h"
#include "netfrac/puretest.h"
#include "netfrac/results.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

/* ---- a small run, made once ----------------------------------------------------- */

typedef struct run {
    nf_case c;
    nf_strand *s;
    nf_puretest_result r;
    cJSON *root; /* its results.json, parsed back */
} run;

static cJSON *read_json(const char *path) {
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, fp);
    fclose(fp);
    text[n] = '\0';
    return cJSON_Parse(text);
}

static int setup(void **state) {
    run *u = calloc(1, sizeof *u);
    nf_strand_params p;
    nf_strand_info in;
    char dir[64] = "/tmp/nf_test_results_XXXXXX", path[128];
    if (!u || !mkdtemp(dir)) return -1;
    nf_case_default(&u->c);
    if (nf_case_set(&u->c, "network.layers=6") < 0) return -1;
    nf_case_strand_params(&u->c, &p);
    if (nf_strand_create(&p, &u->s) < 0) return -1;
    nf_strand_get_info(u->s, &in);
    u->c.lattice.L0 = in.L0;
    if (nf_puretest_run(&u->c, u->s, &u->r, NULL, NULL, NULL, NULL, NULL) < 0) return -1;
    if (u->r.outcome != NF_OUTCOME_RUPTURE) return -1;
    if (nf_io_write_run(dir, &u->c, u->s, &u->r, NULL, NULL, NULL) < 0) return -1;
    snprintf(path, sizeof path, "%s/results.json", dir);
    u->root = read_json(path);
    unlink(path);
    snprintf(path, sizeof path, "%s/case.ini", dir);
    unlink(path);
    snprintf(path, sizeof path, "%s/%s", dir, NF_IO_MANIFEST);
    unlink(path);
    rmdir(dir);
    *state = u;
    return u->root ? 0 : -1;
}

static int teardown(void **state) {
    run *u = *state;
    cJSON_Delete(u->root);
    nf_strand_destroy(&u->s);
    free(u);
    return 0;
}

/* ---- helpers -------------------------------------------------------------------- */

/* The item has the table's type; a number is finite unless optional. */
static void check_type(const char *name, const cJSON *it, nf_result_type type,
                       unsigned flags) {
    switch (type) {
    case NF_RESULT_NUMBER:
        if (cJSON_IsNull(it) && (flags & NF_RESULT_OPTIONAL)) return;
        if (!cJSON_IsNumber(it) || !isfinite(it->valuedouble))
            fail_msg("%s: not a finite number", name);
        break;
    case NF_RESULT_INTEGER:
        if (!cJSON_IsNumber(it) || it->valuedouble != floor(it->valuedouble))
            fail_msg("%s: not an integer", name);
        break;
    case NF_RESULT_STRING:
        if (!cJSON_IsString(it)) fail_msg("%s: not a text", name);
        break;
    case NF_RESULT_OBJECT:
        if (!cJSON_IsObject(it)) fail_msg("%s: not an object", name);
        break;
    case NF_RESULT_BOOL:
        if (!cJSON_IsBool(it)) fail_msg("%s: not a bool", name);
        break;
    case NF_RESULT_ARRAY:
        if (!cJSON_IsArray(it)) fail_msg("%s: not an array", name);
        break;
    }
}

/* obj holds exactly the fields f[0..n) (skipping those with flag skip), in order. */
static void check_block(const cJSON *obj, const nf_result_field *f, int n,
                        unsigned skip) {
    const cJSON *it = obj ? obj->child : NULL;
    for (int j = 0; j < n; j++) {
        if (f[j].flags & skip) continue;
        if (!it) fail_msg("field %s missing (the block ends before it)", f[j].name);
        if (strcmp(it->string, f[j].name))
            fail_msg("field %d: '%s' where the table has '%s'", j, it->string, f[j].name);
        check_type(f[j].name, it, f[j].type, f[j].flags);
        it = it->next;
    }
    if (it) fail_msg("field '%s' is not in the table", it->string);
}

static double num(const cJSON *o, const char *name) {
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, name);
    return cJSON_IsNumber(it) ? it->valuedouble : NAN;
}

/* ---- tests ---------------------------------------------------------------------- */

/* results.json of a 2D run: the table's fields and nothing else, in order */
static void test_run_block_is_the_table(void **state) {
    run *u = *state;
    const cJSON *res = cJSON_GetObjectItemCaseSensitive(u->root, NF_RESULTS_BLOCK);
    assert_non_null(res);
    assert_true(u->r.t0 == 0); /* 2D: no t0, section */
    check_block(res, nf_result_fields, NF_RESULT_COUNT, NF_RESULT_3D);
    const cJSON *sv = cJSON_GetObjectItemCaseSensitive(res, "solver");
    check_block(cJSON_GetObjectItemCaseSensitive(sv, "notched"), nf_solver_fields,
                NF_SOLVER_FIELD_COUNT, 0);
    check_block(cJSON_GetObjectItemCaseSensitive(sv, "unnotched"), nf_solver_fields,
                NF_SOLVER_FIELD_COUNT, 0);
}

/* each value is the one of the struct member the table names */
static void test_values_from_the_struct(void **state) {
    run *u = *state;
    const nf_puretest_result *r = &u->r;
    const cJSON *res = cJSON_GetObjectItemCaseSensitive(u->root, NF_RESULTS_BLOCK);
    for (int id = 0; id < NF_RESULT_COUNT; id++) {
        const nf_result_field *f = &nf_result_fields[id];
        if (f->from != NF_FROM_RESULT || (f->flags & NF_RESULT_3D)) continue;
        const char *m = (const char *)r + f->offset;
        const cJSON *it = cJSON_GetObjectItemCaseSensitive(res, f->name);
        if (f->type == NF_RESULT_NUMBER) {
            /* cJSON prints 15 digits when they read back within DBL_EPSILON */
            const double v = *(const double *)m, w = num(res, f->name);
            if (isfinite(v) && !(fabs(w - v) <= 2 * DBL_EPSILON * fabs(v)))
                fail_msg("%s: %.17g in results.json, %.17g in the result", f->name, w, v);
        } else if (f->type == NF_RESULT_INTEGER) {
            assert_true(num(res, f->name) == (double)*(const int64_t *)m);
        } else if (f->type == NF_RESULT_STRING) {
            assert_string_equal(it->valuestring, m);
        }
    }
    assert_true(r->gamma0 > 0 && num(res, "gamma0") > 0);
    assert_true(num(res, "nodes") == (double)r->nodes && r->nodes > 0);
    assert_true(num(res, "load_steps") ==
                (double)(r->notched_stats.load_steps + r->unnotched_stats.load_steps));
    assert_true(num(res, "outcome_code") == NF_OUTCOME_RUPTURE);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(res, "outcome")->valuestring,
                        "rupture");
    assert_true(num(res, "mpi_ranks") == 1);
}

/* a 3D result adds t0 and section, in their places */
static void test_3d_adds_thickness(void **state) {
    run *u = *state;
    nf_puretest_result r = u->r;
    r.t0 = 0.5, r.section = r.w0 * r.t0;
    int oom = 0;
    cJSON *o = cJSON_CreateObject();
    nf_results_add_all(o, &u->c, &r, &oom);
    assert_int_equal(oom, 0);
    check_block(o, nf_result_fields, NF_RESULT_COUNT, 0);
    assert_true(num(o, "section") == r.section);
    cJSON_Delete(o);
}

/* decay_solver: the counters without those of the loading */
static void test_decay_solver_subset(void **state) {
    run *u = *state;
    int oom = 0, n = 0;
    cJSON *o = cJSON_CreateObject();
    nf_results_add_solver(o, "decay_solver", &u->r.notched_stats, 1, &oom);
    assert_int_equal(oom, 0);
    const cJSON *d = cJSON_GetObjectItemCaseSensitive(o, "decay_solver");
    check_block(d, nf_solver_fields, NF_SOLVER_FIELD_COUNT, NF_RESULT_LOADING);
    assert_null(cJSON_GetObjectItemCaseSensitive(d, "load_steps"));
    for (const cJSON *it = d->child; it; it = it->next)
        n++;
    assert_int_equal(n, NF_SOLVER_FIELD_COUNT - 3);
    cJSON_Delete(o);
}

/* a sweep's record: the run columns read back unchanged, the case's columns */
static void test_sweep_record(void **state) {
    run *u = *state;
    nf_strand_info in;
    nf_strand_get_info(u->s, &in);
    const cJSON *res = cJSON_GetObjectItemCaseSensitive(u->root, NF_RESULTS_BLOCK);
    const nf_sweep_outcome o = {"0123456789abcdef", 1, 1.23456, "rupture", "fine"};
    int oom = 0;
    cJSON *rec = cJSON_CreateObject();
    nf_sweep_record_head(rec, &o, &oom);
    nf_sweep_record_tail(rec, &u->c, &in, res, &o, &oom);
    assert_int_equal(oom, 0);
    const cJSON *it = rec->child;
    for (int j = 0; j < NF_COLUMN_COUNT; j++, it = it->next) {
        nf_sweep_column col = nf_sweep_column_of((nf_column_id)j);
        assert_non_null(it);
        assert_string_equal(it->string, col.name);
        check_type(col.name, it, col.type, 0);
        if (col.from == NF_COLUMN_FROM_RUN && col.type != NF_RESULT_STRING)
            assert_true(num(rec, col.name) == num(res, col.name));
    }
    assert_null(it);
    assert_true(num(rec, "M") == num(res, "M")); /* closed form both ways */
    assert_true(num(rec, "U_strand") == num(res, "U_strand"));
    assert_true(num(rec, "wall_time_s") == 1.235); /* to the ms */
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(rec, "lattice")->valuestring,
                        "triangular");
    cJSON_Delete(rec);
}

/* the tables: names unique, rows complete, columns of a run name a run field */
static void test_tables(void **state) {
    (void)state;
    for (int i = 0; i < NF_RESULT_COUNT; i++) {
        const nf_result_field *f = &nf_result_fields[i];
        assert_non_null(f->name);
        assert_true(f->unit && f->unit[0] && f->meaning && f->meaning[0]);
        assert_true(f->source && f->source[0]);
        assert_string_equal(nf_result_name((nf_result_id)i), f->name);
        for (int j = 0; j < i; j++)
            assert_string_not_equal(nf_result_fields[j].name, f->name);
    }
    for (int i = 0; i < NF_SOLVER_FIELD_COUNT; i++)
        for (int j = 0; j < i; j++)
            assert_string_not_equal(nf_solver_fields[j].name, nf_solver_fields[i].name);
    for (int i = 0; i < NF_COLUMN_COUNT; i++) {
        nf_sweep_column a = nf_sweep_column_of((nf_column_id)i);
        assert_true(a.name && a.unit && a.meaning);
        assert_string_equal(nf_sweep_column_name((nf_column_id)i), a.name);
        if (a.field >= 0) assert_string_equal(a.name, nf_result_fields[a.field].name);
        for (int j = 0; j < i; j++)
            assert_string_not_equal(nf_sweep_column_name((nf_column_id)j), a.name);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_run_block_is_the_table),
        cmocka_unit_test(test_values_from_the_struct),
        cmocka_unit_test(test_3d_adds_thickness),
        cmocka_unit_test(test_decay_solver_subset),
        cmocka_unit_test(test_sweep_record),
        cmocka_unit_test(test_tables),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
