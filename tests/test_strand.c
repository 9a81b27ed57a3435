/* test_strand.c - strand laws (strand.h): m-FJC against mpmath reference values,
 * inversion to round-off, the series/closed-form switch, derivatives by finite
 * differences, energies by quadrature, both parametrisations, both references,
 * the linear and the table law, and the rejection of bad parameters. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"
#include "netfrac/strand.h"

#include "law/mfjc.h"

/* Tolerances (relative unless said otherwise). */
#define TOL_REF        1e-12 /* f, k, u vs mpmath: required accuracy (measured ~2e-14) */
#define TOL_ROUNDTRIP  1e-12 /* f -> q -> f: condition number of q(f) is <= ~160 */
#define TOL_SWITCH     1e-14 /* series vs closed form near XS: both near round-off */
#define TOL_QUAD       1e-12 /* energies vs 20-point Gauss-Legendre on graded panels */
#define TOL_RUPTURE    1e-12 /* f(L_f) = f_f and the two parametrisations agree */
#define TOL_FD         1e-6  /* central difference, h = 1e-4 f/k: O(1e-8) + round-off */
#define TOL_INVERSE    1e-12 /* L(f(L)) = L, in units of L */
#define TOL_TABLE_MFJC 1e-3  /* 41 knots over four decades of force: measured 3e-4 */
#define TOL_KNOT_K     1e-6  /* stiffness jump across a knot, 1e-9 of a segment away */
#define MAX_NEWTON     6     /* Newton steps of the m-FJC inverse (measured <= 5) */

static double rel(double a, double b) {
    double s = fmax(fabs(a), fabs(b));
    return s > 0.0 ? fabs(a - b) / s : 0.0;
}

static const char *data_path(const char *name) {
    static char buf[4096];
    const char *dir = getenv("NF_TEST_DATA");
    snprintf(buf, sizeof buf, "%s/%s", dir ? dir : "tests/data", name);
    return buf;
}

/* ---- quadrature ------------------------------------------------------------ */

#define GL_N 20
static double gl_x[GL_N], gl_w[GL_N]; /* nodes and weights on [-1, 1] */

static void gl_init(void) {
    for (int i = 0; i < GL_N; i++) { /* Newton on P_n from the Chebyshev guess */
        double x = cos(M_PI * (i + 0.75) / (GL_N + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = x;
            for (int n = 2; n <= GL_N; n++) {
                double p2 = ((2.0 * n - 1.0) * x * p1 - (n - 1.0) * p0) / n;
                p0 = p1, p1 = p2;
            }
            dp = GL_N * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16) break;
        }
        gl_x[i] = x;
        gl_w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
}

typedef double (*fun1)(double x, const void *ctx);

/* int_a^b g on panels graded geometrically toward a (where laws bend most). */
static double quad(fun1 g, const void *ctx, double a, double b, int panels,
                   double grade) {
    double sum = 0.0, w = (b - a) * (grade - 1.0) / (pow(grade, panels) - 1.0), x0 = a;
    if (grade == 1.0) w = (b - a) / panels;
    for (int p = 0; p < panels; p++) {
        double x1 = p == panels - 1 ? b : x0 + w, c = 0.5 * (x0 + x1),
               h = 0.5 * (x1 - x0);
        for (int i = 0; i < GL_N; i++)
            sum += h * gl_w[i] * g(c + h * gl_x[i], ctx);
        x0 = x1;
        w *= grade;
    }
    return sum;
}

static double strand_force(double L, const void *s) {
    double f;
    nf_strand_eval(s, L, &f, NULL, NULL);
    return f;
}

typedef struct {
    double K1, K2, Lx;
} mfjc;

static double mfjc_q(double f, const void *ctx) {
    const mfjc *m = ctx;
    return nf_mfjc_extension(f, m->K1, m->K2, m->Lx);
}

/* ---- builders ------------------------------------------------------------- */

static nf_strand *by_point(nf_reference ref, double f_f, double L_f, double r, double lx,
                           double stretch) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.reference = ref;
    p.f_f = f_f, p.L_f = L_f, p.nonlinearity = r, p.Lx_over_Lf = lx,
    p.stretch_f = stretch;
    nf_strand *s = NULL;
    int rc = nf_strand_create(&p, &s);
    if (rc != NF_OK) fail_msg("create: %s", nf_error_message());
    return s;
}

static nf_strand *table_strand(const char *name, nf_reference ref, double f_f, double L0,
                               double lunit, double funit) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.law = NF_LAW_TABLE;
    p.reference = ref;
    p.table = data_path(name);
    p.f_f = f_f, p.L0 = L0;
    p.table_length_unit = lunit, p.table_force_unit = funit;
    nf_strand *s = NULL;
    int rc = nf_strand_create(&p, &s);
    if (rc != NF_OK) fail_msg("create: %s", nf_error_message());
    return s;
}

/* Force vs central difference of energy, stiffness vs central difference of
 * force, and L(f(L)) = L, at forces 1.2345 f_f 10^{-6..1} (off the table
 * knots, where f'' jumps), at L0 and in compression. */
