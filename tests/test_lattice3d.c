/* test_lattice3d.c - the 3D lattices (lattice.h, lattice3d.c): cells, strand
 * lengths with periodic offsets, coordination, M by counting against the
 * closed form, free against periodic z faces, rotation about z, parameter
 * checks. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "netfrac/lattice.h"
#include "netfrac/network.h"
#include "netfrac/status.h"

#include "support.h"

#define SQRT3   1.7320508075688772935
#define TOL_POS 1e-9 /* positions are sums of a few lattice vectors */
/* A sample rotated about z counts M to a few percent (as in 2D: the count
 * over one plane depends on where it cuts the cells). */
#define TOL_M_ROTATED 0.05

static const nf_lattice_kind KINDS[3] = {NF_LATTICE_SIMPLE_CUBIC, NF_LATTICE_BCC,
                                         NF_LATTICE_DIAMOND};
static const int COORD[3] = {6, 8, 4};
static const int BASIS[3] = {1, 2, 8};

static nf_network *build(nf_lattice_kind kind, int64_t layers, double ratio,
                         int64_t thickness, int z_faces, double angle, double notch) {
    nf_lattice_params p = {kind,  1.0,       layers,  ratio,     angle,
                           notch, thickness, z_faces, {0, 0, 0}, {0, 0, 0}};
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&p, &net), NF_OK);
    assert_non_null(net);
    assert_int_equal(net->dim, 3);
    return net;
}

/* Every bond of a cell has length L0; every atom has the lattice's
 * coordination; M from the cell (sum |d_y| / V) equals the closed form. */
static void test_cells(void **st) {
    (void)st;
    for (int k = 0; k < 3; k++) {
        nf_lattice_cell c;
        nf_lattice_cell_get(KINDS[k], 1.0, 0.0, &c);
        assert_int_equal(c.dim, 3);
        assert_int_equal(c.n_basis, BASIS[k]);
        assert_int_equal(nf_lattice_dim(KINDS[k]), 3);
        int deg[8] = {0};
        double sum_dy = 0;
        for (int b = 0; b < c.n_bonds; b++) {
            assert_true(c.bond_to[b] >= 0);
            assert_near(hypot(hypot(c.d[b][0], c.d[b][1]), c.d[b][2]), 1.0, 1e-14);
            deg[c.bond_from[b]]++, deg[c.bond_to[b]]++;
            sum_dy += fabs(c.d[b][1]);
            /* d = basis_to + cell offset - basis_from */
            for (int p = 0; p < 3; p++)
                assert_near(c.basis[c.bond_to[b]][p] + c.bond_di[b] * c.a1[p] +
                                c.bond_dj[b] * c.a2[p] + c.bond_dk[b] * c.a3[p] -
                                c.basis[c.bond_from[b]][p],
                            c.d[b][p], 1e-14);
        }
        for (int a = 0; a < c.n_basis; a++)
            assert_int_equal(deg[a], COORD[k]);
        assert_near(sum_dy / c.area, nf_lattice_M(KINDS[k], 1.0, 0.0), 1e-13);
    }
    assert_near(nf_lattice_M(NF_LATTICE_SIMPLE_CUBIC, 2.0, 0), 0.25, 1e-15);
    assert_near(nf_lattice_M(NF_LATTICE_BCC, 1.0, 0), 3.0, 1e-15);
    assert_near(nf_lattice_M(NF_LATTICE_DIAMOND, 1.0, 0), 0.75, 1e-15);
    assert_int_equal(nf_lattice_n_loop(NF_LATTICE_DIAMOND), 6);
}

/* Every strand of net is L0 = 1 long with a z offset of 0 or +-t0 (and,
 * z_only, none along x or y); the strands of each node, counted (calloc'd,
 * size n_nodes: the caller frees). */
static int *unit_strands(const nf_network *net, int z_only) {
    int *deg = calloc((size_t)net->n_nodes, sizeof *deg);
    assert_non_null(deg);
    for (int64_t s = 0; s < net->n_strands; s++) {
        assert_near(nf_network_strand_length0(net, s), 1.0, TOL_POS);
        deg[net->ends[2 * s]]++, deg[net->ends[2 * s + 1]]++;
        if (net->offset) {
            double oz = net->offset[3 * s + 2];
            assert_true(oz == 0.0 || fabs(fabs(oz) - net->t0) < 1e-12);
            if (z_only)
                assert_true(net->offset[3 * s] == 0.0 && net->offset[3 * s + 1] == 0.0);
        }
    }
    return deg;
}

