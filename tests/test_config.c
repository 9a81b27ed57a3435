/* test_config.c - the case: defaults, strict parsing and its messages, --set
 * overrides, case files, table path resolution, the JSON / INI echo and the
 * default resolution of [strand] (config.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/config.h"
#include "netfrac/status.h"

/* Fixtures live in tests/data (NF_TEST_DATA, set by ctest). */
static const char *data_dir(void) {
    const char *d = getenv("NF_TEST_DATA");
    return d ? d : "tests/data";
}

static void data_path(const char *name, char *out, size_t n) {
    snprintf(out, n, "%s/%s", data_dir(), name);
}

static void assert_contains(const char *haystack, const char *needle) {
    if (!strstr(haystack, needle)) {
        print_error("expected '%s' in message: %s\n", needle, haystack);
        fail();
    }
}

/* ---- defaults ---------------------------------------------------------------- */

/* Setting assignment is accepted but the case then fails validation with a
 * message holding want (and want2 unless NULL). */
static void refused_after(nf_case *c, const char *assignment, const char *want,
                          const char *want2) {
    assert_int_equal(nf_case_set(c, assignment), NF_OK);
    assert_int_equal(nf_case_validate(c), NF_EINVAL);
    assert_contains(nf_error_message(), want);
    if (want2) assert_contains(nf_error_message(), want2);
}

static void test_defaults(void **state) {
    nf_case c;
    nf_solver_params sp;
    nf_case_default(&c);
    assert_string_equal(c.name, "default");
    assert_int_equal(c.strand.law, NF_LAW_MFJC);
    assert_int_equal(c.strand.reference, NF_REF_STRESS_FREE);
    assert_true(c.strand.f_f == 1.0);
    assert_true(c.strand.L_f == 1.0);
    assert_true(c.strand.nonlinearity == 100.0);
    assert_true(c.strand.Lx_over_Lf == 0.5);
    assert_true(isnan(c.strand.K1) && isnan(c.strand.K2) && isnan(c.strand.Lx));
    assert_true(c.strand.stretch_f == 6.0);
    assert_true(isnan(c.strand.L0));
    assert_null(c.strand.table);
    assert_string_equal(c.table_path, "");
    assert_true(c.strand.table_length_unit == 1.0 && c.strand.table_force_unit == 1.0);
    assert_int_equal(c.lattice.kind, NF_LATTICE_TRIANGULAR);
    assert_int_equal(c.lattice.layers, 40);
    assert_true(c.lattice.width_ratio == 2.0);
    assert_true(c.lattice.angle == 0.0);
    assert_true(c.lattice.notch == 0.5);
    assert_true(c.solver.newton_tol == 1e-10);
    assert_true(c.solver.residual_tol == 1e-9);
    assert_int_equal(c.solver.max_newton, 100);
    assert_true(c.solver.dh_initial == 0.01);
    assert_true(c.solver.dh_max == 0.25);
    assert_true(c.solver.dh_min == 1e-7);
    assert_true(c.solver.hc_tol == 1e-8);
    assert_true(c.solver.h_max_over_h0 == 20.0);
    assert_int_equal(c.solver.threads, 0);
    assert_int_equal(c.solver.backend, NF_BACKEND_CHOLMOD);
    assert_int_equal(c.solver.petsc_solver, NF_PETSC_DIRECT);
    assert_string_equal(c.solver.petsc_options, "");
    assert_int_equal(c.write_curves, 1);
    assert_int_equal(c.write_vtk, 0);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    assert_false(nf_case_is_given(&c, "strand.f_f"));

    nf_solver_params_default(&sp);
    assert_memory_equal(&sp, &c.solver, sizeof sp);
}

/* ---- parse errors ---------------------------------------------------------------- */

typedef struct bad_case {
    const char *assignment;
    const char *key;   /* must appear in the message */
    const char *value; /* must appear in the message */
} bad_case;

