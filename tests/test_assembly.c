/* test_assembly.c - energy, gradient and Hessian of a small random network
 * against finite differences; rigid-motion invariance; fixed pattern. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/assembly.h"
#include "netfrac/lattice.h"
#include "netfrac/network.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#define FD_STEP   1e-6  /* central difference step relative to L0 */
#define FD_TOL    1e-6  /* FD truncation O(h^2 f''') + round-off, relative */
#define RIGID_TOL 1e-11 /* energy under a rigid motion, relative */

static nf_strand *make_law(nf_reference ref, double nonlinearity) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.law = NF_LAW_MFJC;
    p.reference = ref;
    p.f_f = 1.0;
    p.L_f = 1.0;
    p.nonlinearity = nonlinearity;
    p.Lx_over_Lf = 0.5;
    p.stretch_f = 6.0;
    nf_strand *s = NULL;
    assert_int_equal(nf_strand_create(&p, &s), NF_OK);
    return s;
}

/* A 4 x 4 grid of nodes, jittered, with all pairs closer than 1.5 L0 joined
 * (diagonals included); bottom row clamped, top row gripped, one side node. */
static nf_network *random_network(double L0, unsigned seed) {
    const int nx = 4, ny = 4;
    int64_t n = nx * ny;
    srand(seed);
    double X[32];
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            X[2 * (j * nx + i)] = L0 * (i + 0.3 * (rand() / (double)RAND_MAX - 0.5));
            X[2 * (j * nx + i) + 1] = L0 * (j + 0.3 * (rand() / (double)RAND_MAX - 0.5));
        }
    int64_t ends[200];
    int64_t m = 0;
    for (int64_t a = 0; a < n; a++)
        for (int64_t b = a + 1; b < n; b++) {
            double dx = X[2 * b] - X[2 * a], dy = X[2 * b + 1] - X[2 * a + 1];
            if (sqrt(dx * dx + dy * dy) < 1.5 * L0)
                ends[2 * m] = a, ends[2 * m + 1] = b, m++;
        }
    nf_network *net = NULL;
    assert_int_equal(nf_network_create(2, n, m, &net), NF_OK);
    memcpy(net->X, X, sizeof(double) * 2 * n);
    memcpy(net->ends, ends, sizeof(int64_t) * 2 * m);
    for (int i = 0; i < nx; i++) {
        net->role[i] = NF_NODE_BOTTOM;
        net->role[(ny - 1) * nx + i] = NF_NODE_TOP;
    }
    net->role[nx] = NF_NODE_LEFT;
    net->L0 = L0;
    net->h0 = (ny - 1) * L0;
    net->w0 = (nx - 1) * L0;
    return net;
}

/* Deformed, stretched positions: strands in tension and compression. */
static void deform(const nf_network *net, double *x, double scale) {
    for (int64_t c = 0; c < 2 * net->n_nodes; c++)
        x[c] = net->X[c] * (c % 2 ? 1.8 : 1.1) + scale * 0.05 * sin(3.0 * c + 1.0);
}

/* Internal forces balance: the gradient summed over all nodes is zero. */
static void assert_balanced(const double *g, int64_t n_nodes, int dim) {
    double sum[3] = {0, 0, 0}, gscale = 0;
    for (int64_t c = 0; c < dim * n_nodes; c++) {
        sum[c % dim] += g[c];
        gscale = fmax(gscale, fabs(g[c]));
    }
    for (int p = 0; p < dim; p++)
        if (!(fabs(sum[p]) <= 1e-12 * gscale * (double)(dim * n_nodes)))
            fail_msg("net force component %d = %g (gradient scale %g)", p, sum[p],
                     gscale);
}

/* Gradient (every coordinate, reactions included) against central energy
 * differences and the Hessian (free coordinates) against central gradient
 * differences, at x; returns U(x) and leaves the gradient at x in g. */
