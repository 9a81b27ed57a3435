/* test_lammps.c - the LAMMPS export (lammps.h) without LAMMPS: the table's
 * force column is -dE/dr of its energy column (LAMMPS's sign convention) and
 * matches the strand law, FP holds the force derivative; bond types follow
 * (span, weight); the data file has the counts, types and positions it
 * declares; the export writes its three files and no temporaries.
 * bench/lammps_check.sh runs LAMMPS on exported networks. */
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

#include "netfrac/lammps.h"
#include "netfrac/io.h"
#include "netfrac/lattice.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#define DIFF_TOL 1e-6 /* central difference of E on the table grid: O(h^2) */

static nf_strand *make_law(void) {
    nf_strand_params p;
    nf_strand *s = NULL;
    nf_strand_params_init(&p);
    p.f_f = 2.0, p.L_f = 3.0, p.nonlinearity = 100, p.Lx_over_Lf = 0.5, p.stretch_f = 6;
    assert_int_equal(nf_strand_create(&p, &s), NF_OK);
    return s;
}

static void test_table(void **state) {
    nf_strand *s = make_law();
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    nf_lattice_params lp = {NF_LATTICE_TRIANGULAR, in.L0, 4, 2.0, 0.0, 0.5, 0, 0, {0, 0, 0}, {0, 0, 0}};
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&lp, &net), NF_OK);
    net->span[0] = 2.0, net->weight[0] = 2.0; /* a coarse strand: its own type */
    nf_lammps_options o;
    nf_lammps_options_default(&o);
    o.table_points = 2001;
    char *text = NULL;
    size_t size = 0;
    FILE *fp = open_memstream(&text, &size);
    assert_int_equal(nf_lammps_write_table(net, s, &o, fp), NF_OK);
    fclose(fp);
    for (int t = 1; t <= 2; t++) {
        char key[32];
        snprintf(key, sizeof key, "\nSTRAND_%d\n", t);
        char *p = strstr(text, key);
        assert_non_null(p);
        char *c = p; /* "# span m = .., weight w = .." just above */
        while (c > text && c[-1] != '#')
            c--;
        double m, w;
        assert_int_equal(sscanf(c, " span m = %lf, weight w = %lf", &m, &w), 2);
        assert_true(m == w && (m == 1.0 || m == 2.0)); /* the types set above */
        p += strlen(key);
        long long n;
        double fplo, fphi;
        assert_int_equal(sscanf(p, "N %lld FP %lf %lf", &n, &fplo, &fphi), 3);
        assert_int_equal(n, 2001);
        p = strstr(p, "\n\n") + 2;
        double *r = malloc(n * sizeof *r), *E = malloc(n * sizeof *E),
               *F = malloc(n * sizeof *F);
        for (long long i = 0; i < n; i++) {
            long long idx;
            int got = sscanf(p, "%lld %lf %lf %lf", &idx, &r[i], &E[i], &F[i]);
            assert_int_equal(got, 4);
            assert_int_equal(idx, i + 1);
            p = strchr(p, '\n') + 1;
        }
        assert_true(fabs(r[0] - o.lo_over_L0 * m * in.L0) < 1e-12);
        assert_true(fabs(r[n - 1] - o.hi_over_Lf * m * in.L_f) < 1e-12);
        double Fscale = w * in.f_f * 10; /* forces reach ~f_f (beyond L_f more) */
        for (long long i = 1; i < n - 1; i++) {
            double dEdr = (E[i + 1] - E[i - 1]) / (r[i + 1] - r[i - 1]);
            assert_true(fabs(F[i] + dEdr) < DIFF_TOL * Fscale); /* F = -dE/dr */
            double f;
            nf_strand_eval(s, r[i] / m, &f, NULL, NULL);
            assert_true(fabs(F[i] + w * f) <= 1e-12 * Fscale); /* tension: F < 0 */
        }
        /* a strand at the rupture length is in tension: F = -w f_f there */
        double kf;
        nf_strand_eval(s, r[n - 1] / m, NULL, &kf, NULL);
        assert_true(fabs(fphi + (w / m) * kf) <= 1e-12 * fabs(fphi));
        free(r), free(E), free(F);
    }
    free(text);
    nf_network_destroy(&net);
    nf_strand_destroy(&s);
}