/* Strand lengths (offsets included) are L0 in every sample; in a periodic
 * un-notched sample every node off the grips and sides has the full
 * coordination, and the offsets are exactly +-t0 along z. */
static void test_lengths_coordination(void **st) {
    (void)st;
    for (int k = 0; k < 3; k++)
        for (int zf = 0; zf < 2; zf++) {
            nf_network *net = build(KINDS[k], 8, 2.0, 3, zf, 0.0, 0.0);
            int *deg = unit_strands(net, 1);
            assert_true(zf == NF_Z_PERIODIC ? net->offset != NULL : net->offset == NULL);
            for (int64_t v = 0; v < net->n_nodes; v++) {
                double z = net->X[3 * v + 2];
                assert_true(z > -TOL_POS && z < net->t0 + TOL_POS);
                int face = zf == NF_Z_FREE && (z < TOL_POS || z > net->t0 - TOL_POS);
                if (!net->role[v] && !face) assert_int_equal(deg[v], COORD[k]);
                if (zf == NF_Z_PERIODIC) assert_true(z < net->t0 - TOL_POS);
            }
            free(deg);
            nf_network_destroy(&net);
        }
}

/* M by counting: bcc and diamond count the closed form exactly (every node
 * row along x holds w0/a nodes per period); simple cubic has one column of
 * nodes more than cells: M (1 + a/w0). Free faces add a layer of nodes. */
static void test_M_counted(void **st) {
    (void)st;
    for (int k = 0; k < 3; k++) {
        nf_network *net = build(KINDS[k], 12, 2.0, 2, NF_Z_PERIODIC, 0.0, 0.5);
        double a = nf_lattice_cube_edge(KINDS[k], 1.0),
               M = nf_lattice_M(KINDS[k], 1.0, 0);
        double want = KINDS[k] == NF_LATTICE_SIMPLE_CUBIC ? M * (1 + a / net->w0) : M;
        assert_near(nf_lattice_M_counted(net), want, 1e-12 * M);
        assert_near(net->t0, 2 * a, 1e-12);
        /* the notch: half the crossing strands, through the whole thickness */
        int64_t crossing = 0;
        for (int64_t s = 0; s < net->n_strands; s++)
            crossing += net->crossing[s];
        assert_true(net->n_notched > 0);
        assert_near((double)net->n_notched / (double)crossing, 0.5, 0.1);
        nf_network_destroy(&net);
    }
}

/* Rotated about z: strands keep length L0 and the counted M approaches
 * sum |d_y| / V at that angle. */
static void test_rotated(void **st) {
    (void)st;
    for (int k = 0; k < 3; k++) {
        nf_network *net = build(KINDS[k], 40, 2.0, 1, NF_Z_PERIODIC, 30.0, 0.0);
        for (int64_t s = 0; s < net->n_strands; s++)
            assert_near(nf_network_strand_length0(net, s), 1.0, TOL_POS);
        double M = nf_lattice_M(KINDS[k], 1.0, 30.0);
        assert_near(nf_lattice_M_counted(net) / M, 1.0, TOL_M_ROTATED);
        nf_network_destroy(&net);
    }
    /* 90 degrees: the same lattice as 0 (cubic symmetry) */
    assert_near(nf_lattice_M(NF_LATTICE_BCC, 1.0, 90.0), 3.0, 1e-12);
}

/* A tilted sample: crack plane (h k l), front [u v w]. */
static nf_network *build_tilted(nf_lattice_kind kind, int64_t layers, int64_t thickness,
                                int z_faces, const int plane[3], const int front[3],
                                double notch) {
    nf_lattice_params p = {kind,
                           1.0,
                           layers,
                           2.0,
                           0.0,
                           notch,
                           thickness,
                           z_faces,
                           {plane[0], plane[1], plane[2]},
                           {front[0], front[1], front[2]}};
    nf_network *net = NULL;
    if (nf_lattice_build(&p, &net) != NF_OK) fail_msg("%s", nf_error_message());
    return net;
}

static const int TILT_PLANE[3][3] = {{1, 1, 0}, {1, 1, 1}, {1, 1, 0}};
static const int TILT_FRONT[3][3] = {{0, 0, 1}, {1, -1, 0}, {1, -1, 1}};

/* Tilted lattices, periodic along the front: every strand has length L0 with
 * its offset, offsets are whole periods t0 = thickness a |[u v w]| along z,
 * every node is in [0, t0), nodes over L0 from the x-y faces have the full
 * coordination (the
 * wrap closes every bond), and the counted M is the closed form of
 * nf_lattice_M_of but for the strands at the sides: M (w0 - delta) with
 * |delta| <= 2a at 24 and 48 layers (measured 0.27 - 1.33 L0). */
