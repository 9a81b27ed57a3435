/* test_lattice.c - the network container and the lattice generator
 * (network.h, lattice.h): hand counts, coordination, lengths, M, roles, crack
 * plane, notch, pruning, rotations, parameter checks. */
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

#define SQRT3 1.7320508075688772935
/* Positions are sums of a few lattice vectors: round-off is ~1e-13 L0. */
#define TOL_POS 1e-9
/* A rotated wide sample counts M to a few percent: the count over one plane
 * depends on where the plane cuts the cell (quasi-periodicity; near-rational
 * directions keep it from averaging out). Triangular and square stay within
 * 1% at 17 and 33 deg; the honeycomb's three families move between -4% and +6%
 * of the mean as the plane moves through a cell at 17 deg. */
#define TOL_M_ROTATED     0.02
#define TOL_M_ROTATED_HEX 0.05

static const nf_lattice_kind KINDS[3] = {NF_LATTICE_TRIANGULAR, NF_LATTICE_SQUARE,
                                         NF_LATTICE_HEXAGONAL};
static const int COORD[3] = {6, 4, 3};

static nf_lattice_params params(nf_lattice_kind kind, int64_t layers, double ratio,
                                double angle, double notch) {
    nf_lattice_params p = {kind,  1.0, layers,        ratio,     angle,
                           notch, 2,   NF_Z_PERIODIC, {0, 0, 0}, {0, 0, 0}};
    return p;
}

static nf_network *build(nf_lattice_kind kind, int64_t layers, double ratio, double angle,
                         double notch) {
    nf_lattice_params p = params(kind, layers, ratio, angle, notch);
    nf_network *net = NULL;
    int rc = nf_lattice_build(&p, &net);
    if (rc != NF_OK) fail_msg("build failed: %s", nf_error_message());
    assert_non_null(net);
    return net;
}

/* Intact-strand degree of every node (caller frees). */
static int64_t *degrees(const nf_network *net) {
    int64_t *deg = calloc((size_t)net->n_nodes + 1, sizeof *deg);
    assert_non_null(deg);
    for (int64_t s = 0; s < net->n_strands; s++)
        if (!net->broken[s]) {
            deg[net->ends[2 * s]]++;
            deg[net->ends[2 * s + 1]]++;
        }
    return deg;
}

static int64_t count_role(const nf_network *net, int role) {
    int64_t n = 0;
    for (int64_t v = 0; v < net->n_nodes; v++)
        n += (net->role[v] & role) != 0;
    return n;
}

static int64_t count_crossing(const nf_network *net) {
    int64_t n = 0;
    for (int64_t s = 0; s < net->n_strands; s++)
        n += net->crossing[s];
    return n;
}

/* A small sample as counted by hand: nodes, strands, the nodes of each
 * grip and side, the crack plane and the strands crossing it. */
static void expect_sample(const nf_network *net, int64_t nodes, int64_t strands,
                          int64_t bottom, int64_t top, int64_t left, int64_t right,
                          double y_crack, int64_t crossing) {
    assert_int_equal(net->n_nodes, nodes);
    assert_int_equal(net->n_strands, strands);
    assert_int_equal(count_role(net, NF_NODE_BOTTOM), bottom);
    assert_int_equal(count_role(net, NF_NODE_TOP), top);
    assert_int_equal(count_role(net, NF_NODE_LEFT), left);
    assert_int_equal(count_role(net, NF_NODE_RIGHT), right);
    assert_near(net->y_crack, y_crack, 1e-15);
    assert_int_equal(count_crossing(net), crossing);
}

/* --- network container --------------------------------------------------- */