static const bad_case bad[] = {
    {"strand.f_f=1.0x", "strand.f_f", "1.0x"},
    {"strand.f_f=", "strand.f_f", "''"},
    {"strand.f_f=nan", "strand.f_f", "nan"},
    {"strand.f_f=inf", "strand.f_f", "inf"},
    {"strand.f_f=-1", "strand.f_f", "-1"},
    {"strand.f_f=0", "strand.f_f", "'0'"},
    {"strand.f_f=0x10", "strand.f_f", "0x10"},
    {"strand.f_f=1e999", "strand.f_f", "1e999"},
    {"strand.L_f=1 2", "strand.L_f", "1 2"},
    {"strand.L0=-1", "strand.L0", "-1"},
    {"strand.L0=0", "strand.L0", "'0'"},
    {"strand.stretch_f=1", "strand.stretch_f", "'1'"},
    {"strand.stretch_f=0.5", "strand.stretch_f", "0.5"},
    {"strand.nonlinearity=0", "strand.nonlinearity", "'0'"},
    {"strand.nonlinearity=-3", "strand.nonlinearity", "-3"},
    {"strand.Lx_over_Lf=-0.5", "strand.Lx_over_Lf", "-0.5"},
    {"strand.K1=0", "strand.K1", "'0'"},
    {"strand.table_force_unit=0", "strand.table_force_unit", "'0'"},
    {"strand.law=wlc", "strand.law", "wlc"},
    {"strand.reference=free", "strand.reference", "free"},
    {"network.lattice=kagome", "network.lattice", "kagome"},
    {"network.layers=3", "network.layers", "'3'"},
    {"network.layers=100001", "network.layers", "100001"},
    {"network.layers=4.5", "network.layers", "4.5"},
    {"network.layers=12abc", "network.layers", "12abc"},
    {"network.layers=99999999999999999999", "network.layers", "99999999999999999999"},
    {"network.width_ratio=0", "network.width_ratio", "'0'"},
    {"network.angle=nan", "network.angle", "nan"},
    {"network.notch=0", "network.notch", "'0'"},
    {"network.notch=1", "network.notch", "'1'"},
    {"solver.hc_tol=1e-5", "solver.hc_tol", "1e-5"},
    {"solver.hc_tol=0", "solver.hc_tol", "'0'"},
    {"solver.h_max_over_h0=1", "solver.h_max_over_h0", "'1'"},
    {"solver.max_newton=0", "solver.max_newton", "'0'"},
    {"solver.threads=-1", "solver.threads", "-1"},
    {"output.curves=yes", "output.curves", "yes"},
    {"output.vtk=1", "output.vtk", "'1'"},
    {"network.crack_plane=1 1", "network.crack_plane", "'1 1'"},
    {"network.crack_plane=1 1 1 1", "network.crack_plane", "'1 1 1 1'"},
    {"network.crack_plane=0 0 0", "network.crack_plane", "'0 0 0'"},
    {"network.crack_front=1 0.5 0", "network.crack_front", "'1 0.5 0'"},
    {"network.crack_front=1 2 5000", "network.crack_front", "'1 2 5000'"},
};

static void test_parse_errors(void **state) {
    nf_case c, ref;
    nf_case_default(&c);
    nf_case_default(&ref);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        nf_error_clear();
        int rc = nf_case_set(&c, bad[i].assignment);
        if (rc != NF_EINVAL) print_error("'%s' gave %d\n", bad[i].assignment, rc);
        assert_int_equal(rc, NF_EINVAL);
        assert_contains(nf_error_message(), bad[i].key);
        assert_contains(nf_error_message(), bad[i].value);
        assert_contains(nf_error_message(), "expected");
        /* a failed assignment changes nothing */
        assert_memory_equal(&c, &ref, sizeof c);
    }
}

/* solver.petsc_options is data: options that start programs, read files or
 * write outside --out are refused by name, from a file and from --set, and
 * the case is left unchanged (issue 18, item 1). */
static void test_petsc_options(void **state) {
    static const char *const refused[][2] = {
        {"-start_in_debugger /tmp/evil.sh", "-start_in_debugger"},
        {"-on_error_attach_debugger", "-on_error_attach_debugger"},
        {"-ksp_rtol 1e-12 -log_view :/tmp/anywhere.txt", "-log_view"},
        {"-options_file /etc/passwd", "-options_file"},
        {"-ksp_view", "-ksp_view"},
        {"-ksp_monitor", "-ksp_monitor"},
        {"-ksp_type cg:/tmp/x", "cg:/tmp/x"},
        {"-pc_type ../hypre", "../hypre"},
        {"hypre", "hypre"},
        {"-ksp_rtol 1e-12 1e-11", "1e-11"},
        {"-mat_mumps_icntl_x 1", "-mat_mumps_icntl_x"},
        {"-mat_mumps_icntl_", "-mat_mumps_icntl_"},
        {"-mat_mumps_icntl_2 78", "-mat_mumps_icntl_2"},  /* writes fort.78 */
        {"-mat_mumps_icntl_22 1", "-mat_mumps_icntl_22"}, /* out-of-core files */
    };
    static const char *const accepted[] = {
        "",
        "-ksp_rtol 1e-12 -pc_type hypre",
        "  -ksp_type\tcg   -pc_gamg_threshold -1 ",
        "-mat_mumps_icntl_14 50 -mat_mumps_cntl_1 0.01",
        "-pc_type gamg -pc_gamg_agg_nsmooths 1 -ksp_initial_guess_nonzero",
    };
    nf_case c, ref;
    nf_case_default(&c);
    nf_case_default(&ref);
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        char a[256];
        snprintf(a, sizeof a, "solver.petsc_options=%s", refused[i][0]);
        nf_error_clear();
        int rc = nf_case_set(&c, a);
        if (rc != NF_EINVAL) print_error("'%s' gave %d\n", a, rc);
        assert_int_equal(rc, NF_EINVAL);
        assert_contains(nf_error_message(), "solver.petsc_options");
        assert_contains(nf_error_message(), refused[i][1]);
        assert_memory_equal(&c, &ref, sizeof c);
    }
    for (size_t i = 0; i < sizeof accepted / sizeof accepted[0]; i++) {
        char a[256];
        snprintf(a, sizeof a, "solver.petsc_options=%s", accepted[i]);
        if (nf_case_set(&c, a) != NF_OK) print_error("'%s': %s\n", a, nf_error_message());
        assert_int_equal(nf_case_set(&c, a), NF_OK);
        assert_int_equal(nf_case_validate(&c), NF_OK);
    }
    /* a value written into the struct directly is checked by validation too */
    snprintf(c.solver.petsc_options, sizeof c.solver.petsc_options,
             "-start_in_debugger noxterm");
    assert_int_equal(nf_case_validate(&c), NF_EINVAL);
    assert_contains(nf_error_message(), "-start_in_debugger");
    /* and in a case file */
    char path[] = "/tmp/nf_petsc_optsXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char text[] = "[solver]\npetsc_options = -log_view :/tmp/nf_written\n";
    assert_int_equal(write(fd, text, sizeof text - 1), (ssize_t)(sizeof text - 1));
    close(fd);
    nf_case_default(&c);
    assert_int_equal(nf_case_read_file(&c, path), NF_EINVAL);
    assert_contains(nf_error_message(), "-log_view");
    unlink(path);
}