static void check_derivatives(const nf_strand *s) {
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    double Ls[16];
    int n = 0;
    for (int e = -6; e <= 1; e++)
        Ls[n++] = nf_strand_length(s, 1.2345 * in.f_f * pow(10.0, e));
    Ls[n++] = in.L0;
    Ls[n++] = in.L0 + 0.4321 * (in.L_f - in.L0);
    if (in.reference == NF_REF_STRESS_FREE) Ls[n++] = 0.7 * in.L0; /* compression */
    for (int i = 0; i < n; i++) {
        double L = Ls[i], f, k, u, fp, fm, up, um;
        nf_strand_eval(s, L, &f, &k, &u);
        assert_true(k > 0.0);
        double scale = fabs(f) > 0.0 ? fabs(f) / k : in.L0;
        /* at L0 f'' may jump (stress-free: compression spring | law): the
         * difference is then only first order in h */
        double h = (L == in.L0 ? 1e-7 : 1e-4) * fmin(scale, 0.5 * L);
        nf_strand_eval(s, L + h, &fp, NULL, &up);
        nf_strand_eval(s, L - h, &fm, NULL, &um);
        /* f = 0 at L0 (stress-free); u is a difference of energies of the
         * size f_L0 L0 (prestressed), whose round-off the step amplifies */
        double ftol = TOL_FD * fmax(fabs(f), k * h) +
                      1e-14 * (fabs(in.f_L0) * in.L0 + fabs(u) + in.U_strand) / h;
        if (fabs((up - um) / (2.0 * h) - f) > ftol)
            fail_msg("law %d ref %d L = %g: f = %.15g, du/dL = %.15g", in.law,
                     in.reference, L, f, (up - um) / (2.0 * h));
        if (rel((fp - fm) / (2.0 * h), k) > TOL_FD)
            fail_msg("law %d ref %d L = %g: k = %.15g, df/dL = %.15g", in.law,
                     in.reference, L, k, (fp - fm) / (2.0 * h));
        double Lb = nf_strand_length(s, f);
        if (fabs(Lb - L) > TOL_INVERSE * fmax(L, in.L0))
            fail_msg("law %d ref %d: L = %.17g, L(f(L)) = %.17g", in.law, in.reference, L,
                     Lb);
    }
}

/* int_a^b f dL, split at the table knots (the interpolant is cubic between them). */
static double quad_force(const nf_strand *s, double a, double b, const double *knots,
                         int n) {
    double sum = 0.0, x0 = a;
    for (int i = 0; i <= n; i++) {
        double x1 = i < n ? knots[i] : b;
        if (x1 <= x0) continue;
        if (x1 > b) x1 = b;
        sum += quad(strand_force, s, x0, x1, n ? 1 : 1000, 1.0);
        x0 = x1;
        if (x0 >= b) break;
    }
    return sum;
}

/* Knot lengths of a table fixture (scaled), sorted; returns their number. */
static int read_knots(const char *name, double unit, double *knots, int max) {
    FILE *fp = fopen(data_path(name), "r");
    assert_non_null(fp);
    char line[256];
    int n = 0;
    double L, F;
    while (n < max && fgets(line, sizeof line, fp))
        if (sscanf(line, "%lf,%lf", &L, &F) == 2) knots[n++] = L * unit;
    fclose(fp);
    return n;
}

/* U_strand and u(L) vs quadrature of f dL (knots: table lengths, or NULL). */
static void check_energy_quadrature(const nf_strand *s, const double *knots, int n) {
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    double U = quad_force(s, in.L0, in.L_f, knots, n);
    if (rel(U, in.U_strand) > TOL_QUAD)
        fail_msg("U_strand = %.17g, quadrature %.17g", in.U_strand, U);
    double L = in.L0 + 0.37 * (in.L_f - in.L0), u;
    nf_strand_eval(s, L, NULL, NULL, &u);
    double uq = quad_force(s, in.L0, L, knots, n);
    if (rel(u, uq) > TOL_QUAD) fail_msg("u(%g) = %.17g, quadrature %.17g", L, u, uq);
}

/* ---- m-FJC raw law ----------------------------------------------------------- */

/* f, k, u from q against mpmath (60 digits), and q from f. */
static void test_mfjc_reference(void **state) {
    FILE *fp = fopen(data_path("strand_mfjc_reference.csv"), "r");
    assert_non_null(fp);
    char line[512];
    int rows = 0;
    double worst[4] = {0};
    while (fgets(line, sizeof line, fp)) {
        double r, x, q, dqdf, u, f, k, uu;
        if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", &r, &x, &q, &dqdf, &u) != 5) continue;
        rows++;
        /* scale K1 and Lx away from 1 to catch unit slips */
        const double K1 = 2.5e-9, Lx = 4e-8;
        nf_mfjc_force(q * Lx, K1, r * K1, Lx, &f, &k, &uu);
        double e[4] = {rel(f, x * K1), rel(k, K1 / (Lx * dqdf)), rel(uu, u * Lx * K1),
                       rel(nf_mfjc_extension(x * K1, K1, r * K1, Lx), q * Lx)};
        for (int i = 0; i < 4; i++) {
            worst[i] = fmax(worst[i], e[i]);
            if (e[i] > TOL_REF) fail_msg("r = %g x = %g: error %d = %.3e", r, x, i, e[i]);
        }
    }
    fclose(fp);
    assert_int_equal(rows, 4 * 29);
    print_message("m-FJC vs mpmath: max rel error f %.1e k %.1e u %.1e q %.1e\n",
                  worst[0], worst[1], worst[2], worst[3]);
}