static void test_tilted(void **st) {
    (void)st;
    for (int k = 0; k < 3; k++)
        for (int o = 0; o < 3; o++) {
            const int *pl = TILT_PLANE[o], *fr = TILT_FRONT[o];
            /* two periods: one would make simple cubic's bond along [0 0 1] a
             * bond to the node's own image (no strand) */
            nf_network *net = build_tilted(KINDS[k], 24, 2, NF_Z_PERIODIC, pl, fr, 0.0);
            const double a = nf_lattice_cube_edge(KINDS[k], 1.0);
            const double period =
                a * sqrt((double)(fr[0] * fr[0] + fr[1] * fr[1] + fr[2] * fr[2]));
            assert_near(net->t0, 2 * period, 1e-12);
            int *deg = unit_strands(net, 0);
            for (int64_t v = 0; v < net->n_nodes; v++) {
                double z = net->X[3 * v + 2];
                assert_true(z > -TOL_POS && z < net->t0 - TOL_POS);
                double x = net->X[3 * v], y = net->X[3 * v + 1]; /* L0 = 1 */
                if (x > 1 && x < net->w0 - 1 && y > 1 && y < net->h0 - 1)
                    assert_int_equal(deg[v], COORD[k]);
            }
            nf_lattice_params p = {KINDS[k],
                                   1.0,
                                   24,
                                   2.0,
                                   0.0,
                                   0.0,
                                   2,
                                   NF_Z_PERIODIC,
                                   {pl[0], pl[1], pl[2]},
                                   {fr[0], fr[1], fr[2]}};
            double M = nf_lattice_M_of(&p);
            double r24 = nf_lattice_M_counted(net) / M;
            nf_network *big = build_tilted(KINDS[k], 48, 2, NF_Z_PERIODIC, pl, fr, 0.0);
            double r48 = nf_lattice_M_counted(big) / M;
            /* the missing strands are those at the sides: at most two cube
             * cells' worth of width, at either size */
            assert_true(fabs(1 - r24) * net->w0 <= 2 * a);
            assert_true(fabs(1 - r48) * big->w0 <= 2 * a);
            nf_network_destroy(&big);
            free(deg);
            nf_network_destroy(&net);
        }
}

/* M of a tilt in closed form, the count across the widest gap: (1 1 0)
 * planes of simple cubic sqrt2/a^2 and of bcc 2 sqrt2/a^2 (one gap, equal
 * to the average sum |d_y| / V); (1 1 1) planes of diamond 4/(sqrt3 a^2):
 * per atom of a (1 1 1) layer (4/(sqrt3 a^2) per area) one bond crosses the
 * wide gap (L0 thick), three the narrow one (L0/3), so the average would be
 * (1 * 3/4 + 3 * 1/4) 4/(sqrt3 a^2) = 2 sqrt3/a^2. */
static void test_tilted_M(void **st) {
    (void)st;
    const int z[3] = {0, 0, 1}, f111[3] = {1, -1, 0};
    nf_lattice_params p = {
        NF_LATTICE_SIMPLE_CUBIC, 1.0, 8, 2.0, 0.0, 0.5, 1, 0, {1, 1, 0},
        {z[0], z[1], z[2]}};
    assert_near(nf_lattice_M_of(&p), sqrt(2.0), 1e-12);
    p.kind = NF_LATTICE_BCC;
    double a = 2 / SQRT3;
    assert_near(nf_lattice_M_of(&p), 2 * sqrt(2.0) / (a * a), 1e-12);
    p.kind = NF_LATTICE_DIAMOND;
    p.plane[2] = 1;
    for (int q = 0; q < 3; q++)
        p.front[q] = f111[q];
    a = 4 / SQRT3;
    assert_near(nf_lattice_M_of(&p), 4 / (SQRT3 * a * a), 1e-12);
    nf_lattice_cell cell;
    assert_int_equal(nf_lattice_cell_of(&p, &cell), NF_OK);
    double avg = 0;
    for (int b = 0; b < cell.n_bonds; b++)
        avg += fabs(cell.d[b][1]) / cell.area;
    assert_near(avg, 2 * SQRT3 / (a * a), 1e-12);
    /* the default orientation written out, and a multiple of it */
    p.kind = NF_LATTICE_BCC;
    int y2[3] = {0, 2, 0}, z3[3] = {0, 0, 3};
    for (int q = 0; q < 3; q++)
        p.plane[q] = y2[q], p.front[q] = z3[q];
    assert_true(nf_lattice_about_z(&p));
    assert_near(nf_lattice_M_of(&p), 3.0, 1e-15);
}