static void test_message_style(void **state) {
    nf_case c;
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.f_f=1.0x"), NF_EINVAL);
    assert_string_equal(nf_error_message(),
                        "strand.f_f = '1.0x': not a number (expected a real in [1e-30, "
                        "1e+30], unit: force)");
    assert_int_equal(nf_case_set(&c, "network.notch=2"), NF_EINVAL);
    assert_contains(nf_error_message(), "out of range");
    assert_contains(nf_error_message(), "(0, 1)");
    assert_int_equal(nf_case_set(&c, "network.lattice=kagome"), NF_EINVAL);
    assert_contains(nf_error_message(), "triangular|square|hexagonal");
}

static void test_unknown_names(void **state) {
    nf_case c;
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.foo=1"), NF_EINVAL);
    assert_contains(nf_error_message(), "strand.foo");
    assert_contains(nf_error_message(), "nonlinearity"); /* lists the valid keys */
    assert_contains(nf_error_message(), "stretch_f");

    assert_int_equal(nf_case_set(&c, "strand.l0=1"), NF_EINVAL);
    assert_contains(nf_error_message(), "did you mean 'strand.L0'");

    assert_int_equal(nf_case_set(&c, "mesh.layers=8"), NF_EINVAL);
    assert_contains(nf_error_message(), "[mesh]");
    assert_contains(nf_error_message(), "network"); /* lists the valid sections */

    assert_int_equal(nf_case_set(&c, "strand.f_f"), NF_EINVAL); /* no '=' */
    assert_contains(nf_error_message(), "section.key=value");
    assert_int_equal(nf_case_set(&c, "f_f=2"), NF_EINVAL); /* no section */
    assert_contains(nf_error_message(), "f_f=2");
}

/* ---- overrides --------------------------------------------------------------------- */

static void test_set_overrides(void **state) {
    nf_case c;
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.f_f=2.5"), NF_OK);
    assert_true(c.strand.f_f == 2.5);
    assert_true(nf_case_is_given(&c, "strand.f_f"));
    assert_int_equal(nf_case_set(&c, "  strand.f_f =  3e-9 "), NF_OK); /* last wins */
    assert_true(c.strand.f_f == 3e-9);
    assert_int_equal(nf_case_set(&c, "network.lattice=square"), NF_OK);
    assert_int_equal(c.lattice.kind, NF_LATTICE_SQUARE);
    assert_int_equal(nf_case_set(&c, "network.layers=+8"), NF_OK);
    assert_int_equal(c.lattice.layers, 8);
    assert_int_equal(nf_case_set(&c, "output.curves=false"), NF_OK);
    assert_int_equal(c.write_curves, 0);
    assert_int_equal(nf_case_set(&c, "strand.reference=prestressed"), NF_OK);
    assert_int_equal(c.strand.reference, NF_REF_PRESTRESSED);
    assert_int_equal(nf_case_set(&c, "network.crack_plane= 1, -1,0 "), NF_OK);
    assert_int_equal(c.lattice.plane[0], 1);
    assert_int_equal(c.lattice.plane[1], -1);
    assert_int_equal(c.lattice.plane[2], 0);
    assert_int_equal(nf_case_set(&c, "network.crack_plane=0 1 0"), NF_OK); /* 2D again */
    assert_int_equal(nf_case_set(&c, "case.name=run a=b"), NF_OK); /* first '=' splits */
    assert_string_equal(c.name, "run a=b");
    assert_int_equal(nf_case_set(&c, "solver.hc_tol=1e-6"), NF_OK); /* bound included */
    assert_int_equal(nf_case_validate(&c), NF_OK);
}