static void test_data_and_export(void **state) {
    nf_strand *s = make_law();
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    nf_lattice_params lp = {NF_LATTICE_SQUARE, in.L0, 6, 2.0, 0.0, 0.5, 0, 0, {0, 0, 0}, {0, 0, 0}};
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&lp, &net), NF_OK);
    int64_t intact = 0;
    for (int64_t k = 0; k < net->n_strands; k++)
        intact += !net->broken[k];
    assert_true(intact < net->n_strands); /* the notch is left out */
    nf_state st = {net, net->X, net->h0};
    nf_lammps_options o;
    nf_lammps_options_default(&o);
    o.table_points = 100;
    o.U_ref = nf_lammps_state_energy(&st, s);
    assert_true(fabs(o.U_ref) < 1e-12); /* stress-free reference: no energy */
    char *text = NULL;
    size_t size = 0;
    FILE *fp = open_memstream(&text, &size);
    assert_int_equal(nf_lammps_write_data(&st, s, &o, "t", fp), NF_OK);
    fclose(fp);
    long long na, nb;
    int nt;
    char *p = strstr(text, " atoms\n");
    assert_non_null(p);
    while (p > text && p[-1] != '\n')
        p--;
    assert_int_equal(
        sscanf(p, "%lld atoms\n4 atom types\n%lld bonds\n%d bond types", &na, &nb, &nt),
        3);
    assert_int_equal(na, net->n_nodes);
    assert_int_equal(nb, intact);
    assert_int_equal(nt, 1);
    /* atom types: every node once, bottom nodes type 2 */
    p = strstr(text, "Atoms # bond\n\n") + strlen("Atoms # bond\n\n");
    for (int64_t i = 0; i < net->n_nodes; i++) {
        long long id, mol;
        int type;
        double x, y, z;
        assert_int_equal(
            sscanf(p, "%lld %lld %d %lf %lf %lf", &id, &mol, &type, &x, &y, &z), 6);
        assert_int_equal(id, i + 1);
        if (net->role[i] & NF_NODE_BOTTOM) assert_int_equal(type, 2);
        if (!net->role[i]) assert_int_equal(type, 1);
        assert_true(fabs(x - net->X[2 * i]) < 1e-14 &&
                    fabs(y - net->X[2 * i + 1]) < 1e-14);
        p = strchr(p, '\n') + 1;
    }
    free(text);
    /* the export: three files, no temporary */
    char dir[] = "/tmp/nf_test_lammps_XXXXXX", f[128];
    assert_non_null(mkdtemp(dir));
    assert_int_equal(nf_lammps_export(dir, &st, s, &o, "t"), NF_OK);
    const char *names[3] = {"network.data", "strand.table", "in.minimize"};
    struct stat sb;
    for (int i = 0; i < 3; i++) {
        snprintf(f, sizeof f, "%s/%s", dir, names[i]);
        assert_int_equal(stat(f, &sb), 0);
        assert_true(sb.st_size > 100);
    }
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
            strcmp(e->d_name, NF_IO_MANIFEST)) { /* the set's manifest */
            assert_true(e->d_name[0] != '.');
            n++;
        }
    closedir(d);
    assert_int_equal(n, 3);
    snprintf(f, sizeof f, "%s/in.minimize", dir);
    fp = fopen(f, "r");
    char buf[8192];
    size_t got = fread(buf, 1, sizeof buf - 1, fp);
    buf[got] = '\0';
    fclose(fp);
    assert_non_null(strstr(buf, "bond_style table spline 100"));
    assert_non_null(strstr(buf, "bond_coeff 1 strand.table STRAND_1"));
    assert_non_null(strstr(buf, "netfrac_energy"));
    for (int i = 0; i < 3; i++) {
        snprintf(f, sizeof f, "%s/%s", dir, names[i]);
        unlink(f);
    }
    snprintf(f, sizeof f, "%s/%s", dir, NF_IO_MANIFEST);
    unlink(f);
    rmdir(dir);
    o.table_points = 5;
    assert_int_equal(nf_lammps_export("/tmp", &st, s, &o, "t"), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "5 points"));
    nf_network_destroy(&net);
    nf_strand_destroy(&s);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_data_and_export),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