static double fd_check(nf_system *sys, double *x, double *g, double L0) {
    const int64_t n = sys->n_full, nf = sys->n_free;
    double U;
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT | NF_EVAL_HESSIAN, &U);
    memcpy(g, sys->g, sizeof(double) * n);
    /* dense copy of the Hessian from the upper CSC */
    double *H = calloc((size_t)(nf * nf), sizeof(double));
    for (int64_t c = 0; c < nf; c++)
        for (int64_t k = sys->Ap[c]; k < sys->Ap[c + 1]; k++) {
            H[sys->Ai[k] * nf + c] = sys->Ax[k];
            H[c * nf + sys->Ai[k]] = sys->Ax[k];
        }
    double h = FD_STEP * L0, gscale = 0, hscale = 0;
    for (int64_t c = 0; c < n; c++)
        gscale = fmax(gscale, fabs(g[c]));
    for (int64_t k = 0; k < nf * nf; k++)
        hscale = fmax(hscale, fabs(H[k]));
    double *gp = malloc(sizeof(double) * n), *gm = malloc(sizeof(double) * n);
    for (int64_t c = 0; c < n; c++) {
        double xc = x[c], Up, Um;
        x[c] = xc + h;
        nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &Up);
        memcpy(gp, sys->g, sizeof(double) * n);
        x[c] = xc - h;
        nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &Um);
        memcpy(gm, sys->g, sizeof(double) * n);
        x[c] = xc;
        /* gradient (all coordinates, reactions included) vs energy */
        assert_true(fabs((Up - Um) / (2 * h) - g[c]) <= FD_TOL * gscale);
        int64_t col = sys->dof[c];
        if (col < 0) continue;
        for (int64_t r = 0; r < nf; r++) {
            double fd = (gp[sys->free_coord[r]] - gm[sys->free_coord[r]]) / (2 * h);
            if (fabs(fd - H[r * nf + col]) > FD_TOL * hscale)
                fail_msg("H[%lld][%lld] = %.12g, finite difference %.12g", (long long)r,
                         (long long)col, H[r * nf + col], fd);
        }
    }
    free(gp), free(gm), free(H);
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U);
    memcpy(g, sys->g, sizeof(double) * n);
    return U;
}