/* ---- case files ----------------------------------------------------------------------
 */

static void test_read_full(void **state) {
    char path[NF_PATH_MAX];
    nf_case c;
    nf_case_default(&c);
    data_path("case_full.ini", path, sizeof path);
    assert_int_equal(nf_case_read_file(&c, path), NF_OK);
    assert_string_equal(c.name, "full");
    assert_int_equal(c.strand.reference, NF_REF_PRESTRESSED);
    assert_true(c.strand.f_f == 2.5 && c.strand.L_f == 3.0);
    assert_true(c.strand.nonlinearity == 1000.0 && c.strand.Lx_over_Lf == 0.75);
    assert_true(c.strand.stretch_f == 8.0);
    assert_int_equal(c.lattice.kind, NF_LATTICE_HEXAGONAL);
    assert_int_equal(c.lattice.layers, 12);
    assert_true(c.lattice.width_ratio == 1.5 && c.lattice.angle == 15.0);
    assert_true(c.lattice.notch == 0.25);
    assert_true(c.solver.newton_tol == 1e-11 && c.solver.residual_tol == 1e-8);
    assert_int_equal(c.solver.max_newton, 40);
    assert_true(c.solver.dh_initial == 0.02 && c.solver.dh_max == 0.1);
    assert_true(c.solver.dh_min == 1e-6 && c.solver.hc_tol == 1e-7);
    assert_true(c.solver.h_max_over_h0 == 10.0);
    assert_int_equal(c.solver.threads, 1);
    assert_int_equal(c.write_curves, 0);
    assert_int_equal(c.write_vtk, 1);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    /* --set after the file wins */
    assert_int_equal(nf_case_set(&c, "network.layers=16"), NF_OK);
    assert_int_equal(c.lattice.layers, 16);
}

static void test_read_errors(void **state) {
    char path[NF_PATH_MAX];
    nf_case c, ref;
    nf_case_default(&c);
    nf_case_default(&ref);

    data_path("case_syntax_error.ini", path, sizeof path);
    assert_int_equal(nf_case_read_file(&c, path), NF_EINVAL);
    assert_contains(nf_error_message(), ":4:"); /* the line number */
    assert_contains(nf_error_message(), "syntax");

    data_path("case_bad_number.ini", path, sizeof path);
    assert_int_equal(nf_case_read_file(&c, path), NF_EINVAL);
    assert_contains(nf_error_message(), ":3:");
    assert_contains(nf_error_message(), "strand.f_f");
    assert_contains(nf_error_message(), "1.0x");
    assert_memory_equal(&c, &ref, sizeof c); /* L_f = 2 on line 2 was not kept */

    data_path("case_duplicate.ini", path, sizeof path);
    assert_int_equal(nf_case_read_file(&c, path), NF_EINVAL);
    assert_contains(nf_error_message(), "network.layers");
    assert_contains(nf_error_message(), ":3:");

    data_path("case_does_not_exist.ini", path, sizeof path);
    assert_int_equal(nf_case_read_file(&c, path), NF_EIO);
    assert_contains(nf_error_message(), path);
    assert_memory_equal(&c, &ref, sizeof c);
}

/* Unknown section / key inside a file, via a temporary file. */
static void test_read_unknown(void **state) {
    char path[] = "/tmp/nf_test_config_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "[strand]\nf_f = 2\n[mesh]\nsize = 3\n");
    fclose(fp);
    nf_case c;
    nf_case_default(&c);
    assert_int_equal(nf_case_read_file(&c, path), NF_EINVAL);
    assert_contains(nf_error_message(), "[mesh]");
    assert_contains(nf_error_message(), ":4:");

    fp = fopen(path, "w");
    fprintf(fp, "layers = 8\n"); /* outside any section */
    fclose(fp);
    assert_int_equal(nf_case_read_file(&c, path), NF_EINVAL);
    assert_contains(nf_error_message(), "layers");
    assert_contains(nf_error_message(), "outside any section");
    remove(path);
}

/* ---- table paths
 * ------------------------------------------------------------------------- */

static void test_table_path(void **state) {
    char path[NF_PATH_MAX];
    nf_case c;
    nf_strand_params p;
    nf_case_default(&c);
    data_path("case_table.ini", path, sizeof path);
    assert_int_equal(nf_case_read_file(&c, path), NF_OK);
    assert_int_equal(c.strand.law, NF_LAW_TABLE);
    assert_true(c.table_path[0] == '/'); /* resolved against the case dir, absolute */
    const char *tail = "examples/data/strand_measured_invented.csv";
    size_t n = strlen(c.table_path);
    assert_true(n > strlen(tail));
    assert_string_equal(c.table_path + n - strlen(tail), tail);
    assert_ptr_equal(c.strand.table, c.table_path);
    FILE *fp = fopen(c.table_path, "r"); /* it points at the real file */
    assert_non_null(fp);
    fclose(fp);
    assert_true(c.strand.table_length_unit == 1e-3);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    nf_case_strand_params(&c, &p);
    assert_ptr_equal(p.table, c.table_path);

    /* --set keeps a path as given (relative to the working directory) */
    assert_int_equal(nf_case_set(&c, "strand.table=some/where.csv"), NF_OK);
    assert_string_equal(c.table_path, "some/where.csv");
    assert_int_equal(nf_case_validate(&c), NF_EIO); /* missing table file */
    assert_contains(nf_error_message(), "strand.table");
    assert_contains(nf_error_message(), "some/where.csv");

    /* law = table without a table */
    nf_case_default(&c);
    refused_after(&c, "strand.law=table", "strand.table", NULL);
}