static void test_network_create_copy_destroy(void **state) {
    (void)state;
    nf_network *a = NULL, *b = NULL;
    assert_int_equal(nf_network_create(2, 3, 2, &a), NF_OK);
    assert_int_equal(a->n_nodes, 3);
    assert_int_equal(a->n_strands, 2);
    for (int k = 0; k < 6; k++)
        assert_true(a->X[k] == 0.0);
    a->X[2] = 3.0, a->X[3] = 4.0; /* node 1 at (3, 4) */
    a->ends[0] = 0, a->ends[1] = 1, a->ends[2] = 1, a->ends[3] = 2;
    a->role[0] = NF_NODE_BOTTOM;
    a->broken[1] = 1;
    a->L0 = 5, a->h0 = 7, a->w0 = 14, a->y_crack = 3.5, a->n_notched = 1;
    assert_near(nf_network_strand_length0(a, 0), 5.0, 1e-15);
    assert_int_equal(nf_network_copy(a, &b), NF_OK);
    assert_ptr_not_equal(a->X, b->X);
    assert_memory_equal(a->X, b->X, 6 * sizeof(double));
    assert_memory_equal(a->ends, b->ends, 4 * sizeof(int64_t));
    assert_int_equal(b->role[0], NF_NODE_BOTTOM);
    assert_int_equal(b->broken[1], 1);
    assert_true(b->y_crack == 3.5 && b->n_notched == 1 && b->w0 == 14);
    nf_network_destroy(&a);
    assert_null(a);
    nf_network_destroy(&a); /* already NULL: no-op */
    nf_network_destroy(NULL);
    nf_network_destroy(&b);
    assert_int_equal(nf_network_create(2, 0, 0, &a), NF_OK); /* empty is fine */
    nf_network_destroy(&a);
    assert_int_equal(nf_network_create(2, -1, 0, &a), NF_EINVAL);
    assert_null(a);
}

/* --- small samples against hand counts ----------------------------------- */

/* Triangular, 3 layers, w0 = 4.25: rows y = 0, s, 2s, 3s with 5, 4, 5, 4
 * nodes (x = 0..4 and 0.5..3.5); 14 in-row strands + 3 x 8 between rows. */
static void test_triangular_small(void **state) {
    (void)state;
    const double s = 0.5 * SQRT3;
    nf_network *net = build(NF_LATTICE_TRIANGULAR, 3, 4.25 / (3 * s), 0, 0);
    assert_int_equal(net->n_nodes, 18);
    assert_int_equal(net->n_strands, 38);
    assert_int_equal(count_role(net, NF_NODE_BOTTOM), 5);
    assert_int_equal(count_role(net, NF_NODE_TOP), 4);
    assert_int_equal(count_role(net, NF_NODE_LEFT), 4);
    assert_int_equal(count_role(net, NF_NODE_RIGHT), 4);
    assert_near(net->h0, 3 * s, 1e-15);
    assert_near(net->w0, 4.25, 1e-12);
    assert_near(net->y_crack, 1.5 * s, 1e-15); /* odd layers: h0/2 */
    assert_int_equal(count_crossing(net), 8);
    assert_int_equal(net->n_notched, 0);
    nf_network_destroy(&net);
    /* notch 1/2: crossing points x = 0.25, 0.75, ..., 3.75 left of 2.125 */
    net = build(NF_LATTICE_TRIANGULAR, 3, 4.25 / (3 * s), 0, 0.5);
    assert_int_equal(net->n_nodes, 18);
    assert_int_equal(net->n_strands, 38);
    assert_int_equal(net->n_notched, 4);
    nf_network_destroy(&net);
}

/* Square, 3 layers, w0 = 4.5: 4 rows of 5 nodes; 16 + 15 strands. */
static void test_square_small(void **state) {
    (void)state;
    nf_network *net = build(NF_LATTICE_SQUARE, 3, 1.5, 0, 0);
    expect_sample(net, 20, 31, 5, 5, 4, 4, 1.5, 5);
    nf_network_destroy(&net);
    net = build(NF_LATTICE_SQUARE, 3, 1.5, 0, 0.5); /* x = 0, 1, 2 < 2.25 */
    assert_int_equal(net->n_notched, 3);
    nf_network_destroy(&net);
}

/* Hexagonal, 2 layers (h0 = 3), w0 = 4.5: node rows y = 0 (B: x = 0, r3, 2 r3),
 * 0.5 and 1.5 (x = r3/2 + {0, r3, 2 r3}), 2 and 3 (x = 0, r3, 2 r3): 15 nodes;
 * 6 vertical + 5 + 5 slanted strands; the plane y = 1 cuts 3 vertical ones. */
