/* lattice2d.c - the pure-shear sample of a 2D lattice (builders.h,
 * lattice.h nf_lattice_build; methods.md §2-3).
 *
 * Placement at angle 0 (cell (0,0), atom 0 at p0):
 *   triangular, square: p0 = (0, 0); node rows at y = j*s, j = 0..layers
 *     (s = layer spacing), so the bottom and top edges are whole rows.
 *   hexagonal: p0 = (sqrt3/2, 1/2): B atoms (lower vertices of the zigzag
 *     chains) at y = 1.5 m, A atoms (upper vertices) at y = 1.5 m + 1/2, the
 *     vertical bonds span [1.5 m + 1/2, 1.5 m + 3/2], m = 0..layers-1. The
 *     bottom edge (y = 0) is the lower row of a whole zigzag chain; the top edge
 *     (y = h0 = 1.5 layers) is a row of B atoms, each held by one vertical
 *     strand ("legs"). With h0 = 1.5 layers and whole rows at y = 0 and h0, no
 *     placement puts a vertical-bond midpoint at h0/2 for either parity of
 *     layers (the midpoints sit at 1/2 or 1 mod 1.5 from an edge row; h0/2 is
 *     0 or 0.75 mod 1.5), so the crack plane is the vertical-bond midplane
 *     nearest h0/2 (see y_crack below).
 * Crack plane y_crack, angle 0 (it lies midway between node levels, so no node
 * is on it and every crossing strand is well defined):
 *   triangular, square: y_crack = (floor(layers/2) + 1/2) s: h0/2 for odd
 *     layers; for even layers h0/2 is a node row and the plane is moved up
 *     half a layer, to h0/2 + s/2.
 *   hexagonal: the vertical-bond midplane 1.5 m + 1 nearest h0/2:
 *     odd layers h0/2 + L0/4, even layers h0/2 - L0/2. Only vertical strands
 *     cross it.
 * Rotated lattices (angle != 0 mod 360): the infinite lattice placed as above
 * is rotated by angle (degrees, counter-clockwise) about the sample centre
 * (w0/2, h0/2) and clipped to [0,w0] x [0,h0] (tolerance tol = 1e-9 L0);
 * y_crack = h0/2, moved to the middle of the gap to the next node level above
 * if a node lies within 1e-6 L0 of it.
 * Node roles (bit flags, a node may have several):
 *   BOTTOM y < band_y, TOP y > h0 - band_y, LEFT x < band_x,
 *   RIGHT x > w0 - band_x, with
 *   band_x = d_row - tol, d_row the in-row spacing at angle 0 (L0, L0,
 *     sqrt3 L0): nodes are generated at x >= -tol, so at angle 0 exactly the
 *     first and the last node of every row are LEFT and RIGHT;
 *   band_y = tol at angle 0 (exactly the edge rows); band_y = s - tol at other
 *     angles. (Half a layer spacing is not enough: the triangular lattice at
 *     30 deg has node levels L0/2 > s/2 apart, so a band of s/2 can miss the
 *     lowest level. No family of lattice lines of these lattices is spaced
 *     more than s apart, so a band of s always holds a whole line of nodes.)
 * Crossing and notch: a strand crosses if its ends lie on opposite sides of
 * y_crack; a crossing strand whose crossing point has x < notch*w0 is marked
 * broken (the notch) and counted in n_notched.
 * Pruning (after the notch): nf_network_prune (network.c) removes dangling
 *   free nodes and nodes no grip reaches; nodes keep generation order (rows
 *   of increasing y at angle 0).
 * Method: each lattice row (cell row j, basis atom b) meets the rectangle in
 * an interval of cell index i, computed in closed form and checked against
 * the node positions; a node's index is its row start + (i - i_min), so
 * neighbours are found by index arithmetic: O(n) time, no search structure.
 * Validation: kind, L0 > 0, layers >= 2, width_ratio > 0 with w0 >= 2 d_row
 * (so LEFT and RIGHT differ), finite angle, notch in [0, 1), at most ~2e9
 * nodes. Failure: NF_EINVAL (message names network.<key>, the value and what
 * is allowed) or NF_ENOMEM; *out = NULL either way.
 */
#include "geom/builders.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/memory.h"
#include "netfrac/status.h"