/* ---- echo
 * ------------------------------------------------------------------------------------ */

static const char *const every_key[] = {
    "case.name",
    "strand.law",
    "strand.reference",
    "strand.f_f",
    "strand.L_f",
    "strand.nonlinearity",
    "strand.Lx_over_Lf",
    "strand.K1",
    "strand.K2",
    "strand.Lx",
    "strand.stretch_f",
    "strand.L0",
    "strand.table",
    "strand.table_length_unit",
    "strand.table_force_unit",
    "network.lattice",
    "network.layers",
    "network.width_ratio",
    "network.angle",
    "network.notch",
    "network.thickness",
    "network.z_faces",
    "network.crack_plane",
    "network.crack_front",
    "network.coarse",
    "network.coarse_fine_radius",
    "network.coarse_level_width",
    "network.coarse_band_along",
    "network.coarse_band_across",
    "network.coarse_max_level",
    "solver.newton_tol",
    "solver.residual_tol",
    "solver.max_newton",
    "solver.dh_initial",
    "solver.dh_max",
    "solver.dh_min",
    "solver.hc_tol",
    "solver.h_max_over_h0",
    "solver.threads",
    "solver.checkpoint_every",
    "solver.backend",
    "solver.petsc_solver",
    "solver.petsc_options",
    "output.curves",
    "output.vtk",
    "decay.stiffness",
    "decay.force_tol",
    "decay.max_distance",
    "decay.df_max",
    "decay.step_max",
    "decay.step_min",
};

static cJSON *json_key(cJSON *root, const char *section_key) {
    char sec[64];
    const char *dot = strchr(section_key, '.');
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - section_key), section_key);
    cJSON *s = cJSON_GetObjectItemCaseSensitive(root, sec);
    return s ? cJSON_GetObjectItemCaseSensitive(s, dot + 1) : NULL;
}

static void test_json_echo(void **state) {
    nf_case c;
    nf_case_default(&c);
    cJSON *j = nf_case_to_json(&c);
    assert_non_null(j);
    for (size_t i = 0; i < sizeof every_key / sizeof every_key[0]; i++) {
        if (!json_key(j, every_key[i])) print_error("missing %s\n", every_key[i]);
        assert_non_null(json_key(j, every_key[i]));
    }
    assert_true(cJSON_IsNull(json_key(j, "strand.K1")));    /* not given */
    assert_true(cJSON_IsNull(json_key(j, "strand.table"))); /* none */
    assert_string_equal(json_key(j, "strand.law")->valuestring, "mfjc");
    assert_string_equal(json_key(j, "network.lattice")->valuestring, "triangular");
    assert_true(cJSON_IsTrue(json_key(j, "output.curves")));
    assert_true(json_key(j, "network.layers")->valuedouble == 40.0);
    cJSON *plane = json_key(j, "network.crack_plane"); /* [0, 1, 0] */
    assert_true(cJSON_IsArray(plane) && cJSON_GetArraySize(plane) == 3);
    assert_true(cJSON_GetArrayItem(plane, 1)->valuedouble == 1.0);

    /* ... and every key the table documents (the first column of `keys`) */
    char *text = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&text, &len);
    nf_case_print_keys(fp);
    fclose(fp);
    int documented = 0;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        char key[64];
        if (sscanf(line, "%63s", key) != 1 || !strchr(key, '.')) continue;
        if (strncmp(line, key, strlen(key)) != 0) continue; /* not a table row */
        if (!json_key(j, key)) print_error("documented key %s not echoed\n", key);
        assert_non_null(json_key(j, key));
        documented++;
    }
    assert_int_equal(documented, (int)(sizeof every_key / sizeof every_key[0]));
    free(text);
    cJSON_Delete(j);
}