static void check_derivatives(nf_reference ref, double nonlinearity, int spring,
                              int hang) {
    const double L0 = 1.0 / 6.0;
    nf_strand *law = make_law(ref, nonlinearity);
    nf_network *net = random_network(L0, 7);
    net->broken[3] = 1;                  /* a removed strand must contribute nothing */
    net->span[1] = net->weight[1] = 2.0; /* a coarse strand, F = 2 f(L/2) */
    net->span[2] = 2.0, net->weight[2] = 0.75; /* an interface strand */
    if (hang) { /* node 9 hangs between 8 and 10, node 10 between 6 and 14 (a chain) */
        net->master[18] = 8, net->master[19] = 10;
        net->master[20] = 6, net->master[21] = 14;
    }
    nf_system *sys = NULL;
    assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
    int64_t n = sys->n_full, nf = sys->n_free;
    double *x = malloc(sizeof(double) * n), *g = malloc(sizeof(double) * n);
    deform(net, x, L0);
    if (spring) { /* the artificial springs of the force-decay protocol: on the
                     broken strand 3, on the coarse strand 1 and on strand 5, each
                     with its own stiffness and rest length */
        const int64_t on[3] = {3, 1, 5};
        const double k[3] = {50.0, 20.0, 80.0}, rest[3] = {0.8 * L0, 1.3 * L0, 0.5 * L0};
        assert_int_equal(nf_system_springs_on(sys, 3, on, k, rest), NF_OK);
        assert_int_equal(sys->n_springs, 3);
    }
    double U = fd_check(sys, x, g, L0);
    assert_balanced(g, net->n_nodes, 2);
    /* rigid rotation + translation leaves the energy unchanged */
    double th = 0.7, *xr = malloc(sizeof(double) * n);
    for (int64_t i = 0; i < net->n_nodes; i++) {
        xr[2 * i] = cos(th) * x[2 * i] - sin(th) * x[2 * i + 1] + 3.0;
        xr[2 * i + 1] = sin(th) * x[2 * i] + cos(th) * x[2 * i + 1] - 2.0;
    }
    double Ur;
    nf_system_eval(sys, xr, NF_EVAL_ENERGY, &Ur);
    assert_true(fabs(Ur - U) <= RIGID_TOL * fabs(U));
    /* energy_along agrees with eval */
    double *dx = calloc((size_t)nf, sizeof(double));
    for (int64_t k = 0; k < nf; k++)
        dx[k] = 0.01 * L0 * cos(k);
    double Ua = nf_system_energy_along(sys, x, dx, 0.5);
    for (int64_t k = 0; k < nf; k++)
        x[sys->free_coord[k]] += 0.5 * dx[k];
    double Ue;
    nf_system_eval(sys, x, NF_EVAL_ENERGY, &Ue);
    assert_true(fabs(Ua - Ue) <= 1e-13 * fabs(Ue));
    if (hang) { /* the same network with the hanging nodes placed by hand */
        nf_network *plain = NULL;
        nf_system *psys = NULL;
        assert_int_equal(nf_network_copy(net, &plain), NF_OK);
        for (int64_t i = 0; i < 2 * plain->n_nodes; i++)
            plain->master[i] = -1;
        assert_int_equal(nf_system_create(plain, law, 1, &psys), NF_OK);
        nf_system_place_hanging(sys, x);
        nf_system_springs_off(sys); /* compare the strands alone */
        assert_true(fabs(x[20] - 0.5 * (x[12] + x[28])) < 1e-15 * L0 + 1e-15 &&
                    fabs(x[18] - 0.5 * (x[16] + x[20])) < 1e-15 * L0 + 1e-15);
        double Uh, Up;
        nf_system_eval(sys, x, NF_EVAL_ENERGY, &Uh);
        nf_system_eval(psys, x, NF_EVAL_ENERGY, &Up);
        if (!(fabs(Uh - Up) <= 1e-13 * fabs(Up))) fail_msg("Uh %.17g Up %.17g", Uh, Up);
        nf_system_destroy(&psys);
        nf_network_destroy(&plain);
    }
    free(dx), free(xr), free(x), free(g);
    nf_system_destroy(&sys);
    assert_null(sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
}

static void test_derivatives_stress_free(void **st) {
    (void)st;
    check_derivatives(NF_REF_STRESS_FREE, 100.0, 0, 0);
    check_derivatives(NF_REF_STRESS_FREE, 1.0, 1, 0);
    check_derivatives(NF_REF_STRESS_FREE, 100.0, 0, 1);
    check_derivatives(NF_REF_STRESS_FREE, 100.0, 1, 1); /* springs on hanging nodes */
}

/* The springs' bookkeeping: each carries u = k/2 (L - rest)^2 on its
 * strand's length, a set replaces the one before, off removes all, and bad
 * sets are refused (naming the spring) leaving the earlier set. */
static void test_springs(void **st) {
    (void)st;
    const double L0 = 1.0;
    nf_strand *law = make_law(NF_REF_STRESS_FREE, 10.0);
    nf_network *net = random_network(L0, 11);
    nf_system *sys = NULL;
    assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
    double *x = malloc(sizeof(double) * sys->n_full), U0, U;
    deform(net, x, L0);
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U0);
    const int64_t on[2] = {0, 4};
    const double k[2] = {3.0, 7.0}, rest[2] = {0.9, 1.1};
    assert_int_equal(nf_system_springs_on(sys, 2, on, k, rest), NF_OK);
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U);
    double e0 = sys->L_strand[0] - 0.9, e4 = sys->L_strand[4] - 1.1;
    assert_true(fabs(U - U0 - 1.5 * e0 * e0 - 3.5 * e4 * e4) < 1e-12 * fabs(U));
    assert_true(fabs(sys->springs[0].L - sys->L_strand[0]) < 1e-15 * L0);
    assert_true(fabs(sys->springs[1].f - 7.0 * e4) < 1e-14);
    nf_system_spring_rest(sys, 1, 1.2); /* move one */
    nf_system_spring_rest(sys, 5, 1.2); /* no spring 5: ignored */
    nf_system_eval(sys, x, NF_EVAL_ENERGY, &U);
    e4 = sys->L_strand[4] - 1.2;
    assert_true(fabs(U - U0 - 1.5 * e0 * e0 - 3.5 * e4 * e4) < 1e-12 * fabs(U));
    const int64_t bad_s[2] = {0, net->n_strands};
    const double bad_k[2] = {3.0, -1.0};
    assert_int_equal(nf_system_springs_on(sys, 2, bad_s, k, rest), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "out of range"));
    assert_int_equal(nf_system_springs_on(sys, 2, on, bad_k, rest), NF_EINVAL);
    assert_non_null(strstr(nf_error_message(), "spring 1"));
    assert_int_equal(nf_system_springs_on(sys, 0, on, k, rest), NF_EINVAL);
    assert_int_equal(sys->n_springs, 2); /* the earlier set stays */
    assert_int_equal(nf_system_springs_on(sys, 1, on + 1, k + 1, rest + 1), NF_OK);
    assert_int_equal(sys->n_springs, 1);
    assert_int_equal(sys->springs[0].strand, 4);
    nf_system_springs_off(sys);
    nf_system_eval(sys, x, NF_EVAL_ENERGY, &U);
    assert_true(U == U0);
    free(x);
    nf_system_destroy(&sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
}

