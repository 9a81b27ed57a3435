/* test_plot.c - figures are produced and non-empty (plot.h, figures.h): every
 * plot writes PATH.png (the PNG signature) and PATH.svg (an <svg> document),
 * log axes survive non-positive and non-finite values, a network drawing of a
 * built lattice, the standard figures from synthetic fit data and a real
 * critical state; a figure that cannot be written returns NF_EIO and leaves
 * no file (neither the PNG nor a temporary) behind. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "netfrac/config.h"
#include "netfrac/figures.h"
#include "netfrac/fit.h"
#include "netfrac/lattice.h"
#include "netfrac/plot.h"
#include "netfrac/puretest.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#define MIN_PNG_BYTES 2000 /* a blank 1200x900 PNG is ~5 kB; a figure more */

static char dir[] = "/tmp/nf_test_plot_XXXXXX";

static int setup(void **state) {
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state) {
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[512];
    while (d && (e = readdir(d))) {
        if (e->d_name[0] == '.' && (!e->d_name[1] || !strcmp(e->d_name, ".."))) continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        unlink(p);
    }
    if (d) closedir(d);
    rmdir(dir);
    return 0;
}

/* PATH.png starts with the PNG signature and is not tiny; PATH.svg is an SVG
 * document; no temporary is left in the directory. */
static void check_figure(const char *path) {
    char f[512], buf[4096];
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    struct stat st;
    snprintf(f, sizeof f, "%s.png", path);
    FILE *fp = fopen(f, "rb");
    assert_non_null(fp);
    assert_int_equal(fread(buf, 1, 8, fp), 8);
    fclose(fp);
    assert_memory_equal(buf, sig, 8);
    assert_int_equal(stat(f, &st), 0);
    assert_true(st.st_size > MIN_PNG_BYTES);
    snprintf(f, sizeof f, "%s.svg", path);
    fp = fopen(f, "rb");
    assert_non_null(fp);
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    assert_non_null(strstr(buf, "<svg"));
    DIR *d = opendir(dir);
    struct dirent *e;
    while ((e = readdir(d)))
        if (e->d_name[0] == '.' && e->d_name[1] && strcmp(e->d_name, ".."))
            fail_msg("temporary left: %s", e->d_name);
    closedir(d);
}

static void test_xy(void **state) {
    enum { N = 60 };
    double x[N], y[N], lo[N], hi[N];
    for (int i = 0; i < N; i++) {
        x[i] = pow(10.0, -9.0 + 0.15 * i);
        y[i] = 0.5 * x[i], lo[i] = 0.1 * x[i], hi[i] = x[i];
    }
    y[7] = -1.0, y[8] = NAN, x[9] = 0.0; /* not drawable on log axes: skipped */
    nf_plot *p = NULL;
    assert_int_equal(nf_plot_create("Γ#d0#u/M", "f#df#u L#df#u", "Γ#d0#u/M", NF_PLOT_LOG,
                                    NF_PLOT_LOG, &p),
                     NF_OK);
    assert_int_equal(nf_plot_area(p, x, lo, hi, N, "band", 2), NF_OK);
    for (int c = 0; c < NF_PLOT_COLORS + 2; c++) /* colours wrap around */
        assert_int_equal(nf_plot_series(p, x, y, N, c == 0 ? "markers" : NULL, c,
                                        c % 3 == 0   ? NF_PLOT_MARKERS
                                        : c % 3 == 1 ? NF_PLOT_SOLID
                                                     : NF_PLOT_DASHED),
                         NF_OK);
    assert_int_equal(nf_plot_note(p, 0.5, 0.1, "a note"), NF_OK);
    char path[256];
    snprintf(path, sizeof path, "%s/xy", dir);
    assert_int_equal(nf_plot_write(p, path), NF_OK);
    check_figure(path);
    /* again, to the same name (replaced), and with fixed linear ranges */
    nf_plot_xrange(p, 1e-6, 1e-3);
    nf_plot_yrange(p, 1e-7, 1e-2);
    assert_int_equal(nf_plot_write(p, path), NF_OK);
    check_figure(path);
    nf_plot_destroy(&p);
    assert_null(p);
    nf_plot_destroy(&p); /* accepts NULL */
    /* an empty plot is still a figure */
    assert_int_equal(
        nf_plot_create("empty", "x", "y", NF_PLOT_LINEAR, NF_PLOT_LINEAR, &p), NF_OK);
    snprintf(path, sizeof path, "%s/empty", dir);
    assert_int_equal(nf_plot_write(p, path), NF_OK);
    check_figure(path);
    nf_plot_destroy(&p);
}

static void test_unwritable(void **state) {
    nf_plot *p = NULL;
    double x[2] = {0, 1}, y[2] = {0, 1};
    assert_int_equal(nf_plot_create("t", "x", "y", NF_PLOT_LINEAR, NF_PLOT_LINEAR, &p),
                     NF_OK);
    assert_int_equal(nf_plot_series(p, x, y, 2, "l", 0, NF_PLOT_SOLID), NF_OK);
    assert_int_equal(nf_plot_write(p, "/nonexistent_dir_nf/fig"), NF_EIO);
    assert_non_null(strstr(nf_error_message(), "/nonexistent_dir_nf/fig.png"));
    nf_plot_destroy(&p);
}