/* write_ini -> read back -> the same case. */
static void test_ini_round_trip(void **state) {
    char path[NF_PATH_MAX];
    const char *variants[][3] = {
        {NULL, NULL, NULL},
        {"strand.L0=0.2", "network.angle=12.5", "solver.dh_min=3.3e-8"},
        {"strand.K1=0.01", "strand.K2=1", "strand.Lx=1"},
    };
    for (size_t v = 0; v < 4; v++) {
        nf_case a, b;
        nf_case_default(&a);
        if (v < 3) {
            for (int i = 0; i < 3; i++)
                if (variants[v][i])
                    assert_int_equal(nf_case_set(&a, variants[v][i]), NF_OK);
        } else {
            data_path("case_table.ini", path, sizeof path);
            assert_int_equal(nf_case_read_file(&a, path), NF_OK);
        }
        char tmp[] = "/tmp/nf_test_config_ini_XXXXXX";
        int fd = mkstemp(tmp);
        assert_true(fd >= 0);
        FILE *fp = fdopen(fd, "w");
        assert_int_equal(nf_case_write_ini(&a, fp), NF_OK);
        fclose(fp);
        nf_case_default(&b);
        assert_int_equal(nf_case_read_file(&b, tmp), NF_OK);
        remove(tmp);
        cJSON *ja = nf_case_to_json(&a), *jb = nf_case_to_json(&b);
        assert_true(cJSON_Compare(ja, jb, 1));
        cJSON_Delete(ja);
        cJSON_Delete(jb);
        assert_int_equal(nf_case_validate(&b), NF_OK);
    }
}

/* The echo names the table by its absolute canonical path, so the echoed
 * case.ini reads back to the same file from any directory: a --set path is
 * relative to the working directory, a path read from a file relative to
 * that file's directory (which may itself be given relative). */
static void test_echo_table_path(void **state) {
    char dir[] = "/tmp/nf_test_config_echo_XXXXXX", cwd[NF_PATH_MAX], real[NF_PATH_MAX];
    char path[NF_PATH_MAX + 32];
    assert_non_null(mkdtemp(dir));
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0);
    assert_int_equal(mkdir("sub", 0700), 0);
    assert_int_equal(mkdir("elsewhere", 0700), 0);
    FILE *fp = fopen("t.csv", "w");
    assert_non_null(fp);
    fputs("length,force\n1,0\n2,1\n3,2\n4,3\n", fp);
    fclose(fp);
    assert_non_null(realpath("t.csv", real));

    /* 1. --set strand.table=t.csv (relative to the working directory) */
    nf_case a, b;
    nf_case_default(&a);
    assert_int_equal(nf_case_set(&a, "strand.law=table"), NF_OK);
    assert_int_equal(nf_case_set(&a, "strand.table=t.csv"), NF_OK);
    assert_int_equal(nf_case_validate(&a), NF_OK);
    fp = fopen("sub/case.ini", "w");
    assert_non_null(fp);
    assert_int_equal(nf_case_write_ini(&a, fp), NF_OK);
    fclose(fp);
    cJSON *j = nf_case_to_json(&a);
    assert_string_equal(json_key(j, "strand.table")->valuestring, real);
    cJSON_Delete(j);
    /* read back from another directory, by a relative path */
    assert_int_equal(chdir("elsewhere"), 0);
    nf_case_default(&b);
    assert_int_equal(nf_case_read_file(&b, "../sub/case.ini"), NF_OK);
    assert_int_equal(nf_case_validate(&b), NF_OK);
    assert_string_equal(b.table_path, real);

    /* 2. a case file in ../sub naming ../t.csv, echoed, read back from / */
    fp = fopen("../sub/rel.ini", "w");
    assert_non_null(fp);
    fputs("[strand]\nlaw = table\ntable = ../t.csv\n", fp);
    fclose(fp);
    nf_case_default(&a);
    assert_int_equal(nf_case_read_file(&a, "../sub/rel.ini"), NF_OK);
    assert_int_equal(nf_case_validate(&a), NF_OK);
    snprintf(path, sizeof path, "%s/sub/echo.ini", dir);
    fp = fopen(path, "w");
    assert_non_null(fp);
    assert_int_equal(nf_case_write_ini(&a, fp), NF_OK);
    fclose(fp);
    assert_int_equal(chdir("/"), 0);
    nf_case_default(&b);
    assert_int_equal(nf_case_read_file(&b, path), NF_OK);
    assert_int_equal(nf_case_validate(&b), NF_OK);
    assert_string_equal(b.table_path, real);

    assert_int_equal(chdir(cwd), 0);
    snprintf(path, sizeof path, "%s/sub/case.ini", dir);
    remove(path);
    snprintf(path, sizeof path, "%s/sub/rel.ini", dir);
    remove(path);
    snprintf(path, sizeof path, "%s/sub/echo.ini", dir);
    remove(path);
    snprintf(path, sizeof path, "%s/sub", dir);
    rmdir(path);
    snprintf(path, sizeof path, "%s/elsewhere", dir);
    rmdir(path);
    remove(real);
    rmdir(dir);
}

/* The case file name of tests/data read over the defaults, and its
 * resolved strand parameters. */
static void read_case(nf_case *c, const char *name, nf_strand_params *p) {
    char path[NF_PATH_MAX];
    nf_case_default(c);
    data_path(name, path, sizeof path);
    assert_int_equal(nf_case_read_file(c, path), NF_OK);
    nf_case_strand_params(c, p);
}