static void test_derivatives_prestressed(void **st) {
    (void)st;
    check_derivatives(NF_REF_PRESTRESSED, 1e4, 1, 1);
}

/* Breaking strands must not change the pattern: same nnz, values become 0. */
static void test_pattern_fixed_under_rupture(void **st) {
    (void)st;
    nf_strand *law = make_law(NF_REF_STRESS_FREE, 10.0);
    nf_network *net = random_network(1.0, 3);
    nf_system *sys = NULL;
    assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
    int64_t nnz = sys->nnz;
    double *x = malloc(sizeof(double) * sys->n_full);
    deform(net, x, 1.0);
    for (int64_t s = 0; s < net->n_strands; s++)
        net->broken[s] = 1;
    double U;
    nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT | NF_EVAL_HESSIAN, &U);
    assert_int_equal(sys->nnz, nnz);
    assert_true(U == 0.0);
    for (int64_t k = 0; k < sys->nnz; k++)
        assert_true(sys->Ax[k] == 0.0);
    free(x);
    nf_system_destroy(&sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
}

/* The grip moves exactly the top y coordinates. */
static void test_grip(void **st) {
    (void)st;
    nf_strand *law = make_law(NF_REF_STRESS_FREE, 10.0);
    nf_network *net = random_network(1.0, 5);
    nf_system *sys = NULL;
    assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
    double *x = malloc(sizeof(double) * sys->n_full);
    memcpy(x, net->X, sizeof(double) * sys->n_full);
    nf_system_apply_grip(sys, net->h0 + 0.25, x);
    for (int64_t i = 0; i < net->n_nodes; i++) {
        double dy = x[2 * i + 1] - net->X[2 * i + 1];
        assert_true(fabs(dy - ((net->role[i] & NF_NODE_TOP) ? 0.25 : 0.0)) < 1e-15);
        assert_true(x[2 * i] == net->X[2 * i]);
    }
    assert_int_equal(sys->n_top_y, 4);
    assert_int_equal(sys->n_free, 2 * 16 - 2 * 8 - 1);
    free(x);
    nf_system_destroy(&sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
}

/* 3D: small periodic bcc and simple cubic samples (strands across z = t0
 * carry an offset), a periodic bcc slab one cell thick (pairs of strands
 * join the same two nodes with different offsets) and a diamond sample with
 * free z faces. Artificial springs sit on a wrapped strand, on every other
 * strand joining the same two nodes, and on the first strand with distinct
 * ends. Derivatives by finite differences, and the energy is unchanged by a
 * rigid rotation about z and a translation (the offsets are along z), also
 * for tilted lattices (their wrap is a lattice vector along the front). */
static void check_derivatives_3d(nf_lattice_kind kind, int z_faces, int64_t thickness,
                                 const int plane[3], const int front[3]) {
    const double L0 = 1.0 / 6.0;
    nf_strand *law = make_law(NF_REF_STRESS_FREE, 100.0);
    nf_lattice_params lp = {kind,      L0,      4, 2.0, 0.0, 0.5, thickness, z_faces,
                            {plane[0], plane[1], plane[2]}, {front[0], front[1], front[2]}};
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&lp, &net), NF_OK);
    assert_int_equal(net->dim, 3);
    nf_system *sys = NULL;
    assert_int_equal(nf_system_create(net, law, 1, &sys), NF_OK);
    int64_t wrapped = -1;
    for (int64_t s = 0; net->offset && s < net->n_strands && wrapped < 0; s++)
        if (net->offset[3 * s + 2] != 0.0 && !net->broken[s] &&
            net->ends[2 * s] != net->ends[2 * s + 1])
            wrapped = s;
    assert_true(z_faces == NF_Z_PERIODIC ? wrapped >= 0 : net->offset == NULL);
    int64_t on[8], n_on = 0, twins = 0;
    double k[8], rest[8];
    if (wrapped >= 0) {
        on[n_on++] = wrapped;
        for (int64_t s = 0; s < net->n_strands && n_on < 6; s++) {
            const int64_t *e = net->ends + 2 * s, *ew = net->ends + 2 * wrapped;
            if (s != wrapped &&
                ((e[0] == ew[0] && e[1] == ew[1]) || (e[0] == ew[1] && e[1] == ew[0])))
                on[n_on++] = s, twins++;
        }
    }
    for (int64_t s = 0; s < net->n_strands; s++)
        if (net->ends[2 * s] != net->ends[2 * s + 1] && s != wrapped) {
            on[n_on++] = s;
            break;
        }
    for (int64_t q = 0; q < n_on; q++)
        k[q] = 50.0 + 10.0 * (double)q, rest[q] = (0.8 + 0.05 * (double)q) * L0;
    assert_int_equal(nf_system_springs_on(sys, n_on, on, k, rest), NF_OK);
    if (kind == NF_LATTICE_BCC && thickness == 1 && z_faces == NF_Z_PERIODIC)
        assert_true(twins >= 1); /* the case a node-pair spring got wrong */
    const int64_t n = sys->n_full;
    double *x = malloc(sizeof(double) * n), *g = malloc(sizeof(double) * n);
    for (int64_t c = 0; c < n; c++) /* stretched, sheared, jittered */
        x[c] = net->X[c] * (c % 3 == 1   ? 1.8
                            : c % 3 == 2 ? 1.05
                                         : 1.1) +
               0.05 * L0 * sin(3.0 * c + 1.0);
    double U = fd_check(sys, x, g, L0);
    assert_balanced(g, net->n_nodes, 3);
    double th = 0.7, *xr = malloc(sizeof(double) * n), Ur;
    for (int64_t i = 0; i < net->n_nodes; i++) {
        xr[3 * i] = cos(th) * x[3 * i] - sin(th) * x[3 * i + 1] + 3.0;
        xr[3 * i + 1] = sin(th) * x[3 * i] + cos(th) * x[3 * i + 1] - 2.0;
        xr[3 * i + 2] = x[3 * i + 2] + 0.5;
    }
    nf_system_eval(sys, xr, NF_EVAL_ENERGY, &Ur);
    assert_true(fabs(Ur - U) <= RIGID_TOL * fabs(U));
    free(xr), free(x), free(g);
    nf_system_destroy(&sys);
    nf_network_destroy(&net);
    nf_strand_destroy(&law);
}