/* The nodes of a sample as (x, y, z, role) rows in lexicographic order of
 * x, y, z rounded to 1e-6 L0 (malloc'd). */
static int cmp_row(const void *p, const void *q) {
    const double *a = p, *b = q;
    for (int k = 0; k < 3; k++) {
        double ra = round(a[k] * 1e6), rb = round(b[k] * 1e6);
        if (ra != rb) return ra < rb ? -1 : 1;
    }
    return 0;
}

static double *sorted_nodes(const nf_network *net) {
    double *r = malloc(4 * (size_t)net->n_nodes * sizeof *r);
    for (int64_t v = 0; v < net->n_nodes; v++) {
        for (int k = 0; k < 3; k++)
            r[4 * v + k] = net->X[3 * v + k];
        r[4 * v + 3] = net->role[v];
    }
    qsort(r, (size_t)net->n_nodes, 4 * sizeof *r, cmp_row);
    return r;
}

/* Cubic symmetry: (1 1 0)[0 0 1] and (0 1 1)[1 0 0] are the same sample
 * (a cyclic permutation of the cubic axes maps the one onto the other), so
 * the builder, whatever axis it sweeps, gives the same node set (positions
 * and roles). */
static void test_tilted_symmetry(void **st) {
    (void)st;
    const int p1[3] = {1, 1, 0}, f1[3] = {0, 0, 1}, p2[3] = {0, 1, 1}, f2[3] = {1, 0, 0};
    for (int k = 0; k < 3; k++) {
        /* a notch tip off any lattice position, so round-off does not decide */
        nf_network *a = build_tilted(KINDS[k], 12, 2, NF_Z_FREE, p1, f1, 0.4567);
        nf_network *b = build_tilted(KINDS[k], 12, 2, NF_Z_FREE, p2, f2, 0.4567);
        assert_int_equal(a->n_nodes, b->n_nodes);
        assert_int_equal(a->n_strands, b->n_strands);
        assert_int_equal(a->n_notched, b->n_notched);
        double *pa = sorted_nodes(a), *pb = sorted_nodes(b);
        for (int64_t v = 0; v < 4 * a->n_nodes; v++)
            assert_near(pa[v], pb[v], 1e-9);
        free(pa), free(pb);
        assert_near(a->y_crack, b->y_crack, 1e-9);
        nf_network_destroy(&a);
        nf_network_destroy(&b);
    }
}

static void expect_error(nf_lattice_params p, const char *key) {
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&p, &net), NF_EINVAL);
    assert_null(net);
    if (!strstr(nf_error_message(), key))
        fail_msg("message '%s' lacks %s", nf_error_message(), key);
}

static void test_bad_parameters(void **st) {
    (void)st;
    nf_lattice_params good = {NF_LATTICE_BCC, 1.0,       8,        2.0, 0.0, 0.5, 2,
                              NF_Z_PERIODIC,  {0, 0, 0}, {0, 0, 0}};
    nf_lattice_params p = good;
    p.thickness = 0;
    expect_error(p, "network.thickness");
    p = good, p.z_faces = 7;
    expect_error(p, "network.z_faces");
    p = good, p.width_ratio = 0.1;
    expect_error(p, "network.width_ratio");
    p = good, p.layers = 100000, p.thickness = 100000;
    expect_error(p, "nodes");
    p = good, p.plane[0] = 1, p.plane[1] = 1, p.plane[2] = 1; /* [0 0 1] not in it */
    expect_error(p, "network.crack_front = '0 0 1'");
    p = good, p.kind = NF_LATTICE_SQUARE, p.plane[0] = 1, p.plane[1] = 1;
    expect_error(p, "2D lattice");
    p = good, p.plane[0] = 1, p.plane[1] = 1, p.angle = 10; /* a tilt turned */
    expect_error(p, "network.angle = 10");
    p = good, p.plane[0] = 1, p.plane[1] = 1, p.front[0] = 2000, p.front[1] = -2000;
    expect_error(p, "[-1000, 1000]");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cells),
        cmocka_unit_test(test_lengths_coordination),
        cmocka_unit_test(test_M_counted),
        cmocka_unit_test(test_rotated),
        cmocka_unit_test(test_tilted),
        cmocka_unit_test(test_tilted_M),
        cmocka_unit_test(test_tilted_symmetry),
        cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
