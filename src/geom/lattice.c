/* lattice.c - the 2D lattices and the pure-shear sample built from them
 * (lattice.h; methods.md §2-3); the 3D lattices are in lattice3d.c, reached
 * through the same functions.
 *
 * Cells (angle 0, L0 = 1; nf_lattice_cell_get):
 *   triangular: a1 = (1, 0), a2 = (1/2, sqrt3/2), one atom; bonds a1, a2, a2-a1.
 *   square:     a1 = (1, 0), a2 = (0, 1), one atom; bonds a1, a2.
 *   hexagonal:  a1 = (sqrt3, 0), a2 = (sqrt3/2, 3/2), atoms A = (0,0), B = (0,1);
 *               bonds from A: (0, 1) (vertical), (+-sqrt3/2, -1/2).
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
#include "netfrac/lattice.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lattice3d.h"
#include "base/memory.h"
#include "netfrac/status.h"

#define SQRT3 1.7320508075688772935

/* Clipping tolerance / L0: node positions carry round-off of ~1e-16 h0/L0. */
#define TOL_CLIP 1e-9
/* Distance / L0 below which a node counts as lying on a rotated crack plane. */
#define TOL_PLANE 1e-6
/* Largest sample we agree to build (nodes); beyond it, coarse-grain. */
#define MAX_NODES 2e9

const char *nf_lattice_name(nf_lattice_kind kind) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        return "triangular";
    case NF_LATTICE_SQUARE:
        return "square";
    case NF_LATTICE_HEXAGONAL:
        return "hexagonal";
    case NF_LATTICE_SIMPLE_CUBIC:
        return "simple_cubic";
    case NF_LATTICE_BCC:
        return "bcc";
    case NF_LATTICE_DIAMOND:
        return "diamond";
    }
    return "unknown";
}

int nf_lattice_by_name(const char *name) {
    for (int k = NF_LATTICE_TRIANGULAR; k <= NF_LATTICE_DIAMOND; k++)
        if (!strcmp(name, nf_lattice_name((nf_lattice_kind)k))) return k;
    return -1;
}

int nf_lattice_n_loop(nf_lattice_kind kind) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        return 3;
    case NF_LATTICE_SQUARE:
        return 4;
    case NF_LATTICE_HEXAGONAL:
        return 6;
    case NF_LATTICE_SIMPLE_CUBIC:
    case NF_LATTICE_BCC:
        return 4;
    case NF_LATTICE_DIAMOND:
        return 6;
    }
    return 0;
}

int nf_lattice_dim(nf_lattice_kind kind) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
    case NF_LATTICE_SQUARE:
    case NF_LATTICE_HEXAGONAL:
        return 2;
    case NF_LATTICE_SIMPLE_CUBIC:
    case NF_LATTICE_BCC:
    case NF_LATTICE_DIAMOND:
        return 3;
    }
    return 0;
}

double nf_lattice_cube_edge(nf_lattice_kind kind, double L0) {
    switch (kind) {
    case NF_LATTICE_SIMPLE_CUBIC:
        return L0;
    case NF_LATTICE_BCC:
        return 2.0 * L0 / SQRT3;
    case NF_LATTICE_DIAMOND:
        return 4.0 * L0 / SQRT3;
    default:
        return NAN;
    }
}

double nf_lattice_layer_spacing(nf_lattice_kind kind, double L0) {
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        return 0.5 * SQRT3 * L0;
    case NF_LATTICE_SQUARE:
        return L0;
    case NF_LATTICE_HEXAGONAL:
        return 1.5 * L0;
    case NF_LATTICE_SIMPLE_CUBIC:
        return L0;
    case NF_LATTICE_BCC:
    case NF_LATTICE_DIAMOND:
        return L0 / SQRT3; /* a/2, a/4 */
    }
    return NAN;
}

double nf_lattice_row_spacing(nf_lattice_kind kind, double L0) {
    if (nf_lattice_dim(kind) == 3) return nf_lattice_cube_edge(kind, L0);
    return kind == NF_LATTICE_HEXAGONAL ? SQRT3 * L0 : L0;
}

/* angle reduced to (-360, 360): angle 360 is exactly angle 0 */
static double reduce_angle(double angle) {
    return fmod(angle, 360.0);
}

static void rotate(double c, double s, const double v[2], double out[2]) {
    double x = c * v[0] - s * v[1], y = s * v[0] + c * v[1];
    out[0] = x;
    out[1] = y;
}