#define SQRT3 1.7320508075688772935

/* Clipping tolerance / L0: node positions carry round-off of ~1e-16 h0/L0. */
#define TOL_CLIP 1e-9
/* Distance / L0 below which a node counts as lying on a rotated crack plane. */
#define TOL_PLANE 1e-6
/* Largest sample we agree to build (nodes); beyond it, coarse-grain. */
#define MAX_NODES 2e9

static int validate(const nf_lattice_params *p) {
    if (nf_lattice_dim(p->kind) != 2)
        return nf_error(NF_EINVAL,
                        "network.lattice = %d: allowed triangular, square, hexagonal, "
                        "simple_cubic, bcc, diamond",
                        (int)p->kind);
    NF_TRY(nf_lattice_check_sample(p));
    double s = nf_lattice_layer_spacing(p->kind, p->L0);
    double d_row = nf_lattice_row_spacing(p->kind, p->L0);
    double h0 = (double)p->layers * s, w0 = p->width_ratio * h0;
    if (w0 < 2 * d_row)
        return nf_error(NF_EINVAL,
                        "network.width_ratio = %g: w0 = %g must span at least two "
                        "in-row spacings (width_ratio >= %g for %lld layers)",
                        p->width_ratio, w0, 2 * d_row / h0, (long long)p->layers);
    nf_lattice_cell cell;
    nf_lattice_cell_get(p->kind, p->L0, 0.0, &cell);
    double est = (w0 + 2 * d_row) * (h0 + 2 * s) / cell.area * cell.n_basis;
    if (est > MAX_NODES)
        return nf_error(NF_EINVAL,
                        "network.layers = %lld, network.width_ratio = %g: about %.3g "
                        "nodes, more than the %.0e allowed (coarse-grain instead)",
                        (long long)p->layers, p->width_ratio, est, MAX_NODES);
    /* what it will need in memory, before anything is allocated */
    double nodes = (w0 + d_row) * (h0 + s) / cell.area * cell.n_basis;
    double free_frac =
        (double)(p->layers - 1) / (double)(p->layers + 1); /* not gripped */
    double shape[3] = {w0, free_frac * h0, 0.0};
    nf_memory_need need;
    nf_memory_sample(2, nodes, nodes * cell.n_bonds / cell.n_basis, free_frac, shape,
                     &need);
    char keys[160];
    snprintf(keys, sizeof keys, "network.layers = %lld, network.width_ratio = %g",
             (long long)p->layers, p->width_ratio);
    return nf_memory_check(&need, keys);
}

/* The clipped lattice: row r = (j - j_lo)*n_basis + b holds the nodes
 * (i, j, b), i = i_min[r] .. i_max[r], numbered from start[r]. */
typedef struct rows {
    nf_lattice_cell cell;
    double origin[2]; /* position of atom 0 of cell (0, 0) [length] */
    double w0, h0, tol;
    int64_t j_lo, j_hi, n_rows;
    int64_t *i_min, *i_max, *start; /* size n_rows each */
} rows;

static void node_pos(const rows *R, int64_t i, int64_t j, int b, double *x, double *y) {
    const nf_lattice_cell *c = &R->cell;
    *x = R->origin[0] + c->basis[b][0] + (double)j * c->a2[0] + (double)i * c->a1[0];
    *y = R->origin[1] + c->basis[b][1] + (double)j * c->a2[1] + (double)i * c->a1[1];
}

static int inside(const rows *R, int64_t i, int64_t j, int b) {
    double x, y;
    node_pos(R, i, j, b, &x, &y);
    return x >= -R->tol && x <= R->w0 + R->tol && y >= -R->tol && y <= R->h0 + R->tol;
}

/* Interval [lo, hi] of t with lo_c <= q + t a <= hi_c, intersected in. */
static void clip(double q, double a, double lo_c, double hi_c, double *lo, double *hi) {
    if (a == 0.0) {
        if (q < lo_c || q > hi_c) *lo = INFINITY, *hi = -INFINITY;
        return;
    }
    double t1 = (lo_c - q) / a, t2 = (hi_c - q) / a;
    if (t1 > t2) {
        double t = t1;
        t1 = t2, t2 = t;
    }
    if (t1 > *lo) *lo = t1;
    if (t2 < *hi) *hi = t2;
}