static void test_hexagonal_small(void **state) {
    (void)state;
    nf_network *net = build(NF_LATTICE_HEXAGONAL, 2, 1.5, 0, 0);
    expect_sample(net, 15, 16, 3, 3, 5, 5, 1.0, 3);
    for (int64_t s = 0; s < net->n_strands; s++)
        if (net->crossing[s]) { /* only vertical strands cross */
            const double *a = &net->X[2 * net->ends[2 * s]];
            const double *b = &net->X[2 * net->ends[2 * s + 1]];
            assert_near(a[0], b[0], TOL_POS);
        }
    nf_network_destroy(&net);
    net = build(NF_LATTICE_HEXAGONAL, 2, 1.5, 0, 0.5); /* x = r3/2 < 2.25 */
    assert_int_equal(net->n_notched, 1);
    assert_int_equal(net->n_nodes, 15);
    nf_network_destroy(&net);
}

/* Crack plane at angle 0 for both parities of layers (lattice.c header). */
static void test_crack_plane_angle0(void **state) {
    (void)state;
    const double s = 0.5 * SQRT3;
    struct {
        nf_lattice_kind kind;
        int64_t layers;
        double y;
    } c[] = {{NF_LATTICE_TRIANGULAR, 3, 1.5 * s}, {NF_LATTICE_TRIANGULAR, 4, 2.5 * s},
             {NF_LATTICE_SQUARE, 5, 2.5},         {NF_LATTICE_SQUARE, 6, 3.5},
             {NF_LATTICE_HEXAGONAL, 3, 2.5},      {NF_LATTICE_HEXAGONAL, 4, 2.5},
             {NF_LATTICE_HEXAGONAL, 41, 31.0},    {NF_LATTICE_HEXAGONAL, 40, 29.5}};
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        nf_network *net = build(c[k].kind, c[k].layers, 2, 0, 0);
        assert_near(net->y_crack, c[k].y, 1e-12);
        /* midway between node levels: nearest node half a gap away */
        double dmin = INFINITY;
        for (int64_t v = 0; v < net->n_nodes; v++) {
            double d = fabs(net->X[2 * v + 1] - net->y_crack);
            if (d < dmin) dmin = d;
        }
        double want = c[k].kind == NF_LATTICE_TRIANGULAR ? 0.5 * s : 0.5;
        assert_near(dmin, want, 1e-12);
        nf_network_destroy(&net);
    }
}

/* --- structure of larger samples ----------------------------------------- */

static void test_bulk_coordination_and_lengths(void **state) {
    (void)state;
    const double angles[] = {0, 17, 33, 60};
    for (int k = 0; k < 3; k++)
        for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
            nf_network *net = build(KINDS[k], 12, 2, angles[a], 0);
            int64_t *deg = degrees(net);
            int64_t bulk = 0;
            for (int64_t v = 0; v < net->n_nodes; v++) {
                double x = net->X[2 * v], y = net->X[2 * v + 1];
                if (x > 2.5 && x < net->w0 - 2.5 && y > 2.5 && y < net->h0 - 2.5) {
                    assert_int_equal(deg[v], COORD[k]);
                    bulk++;
                }
            }
            assert_true(bulk > 50);
            for (int64_t s = 0; s < net->n_strands; s++)
                assert_near(nf_network_strand_length0(net, s), 1.0, TOL_POS);
            for (int64_t v = 0; v < net->n_nodes; v++) { /* inside the rectangle */
                assert_true(net->X[2 * v] >= -TOL_POS &&
                            net->X[2 * v] <= net->w0 + TOL_POS);
                assert_true(net->X[2 * v + 1] >= -TOL_POS &&
                            net->X[2 * v + 1] <= net->h0 + TOL_POS);
            }
            free(deg);
            nf_network_destroy(&net);
        }
}

/* At angle 0: BOTTOM = the row y = 0, TOP = the row y = h0, and exactly one
 * LEFT (the first) and one RIGHT (the last) node per row. */