/* ---- default resolution
 * ------------------------------------------------------------------- */

static void test_resolution_direct_mfjc(void **state) {
    nf_case c;
    nf_strand_params p;
    read_case(&c, "case_direct_mfjc.ini", &p);
    assert_true(p.K1 == 0.01 && p.K2 == 1.0 && p.Lx == 1.0);
    assert_true(p.f_f == 0.5);                                 /* given */
    assert_true(isnan(p.nonlinearity) && isnan(p.Lx_over_Lf)); /* defaults dropped */
    assert_true(isnan(p.L_f));
    assert_true(p.L0 == 0.2 && isnan(p.stretch_f)); /* L0 drops stretch_f */
    assert_memory_equal(&p, &c.strand, sizeof p);   /* c->strand is resolved too */
    assert_int_equal(nf_case_validate(&c), NF_OK);

    /* K1/K2/Lx alone keep the default f_f and stretch_f */
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.K1=2"), NF_OK);
    assert_int_equal(nf_case_set(&c, "strand.K2=200"), NF_OK);
    assert_int_equal(nf_case_set(&c, "strand.Lx=0.5"), NF_OK);
    nf_case_strand_params(&c, &p);
    assert_true(p.f_f == 1.0 && p.stretch_f == 6.0);
    assert_true(isnan(p.L_f) && isnan(p.nonlinearity) && isnan(p.Lx_over_Lf));
    assert_int_equal(nf_case_validate(&c), NF_OK);

    /* an explicit L_f stays, and is a conflict */
    assert_int_equal(nf_case_set(&c, "strand.L_f=1"), NF_OK);
    nf_case_strand_params(&c, &p);
    assert_true(p.L_f == 1.0);
    assert_int_equal(nf_case_validate(&c), NF_EINVAL);
    assert_contains(nf_error_message(), "strand.L_f");

    /* K1 without K2, Lx */
    nf_case_default(&c);
    refused_after(&c, "strand.K1=2", "strand.K2", NULL);
}

static void test_resolution_L0(void **state) {
    nf_case c;
    nf_strand_params p;
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.L0=0.125"), NF_OK);
    nf_case_strand_params(&c, &p);
    assert_true(p.L0 == 0.125 && isnan(p.stretch_f));
    assert_true(p.L_f == 1.0 && p.nonlinearity == 100.0); /* others untouched */
    assert_int_equal(nf_case_validate(&c), NF_OK);
    /* both given explicitly: refused */
    refused_after(&c, "strand.stretch_f=8", "strand.stretch_f", "strand.L0");

    /* code that fills the struct directly is resolved the same way */
    nf_case_default(&c);
    c.strand.L0 = 0.25;
    nf_case_strand_params(&c, &p);
    assert_true(p.L0 == 0.25 && isnan(p.stretch_f));
    assert_int_equal(nf_case_validate(&c), NF_OK);
}

static void test_resolution_table(void **state) {
    nf_case c;
    nf_strand_params p;
    read_case(&c, "case_table.ini", &p);
    assert_true(isnan(p.f_f) && isnan(p.L_f) && isnan(p.nonlinearity));
    assert_true(isnan(p.Lx_over_Lf) && isnan(p.stretch_f) && isnan(p.L0));
    assert_non_null(p.table);
    /* an explicit f_f survives */
    assert_int_equal(nf_case_set(&c, "strand.f_f=0.9"), NF_OK);
    nf_case_strand_params(&c, &p);
    assert_true(p.f_f == 0.9);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    /* keys a table law does not use are refused */
    refused_after(&c, "strand.nonlinearity=10", "strand.nonlinearity", NULL);

    /* order does not matter: back to m-FJC brings the defaults back */
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.law=table"), NF_OK);
    assert_true(isnan(c.strand.f_f) && isnan(c.strand.stretch_f));
    assert_int_equal(nf_case_set(&c, "strand.law=mfjc"), NF_OK);
    assert_true(c.strand.f_f == 1.0 && c.strand.stretch_f == 6.0);
    assert_true(c.strand.L_f == 1.0 && c.strand.nonlinearity == 100.0);

    /* linear: the m-FJC shape defaults go */
    assert_int_equal(nf_case_set(&c, "strand.law=linear"), NF_OK);
    nf_case_strand_params(&c, &p);
    assert_true(isnan(p.nonlinearity) && isnan(p.Lx_over_Lf));
    assert_true(p.f_f == 1.0 && p.L_f == 1.0 && p.stretch_f == 6.0);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    refused_after(&c, "strand.K1=1", "strand.K1", NULL);
}

