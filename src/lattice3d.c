/* lattice3d.c - the 3D lattices and their pure-shear samples (lattice.h,
 * lattice3d.h; methods.md §7).
 *
 * Cells (angle 0, cube edge a; nf_lattice3d_cell), positions in units of a:
 *   simple_cubic: one atom (0,0,0); bonds a1, a2, a3 (a = L0).
 *   bcc: atoms (0,0,0) and (1/2,1/2,1/2); eight bonds from the centre atom
 *     to the corners (delta - 1/2), delta in {0,1}^3 (a = 2 L0/sqrt3).
 *   diamond: the fcc atoms f = (0,0,0), (0,1/2,1/2), (1/2,0,1/2), (1/2,1/2,0)
 *     and g = f + (1/4,1/4,1/4); sixteen bonds, from every g to the four f at
 *     g - v, v in {(1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1)}/4 (a = 4 L0/sqrt3).
 *   The neighbour cell of a bond is found by matching its end to a basis atom
 *   (an integer cell offset), so no offset table is typed by hand.
 *   Rotation: about z by angle, a3 = a e_z unchanged, so the sample stays
 *   periodic along z with period a at any angle.
 * Placement: atom 0 of cell (0,0,0) at the origin at angle 0 (atom layers at
 *   y = 0, s, 2s, ... with s the layer spacing a, a/2, a/4: whole layers at
 *   y = 0 and y = h0); a rotated lattice is rotated about (w0/2, h0/2) and
 *   clipped, as in 2D. Cells k = 0 .. thickness-1 along z with periodic z
 *   faces (every node has 0 <= z < t0; a bond reaching cell k' outside wraps
 *   to k' mod thickness and its strand carries the offset (k' - k'') / thickness
 *   * t0 e_z); with free z faces the box is [0, t0] closed, both face layers
 *   included, and no strand wraps. A bond from a node to its own periodic
 *   image (simple cubic one cell thick: the bond along z) has the constant
 *   length t0 and no energy to vary: it is not made a strand.
 * Crack plane: angle 0: y_crack = (floor(layers/2) + 1/2) s, midway between two
 *   atom layers (as for the triangular and square lattices); other angles:
 *   h0/2 moved off any node level (lattice.c).
 * Roles: BOTTOM y < band_y, TOP y > h0 - band_y, LEFT x < band_x, RIGHT
 *   x > w0 - band_x with band_x = a - tol (at angle 0: the first and last
 *   node of every row along x, all three lattices having row spacing a) and
 *   band_y = tol at angle 0 (the edge layers) or a - tol at other angles (no
 *   family of lattice planes containing z is spaced more than a apart).
 * Method: a dense index map over the cell range that covers the box (the
 *   rotated box's bounding range in cell coordinates), so neighbours are
 *   found by index arithmetic; at most ~2x the node count of map entries.
 * Validation: L0 > 0, layers >= 2, width_ratio > 0 with w0 >= 2a, thickness
 *   >= 1, z_faces periodic|free, finite angle, notch in [0, 1), at most
 *   MAX_NODES nodes. NF_EINVAL names network.<key>, the value and what is
 *   allowed; NF_ENOMEM; *out = NULL on failure.
 */
#include "lattice3d.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"

#define SQRT3     1.7320508075688772935
#define TOL_CLIP  1e-9 /* clipping tolerance / L0 */
#define TOL_PLANE 1e-6 /* node-on-plane distance / a, rotated crack plane */
#define MAX_NODES 2e8  /* 3D samples this big do not fit a direct solver */