/* f -> q -> f over f/K1 in [1e-8, 1e6] and K2/K1 in {1, 10, 1e3, 1e5}, with the
 * Newton count, and k = 1/(dq/df). */
static void test_mfjc_roundtrip(void **state) {
    const double rs[] = {1.0, 10.0, 1e3, 1e5};
    double worst = 0.0;
    int maxit = 0;
    for (int ir = 0; ir < 4; ir++) {
        for (int i = 0; i <= 280; i++) {
            double x = pow(10.0, -8.0 + 14.0 * i / 280.0);
            const double K1 = 3.0, Lx = 0.7, K2 = rs[ir] * K1;
            double q = nf_mfjc_extension(x * K1, K1, K2, Lx), f, k;
            nf_mfjc_force(q, K1, K2, Lx, &f, &k, NULL);
            worst = fmax(worst, rel(f, x * K1));
            if (rel(f, x * K1) > TOL_ROUNDTRIP)
                fail_msg("r = %g f/K1 = %.17g: back %.17g", rs[ir], x, f / K1);
            int it;
            nf__mfjc_x(q / Lx, K1 / K2, &it);
            maxit = it > maxit ? it : maxit;
            double h = 1e-6 * x * K1; /* dq/df by central difference */
            double dq = (nf_mfjc_extension(x * K1 + h, K1, K2, Lx) -
                         nf_mfjc_extension(x * K1 - h, K1, K2, Lx)) /
                        (2.0 * h);
            if (rel(k * dq, 1.0) > TOL_FD)
                fail_msg("r = %g x = %g: k dq/df = %.15g", rs[ir], x, k * dq);
        }
    }
    assert_true(maxit <= MAX_NEWTON);
    print_message("m-FJC round trip: max rel error %.1e, max Newton steps %d\n", worst,
                  maxit);
    /* q = 0 and below: the linear spring of k0 = 3 K1/Lx */
    double f, k, u;
    nf_mfjc_force(0.0, 2.0, 20.0, 3.0, &f, &k, &u);
    assert_true(f == 0.0 && u == 0.0 && rel(k, 2.0) < 1e-15);
    nf_mfjc_force(-0.1, 2.0, 20.0, 3.0, &f, &k, &u);
    assert_true(rel(f, -0.2) < 1e-15 && rel(k, 2.0) < 1e-15 && rel(u, 0.01) < 1e-15);
}

/* The series and the closed forms agree where they meet (XS = 1), and the law
 * is smooth across it. */
static void test_mfjc_switch(void **state) {
    double worst = 0.0;
    for (int i = 0; i <= 60; i++) {
        double x = 0.6 + 0.6 * i / 60.0, a[6], b[6];
        nf__mfjc_terms(x, 0, a);
        nf__mfjc_terms(x, 1, b);
        for (int j = 0; j < 6; j++) {
            worst = fmax(worst, rel(a[j], b[j]));
            if (rel(a[j], b[j]) > TOL_SWITCH)
                fail_msg("x = %g term %d: series %.17g closed %.17g", x, j, a[j], b[j]);
        }
    }
    print_message("series vs closed form on [0.6, 1.2]: max rel difference %.1e\n",
                  worst);
    const double K1 = 1.0, K2 = 50.0, Lx = 1.0;
    double fa, ka, ua, fb, kb, ub;
    double qa = nf_mfjc_extension(1.0 - 1e-13, K1, K2, Lx);
    double qb = nf_mfjc_extension(1.0 + 1e-13, K1, K2, Lx);
    nf_mfjc_force(qa, K1, K2, Lx, &fa, &ka, &ua);
    nf_mfjc_force(qb, K1, K2, Lx, &fb, &kb, &ub);
    assert_true(rel(fa, fb) < 1e-12 && rel(ka, kb) < 1e-12 && rel(ua, ub) < 1e-12);
    assert_true(fb > fa && ub > ua);
}

/* u = f q - int_0^f q df' (closed form) vs quadrature of the extension. */
static void test_mfjc_energy_quadrature(void **state) {
    const double rs[] = {1.0, 10.0, 1e3, 1e5};
    const double xs[] = {1e-6, 0.3, 0.999, 1.001, 4.0, 37.0, 1e3, 1e5};
    for (int ir = 0; ir < 4; ir++) {
        for (int ix = 0; ix < 8; ix++) {
            mfjc m = {1.5, 1.5 * rs[ir], 0.8};
            double f = xs[ix] * m.K1, q = mfjc_q(f, &m), u;
            nf_mfjc_force(q, m.K1, m.K2, m.Lx, NULL, NULL, &u);
            /* panels graded toward f = 0 cover the decades of x */
            double comp = quad(mfjc_q, &m, 0.0, f, 80, xs[ix] > 10.0 ? 1.25 : 1.0);
            double uq = f * q - comp;
            if (rel(u, uq) > TOL_QUAD)
                fail_msg("r = %g x = %g: u = %.17g, quadrature %.17g", rs[ir], xs[ix], u,
                         uq);
        }
    }
}