static void test_roles_angle0(void **state) {
    (void)state;
    for (int k = 0; k < 3; k++) {
        nf_network *net = build(KINDS[k], 9, 2, 0, 0);
        int64_t n_bottom_row = 0, n_top_row = 0;
        for (int64_t v = 0; v < net->n_nodes; v++) {
            double y = net->X[2 * v + 1];
            int at_bottom = fabs(y) < TOL_POS, at_top = fabs(y - net->h0) < TOL_POS;
            n_bottom_row += at_bottom;
            n_top_row += at_top;
            assert_int_equal((net->role[v] & NF_NODE_BOTTOM) != 0, at_bottom);
            assert_int_equal((net->role[v] & NF_NODE_TOP) != 0, at_top);
        }
        assert_int_equal(count_role(net, NF_NODE_BOTTOM), n_bottom_row);
        assert_int_equal(count_role(net, NF_NODE_TOP), n_top_row);
        assert_true(n_bottom_row > 5 && n_top_row > 5);
        /* rows: nodes are generated row by row in increasing y */
        int64_t v0 = 0, n_rows = 0;
        while (v0 < net->n_nodes) {
            double y = net->X[2 * v0 + 1];
            int64_t v1 = v0, n_left = 0, n_right = 0;
            double xmin = INFINITY, xmax = -INFINITY;
            while (v1 < net->n_nodes && fabs(net->X[2 * v1 + 1] - y) < TOL_POS)
                v1++;
            for (int64_t v = v0; v < v1; v++) {
                double x = net->X[2 * v];
                if (x < xmin) xmin = x;
                if (x > xmax) xmax = x;
            }
            for (int64_t v = v0; v < v1; v++) {
                double x = net->X[2 * v];
                if (net->role[v] & NF_NODE_LEFT) n_left++, assert_true(x == xmin);
                if (net->role[v] & NF_NODE_RIGHT) n_right++, assert_true(x == xmax);
            }
            assert_int_equal(n_left, 1);
            assert_int_equal(n_right, 1);
            n_rows++;
            v0 = v1;
        }
        int64_t want_rows = KINDS[k] == NF_LATTICE_HEXAGONAL ? 2 * 9 + 1 : 9 + 1;
        assert_int_equal(n_rows, want_rows);
        assert_int_equal(count_role(net, NF_NODE_LEFT), want_rows);
        assert_int_equal(count_role(net, NF_NODE_RIGHT), want_rows);
        nf_network_destroy(&net);
    }
}

/* The paper's densities: the count over the crack plane is the closed form up
 * to the edge cells at angle 0; rotated wide samples agree to a few percent. */
static void test_M_counted(void **state) {
    (void)state;
    for (int k = 0; k < 3; k++) {
        nf_network *net = build(KINDS[k], 40, 2, 0, 0);
        double M = nf_lattice_M(KINDS[k], 1.0, 0);
        double Mc = nf_lattice_M_counted(net);
        assert_true(fabs(Mc - M) * net->w0 <= 2.0); /* at most 2 strands short */
        nf_network_destroy(&net);
    }
    assert_near(nf_lattice_M(NF_LATTICE_TRIANGULAR, 2.0, 0), 1.0, 1e-15);
    assert_near(nf_lattice_M(NF_LATTICE_SQUARE, 2.0, 0), 0.5, 1e-15);
    assert_near(nf_lattice_M(NF_LATTICE_HEXAGONAL, 1.0, 0), 1 / SQRT3, 1e-15);
    const double angles[] = {17, 33};
    for (int k = 0; k < 3; k++)
        for (int a = 0; a < 2; a++) {
            nf_network *net = build(KINDS[k], 40, 4, angles[a], 0);
            double M = nf_lattice_M(KINDS[k], 1.0, angles[a]);
            double Mc = nf_lattice_M_counted(net);
            double tol =
                KINDS[k] == NF_LATTICE_HEXAGONAL ? TOL_M_ROTATED_HEX : TOL_M_ROTATED;
            if (fabs(Mc / M - 1) > tol)
                fail_msg("%s at %g deg: M counted %g, closed form %g",
                         nf_lattice_name(KINDS[k]), angles[a], Mc, M);
            nf_network_destroy(&net);
        }
}