/* Unrotated cell in units of a: basis and bond vectors. */
static int cell_units(nf_lattice_kind kind, double basis[][3], double vec[][3], int *from,
                      int *n_basis) {
    static const double fcc[4][3] = {{0, 0, 0}, {0, .5, .5}, {.5, 0, .5}, {.5, .5, 0}};
    static const double v4[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    int nb = 0, n = 0;
    switch (kind) {
    case NF_LATTICE_SIMPLE_CUBIC:
        nb = 1;
        memset(basis, 0, 3 * sizeof basis[0][0]);
        for (int e = 0; e < 3; e++, n++) {
            from[n] = 0;
            for (int p = 0; p < 3; p++)
                vec[n][p] = p == e;
        }
        break;
    case NF_LATTICE_BCC:
        nb = 2;
        for (int p = 0; p < 3; p++)
            basis[0][p] = 0.0, basis[1][p] = 0.5;
        for (int dlt = 0; dlt < 8; dlt++, n++) {
            from[n] = 1;
            for (int p = 0; p < 3; p++)
                vec[n][p] = (double)((dlt >> p) & 1) - 0.5;
        }
        break;
    case NF_LATTICE_DIAMOND:
        nb = 8;
        for (int m = 0; m < 4; m++)
            for (int p = 0; p < 3; p++) {
                basis[m][p] = fcc[m][p];
                basis[4 + m][p] = fcc[m][p] + 0.25;
            }
        for (int m = 0; m < 4; m++)
            for (int v = 0; v < 4; v++, n++) {
                from[n] = 4 + m;
                for (int p = 0; p < 3; p++)
                    vec[n][p] = -0.25 * v4[v][p];
            }
        break;
    default:
        break;
    }
    *n_basis = nb;
    return n;
}

void nf_lattice3d_cell(nf_lattice_kind kind, double L0, double angle,
                       nf_lattice_cell *cell) {
    memset(cell, 0, sizeof *cell);
    double basis[NF_LATTICE_MAX_BASIS][3], vec[NF_LATTICE_MAX_BONDS][3];
    int from[NF_LATTICE_MAX_BONDS], nb;
    int nbond = cell_units(kind, basis, vec, from, &nb);
    if (nbond == 0) return;
    const double a = nf_lattice_cube_edge(kind, L0);
    const double th = fmod(angle, 360.0) * (M_PI / 180.0), c = cos(th), s = sin(th);
    cell->dim = 3;
    cell->n_basis = nb;
    cell->n_bonds = nbond;
    const double e1[3] = {c * a, s * a, 0}, e2[3] = {-s * a, c * a, 0}, e3[3] = {0, 0, a};
    for (int p = 0; p < 3; p++)
        cell->a1[p] = e1[p], cell->a2[p] = e2[p], cell->a3[p] = e3[p];
    for (int k = 0; k < nb; k++)
        for (int p = 0; p < 3; p++)
            cell->basis[k][p] =
                basis[k][0] * e1[p] + basis[k][1] * e2[p] + basis[k][2] * e3[p];
    for (int b = 0; b < nbond; b++) {
        double q[3]; /* the bond's end, in cell units */
        for (int p = 0; p < 3; p++)
            q[p] = basis[from[b]][p] + vec[b][p];
        int to = -1, off[3] = {0, 0, 0};
        for (int t = 0; t < nb && to < 0; t++) {
            int ok = 1;
            for (int p = 0; p < 3; p++) {
                double r = q[p] - basis[t][p];
                off[p] = (int)lround(r);
                ok &= fabs(r - off[p]) < 1e-9;
            }
            if (ok) to = t;
        }
        cell->bond_from[b] = from[b];
        cell->bond_to[b] = to;
        cell->bond_di[b] = off[0], cell->bond_dj[b] = off[1], cell->bond_dk[b] = off[2];
        for (int p = 0; p < 3; p++)
            cell->d[b][p] = vec[b][0] * e1[p] + vec[b][1] * e2[p] + vec[b][2] * e3[p];
    }
    cell->area = a * a * a;
}

static int validate(const nf_lattice_params *p) {
    NF_TRY(nf_lattice_check_sample(p));
    if (p->thickness < 1)
        return nf_error(NF_EINVAL,
                        "network.thickness = %lld: must be an integer >= 1 (cube cells "
                        "along z)",
                        (long long)p->thickness);
    if (p->z_faces != NF_Z_PERIODIC && p->z_faces != NF_Z_FREE)
        return nf_error(NF_EINVAL, "network.z_faces = %d: allowed periodic, free",
                        p->z_faces);
    const double a = nf_lattice_cube_edge(p->kind, p->L0);
    const double h0 = (double)p->layers * nf_lattice_layer_spacing(p->kind, p->L0);
    const double w0 = p->width_ratio * h0;
    if (w0 < 2 * a)
        return nf_error(NF_EINVAL,
                        "network.width_ratio = %g: w0 = %g must span at least two cube "
                        "cells (width_ratio >= %g for %lld layers)",
                        p->width_ratio, w0, 2 * a / h0, (long long)p->layers);
    nf_lattice_cell cell;
    nf_lattice3d_cell(p->kind, p->L0, 0.0, &cell);
    double est = (w0 + 2 * a) * (h0 + 2 * a) * ((double)p->thickness + 1) * a /
                 cell.area * cell.n_basis;
    if (est > MAX_NODES)
        return nf_error(NF_EINVAL,
                        "network.layers = %lld, network.width_ratio = %g, "
                        "network.thickness = %lld: about %.3g nodes, more than the %.0e "
                        "a 3D sample may have",
                        (long long)p->layers, p->width_ratio, (long long)p->thickness,
                        est, MAX_NODES);
    return NF_OK;
}

/* The cell range covering the box and its dense node map. */
typedef struct grid {
    nf_lattice_cell cell;
    double origin[3];
    double w0, h0, t0, tol;
    int periodic;
    int64_t nz; /* thickness in cells */
    int64_t i0, j0, k0, ni, nj, nk;
    int64_t *map; /* node of (i, j, k, b) or -1 */
} grid;

static void position(const grid *G, int64_t i, int64_t j, int64_t k, int b, double *x) {
    const nf_lattice_cell *c = &G->cell;
    for (int p = 0; p < 3; p++)
        x[p] = G->origin[p] + c->basis[b][p] + (double)i * c->a1[p] +
               (double)j * c->a2[p] + (double)k * c->a3[p];
}

static int inside(const grid *G, const double *x) {
    const double t = G->tol;
    int z_ok = G->periodic ? (x[2] >= -t && x[2] < G->t0 - t)
                           : (x[2] >= -t && x[2] <= G->t0 + t);
    return x[0] >= -t && x[0] <= G->w0 + t && x[1] >= -t && x[1] <= G->h0 + t && z_ok;
}

static int64_t *slot(const grid *G, int64_t i, int64_t j, int64_t k, int b) {
    if (i < G->i0 || i >= G->i0 + G->ni || j < G->j0 || j >= G->j0 + G->nj || k < G->k0 ||
        k >= G->k0 + G->nk)
        return NULL;
    int64_t q = (((k - G->k0) * G->nj + (j - G->j0)) * G->ni + (i - G->i0));
    return &G->map[q * G->cell.n_basis + b];
}

/* Node at the end of bond e of node (i, j, k), wrapped in z when periodic;
 * its z offset in *dz. -1 if outside. */
static int64_t neighbour(const grid *G, int64_t i, int64_t j, int64_t k, int e,
                         double *dz) {
    const nf_lattice_cell *c = &G->cell;
    int64_t kt = k + c->bond_dk[e], kw = kt;
    *dz = 0.0;
    if (G->periodic) {
        kw = ((kt % G->nz) + G->nz) % G->nz;
        *dz = (double)((kt - kw) / G->nz) * G->t0;
    }
    const int64_t *q = slot(G, i + c->bond_di[e], j + c->bond_dj[e], kw, c->bond_to[e]);
    return q ? *q : -1;
}

int nf_lattice3d_build(const nf_lattice_params *p, nf_network **out) {
    *out = NULL;
    NF_TRY(validate(p));
    grid G;
    memset(&G, 0, sizeof G);
    const double L0 = p->L0, a = nf_lattice_cube_edge(p->kind, L0);
    const double s = nf_lattice_layer_spacing(p->kind, L0);
    const double angle = fmod(p->angle, 360.0);
    const int angle0 = angle == 0.0;
    nf_lattice3d_cell(p->kind, L0, angle, &G.cell);
    const int nb = G.cell.n_basis;
    G.h0 = (double)p->layers * s;
    G.w0 = p->width_ratio * G.h0;
    G.nz = p->thickness;
    G.t0 = (double)p->thickness * a;
    G.tol = TOL_CLIP * L0;
    G.periodic = p->z_faces == NF_Z_PERIODIC;
    const double th = angle * (M_PI / 180.0), cth = cos(th), sth = sin(th);
    if (!angle0) { /* origin = c + Rot(-c), c the box centre */
        double cx = 0.5 * G.w0, cy = 0.5 * G.h0;
        G.origin[0] = cx - (cth * cx - sth * cy);
        G.origin[1] = cy - (sth * cx + cth * cy);
    }
    /* cell range: the box corners in cell coordinates, one cell of margin */
    double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (int q = 0; q < 4; q++) {
        double x = (q & 1 ? G.w0 : 0.0) - G.origin[0],
               y = (q & 2 ? G.h0 : 0.0) - G.origin[1];
        double u = (cth * x + sth * y) / a, v = (-sth * x + cth * y) / a;
        umin = fmin(umin, u), umax = fmax(umax, u), vmin = fmin(vmin, v),
        vmax = fmax(vmax, v);
    }
    G.i0 = (int64_t)floor(umin) - 1, G.ni = (int64_t)ceil(umax) + 2 - G.i0;
    G.j0 = (int64_t)floor(vmin) - 1, G.nj = (int64_t)ceil(vmax) + 2 - G.j0;
    G.k0 = G.periodic ? 0 : -1, G.nk = G.periodic ? G.nz : G.nz + 2;
    size_t nmap = (size_t)(G.ni * G.nj * G.nk * nb);
    G.map = malloc(nmap * sizeof *G.map);
    int rc = NF_OK;
    nf_network *net = NULL;
    if (!G.map) {
        rc = nf_error(NF_ENOMEM, "lattice: out of memory for a map of %zu lattice sites",
                      nmap);
        goto done;
    }
    /* nodes: layers of cells j, then k, then i */
    int64_t n = 0;
    for (int64_t j = G.j0; j < G.j0 + G.nj; j++)
        for (int64_t k = G.k0; k < G.k0 + G.nk; k++)
            for (int64_t i = G.i0; i < G.i0 + G.ni; i++)
                for (int b = 0; b < nb; b++) {
                    double x[3];
                    position(&G, i, j, k, b, x);
                    *slot(&G, i, j, k, b) = inside(&G, x) ? n++ : -1;
                }
    /* strands: each bond of each node once */
    int64_t m = 0, wrapped = 0;
    for (int pass = 0; pass < 2; pass++) {
        m = 0;
        for (int64_t j = G.j0; j < G.j0 + G.nj; j++)
            for (int64_t k = G.k0; k < G.k0 + G.nk; k++)
                for (int64_t i = G.i0; i < G.i0 + G.ni; i++)
                    for (int e = 0; e < G.cell.n_bonds; e++) {
                        int64_t v = *slot(&G, i, j, k, G.cell.bond_from[e]);
                        double dz;
                        int64_t u = v < 0 ? -1 : neighbour(&G, i, j, k, e, &dz);
                        if (u < 0 || u == v) continue; /* a node's own image: no strand */
                        if (pass == 1) {
                            net->ends[2 * m] = v;
                            net->ends[2 * m + 1] = u;
                            if (net->offset) net->offset[3 * m + 2] = dz;
                        } else {
                            wrapped += dz != 0.0;
                        }
                        m++;
                    }
        if (pass == 0) {
            rc = nf_network_create(3, n, m, &net);
            if (rc >= 0 && wrapped) rc = nf_network_offsets_alloc(net);
            if (rc < 0) goto done;
        }
    }
    net->L0 = L0;
    net->h0 = G.h0;
    net->w0 = G.w0;
    net->t0 = G.t0;
    net->z_periodic = G.periodic;
    for (int64_t j = G.j0; j < G.j0 + G.nj; j++)
        for (int64_t k = G.k0; k < G.k0 + G.nk; k++)
            for (int64_t i = G.i0; i < G.i0 + G.ni; i++)
                for (int b = 0; b < nb; b++) {
                    int64_t v = *slot(&G, i, j, k, b);
                    if (v >= 0) position(&G, i, j, k, b, &net->X[3 * v]);
                }
    /* roles */
    const double band_y = angle0 ? G.tol : a - G.tol, band_x = a - G.tol;
    for (int64_t v = 0; v < n; v++) {
        double x = net->X[3 * v], y = net->X[3 * v + 1];
        uint8_t role = 0;
        if (y < band_y) role |= NF_NODE_BOTTOM;
        if (y > G.h0 - band_y) role |= NF_NODE_TOP;
        if (x < band_x) role |= NF_NODE_LEFT;
        if (x > G.w0 - band_x) role |= NF_NODE_RIGHT;
        net->role[v] = role;
    }
    net->y_crack = angle0 ? ((double)(p->layers / 2) + 0.5) * s
                          : nf_lattice_crack_plane_rotated(net, TOL_PLANE * a);
    nf_lattice_mark_crack(net, p->notch * G.w0);
    rc = nf_network_prune(&net);
    if (rc < 0) goto done;
    *out = net;
    net = NULL;
done:
    nf_network_destroy(&net);
    free(G.map);
    return rc;
}