static void test_network(void **state) {
    nf_lattice_params lp = {NF_LATTICE_HEXAGONAL, 1.0, 8, 2.0, 0.0, 0.5, 0, 0, {0, 0, 0}, {0, 0, 0}};
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&lp, &net), NF_OK);
    double *v = malloc((size_t)net->n_strands * sizeof *v);
    for (int64_t s = 0; s < net->n_strands; s++)
        v[s] = s % 7 == 0 ? NAN : net->X[2 * net->ends[2 * s]];
    nf_state st = {net, net->X, net->h0};
    char path[256];
    snprintf(path, sizeof path, "%s/net", dir);
    assert_int_equal(nf_plot_network(&st, v, "network", "x", NULL, path), NF_OK);
    check_figure(path);
    double win[4] = {2.0, 6.0, 2.0, 5.0};
    assert_int_equal(nf_plot_network(&st, v, "window", "x", win, path), NF_OK);
    check_figure(path);
    double empty[4] = {1.0, 1.0, 0.0, 1.0};
    assert_int_equal(nf_plot_network(&st, v, "bad", "x", empty, path), NF_EINVAL);
    free(v);
    nf_network_destroy(&net);
}

static void test_standard_figures(void **state) {
    /* synthetic fit data */
    nf_fit_point pts[9];
    const char *lat[3] = {"triangular", "square", "hexagonal"};
    for (int k = 0; k < 9; k++) {
        memset(&pts[k], 0, sizeof pts[k]);
        snprintf(pts[k].lattice, sizeof pts[k].lattice, "%s", lat[k / 3]);
        pts[k].n_loop = k / 3 == 0 ? 3 : k / 3 == 1 ? 4 : 6;
        pts[k].f_f = pow(10.0, -9.0 + 4.0 * (k % 3)), pts[k].L_f = 1e-3;
        pts[k].gamma0_over_M = 0.3 * (pts[k].n_loop - 2) * pts[k].f_f * pts[k].L_f;
        pts[k].U_strand = 0.2 * pts[k].f_f * pts[k].L_f;
        pts[k].lake_thomas_ratio = pts[k].gamma0_over_M / pts[k].U_strand;
    }
    nf_fit_data d = {pts, 9, 0, 0};
    nf_fit_lattice *L = NULL;
    int n = 0;
    nf_fit_loop loop;
    assert_int_equal(nf_fit_by_lattice(&d, &L, &n, &loop), NF_OK);
    char path[256];
    snprintf(path, sizeof path, "%s/collapse", dir);
    assert_int_equal(nf_figure_collapse(&d, L, n, path), NF_OK);
    check_figure(path);
    snprintf(path, sizeof path, "%s/alpha_loop", dir);
    assert_int_equal(nf_figure_alpha_loop(L, n, &loop, path), NF_OK);
    check_figure(path);
    free(L);

    /* a real (tiny) run: its critical state, loading curves and law */
    nf_case c;
    nf_case_default(&c);
    assert_int_equal(nf_case_set(&c, "network.layers=6"), NF_OK);
    nf_strand_params sp;
    nf_strand *s = NULL;
    nf_strand_info in;
    nf_case_strand_params(&c, &sp);
    assert_int_equal(nf_strand_create(&sp, &s), NF_OK);
    nf_strand_get_info(s, &in);
    c.lattice.L0 = in.L0;
    nf_puretest_result r;
    nf_curve a = {0}, b = {0};
    nf_state crit = {0};
    assert_int_equal(nf_puretest_run(&c, s, &r, &a, &b, &crit, NULL, NULL), NF_OK);
    assert_int_equal(r.outcome, NF_OUTCOME_RUPTURE);
    snprintf(path, sizeof path, "%s/tip", dir);
    assert_int_equal(nf_figure_network(&crit, s, &r, 1, path), NF_OK);
    check_figure(path);
    snprintf(path, sizeof path, "%s/sample", dir);
    assert_int_equal(nf_figure_network(&crit, s, &r, 0, path), NF_OK);
    check_figure(path);
    snprintf(path, sizeof path, "%s/loading", dir);
    assert_int_equal(nf_figure_loading(&a, &b, &r, path), NF_OK);
    check_figure(path);
    static const double k[3] = {1, 100, 3e4};
    snprintf(path, sizeof path, "%s/laws", dir);
    assert_int_equal(nf_figure_strand_laws(s, k, 3, path), NF_OK);
    check_figure(path);
    nf_state_free(&crit);
    nf_curve_free(&a), nf_curve_free(&b);
    nf_strand_destroy(&s);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_xy),
        cmocka_unit_test(test_unwritable),
        cmocka_unit_test(test_network),
        cmocka_unit_test(test_standard_figures),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