/* ---- m-FJC strands ------------------------------------------------------------ */

static void test_mfjc_stress_free(void **state) {
    nf_strand *s = by_point(NF_REF_STRESS_FREE, 2.0, 6.0, 100.0, 0.6, 5.0);
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    assert_true(in.law == NF_LAW_MFJC && in.table_points == 0 && isnan(in.k_lin));
    assert_true(rel(in.L0, 1.2) < 1e-15 && rel(in.Lx, 3.6) < 1e-15);
    assert_true(rel(in.K2 / in.K1, 100.0) < 1e-15 && in.f_L0 == 0.0);
    double f, k, u;
    nf_strand_eval(s, in.L0, &f, &k, &u);
    assert_true(f == 0.0 && u == 0.0 && rel(k, 3.0 * in.K1 / in.Lx) < 1e-15);
    assert_true(rel(in.k0, k) < 1e-15);
    nf_strand_eval(s, in.L_f, &f, NULL, NULL);
    assert_true(rel(f, in.f_f) < TOL_RUPTURE);
    double d = 0.3 * in.L0; /* compression: linear spring of k0 */
    nf_strand_eval(s, in.L0 - d, &f, &k, &u);
    assert_true(rel(f, -in.k0 * d) < 1e-14 && k == in.k0 &&
                rel(u, 0.5 * in.k0 * d * d) < 1e-14);
    assert_true(nf_strand_length(s, 0.0) == in.L0);
    assert_true(rel(nf_strand_length(s, -in.k0 * d), in.L0 - d) < 1e-14);
    check_derivatives(s);
    check_energy_quadrature(s, NULL, 0);
    nf_strand_destroy(&s);
    assert_null(s);
    nf_strand_destroy(&s); /* NULL is accepted */
}

static void test_mfjc_prestressed(void **state) {
    nf_strand *s = by_point(NF_REF_PRESTRESSED, 2.0, 6.0, 100.0, 0.6, 5.0);
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    double f, k, u, g;
    nf_strand_eval(s, in.L0, &f, &k, &u);
    nf_mfjc_force(in.L0, in.K1, in.K2, in.Lx, &g, NULL, NULL);
    assert_true(f > 0.0 && u == 0.0 && rel(f, in.f_L0) < 1e-15 && rel(f, g) < 1e-15);
    nf_strand_eval(s, in.L_f, &f, NULL, NULL);
    assert_true(rel(f, in.f_f) < TOL_RUPTURE);
    assert_true(nf_strand_length(s, 0.0) == 0.0);
    assert_true(rel(nf_strand_length(s, in.f_L0), in.L0) < TOL_INVERSE);
    assert_true(rel(in.k0, 3.0 * in.K1 / in.Lx) < 1e-15);
    check_derivatives(s);
    check_energy_quadrature(s, NULL, 0);
    nf_strand_destroy(&s);
}

/* Both parametrisations reproduce f(L_f) = f_f and give the same law when fed
 * each other's parameters; stretch_f and L0 are interchangeable. */