/* Rotations that map a lattice onto itself keep M. */
static void test_rotation_symmetry(void **state) {
    (void)state;
    const double M0 = nf_lattice_M(NF_LATTICE_TRIANGULAR, 1.0, 0);
    assert_near(nf_lattice_M(NF_LATTICE_TRIANGULAR, 1.0, 60), M0, 1e-12);
    assert_near(nf_lattice_M(NF_LATTICE_TRIANGULAR, 1.0, -120), M0, 1e-12);
    assert_near(nf_lattice_M(NF_LATTICE_SQUARE, 1.0, 90), 1.0, 1e-12);
    /* 30 deg: a bond family perpendicular to the plane, (1/2 + 1 + 1/2)/A */
    assert_near(nf_lattice_M(NF_LATTICE_TRIANGULAR, 1.0, 30), 4 / SQRT3, 1e-12);
    /* hexagonal away from 0: the plane-averaged 2 / (3 sqrt3 / 2) */
    assert_near(nf_lattice_M(NF_LATTICE_HEXAGONAL, 1.0, 60), 4 / (3 * SQRT3), 1e-12);
    nf_network *net = build(NF_LATTICE_TRIANGULAR, 40, 2, 60, 0);
    double Mc = nf_lattice_M_counted(net);
    assert_true(fabs(Mc / M0 - 1) < TOL_M_ROTATED);
    /* the rotated lattice has the node density of the original, one node
     * per cell area sqrt3/2 (less a few dangling edge nodes) */
    double n_area = net->w0 * net->h0 / (0.5 * SQRT3);
    assert_true(fabs(net->n_nodes / n_area - 1) < 0.01);
    nf_network_destroy(&net);
    /* angle 360 is angle 0 */
    nf_network *a = build(NF_LATTICE_HEXAGONAL, 6, 2, 0, 0.5);
    nf_network *b = build(NF_LATTICE_HEXAGONAL, 6, 2, 360, 0.5);
    assert_int_equal(a->n_nodes, b->n_nodes);
    assert_int_equal(a->n_strands, b->n_strands);
    assert_memory_equal(a->X, b->X, 2 * (size_t)a->n_nodes * sizeof(double));
    assert_true(a->y_crack == b->y_crack);
    nf_network_destroy(&a);
    nf_network_destroy(&b);
}

/* No node on the crack plane; crossing flags are exactly the sign changes. */
static void test_crack_plane_and_crossing(void **state) {
    (void)state;
    const double angles[] = {0, 17, 30, 33, 45, 60, 90};
    for (int k = 0; k < 3; k++)
        for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
            nf_network *net = build(KINDS[k], 10, 2, angles[a], 0);
            for (int64_t v = 0; v < net->n_nodes; v++)
                assert_true(fabs(net->X[2 * v + 1] - net->y_crack) > 1e-7);
            for (int64_t s = 0; s < net->n_strands; s++) {
                double ya = net->X[2 * net->ends[2 * s] + 1];
                double yb = net->X[2 * net->ends[2 * s + 1] + 1];
                int cross = (ya < net->y_crack) != (yb < net->y_crack);
                assert_int_equal(net->crossing[s], cross);
            }
            if (angles[a] != 0) /* h0/2, or moved off a node by less than s/2 */
                assert_true(fabs(net->y_crack - 0.5 * net->h0) <=
                            0.5 * nf_lattice_layer_spacing(KINDS[k], 1.0) + TOL_POS);
            nf_network_destroy(&net);
        }
}

/* The notch breaks exactly the crossing strands whose crossing point is left
 * of notch * w0, and nothing else. */
static void test_notch(void **state) {
    (void)state;
    const double angles[] = {0, 17};
    for (int k = 0; k < 3; k++)
        for (int a = 0; a < 2; a++) {
            nf_network *u = build(KINDS[k], 10, 2, angles[a], 0);
            nf_network *n = build(KINDS[k], 10, 2, angles[a], 0.5);
            int64_t want = 0;
            for (int64_t s = 0; s < n->n_strands; s++) {
                const double *pa = &n->X[2 * n->ends[2 * s]];
                const double *pb = &n->X[2 * n->ends[2 * s + 1]];
                int left = 0;
                if (n->crossing[s]) {
                    double x =
                        pa[0] + (n->y_crack - pa[1]) / (pb[1] - pa[1]) * (pb[0] - pa[0]);
                    left = x < 0.5 * n->w0;
                }
                assert_int_equal(n->broken[s], left);
                want += left;
            }
            assert_int_equal(n->n_notched, want);
            assert_true(want > 0);
            if (angles[a] == 0) { /* nothing pruned by the notch at angle 0 */
                assert_int_equal(n->n_nodes, u->n_nodes);
                assert_int_equal(n->n_strands, u->n_strands);
                assert_int_equal(count_crossing(n), count_crossing(u));
                assert_int_equal(nf_lattice_M_counted(n) == nf_lattice_M_counted(u), 1);
            }
            assert_int_equal(u->n_notched, 0);
            nf_network_destroy(&u);
            nf_network_destroy(&n);
        }
}