static void test_derivatives_3d(void **st) {
    (void)st;
    const int y[3] = {0, 1, 0}, z[3] = {0, 0, 1}, p111[3] = {1, 1, 1}, f110[3] = {1, -1, 0};
    check_derivatives_3d(NF_LATTICE_BCC, NF_Z_PERIODIC, 2, y, z);
    check_derivatives_3d(NF_LATTICE_BCC, NF_Z_PERIODIC, 1, y, z);
    check_derivatives_3d(NF_LATTICE_SIMPLE_CUBIC, NF_Z_PERIODIC, 2, y, z);
    check_derivatives_3d(NF_LATTICE_DIAMOND, NF_Z_FREE, 2, y, z);
    /* tilted: a (1 1 1) crack plane, periodic along the [1 -1 0] front */
    check_derivatives_3d(NF_LATTICE_DIAMOND, NF_Z_PERIODIC, 1, p111, f110);
    check_derivatives_3d(NF_LATTICE_BCC, NF_Z_PERIODIC, 1, p111, f110);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_derivatives_stress_free),
        cmocka_unit_test(test_derivatives_prestressed),
        cmocka_unit_test(test_springs),
        cmocka_unit_test(test_pattern_fixed_under_rupture),
        cmocka_unit_test(test_grip),
        cmocka_unit_test(test_derivatives_3d),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