static void test_mfjc_parametrisations(void **state) {
    const double rs[] = {1.0, 10.0, 1e3, 1e5}, lxs[] = {0.15, 0.8, 2.0},
                 sts[] = {1.5, 5.0, 30.0};
    for (int ref = 0; ref < 2; ref++)
        for (int ir = 0; ir < 4; ir++)
            for (int il = 0; il < 3; il++)
                for (int is = 0; is < 3; is++) {
                    const double f_f = 0.7, L_f = 3.0;
                    nf_strand *a = by_point(ref, f_f, L_f, rs[ir], lxs[il], sts[is]);
                    nf_strand_info ia, ib, ic;
                    nf_strand_get_info(a, &ia);
                    double f;
                    nf_strand_eval(a, L_f, &f, NULL, NULL);
                    if (rel(f, f_f) > TOL_RUPTURE)
                        fail_msg("ref %d r %g: f(L_f) = %.17g", ref, rs[ir], f);
                    assert_true(ia.L_f == L_f && rel(ia.L0, L_f / sts[is]) < 1e-15);
                    /* directly, with L0 */
                    nf_strand_params p;
                    nf_strand_params_init(&p);
                    p.reference = ref;
                    p.K1 = ia.K1, p.K2 = ia.K2, p.Lx = ia.Lx, p.f_f = f_f, p.L0 = ia.L0;
                    nf_strand *b = NULL;
                    assert_int_equal(nf_strand_create(&p, &b), NF_OK);
                    nf_strand_get_info(b, &ib);
                    assert_true(rel(ib.L_f, L_f) < TOL_RUPTURE && ib.L0 == ia.L0);
                    for (int j = 1; j < 8; j++) {
                        double L = ia.L0 * (0.5 + 0.25 * j), fa, fb, ka, kb, ua, ub;
                        nf_strand_eval(a, L, &fa, &ka, &ua);
                        nf_strand_eval(b, L, &fb, &kb, &ub);
                        assert_true(rel(fa, fb) < TOL_RUPTURE &&
                                    rel(ka, kb) < TOL_RUPTURE);
                        assert_true(fabs(ua - ub) <
                                    TOL_RUPTURE * fmax(ia.U_strand, fabs(ua)));
                    }
                    /* directly, with stretch_f */
                    p.L0 = NAN, p.stretch_f = sts[is];
                    nf_strand *c = NULL;
                    assert_int_equal(nf_strand_create(&p, &c), NF_OK);
                    nf_strand_get_info(c, &ic);
                    assert_true(rel(ic.L0, ia.L0) < TOL_RUPTURE &&
                                rel(ic.L_f, L_f) < TOL_RUPTURE);
                    /* back: rupture point from the direct law */
                    nf_strand_params_init(&p);
                    p.reference = ref;
                    p.f_f = ib.f_f, p.L_f = ib.L_f, p.L0 = ib.L0;
                    p.nonlinearity = ib.K2 / ib.K1, p.Lx_over_Lf = ib.Lx / ib.L_f;
                    nf_strand *d = NULL;
                    assert_int_equal(nf_strand_create(&p, &d), NF_OK);
                    nf_strand_get_info(d, &ic);
                    assert_true(rel(ic.K1, ib.K1) < TOL_RUPTURE &&
                                rel(ic.K2, ib.K2) < TOL_RUPTURE);
                    assert_true(rel(ic.Lx, ib.Lx) < TOL_RUPTURE);
                    if (rs[ir] == 10.0 && il == 1 && is == 1) {
                        check_derivatives(a);
                        check_energy_quadrature(a, NULL, 0);
                    }
                    nf_strand_destroy(&a);
                    nf_strand_destroy(&b);
                    nf_strand_destroy(&c);
                    nf_strand_destroy(&d);
                }
}

/* Very nonlinear and nearly linear strands, both references. */
static void test_mfjc_extremes(void **state) {
    const double rs[] = {1.0, 1e4, 1e5};
    for (int ref = 0; ref < 2; ref++)
        for (int i = 0; i < 3; i++) {
            nf_strand *s = by_point(ref, 1e-9, 1e-7, rs[i], 0.5, 8.0);
            check_derivatives(s);
            check_energy_quadrature(s, NULL, 0);
            nf_strand_destroy(&s);
        }
}

/* ---- linear law --------------------------------------------------------------- */

static void test_linear(void **state) {
    for (int ref = 0; ref < 2; ref++) {
        nf_strand_params p;
        nf_strand_params_init(&p);
        p.law = NF_LAW_LINEAR;
        p.reference = ref;
        p.f_f = 3.0, p.L_f = 4.0, p.L0 = 1.0;
        nf_strand *s = NULL;
        assert_int_equal(nf_strand_create(&p, &s), NF_OK);
        nf_strand_info in;
        nf_strand_get_info(s, &in);
        double k_lin = ref == NF_REF_STRESS_FREE ? 1.0 : 0.75;
        assert_true(rel(in.k_lin, k_lin) < 1e-15 && in.k0 == in.k_lin && isnan(in.K1));
        assert_true(rel(in.f_L0, ref == NF_REF_STRESS_FREE ? 0.0 : 0.75) < 1e-15);
        double f;
        nf_strand_eval(s, in.L_f, &f, NULL, NULL);
        assert_true(rel(f, 3.0) < 1e-15);
        double U = ref == NF_REF_STRESS_FREE ? 4.5 : 0.5 * 0.75 * (16.0 - 1.0);
        assert_true(rel(in.U_strand, U) < 1e-15);
        assert_true(nf_strand_length(s, 0.0) == (ref == NF_REF_STRESS_FREE ? 1.0 : 0.0));
        check_derivatives(s);
        check_energy_quadrature(s, NULL, 0);
        nf_strand_destroy(&s);
        p.L0 = NAN, p.stretch_f = 4.0; /* stretch_f instead of L0: same law */
        assert_int_equal(nf_strand_create(&p, &s), NF_OK);
        nf_strand_get_info(s, &in);
        assert_true(rel(in.L0, 1.0) < 1e-15 && rel(in.k_lin, k_lin) < 1e-15);
        nf_strand_destroy(&s);
    }
}

/* ---- table law ---------------------------------------------------------------- */