void nf_lattice_cell_get(nf_lattice_kind kind, double L0, double angle,
                         nf_lattice_cell *cell) {
    memset(cell, 0, sizeof *cell);
    if (nf_lattice_dim(kind) == 3) {
        nf_lattice_params p = {.kind = kind, .L0 = L0, .angle = angle};
        double R[3][3], period;
        if (nf_lattice3d_frame(&p, R, &period) == NF_OK)
            nf_lattice3d_cell(kind, L0, R, cell);
        return;
    }
    cell->dim = 2;
    double a1[2], a2[2], basis[2][2] = {{0, 0}, {0, 0}};
    static const int tri_di[3] = {1, 0, -1}, tri_dj[3] = {0, 1, 1};
    static const int hex_di[3] = {0, 1, 0}, hex_dj[3] = {0, -1, -1};
    switch (kind) {
    case NF_LATTICE_TRIANGULAR:
        a1[0] = L0, a1[1] = 0;
        a2[0] = 0.5 * L0, a2[1] = 0.5 * SQRT3 * L0;
        cell->n_basis = 1;
        cell->n_bonds = 3;
        for (int b = 0; b < 3; b++) {
            cell->bond_di[b] = tri_di[b];
            cell->bond_dj[b] = tri_dj[b];
        }
        break;
    case NF_LATTICE_SQUARE:
        a1[0] = L0, a1[1] = 0;
        a2[0] = 0, a2[1] = L0;
        cell->n_basis = 1;
        cell->n_bonds = 2;
        cell->bond_di[0] = 1, cell->bond_dj[0] = 0;
        cell->bond_di[1] = 0, cell->bond_dj[1] = 1;
        break;
    case NF_LATTICE_HEXAGONAL:
        a1[0] = SQRT3 * L0, a1[1] = 0;
        a2[0] = 0.5 * SQRT3 * L0, a2[1] = 1.5 * L0;
        basis[1][1] = L0;
        cell->n_basis = 2;
        cell->n_bonds = 3;
        for (int b = 0; b < 3; b++) {
            cell->bond_from[b] = 0;
            cell->bond_to[b] = 1;
            cell->bond_di[b] = hex_di[b];
            cell->bond_dj[b] = hex_dj[b];
        }
        break;
    default:
        cell->dim = 0;
        return;
    }
    double th = reduce_angle(angle) * (M_PI / 180.0);
    double c = cos(th), s = sin(th);
    rotate(c, s, a1, cell->a1);
    rotate(c, s, a2, cell->a2);
    for (int k = 0; k < cell->n_basis; k++)
        rotate(c, s, basis[k], cell->basis[k]);
    for (int b = 0; b < cell->n_bonds; b++) {
        int f = cell->bond_from[b], t = cell->bond_to[b];
        for (int d = 0; d < 2; d++) /* d = B_t + di a1 + dj a2 - B_f */
            cell->d[b][d] = cell->basis[t][d] + cell->bond_di[b] * cell->a1[d] +
                            cell->bond_dj[b] * cell->a2[d] - cell->basis[f][d];
    }
    cell->area = fabs(cell->a1[0] * cell->a2[1] - cell->a1[1] * cell->a2[0]);
}

double nf_lattice_M(nf_lattice_kind kind, double L0, double angle) {
    if (reduce_angle(angle) == 0.0) {
        switch (kind) {
        case NF_LATTICE_TRIANGULAR:
            return 2.0 / L0;
        case NF_LATTICE_SQUARE:
            return 1.0 / L0;
        case NF_LATTICE_HEXAGONAL:
            return 1.0 / (SQRT3 * L0);
        case NF_LATTICE_SIMPLE_CUBIC:
            return 1.0 / (L0 * L0);
        case NF_LATTICE_BCC:
            return 3.0 / (L0 * L0);
        case NF_LATTICE_DIAMOND:
            return 0.75 / (L0 * L0);
        }
        return NAN;
    }
    nf_lattice_cell cell;
    nf_lattice_cell_get(kind, L0, angle, &cell);
    if (cell.n_basis == 0) return NAN;
    double sum = 0.0;
    for (int b = 0; b < cell.n_bonds; b++)
        sum += fabs(cell.d[b][1]);
    return sum / cell.area; /* sum_b |b . e_y| / A_cell */
}

int nf_lattice_about_z(const nf_lattice_params *p) {
    const int *n = p->plane, *t = p->front;
    int plane_y = !n[0] && !n[2], front_z = !t[0] && !t[1];
    return plane_y && front_z && n[1] >= 0 && t[2] >= 0;
}

/* A tilt (crack plane or front other than the default) needs a 3D lattice;
 * so does a zero-free index triple that is not the default. */
static int check_orientation(const nf_lattice_params *p) {
    if (nf_lattice_dim(p->kind) == 3 || nf_lattice_about_z(p)) return NF_OK;
    return nf_error(NF_EINVAL,
                    "network.crack_plane = '%d %d %d', network.crack_front = '%d %d %d' "
                    "with network.lattice = %s: a 2D lattice has the crack plane "
                    "(0 1 0) and front [0 0 1] only (turn it with network.angle)",
                    p->plane[0], p->plane[1], p->plane[2], p->front[0], p->front[1],
                    p->front[2], nf_lattice_name(p->kind));
}

double nf_lattice_z_period(const nf_lattice_params *p) {
    double R[3][3], period;
    if (nf_lattice_dim(p->kind) != 3 || nf_lattice3d_frame(p, R, &period) < 0) return NAN;
    return period;
}