static void test_cross_checks(void **state) {
    nf_case c;
    nf_case_default(&c);
    refused_after(&c, "solver.dh_initial=0.5", "solver.dh_initial", NULL);
    nf_case_default(&c);
    c.lattice.layers = 2; /* set in code, bypassing the per-key check */
    assert_int_equal(nf_case_validate(&c), NF_EINVAL);
    assert_contains(nf_error_message(), "network.layers");
    /* a tilt needs a 3D lattice; the front must lie in the crack plane */
    nf_case_default(&c);
    refused_after(&c, "network.crack_plane=1 1 1", "network.crack_plane = '1 1 1'",
                  "2D lattice");
    refused_after(&c, "network.lattice=bcc", "network.crack_front = '0 0 1'",
                  "must be 0");
    assert_int_equal(nf_case_set(&c, "network.crack_front=1 -1 0"), NF_OK);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    /* thickness and z faces are 3D keys: a 2D lattice takes only their
     * defaults (as examples/default.ini and older echoes give them) */
    nf_case_default(&c);
    refused_after(&c, "network.thickness=4", "network.thickness = '4'",
                  "network.lattice = triangular is 2D");
    assert_int_equal(nf_case_set(&c, "network.lattice=diamond"), NF_OK);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "network.z_faces=free"), NF_OK);
    refused_after(&c, "network.lattice=hexagonal", "network.z_faces = 'free'", NULL);
    assert_int_equal(nf_case_set(&c, "network.lattice=simple_cubic"), NF_OK);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "network.thickness=1"), NF_OK);
    assert_int_equal(nf_case_set(&c, "network.z_faces=periodic"), NF_OK);
    assert_int_equal(nf_case_validate(&c), NF_OK);
    /* extreme forces and K2/K1: refused at parsing, naming key, value, range */
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "strand.f_f=1e308"), NF_EINVAL);
    assert_contains(nf_error_message(), "strand.f_f = '1e308': out of range");
    assert_contains(nf_error_message(), "[1e-30, 1e+30]");
    assert_int_equal(nf_case_set(&c, "strand.f_f=1e-320"), NF_EINVAL);
    assert_int_equal(nf_case_set(&c, "strand.nonlinearity=1e-300"), NF_EINVAL);
    assert_contains(nf_error_message(), "strand.nonlinearity = '1e-300'");
    assert_int_equal(nf_case_set(&c, "strand.nonlinearity=1e308"), NF_EINVAL);
    assert_int_equal(nf_case_set(&c, "strand.nonlinearity=1e12"), NF_OK);
    assert_int_equal(nf_case_set(&c, "strand.nonlinearity=1e-6"), NF_OK);
    assert_int_equal(nf_case_set(&c, "strand.f_f=1e30"), NF_OK);
    assert_int_equal(nf_case_validate(&c), NF_OK);
}

/* The examples a user copies: default.ini is the built-in default, and every
 * example reads and validates. */
static void test_examples(void **state) {
    static const char *const examples[] = {
        "default.ini",   "square_k2k1_1e4.ini", "hexagonal_prestressed.ini",
        "table_law.ini", "bcc_3d.ini",          "diamond_111.ini"};
    char path[NF_PATH_MAX];
    for (size_t i = 0; i < sizeof examples / sizeof examples[0]; i++) {
        nf_case c, d;
        nf_case_default(&c);
        nf_case_default(&d);
        snprintf(path, sizeof path, "%s/../../examples/%s", data_dir(), examples[i]);
        if (nf_case_read_file(&c, path) != NF_OK || nf_case_validate(&c) != NF_OK)
            print_error("%s: %s\n", path, nf_error_message());
        assert_int_equal(nf_case_read_file(&c, path), NF_OK);
        assert_int_equal(nf_case_validate(&c), NF_OK);
        if (i == 0) {
            cJSON *a = nf_case_to_json(&c), *b = nf_case_to_json(&d);
            assert_true(cJSON_Compare(a, b, 1));
            cJSON_Delete(a);
            cJSON_Delete(b);
        }
    }
}

/* A line longer than inih reads whole is refused, naming file and line. */
static void test_long_line(void **state) {
    (void)state;
    char path[] = "/tmp/nf_long_line_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "[case]\nname = ");
    for (int i = 0; i < 250; i++)
        fputc('x', fp);
    fputc('\n', fp);
    fclose(fp);
    nf_case c;
    nf_case_default(&c);
    assert_int_equal(nf_case_read_file(&c, path), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), ":2: line longer than"));
    unlink(path);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_long_line),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_petsc_options),
        cmocka_unit_test(test_message_style),
        cmocka_unit_test(test_unknown_names),
        cmocka_unit_test(test_set_overrides),
        cmocka_unit_test(test_read_full),
        cmocka_unit_test(test_read_errors),
        cmocka_unit_test(test_read_unknown),
        cmocka_unit_test(test_table_path),
        cmocka_unit_test(test_json_echo),
        cmocka_unit_test(test_ini_round_trip),
        cmocka_unit_test(test_echo_table_path),
        cmocka_unit_test(test_resolution_direct_mfjc),
        cmocka_unit_test(test_resolution_L0),
        cmocka_unit_test(test_resolution_table),
        cmocka_unit_test(test_cross_checks),
        cmocka_unit_test(test_examples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