static void test_table_mfjc(void **state) {
    /* sampled by mpmath from the m-FJC K1 = 1 nN, K2 = 100 nN, Lx = 10 nm,
     * stress-free at L0 = 2 nm; read in SI units */
    nf_strand *s =
        table_strand("strand_mfjc_table.csv", NF_REF_STRESS_FREE, NAN, NAN, 1e-9, 1e-9);
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    assert_int_equal(in.table_points, 41);
    assert_true(rel(in.L0, 2e-9) < 1e-15 && in.f_L0 == 0.0 && rel(in.f_f, 1e-7) < 1e-15);
    const double K1 = 1e-9, K2 = 1e-7, Lx = 1e-8;
    assert_true(rel(in.L_f, in.L0 + nf_mfjc_extension(in.f_f, K1, K2, Lx)) < 1e-14);
    /* knots reproduced exactly, the mpmath values match the C m-FJC */
    FILE *fp = fopen(data_path("strand_mfjc_table.csv"), "r");
    assert_non_null(fp);
    char line[256];
    double worst = 0.0;
    int rows = 0;
    while (fgets(line, sizeof line, fp)) {
        double L, F, f, q;
        if (sscanf(line, "%lf,%lf", &L, &F) != 2) continue;
        L *= 1e-9, F *= 1e-9;
        nf_strand_eval(s, L, &f, NULL, NULL);
        assert_true(f == F);
        q = nf_mfjc_extension(F, K1, K2, Lx);
        if (rows++ > 0) assert_true(rel(in.L0 + q, L) < 1e-14);
    }
    fclose(fp);
    /* between the knots: within interpolation error, relative to the force */
    for (int i = 1; i <= 400; i++) {
        double fm = 1e-9 * pow(10.0, -2.0 + 4.0 * (i - 0.5) / 400.0), f;
        double L = in.L0 + nf_mfjc_extension(fm, K1, K2, Lx);
        nf_strand_eval(s, L, &f, NULL, NULL);
        worst = fmax(worst, rel(f, fm));
        if (rel(f, fm) > TOL_TABLE_MFJC) fail_msg("f = %g: table %.6g", fm, f);
    }
    print_message("table of an m-FJC (41 knots): max rel force error %.1e\n", worst);
    check_derivatives(s);
    double knots[64];
    int nk = read_knots("strand_mfjc_table.csv", 1e-9, knots, 64);
    check_energy_quadrature(s, knots, nk);
    nf_strand_destroy(&s);
}

static void test_table_shape(void **state) {
    nf_strand *s =
        table_strand("strand_mfjc_table.csv", NF_REF_STRESS_FREE, 50.0, NAN, 1.0, 1.0);
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    double f;
    nf_strand_eval(s, in.L_f, &f, NULL, NULL);
    assert_true(rel(f, 50.0) < 1e-14);
    /* stiffness continuous at knots and positive everywhere, also outside */
    FILE *fp = fopen(data_path("strand_mfjc_table.csv"), "r");
    char line[256];
    double prevL = NAN;
    while (fgets(line, sizeof line, fp)) {
        double L, F, ka, kb;
        if (sscanf(line, "%lf,%lf", &L, &F) != 2) continue;
        if (!isnan(prevL)) {
            double d = 1e-9 * (L - prevL);
            nf_strand_eval(s, L - d, NULL, &ka, NULL);
            nf_strand_eval(s, L + d, NULL, &kb, NULL);
            if (rel(ka, kb) > TOL_KNOT_K) fail_msg("L = %g: k %.15g | %.15g", L, ka, kb);
            for (int j = 1; j < 50; j++) {
                nf_strand_eval(s, prevL + (L - prevL) * j / 50.0, NULL, &ka, NULL);
                assert_true(ka > 0.0);
            }
        }
        prevL = L;
    }
    fclose(fp);
    /* linear continuation below the first and beyond the last point */
    double k0, k, u;
    nf_strand_eval(s, in.L0, &f, &k0, &u);
    assert_true(f == 0.0 && u == 0.0 && k0 > 0.0 && rel(in.k0, k0) < 1e-15);
    nf_strand_eval(s, in.L0 - 0.5, &f, &k, &u);
    assert_true(rel(f, -0.5 * k0) < 1e-14 && k == k0 && rel(u, 0.125 * k0) < 1e-14);
    double kl, fl;
    nf_strand_eval(s, prevL, &fl, &kl, NULL);
    nf_strand_eval(s, prevL + 2.0, &f, &k, NULL);
    assert_true(rel(f, fl + 2.0 * kl) < 1e-14 && k == kl);
    check_derivatives(s);
    nf_strand_destroy(&s);
}

static void test_table_prestressed(void **state) {
    nf_strand *s =
        table_strand("strand_prestressed.csv", NF_REF_PRESTRESSED, NAN, 1.2, 1.0, 1.0);
    nf_strand_info in;
    nf_strand_get_info(s, &in);
    assert_int_equal(in.table_points, 5);
    assert_true(in.f_L0 > 0.5 && in.f_L0 < 1.0 && in.f_f == 8.0 && in.L_f == 3.0);
    double f, u;
    nf_strand_eval(s, in.L0, &f, NULL, &u);
    assert_true(f == in.f_L0 && u == 0.0);
    check_derivatives(s);
    double knots[8];
    check_energy_quadrature(s, knots,
                            read_knots("strand_prestressed.csv", 1.0, knots, 8));
    nf_strand_destroy(&s);
    /* the same table under stress-free reference: rejected, pointing to prestressed */
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.law = NF_LAW_TABLE;
    p.table = data_path("strand_prestressed.csv");
    assert_int_equal(nf_strand_create(&p, &s), NF_EINVAL);
    assert_null(s);
    assert_non_null(strstr(nf_error_message(), "strand.table"));
    assert_non_null(strstr(nf_error_message(), "prestressed"));
}