int nf_lattice_cell_of(const nf_lattice_params *p, nf_lattice_cell *cell) {
    memset(cell, 0, sizeof *cell);
    NF_TRY(check_orientation(p));
    if (nf_lattice_dim(p->kind) != 3) {
        nf_lattice_cell_get(p->kind, p->L0, p->angle, cell);
        return NF_OK;
    }
    double R[3][3], period;
    NF_TRY(nf_lattice3d_frame(p, R, &period));
    nf_lattice3d_cell(p->kind, p->L0, R, cell);
    return NF_OK;
}

double nf_lattice_M_of(const nf_lattice_params *p) {
    if (nf_lattice_about_z(p)) return nf_lattice_M(p->kind, p->L0, p->angle);
    double y_crack, M;
    if (check_orientation(p) < 0 || nf_lattice3d_tilted_crack(p, &y_crack, &M) < 0)
        return NAN;
    return M;
}

double nf_lattice_M_counted(const nf_network *net) {
    double n = 0; /* a coarse strand of weight w stands for w fine ones in parallel */
    for (int64_t s = 0; s < net->n_strands; s++)
        if (net->crossing[s]) n += net->weight[s];
    return n / nf_network_section(net);
}

int nf_lattice_check_sample(const nf_lattice_params *p) {
    NF_TRY(check_orientation(p));
    if (!(isfinite(p->L0) && p->L0 > 0))
        return nf_error(NF_EINVAL, "strand.L0 = %g: must be a finite length > 0", p->L0);
    if (p->layers < 2)
        return nf_error(NF_EINVAL, "network.layers = %lld: must be an integer >= 2",
                        (long long)p->layers);
    if (!(isfinite(p->width_ratio) && p->width_ratio > 0))
        return nf_error(NF_EINVAL, "network.width_ratio = %g: must be finite and > 0",
                        p->width_ratio);
    if (!isfinite(p->angle))
        return nf_error(NF_EINVAL, "network.angle = %g: must be a finite angle [degrees]",
                        p->angle);
    if (!(p->notch >= 0 && p->notch < 1))
        return nf_error(NF_EINVAL, "network.notch = %g: must be in [0, 1)", p->notch);
    /* the sample (up to 2 L0 per layer, w0 = width_ratio h0) and the cell area
     * ~ L0^2 within the floating-point range: lattice coordinates stay finite
     * and their integer row and column indices representable */
    double h = 2.0 * (double)p->layers * p->L0, w = p->width_ratio * h;
    if (!(p->L0 * p->L0 >= 1e-300 && w * h <= 1e300))
        return nf_error(
            NF_EINVAL,
            "strand.L0 = %g with network.layers = %lld and "
            "network.width_ratio = %g: the sample (about %g x %g) is outside the "
            "floating-point range (check strand.L_f, strand.stretch_f, strand.L0)",
            p->L0, (long long)p->layers, p->width_ratio, w, h);
    return NF_OK;
}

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

double nf_lattice_crack_plane_rotated(const nf_network *net, double eps) {
    const int dim = net->dim;
    double yc = 0.5 * net->h0;
    for (int iter = 0; iter < 20; iter++) {
        double y_on = -INFINITY, y_above = INFINITY;
        for (int64_t v = 0; v < net->n_nodes; v++) {
            double y = net->X[dim * v + 1];
            if (fabs(y - yc) < eps) {
                if (y > y_on) y_on = y;
            } else if (y > yc && y < y_above) {
                y_above = y;
            }
        }
        if (y_on == -INFINITY) break;
        if (y_above == INFINITY) y_above = yc + 2 * eps;
        yc = 0.5 * (y_on + y_above);
    }
    return yc;
}

void nf_lattice_mark_crack(nf_network *net, double x_notch) {
    const int dim = net->dim;
    const double yc = net->y_crack;
    net->n_notched = 0;
    for (int64_t e = 0; e < net->n_strands; e++) {
        const double *a = &net->X[dim * net->ends[2 * e]];
        double v[3];
        nf_network_strand_vector(net, net->X, e, v);
        double by = a[1] + v[1]; /* the far end, unwrapped */
        if ((a[1] < yc) == (by < yc)) continue;
        net->crossing[e] = 1;
        double x = a[0] + (yc - a[1]) / v[1] * v[0];
        if (x < x_notch) {
            net->broken[e] = 1;
            net->n_notched++;
        }
    }
}

int nf_lattice_build(const nf_lattice_params *p, nf_network **out) {
    *out = NULL;
    if (nf_lattice_dim(p->kind) == 3) return nf_lattice3d_build(p, out);
    NF_TRY(validate(p));
    const double L0 = p->L0;
    const double s = nf_lattice_layer_spacing(p->kind, L0);
    const double d_row = nf_lattice_row_spacing(p->kind, L0);
    const double angle = reduce_angle(p->angle);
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
        rotate(cos(th), sin(th), v, R.origin);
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
    nf_lattice_mark_crack(full, p->notch * R.w0);
    rc = nf_network_prune(&full);
    if (rc < 0) goto done;
    *out = full;
    full = NULL;
done:
    nf_network_destroy(&full);
    rows_free(&R);
    return rc;
}