/* Node index of (i, j, b), or -1 if it is outside the sample. */
static int64_t node_index(const rows *R, int64_t i, int64_t j, int b) {
    if (j < R->j_lo || j > R->j_hi) return -1;
    int64_t r = (j - R->j_lo) * R->cell.n_basis + b;
    if (i < R->i_min[r] || i > R->i_max[r]) return -1;
    return R->start[r] + (i - R->i_min[r]);
}

static void rows_free(rows *R) {
    free(R->i_min);
    free(R->i_max);
    free(R->start);
}

/* Clip the placed lattice to the rectangle; returns the node count or -1 on
 * out of memory. */
static int64_t rows_build(rows *R) {
    const nf_lattice_cell *c = &R->cell;
    const int nb = c->n_basis;
    double det = c->a1[0] * c->a2[1] - c->a1[1] * c->a2[0];
    double jmin = INFINITY, jmax = -INFINITY;
    const double cx[4] = {-R->tol, R->w0 + R->tol, -R->tol, R->w0 + R->tol};
    const double cy[4] = {-R->tol, -R->tol, R->h0 + R->tol, R->h0 + R->tol};
    for (int k = 0; k < 4; k++)
        for (int b = 0; b < nb; b++) {
            double vx = cx[k] - R->origin[0] - c->basis[b][0];
            double vy = cy[k] - R->origin[1] - c->basis[b][1];
            double v = (c->a1[0] * vy - c->a1[1] * vx) / det; /* coordinate on a2 */
            if (v < jmin) jmin = v;
            if (v > jmax) jmax = v;
        }
    R->j_lo = (int64_t)floor(jmin) - 1;
    R->j_hi = (int64_t)ceil(jmax) + 1;
    R->n_rows = (R->j_hi - R->j_lo + 1) * nb;
    R->i_min = malloc((size_t)R->n_rows * sizeof *R->i_min);
    R->i_max = malloc((size_t)R->n_rows * sizeof *R->i_max);
    R->start = malloc((size_t)R->n_rows * sizeof *R->start);
    if (!R->i_min || !R->i_max || !R->start) return -1;
    int64_t n = 0;
    for (int64_t j = R->j_lo; j <= R->j_hi; j++)
        for (int b = 0; b < nb; b++) {
            int64_t r = (j - R->j_lo) * nb + b;
            double qx = R->origin[0] + c->basis[b][0] + (double)j * c->a2[0];
            double qy = R->origin[1] + c->basis[b][1] + (double)j * c->a2[1];
            double lo = -INFINITY, hi = INFINITY;
            clip(qx, c->a1[0], -R->tol, R->w0 + R->tol, &lo, &hi);
            clip(qy, c->a1[1], -R->tol, R->h0 + R->tol, &lo, &hi);
            int64_t imin = 0, imax = -1;
            if (lo <= hi) {
                imin = (int64_t)ceil(lo);
                imax = (int64_t)floor(hi);
                /* make the interval agree with node_pos to the last bit */
                while (imin <= imax && !inside(R, imin, j, b))
                    imin++;
                while (imax >= imin && !inside(R, imax, j, b))
                    imax--;
                if (imin <= imax) {
                    while (inside(R, imin - 1, j, b))
                        imin--;
                    while (inside(R, imax + 1, j, b))
                        imax++;
                } else {
                    imin = 0, imax = -1;
                }
            }
            R->i_min[r] = imin;
            R->i_max[r] = imax;
            R->start[r] = n;
            n += imax - imin + 1;
        }
    return n;
}