static void expect_table_error(const char *name, int code, const char *what) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.law = NF_LAW_TABLE;
    p.table = data_path(name);
    nf_strand *s = (nf_strand *)&p; /* must be reset to NULL */
    assert_int_equal(nf_strand_create(&p, &s), code);
    assert_null(s);
    const char *msg = nf_error_message();
    if (!strstr(msg, "strand.table") || !strstr(msg, what) || !strstr(msg, name))
        fail_msg("%s: message \"%s\" lacks \"%s\"", name, msg, what);
}

static void test_table_rejects(void **state) {
    expect_table_error("strand_bad_length.csv", NF_EINVAL, "line 4: length 1.9");
    expect_table_error("strand_bad_force.csv", NF_EINVAL, "line 4: force 2");
    expect_table_error("strand_few.csv", NF_EINVAL, "3 data rows");
    expect_table_error("strand_malformed.csv", NF_EINVAL, "line 4");
    expect_table_error("strand_no_such_file.csv", NF_EIO, "cannot open");
}

/* The table must cover L0..L_f with enough rows: L0 outside the tabulated
 * lengths, or too few rows between L0 and L_f, are refused by name. */
static void test_table_coverage(void **state) {
    static const struct {
        double L0, f_f;
        const char *what;
    } cases[] = {
        {0.5, NAN, "strand.L0 = 0.5: outside the lengths"},  /* below the table */
        {3.0, NAN, "strand.L0 = 3: outside the lengths"},    /* at its end */
        {2.2, NAN, "2 rows between L0 = 2.2 and L_f = 3"},   /* too few rows used */
        {1.2, 2.1, "2 rows between L0 = 1.2 and L_f = 2.0"}, /* f_f low in the table */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        nf_strand_params p;
        nf_strand_params_init(&p);
        p.law = NF_LAW_TABLE;
        p.reference = NF_REF_PRESTRESSED;
        p.table = data_path("strand_prestressed.csv");
        p.L0 = cases[i].L0, p.f_f = cases[i].f_f;
        nf_strand *s = NULL;
        assert_int_equal(nf_strand_create(&p, &s), NF_EINVAL);
        assert_null(s);
        const char *msg = nf_error_message();
        if (!strstr(msg, cases[i].what) || !strstr(msg, "strand_prestressed.csv"))
            fail_msg("case %zu: message \"%s\" lacks \"%s\"", i, msg, cases[i].what);
    }
}

/* ---- bad parameters ------------------------------------------------------------- */

typedef struct {
    const char *key; /* expected in the message as strand.<key> */
    void (*edit)(nf_strand_params *p);
} bad_case;

static void base_point(nf_strand_params *p) {
    nf_strand_params_init(p);
    p->f_f = 1.0, p->L_f = 5.0, p->nonlinearity = 10.0, p->Lx_over_Lf = 0.5,
    p->stretch_f = 5.0;
}
static void base_direct(nf_strand_params *p) {
    nf_strand_params_init(p);
    p->K1 = 0.01, p->K2 = 1.0, p->Lx = 1.0, p->f_f = 0.5, p->L0 = 0.2;
}
static void base_linear(nf_strand_params *p) {
    nf_strand_params_init(p);
    p->law = NF_LAW_LINEAR;
    p->f_f = 1.0, p->L_f = 5.0, p->stretch_f = 5.0;
}
static void base_table(nf_strand_params *p) {
    nf_strand_params_init(p);
    p->law = NF_LAW_TABLE;
    p->table = data_path("strand_mfjc_table.csv");
}

#define EDIT(name, base, body)                                                           \
    static void name(nf_strand_params *p) {                                              \
        base(p);                                                                         \
        body;                                                                            \
    }