/* After pruning: no free node has fewer than 2 intact strands, every node has
 * one, and every node is connected to a grip. */
static void test_pruning(void **state) {
    (void)state;
    const double angles[] = {0, 7, 17, 33, 45, 71};
    const double notches[] = {0, 0.5};
    for (int k = 0; k < 3; k++)
        for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++)
            for (int c = 0; c < 2; c++) {
                nf_network *net = build(KINDS[k], 8, 2, angles[a], notches[c]);
                int64_t *deg = degrees(net);
                for (int64_t v = 0; v < net->n_nodes; v++) {
                    assert_true(deg[v] >= 1);
                    if (net->role[v] == 0) assert_true(deg[v] >= 2);
                }
                /* flood from the grips over intact strands (Bellman-Ford style) */
                uint8_t *seen = calloc((size_t)net->n_nodes + 1, 1);
                for (int64_t v = 0; v < net->n_nodes; v++)
                    seen[v] = (net->role[v] & (NF_NODE_BOTTOM | NF_NODE_TOP)) != 0;
                for (int changed = 1; changed;) {
                    changed = 0;
                    for (int64_t s = 0; s < net->n_strands; s++) {
                        if (net->broken[s]) continue;
                        int64_t i = net->ends[2 * s], j = net->ends[2 * s + 1];
                        if (seen[i] != seen[j]) seen[i] = seen[j] = 1, changed = 1;
                    }
                }
                for (int64_t v = 0; v < net->n_nodes; v++)
                    assert_true(seen[v]);
                for (int64_t s = 0; s < net->n_strands; s++) {
                    assert_true(net->ends[2 * s] >= 0 && net->ends[2 * s] < net->n_nodes);
                    assert_true(net->ends[2 * s + 1] >= 0 &&
                                net->ends[2 * s + 1] < net->n_nodes);
                    assert_true(net->ends[2 * s] != net->ends[2 * s + 1]);
                    assert_int_equal(net->level[s], 0);
                }
                assert_true(count_role(net, NF_NODE_BOTTOM) > 0);
                assert_true(count_role(net, NF_NODE_TOP) > 0);
                assert_true(count_role(net, NF_NODE_LEFT) > 0);
                assert_true(count_role(net, NF_NODE_RIGHT) > 0);
                free(seen);
                free(deg);
                nf_network_destroy(&net);
            }
}

/* --- names, spacings, parameter checks ---------------------------------- */

static void test_names(void **state) {
    (void)state;
    assert_string_equal(nf_lattice_name(NF_LATTICE_TRIANGULAR), "triangular");
    assert_string_equal(nf_lattice_name(NF_LATTICE_SQUARE), "square");
    assert_string_equal(nf_lattice_name(NF_LATTICE_HEXAGONAL), "hexagonal");
    assert_int_equal(nf_lattice_n_loop(NF_LATTICE_TRIANGULAR), 3);
    assert_int_equal(nf_lattice_n_loop(NF_LATTICE_SQUARE), 4);
    assert_int_equal(nf_lattice_n_loop(NF_LATTICE_HEXAGONAL), 6);
    assert_near(nf_lattice_layer_spacing(NF_LATTICE_TRIANGULAR, 2), SQRT3, 1e-15);
    assert_near(nf_lattice_layer_spacing(NF_LATTICE_SQUARE, 2), 2, 1e-15);
    assert_near(nf_lattice_layer_spacing(NF_LATTICE_HEXAGONAL, 2), 3, 1e-15);
}