int nf_lattice2d_build(const nf_lattice_params *p, nf_network **out) {
    *out = NULL;
    NF_TRY(validate(p));
    const double L0 = p->L0;
    const double s = nf_lattice_layer_spacing(p->kind, L0);
    const double d_row = nf_lattice_row_spacing(p->kind, L0);
    const double angle = nf_lattice_reduce_angle(p->angle);
    const int angle0 = angle == 0.0;
    rows R;
    memset(&R, 0, sizeof R);
    nf_lattice_cell_get(p->kind, L0, angle, &R.cell);
    R.h0 = (double)p->layers * s;
    R.w0 = p->width_ratio * R.h0;
    R.tol = TOL_CLIP * L0;
    double p0[2] = {0.0, 0.0};
    if (p->kind == NF_LATTICE_HEXAGONAL) p0[0] = 0.5 * SQRT3 * L0, p0[1] = 0.5 * L0;
    if (angle0) {
        R.origin[0] = p0[0], R.origin[1] = p0[1];
    } else { /* origin = c + Rot (p0 - c), c the sample centre */
        double th = angle * (M_PI / 180.0),
               v[2] = {p0[0] - 0.5 * R.w0, p0[1] - 0.5 * R.h0};
        nf_lattice_rotate(cos(th), sin(th), v, R.origin);
        R.origin[0] += 0.5 * R.w0;
        R.origin[1] += 0.5 * R.h0;
    }

    int rc = NF_OK;
    nf_network *full = NULL;
    int64_t n = rows_build(&R);
    if (n < 0) {
        rc = nf_error(NF_ENOMEM, "lattice: out of memory for %lld lattice rows",
                      (long long)R.n_rows);
        goto done;
    }
    const nf_lattice_cell *c = &R.cell;
    const int nb = c->n_basis;
    /* strands: each bond of each cell once, if both ends are inside */
    int64_t m = 0;
    for (int64_t j = R.j_lo; j <= R.j_hi; j++)
        for (int b = 0; b < nb; b++) {
            int64_t r = (j - R.j_lo) * nb + b;
            for (int64_t i = R.i_min[r]; i <= R.i_max[r]; i++)
                for (int e = 0; e < c->n_bonds; e++)
                    if (c->bond_from[e] == b &&
                        node_index(&R, i + c->bond_di[e], j + c->bond_dj[e],
                                   c->bond_to[e]) >= 0)
                        m++;
        }
    rc = nf_network_create(2, n, m, &full);
    if (rc < 0) goto done;
    full->L0 = L0;
    full->h0 = R.h0;
    full->w0 = R.w0;
    int64_t k = 0;
    for (int64_t j = R.j_lo; j <= R.j_hi; j++)
        for (int b = 0; b < nb; b++) {
            int64_t r = (j - R.j_lo) * nb + b;
            for (int64_t i = R.i_min[r]; i <= R.i_max[r]; i++) {
                int64_t v = R.start[r] + (i - R.i_min[r]);
                node_pos(&R, i, j, b, &full->X[2 * v], &full->X[2 * v + 1]);
                for (int e = 0; e < c->n_bonds; e++) {
                    if (c->bond_from[e] != b) continue;
                    int64_t u = node_index(&R, i + c->bond_di[e], j + c->bond_dj[e],
                                           c->bond_to[e]);
                    if (u < 0) continue;
                    full->ends[2 * k] = v;
                    full->ends[2 * k + 1] = u;
                    k++;
                }
            }
        }

    /* roles */
    const double band_y = angle0 ? R.tol : s - R.tol;
    const double band_x = d_row - R.tol;
    for (int64_t v = 0; v < n; v++) {
        double x = full->X[2 * v], y = full->X[2 * v + 1];
        uint8_t role = 0;
        if (y < band_y) role |= NF_NODE_BOTTOM;
        if (y > R.h0 - band_y) role |= NF_NODE_TOP;
        if (x < band_x) role |= NF_NODE_LEFT;
        if (x > R.w0 - band_x) role |= NF_NODE_RIGHT;
        full->role[v] = role;
    }

    /* crack plane, crossing flags, notch */
    if (!angle0)
        full->y_crack = nf_lattice_crack_plane_rotated(full, TOL_PLANE * L0);
    else if (p->kind == NF_LATTICE_HEXAGONAL) {
        int64_t mid = p->layers % 2 ? (p->layers - 1) / 2 : p->layers / 2 - 1;
        full->y_crack = (1.5 * (double)mid + 1.0) * L0; /* vertical-bond midplane */
    } else {
        full->y_crack = ((double)(p->layers / 2) + 0.5) * s; /* between two rows */
    }
    rc = nf_lattice_finish(&full, p->notch * R.w0, out);
done:
    nf_network_destroy(&full);
    rows_free(&R);
    return rc;
}