EDIT(e_ff0, base_point, p->f_f = 0.0)
EDIT(e_ffneg, base_point, p->f_f = -1.0)
EDIT(e_ffinf, base_point, p->f_f = INFINITY)
EDIT(e_Lf0, base_point, p->L_f = 0.0)
EDIT(e_L0neg, base_point, (p->stretch_f = NAN, p->L0 = -1.0))
EDIT(e_st1, base_point, p->stretch_f = 1.0)
EDIT(e_st05, base_point, p->stretch_f = 0.5)
EDIT(e_nl0, base_point, p->nonlinearity = 0.0)
EDIT(e_lx0, base_point, p->Lx_over_Lf = 0.0)
EDIT(e_nl_tiny, base_point, p->nonlinearity = 1e-300) /* K1 = K2 = 0 */
EDIT(e_both, base_point, p->L0 = 1.0)
EDIT(e_mixed, base_point, p->K1 = 1.0)
EDIT(e_no_nl, base_point, p->nonlinearity = NAN)
EDIT(e_no_ff, base_point, p->f_f = NAN)
EDIT(e_no_st, base_point, p->stretch_f = NAN)
EDIT(e_L0big, base_point, (p->stretch_f = NAN, p->L0 = 5.0))
EDIT(e_law, base_point, p->law = (nf_law_kind)7)
EDIT(e_ref, base_point, p->reference = (nf_reference)-1)
EDIT(e_tab_mfjc, base_point, p->table = "x.csv")
EDIT(e_K1, base_direct, p->K1 = 0.0)
EDIT(e_K2, base_direct, p->K2 = -1.0)
EDIT(e_Lx, base_direct, p->Lx = 0.0)
EDIT(e_no_K2, base_direct, p->K2 = NAN)
EDIT(e_dir_Lf, base_direct, p->L_f = 3.0)
EDIT(e_dir_nl, base_direct, p->nonlinearity = 3.0)
EDIT(e_dir_no_L0, base_direct, p->L0 = NAN)
EDIT(e_dir_pre, base_direct, (p->reference = NF_REF_PRESTRESSED, p->L0 = 100.0))
EDIT(e_lin_nl, base_linear, p->nonlinearity = 3.0)
EDIT(e_lin_K1, base_linear, p->K1 = 3.0)
EDIT(e_lin_noLf, base_linear, p->L_f = NAN)
EDIT(e_lin_L0, base_linear, (p->stretch_f = NAN, p->L0 = 6.0))
EDIT(e_tab_none, base_table, p->table = NULL)
EDIT(e_tab_st, base_table, p->stretch_f = 2.0)
EDIT(e_tab_Lf, base_table, p->L_f = 2.0)
EDIT(e_tab_nl, base_table, p->nonlinearity = 2.0)
EDIT(e_tab_lu, base_table, p->table_length_unit = 0.0)
EDIT(e_tab_fu, base_table, p->table_force_unit = NAN)
EDIT(e_tab_ff, base_table, p->f_f = 200.0)
EDIT(e_tab_L0, base_table, p->L0 = 10.0)
EDIT(e_tab_pre_L0, base_table, (p->reference = NF_REF_PRESTRESSED, p->L0 = 1.0))

static void test_bad_params(void **state) {
    const bad_case cases[] = {
        {"f_f", e_ff0},
        {"f_f", e_ffneg},
        {"f_f", e_ffinf},
        {"L_f", e_Lf0},
        {"L0", e_L0neg},
        {"stretch_f", e_st1},
        {"stretch_f", e_st05},
        {"nonlinearity", e_nl0},
        {"Lx_over_Lf", e_lx0},
        {"nonlinearity", e_nl_tiny},
        {"stretch_f", e_both},
        {"nonlinearity", e_mixed},
        {"nonlinearity", e_no_nl},
        {"f_f", e_no_ff},
        {"stretch_f", e_no_st},
        {"L0", e_L0big},
        {"law", e_law},
        {"reference", e_ref},
        {"table", e_tab_mfjc},
        {"K1", e_K1},
        {"K2", e_K2},
        {"Lx", e_Lx},
        {"K2", e_no_K2},
        {"L_f", e_dir_Lf},
        {"nonlinearity", e_dir_nl},
        {"stretch_f", e_dir_no_L0},
        {"L0", e_dir_pre},
        {"nonlinearity", e_lin_nl},
        {"K1", e_lin_K1},
        {"L_f", e_lin_noLf},
        {"L0", e_lin_L0},
        {"table", e_tab_none},
        {"stretch_f", e_tab_st},
        {"L_f", e_tab_Lf},
        {"nonlinearity", e_tab_nl},
        {"table_length_unit", e_tab_lu},
        {"table_force_unit", e_tab_fu},
        {"f_f", e_tab_ff},
        {"L0", e_tab_L0},
        {"L0", e_tab_pre_L0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        nf_strand_params p;
        cases[i].edit(&p);
        nf_strand *s = (nf_strand *)&p;
        nf_error_clear();
        int rc = nf_strand_create(&p, &s);
        char key[64];
        snprintf(key, sizeof key, "strand.%s ", cases[i].key);
        if (rc != NF_EINVAL || s != NULL || !strstr(nf_error_message(), key))
            fail_msg("case %zu (%s): rc %d, message \"%s\"", i, cases[i].key, rc,
                     nf_error_message());
    }
    /* the base cases themselves are fine */
    void (*bases[])(nf_strand_params *) = {base_point, base_direct, base_linear,
                                           base_table};
    for (int i = 0; i < 4; i++) {
        nf_strand_params p;
        bases[i](&p);
        nf_strand *s = NULL;
        if (nf_strand_create(&p, &s) != NF_OK)
            fail_msg("base %d: %s", i, nf_error_message());
        nf_strand_destroy(&s);
    }
}

int main(void) {
    gl_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mfjc_reference),
        cmocka_unit_test(test_mfjc_roundtrip),
        cmocka_unit_test(test_mfjc_switch),
        cmocka_unit_test(test_mfjc_energy_quadrature),
        cmocka_unit_test(test_mfjc_stress_free),
        cmocka_unit_test(test_mfjc_prestressed),
        cmocka_unit_test(test_mfjc_parametrisations),
        cmocka_unit_test(test_mfjc_extremes),
        cmocka_unit_test(test_linear),
        cmocka_unit_test(test_table_mfjc),
        cmocka_unit_test(test_table_shape),
        cmocka_unit_test(test_table_prestressed),
        cmocka_unit_test(test_table_rejects),
        cmocka_unit_test(test_table_coverage),
        cmocka_unit_test(test_bad_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