static void expect_einval(nf_lattice_params p, const char *key) {
    nf_network *net = (nf_network *)&p; /* must be reset to NULL */
    nf_error_clear();
    assert_int_equal(nf_lattice_build(&p, &net), NF_EINVAL);
    assert_null(net);
    if (!strstr(nf_error_message(), key))
        fail_msg("message \"%s\" does not name %s", nf_error_message(), key);
}

static void test_bad_params(void **state) {
    (void)state;
    nf_lattice_params p = params(NF_LATTICE_TRIANGULAR, 10, 2, 0, 0.5);
    nf_lattice_params q;
    q = p, q.kind = (nf_lattice_kind)7, expect_einval(q, "network.lattice");
    q = p, q.L0 = 0, expect_einval(q, "strand.L0");
    q = p, q.L0 = -1, expect_einval(q, "strand.L0");
    q = p, q.L0 = NAN, expect_einval(q, "strand.L0");
    q = p, q.layers = 1, expect_einval(q, "network.layers");
    q = p, q.width_ratio = 0, expect_einval(q, "network.width_ratio");
    q = p, q.width_ratio = INFINITY, expect_einval(q, "network.width_ratio");
    q = p, q.width_ratio = 0.05, expect_einval(q, "network.width_ratio"); /* w0 < 2 L0 */
    q = p, q.angle = NAN, expect_einval(q, "network.angle");
    q = p, q.angle = INFINITY, expect_einval(q, "network.angle");
    q = p, q.notch = 1, expect_einval(q, "network.notch");
    q = p, q.notch = -0.1, expect_einval(q, "network.notch");
    q = p, q.notch = NAN, expect_einval(q, "network.notch");
    q = p, q.layers = 10000000, expect_einval(q, "network.layers");
    /* a sample outside the floating-point range (strand.L_f = 1e308 or
     * strand.stretch_f = 1e308 once gave these L0): refused, no overflow */
    q = p, q.L0 = 1e307, expect_einval(q, "outside the floating-point range");
    q = p, q.L0 = 1e-170, expect_einval(q, "outside the floating-point range");
    q = p, q.L0 = 1e-30, q.layers = 4; /* the smallest strand.L0 allowed */
    nf_network *net = NULL;
    assert_int_equal(nf_lattice_build(&q, &net), NF_OK);
    nf_network_destroy(&net);
    q = p, q.kind = NF_LATTICE_BCC, q.L0 = 1e307, q.thickness = 1;
    expect_einval(q, "outside the floating-point range");
}

/* Lengths scale: the same sample in other units has scaled positions. */
static void test_scaling(void **state) {
    (void)state;
    nf_lattice_params p = params(NF_LATTICE_HEXAGONAL, 6, 2, 17, 0.5), q = p;
    q.L0 = 1e-6;
    nf_network *a = NULL, *b = NULL;
    assert_int_equal(nf_lattice_build(&p, &a), NF_OK);
    assert_int_equal(nf_lattice_build(&q, &b), NF_OK);
    assert_int_equal(a->n_nodes, b->n_nodes);
    assert_int_equal(a->n_strands, b->n_strands);
    assert_int_equal(a->n_notched, b->n_notched);
    for (int64_t v = 0; v < 2 * a->n_nodes; v++)
        assert_near(b->X[v], 1e-6 * a->X[v], 1e-15);
    assert_near(b->L0, 1e-6, 1e-21);
    nf_network_destroy(&a);
    nf_network_destroy(&b);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_network_create_copy_destroy),
        cmocka_unit_test(test_triangular_small),
        cmocka_unit_test(test_square_small),
        cmocka_unit_test(test_hexagonal_small),
        cmocka_unit_test(test_crack_plane_angle0),
        cmocka_unit_test(test_bulk_coordination_and_lengths),
        cmocka_unit_test(test_roles_angle0),
        cmocka_unit_test(test_M_counted),
        cmocka_unit_test(test_rotation_symmetry),
        cmocka_unit_test(test_crack_plane_and_crossing),
        cmocka_unit_test(test_notch),
        cmocka_unit_test(test_pruning),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_bad_params),
        cmocka_unit_test(test_scaling),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
