/* lattice3d.c - the 3D lattices and their pure-shear samples (lattice.h,
 * builders.h; methods.md §7).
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
 *   Orientation (nf_lattice3d_frame): the crack plane (h k l) is the
 *   sample's y plane, the front [u v w] its z axis, x = y cross z; the
 *   default (0 1 0), [0 0 1] may be turned about z by angle (a tilt takes
 *   angle 0). The sample repeats along z with the lattice vector a (u, v, w)
 *   (gcd-reduced): period a |[u v w]|, t0 = thickness periods.
 * Placement: atom 0 of cell (0,0,0) at the origin for the default orientation
 *   at angle 0 (atom layers at y = 0, s, 2s, ... with s the layer spacing a,
 *   a/2, a/4: whole layers at y = 0 and y = h0); otherwise the lattice is
 *   turned about (w0/2, h0/2, 0) and clipped, as in 2D. Periodic z faces:
 *   every node has 0 <= z < t0; a bond reaching beyond wraps by one period
 *   along [u v w] and its strand carries the offset +-t0 e_z; free z faces:
 *   the box is [0, t0] closed, both face layers included, and no strand
 *   wraps. A bond from a node to its own periodic image (simple cubic one
 *   cell thick: the bond along z) has the constant length t0 and no energy
 *   to vary: it is not made a strand.
 * Crack plane: default orientation, angle 0: y_crack = (floor(layers/2) + 1/2)
 *   s, midway between two atom layers (as for the triangular and square
 *   lattices); turned about z: h0/2 moved off any node level (sample_steps.c); a
 *   tilt: the widest gap between (h k l) atom planes nearest h0/2, with M
 *   counted across it in closed form (nf_lattice3d_tilted_crack).
 * Roles: BOTTOM y < band_y, TOP y > h0 - band_y, LEFT x < band_x, RIGHT
 *   x > w0 - band_x with band_x = a - tol (at angle 0: the first and last
 *   node of every row along x, all three lattices having row spacing a);
 *   band_y = tol for the default orientation at angle 0 (the edge layers),
 *   a - tol turned about z (no family of lattice planes containing z is
 *   spaced more than a apart); a tilt grips the outermost atomic layer of
 *   each face: its atom planes up to the first widest gap (tilt_bands).
 * Method: the sites of the box's cell range (swept along the two cube axes
 *   least aligned with z, and along the third only near the slab) hashed by
 *   (cell, basis atom), so a bond's end is found by lookup; memory in
 *   proportion to the nodes.
 * Validation: L0 > 0, layers >= 2, width_ratio > 0 with w0 >= 2a, thickness
 *   >= 1, z_faces periodic|free, finite angle (0 for a tilt), the front in
 *   the crack plane, notch in [0, 1), at most MAX_NODES nodes and MAX_INDEX
 *   cells along an axis. NF_EINVAL names network.<key>, the value and what
 *   is allowed; NF_ENOMEM; *out = NULL on failure.
 */
#include "geom/builders.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/memory.h"
#include "netfrac/status.h"

#define SQRT3     1.7320508075688772935
#define TOL_CLIP  1e-9 /* clipping tolerance / L0 */
#define TOL_PLANE 1e-6 /* node-on-plane distance / a, rotated crack plane */
#define MAX_NODES 2e8  /* 3D samples this big do not fit a direct solver */
#define MAX_INDEX (INT64_C(1) << 19) /* |cell index| < this: 20 bits each in a key */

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

/* Indices reduced by their gcd; 0 if all are zero. */
static int reduce3(const int in[3], int out[3]) {
    int g = 0;
    for (int p = 0; p < 3; p++) {
        int a = abs(in[p]), b = g;
        while (b) {
            int t = a % b;
            a = b, b = t;
        }
        g = a;
    }
    for (int p = 0; p < 3; p++)
        out[p] = g ? in[p] / g : 0;
    return g != 0;
}

/* The crack plane and front as given, all 0 meaning the default. */
static const int *plane_of(const nf_lattice_params *p) {
    static const int y_def[3] = {0, 1, 0};
    return p->plane[0] || p->plane[1] || p->plane[2] ? p->plane : y_def;
}
static const int *front_of(const nf_lattice_params *p) {
    static const int z_def[3] = {0, 0, 1};
    return p->front[0] || p->front[1] || p->front[2] ? p->front : z_def;
}

int nf_lattice3d_frame(const nf_lattice_params *p, double R[3][3], double *period) {
    const int *hkl = plane_of(p), *uvw = front_of(p);
    for (int q = 0; q < 3; q++)
        if (hkl[q] < -NF_INDEX_MAX || hkl[q] > NF_INDEX_MAX || uvw[q] < -NF_INDEX_MAX ||
            uvw[q] > NF_INDEX_MAX)
            return nf_error(NF_EINVAL,
                            "network.crack_plane = '%d %d %d', network.crack_front = '%d %d "
                            "%d': indices must be in [-%d, %d]",
                            hkl[0], hkl[1], hkl[2], uvw[0], uvw[1], uvw[2], NF_INDEX_MAX,
                            NF_INDEX_MAX);
    int n[3], t[3];
    reduce3(hkl, n);
    reduce3(uvw, t);
    const long long dot = (long long)n[0] * t[0] + (long long)n[1] * t[1] +
                          (long long)n[2] * t[2];
    if (dot != 0)
        return nf_error(NF_EINVAL,
                        "network.crack_front = '%d %d %d' with network.crack_plane = "
                        "'%d %d %d': the front must lie in the crack plane (h u + k v + "
                        "l w = %lld, must be 0)",
                        uvw[0], uvw[1], uvw[2], hkl[0], hkl[1], hkl[2], dot);
    if (!isfinite(p->angle))
        return nf_error(NF_EINVAL, "network.angle = %g: must be a finite angle [degrees]",
                        p->angle);
    if (!nf_lattice_about_z(p) && fmod(p->angle, 360.0) != 0.0)
        return nf_error(NF_EINVAL,
                        "network.angle = %g with network.crack_plane = '%d %d %d', "
                        "network.crack_front = '%d %d %d': a tilted lattice takes angle 0 "
                        "(the plane and front fix the orientation; angle turns the default "
                        "one about z)",
                        p->angle, hkl[0], hkl[1], hkl[2], uvw[0], uvw[1], uvw[2]);
    double y[3], z[3], x[3], ny = 0, nz = 0;
    for (int q = 0; q < 3; q++)
        ny += (double)n[q] * n[q], nz += (double)t[q] * t[q];
    for (int q = 0; q < 3; q++)
        y[q] = n[q] / sqrt(ny), z[q] = t[q] / sqrt(nz);
    x[0] = y[1] * z[2] - y[2] * z[1]; /* x = y cross z */
    x[1] = y[2] * z[0] - y[0] * z[2];
    x[2] = y[0] * z[1] - y[1] * z[0];
    const double th = fmod(p->angle, 360.0) * (M_PI / 180.0), c = cos(th), s = sin(th);
    for (int q = 0; q < 3; q++) { /* R = Rz(angle) R0, R0's rows x, y, z */
        R[0][q] = c * x[q] - s * y[q];
        R[1][q] = s * x[q] + c * y[q];
        R[2][q] = z[q];
    }
    *period = nf_lattice_cube_edge(p->kind, p->L0) * sqrt(nz);
    return NF_OK;
}

void nf_lattice3d_cell(nf_lattice_kind kind, double L0, const double R[3][3],
                       nf_lattice_cell *cell) {
    memset(cell, 0, sizeof *cell);
    double basis[NF_LATTICE_MAX_BASIS][3], vec[NF_LATTICE_MAX_BONDS][3];
    int from[NF_LATTICE_MAX_BONDS], nb;
    int nbond = cell_units(kind, basis, vec, from, &nb);
    if (nbond == 0) return;
    const double a = nf_lattice_cube_edge(kind, L0);
    cell->dim = 3;
    cell->n_basis = nb;
    cell->n_bonds = nbond;
    double e1[3], e2[3], e3[3]; /* the cube edges in the sample frame */
    for (int p = 0; p < 3; p++)
        e1[p] = a * R[p][0], e2[p] = a * R[p][1], e3[p] = a * R[p][2];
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

/* Where the sample of a tilted lattice is placed: atom 0 of cell (0, 0, 0)
 * at origin = c - R c, c = (w0/2, h0/2, 0) (turned about the box centre). */
static void tilted_origin(const double R[3][3], double w0, double h0, double origin[3]) {
    const double c[3] = {0.5 * w0, 0.5 * h0, 0.0};
    for (int q = 0; q < 3; q++)
        origin[q] = c[q] - (R[q][0] * c[0] + R[q][1] * c[1] + R[q][2] * c[2]);
}

static int cmp_double(const void *x, const void *y) {
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* The atom planes parallel to a tilt's (h k l): heights lev[0..m) in one
 * spacing D of the cubic lattice's (h k l) planes (they repeat every D),
 * sorted, and the widest gap between neighbours. */
typedef struct planes {
    double D, widest, eps;
    double lev[NF_LATTICE_MAX_BASIS];
    int m;
} planes;

static double gap_above(const planes *L, int i) { /* from lev[i] to the next */
    return (i + 1 < L->m ? L->lev[i + 1] : L->lev[0] + L->D) - L->lev[i];
}

static int tilt_planes(const nf_lattice_params *p, nf_lattice_cell *cell, double origin[3],
                       planes *L) {
    double R[3][3], period;
    NF_TRY(nf_lattice3d_frame(p, R, &period));
    int n[3];
    reduce3(plane_of(p), n);
    nf_lattice3d_cell(p->kind, p->L0, R, cell);
    const double a = nf_lattice_cube_edge(p->kind, p->L0);
    L->D = a / sqrt((double)(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]));
    L->eps = TOL_PLANE * a;
    const double h0 = (double)p->layers * nf_lattice_layer_spacing(p->kind, p->L0);
    tilted_origin(R, p->width_ratio * h0, h0, origin);
    double lev[NF_LATTICE_MAX_BASIS];
    int nl = 0;
    for (int b = 0; b < cell->n_basis; b++) {
        double y = origin[1] + cell->basis[b][1];
        lev[nl++] = y - L->D * floor(y / L->D);
    }
    qsort(lev, (size_t)nl, sizeof *lev, cmp_double);
    L->m = 0; /* merged */
    for (int i = 0; i < nl; i++)
        if (L->m == 0 || lev[i] - L->lev[L->m - 1] > L->eps) L->lev[L->m++] = lev[i];
    if (L->m > 1 && L->lev[L->m - 1] - L->lev[0] > L->D - L->eps) L->m--; /* lev[0] + D */
    L->widest = 0.0;
    for (int i = 0; i < L->m; i++)
        L->widest = fmax(L->widest, gap_above(L, i));
    return NF_OK;
}

int nf_lattice3d_tilted_crack(const nf_lattice_params *p, double *y_crack, double *M) {
    nf_lattice_cell cell;
    double origin[3];
    planes L;
    NF_TRY(tilt_planes(p, &cell, origin, &L));
    const double h0 = (double)p->layers * nf_lattice_layer_spacing(p->kind, p->L0);
    double best = -1.0, yc = 0.5 * h0;
    for (int i = 0; i < L.m; i++) { /* a widest gap, the one nearest h0/2 */
        double gap = gap_above(&L, i);
        if (gap < L.widest - L.eps) continue;
        double mid = L.lev[i] + 0.5 * gap;
        double y = mid + L.D * round((0.5 * h0 - mid) / L.D);
        if (best < 0 || fabs(y - 0.5 * h0) < best) best = fabs(y - 0.5 * h0), yc = y;
    }
    /* strands across y = yc per unit area: bond b from atom planes y_f + k D
     * crosses it for the k with y_f + k D between yc - d_y and yc */
    double count = 0.0;
    for (int b = 0; b < cell.n_bonds; b++) {
        double yf = origin[1] + cell.basis[cell.bond_from[b]][1], dy = cell.d[b][1];
        double lo = yc - fmax(dy, 0.0), hi = yc - fmin(dy, 0.0);
        count += floor((hi - yf) / L.D) - floor((lo - yf) / L.D);
    }
    *y_crack = yc;
    *M = count * L.D / cell.area;
    return NF_OK;
}

/* The grips of a tilt: the outermost atomic layer of each face, its atom
 * planes up to the first widest gap. Nodes with y < *lo are BOTTOM, with
 * y > *hi TOP. */
static void tilt_bands(const nf_lattice_params *p, double h0, double tol, double *lo,
                       double *hi) {
    nf_lattice_cell cell;
    double origin[3];
    planes L;
    if (tilt_planes(p, &cell, origin, &L) < 0) return; /* validated before */
    /* the lowest plane in the box, then up while the gap above is narrower */
    int i = 0;
    double y = INFINITY;
    for (int k = 0; k < L.m; k++) {
        double yk = L.lev[k] + L.D * ceil((-tol - L.lev[k]) / L.D);
        if (yk < y) y = yk, i = k;
    }
    for (int step = 0; step < L.m && gap_above(&L, i) < L.widest - L.eps; step++) {
        y += gap_above(&L, i);
        i = (i + 1) % L.m;
    }
    *lo = y + L.eps;
    /* the highest plane in the box, then down while the gap below is narrower */
    y = -INFINITY;
    for (int k = 0; k < L.m; k++) {
        double yk = L.lev[k] + L.D * floor((h0 + tol - L.lev[k]) / L.D);
        if (yk > y) y = yk, i = k;
    }
    for (int step = 0; step < L.m; step++) {
        int below = (i + L.m - 1) % L.m;
        double g = gap_above(&L, below);
        if (g >= L.widest - L.eps) break;
        y -= g;
        i = below;
    }
    *hi = y - L.eps;
}

static int validate(const nf_lattice_params *p, double R[3][3], double *period) {
    NF_TRY(nf_lattice_check_sample(p));
    NF_TRY(nf_lattice3d_frame(p, R, period));
    if (p->thickness < 1)
        return nf_error(NF_EINVAL,
                        "network.thickness = %lld: must be an integer >= 1 (periods "
                        "along z)",
                        (long long)p->thickness);
    if (p->z_faces != NF_Z_PERIODIC && p->z_faces != NF_Z_FREE)
        return nf_error(NF_EINVAL, "network.z_faces = %d: allowed periodic, free",
                        p->z_faces);
    const double a = nf_lattice_cube_edge(p->kind, p->L0);
    const double h0 = (double)p->layers * nf_lattice_layer_spacing(p->kind, p->L0);
    const double w0 = p->width_ratio * h0, t0 = (double)p->thickness * *period;
    if (w0 < 2 * a)
        return nf_error(NF_EINVAL,
                        "network.width_ratio = %g: w0 = %g must span at least two cube "
                        "cells (width_ratio >= %g for %lld layers)",
                        p->width_ratio, w0, 2 * a / h0, (long long)p->layers);
    nf_lattice_cell cell;
    nf_lattice3d_cell(p->kind, p->L0, R, &cell);
    double est = (w0 + 2 * a) * (h0 + 2 * a) * (t0 + a) / cell.area * cell.n_basis;
    double span = (w0 + h0 + t0) / a + 8; /* cells along any axis, at most */
    if (span > (double)MAX_INDEX)
        return nf_error(NF_EINVAL,
                        "network.layers = %lld, network.width_ratio = %g: the sample spans "
                        "about %.3g cube cells, more than the %lld a 3D sample may span",
                        (long long)p->layers, p->width_ratio, span, (long long)MAX_INDEX);
    if (est > MAX_NODES)
        return nf_error(NF_EINVAL,
                        "network.layers = %lld, network.width_ratio = %g, "
                        "network.thickness = %lld: about %.3g nodes, more than the %.0e "
                        "a 3D sample may have",
                        (long long)p->layers, p->width_ratio, (long long)p->thickness,
                        est, MAX_NODES);
    /* what it will need in memory, before anything is allocated */
    double t_nodes = t0 + (p->z_faces == NF_Z_FREE ? a : 0.0);
    double nodes = (w0 + 0.5 * a) * (h0 + 0.5 * a) * t_nodes / cell.area * cell.n_basis;
    double free_frac = (double)(p->layers - 1) / (double)(p->layers + 1); /* not gripped */
    double shape[3] = {w0, free_frac * h0, t_nodes};
    nf_memory_need need;
    nf_memory_sample(3, nodes, nodes * cell.n_bonds / cell.n_basis, free_frac, shape,
                     &need);
    char keys[200];
    snprintf(keys, sizeof keys,
             "network.layers = %lld, network.width_ratio = %g, network.thickness = %lld "
             "(network.lattice = %s)",
             (long long)p->layers, p->width_ratio, (long long)p->thickness,
             nf_lattice_name(p->kind));
    return nf_memory_check(&need, keys);
}

/* The sites of the box: the placed lattice, its nodes hashed by (cell,
 * basis atom). */
typedef struct sites {
    nf_lattice_cell cell;
    double origin[3];
    double w0, h0, t0, tol;
    int periodic;
    int64_t wrap[3]; /* cell translation of one period t0 along z */
    uint64_t *key;   /* open addressing, EMPTY or a packed site */
    int64_t *node;
    size_t mask;
} sites;

#define EMPTY UINT64_MAX

static uint64_t pack(const int64_t n[3], int b) {
    uint64_t k = 0;
    for (int p = 0; p < 3; p++)
        k = (k << 20) | (uint64_t)(n[p] + MAX_INDEX);
    return (k << 3) | (uint64_t)b;
}

static size_t hash(uint64_t k) { /* splitmix64's finaliser */
    k ^= k >> 30, k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27, k *= 0x94d049bb133111ebULL;
    return (size_t)(k ^ (k >> 31));
}

/* The slot of key k: where it is, or the empty slot where it goes. */
static size_t find(const sites *S, uint64_t k) {
    size_t q = hash(k) & S->mask;
    while (S->key[q] != EMPTY && S->key[q] != k)
        q = (q + 1) & S->mask;
    return q;
}

static void position(const sites *S, const int64_t n[3], int b, double *x) {
    const nf_lattice_cell *c = &S->cell;
    for (int p = 0; p < 3; p++)
        x[p] = S->origin[p] + c->basis[b][p] + (double)n[0] * c->a1[p] +
               (double)n[1] * c->a2[p] + (double)n[2] * c->a3[p];
}

static int inside(const sites *S, const double *x) {
    const double t = S->tol;
    int z_ok = S->periodic ? (x[2] >= -t && x[2] < S->t0 - t)
                           : (x[2] >= -t && x[2] <= S->t0 + t);
    return x[0] >= -t && x[0] <= S->w0 + t && x[1] >= -t && x[1] <= S->h0 + t && z_ok;
}

/* Visit every site inside the box: cells over the box's range along the two
 * cube axes least aligned with z, and along the third (|R[2][c]| >= 1/sqrt3)
 * only those within 2a of the slab. visit returns < 0 to stop. */
typedef int (*site_fn)(sites *S, const int64_t n[3], int b, const double *x, void *ctx);

static int for_sites(sites *S, const double R[3][3], double a, site_fn visit, void *ctx) {
    int cz = 0;
    for (int c = 1; c < 3; c++)
        if (fabs(R[2][c]) > fabs(R[2][cz])) cz = c;
    const int ca = cz == 0 ? 1 : 0, cb = cz == 2 ? 1 : 2;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int q = 0; q < 8; q++) { /* box corners in cell coordinates */
        double y[3] = {(q & 1 ? S->w0 : 0.0) - S->origin[0],
                       (q & 2 ? S->h0 : 0.0) - S->origin[1],
                       (q & 4 ? S->t0 : 0.0) - S->origin[2]};
        for (int c = 0; c < 3; c++) {
            double u = (R[0][c] * y[0] + R[1][c] * y[1] + R[2][c] * y[2]) / a;
            lo[c] = fmin(lo[c], u), hi[c] = fmax(hi[c], u);
        }
    }
    const double rz = a * R[2][cz];
    int64_t n[3];
    for (n[ca] = (int64_t)floor(lo[ca]) - 2; n[ca] <= (int64_t)ceil(hi[ca]) + 2; n[ca]++)
        for (n[cb] = (int64_t)floor(lo[cb]) - 2; n[cb] <= (int64_t)ceil(hi[cb]) + 2;
             n[cb]++) {
            double z0 = S->origin[2] + a * (R[2][ca] * (double)n[ca] +
                                            R[2][cb] * (double)n[cb]);
            double k1 = (-2 * a - z0) / rz, k2 = (S->t0 + 2 * a - z0) / rz;
            int64_t klo = (int64_t)floor(fmin(k1, k2)), khi = (int64_t)ceil(fmax(k1, k2));
            for (n[cz] = klo; n[cz] <= khi; n[cz]++)
                for (int b = 0; b < S->cell.n_basis; b++) {
                    double x[3];
                    position(S, n, b, x);
                    if (inside(S, x)) NF_TRY(visit(S, n, b, x, ctx));
                }
        }
    return NF_OK;
}

static int count_site(sites *S, const int64_t n[3], int b, const double *x, void *ctx) {
    (void)S, (void)n, (void)b, (void)x;
    ++*(int64_t *)ctx;
    return NF_OK;
}

typedef struct placing {
    double *X; /* 3 per node */
    int64_t next;
    int64_t *cell_of; /* 4 per node: the cell (3) and basis atom */
} placing;

static int place_site(sites *S, const int64_t n[3], int b, const double *x, void *ctx) {
    placing *P = ctx;
    const int64_t v = P->next++;
    const uint64_t k = pack(n, b);
    const size_t q = find(S, k);
    S->key[q] = k;
    S->node[q] = v;
    memcpy(&P->X[3 * v], x, 3 * sizeof *x);
    for (int p = 0; p < 3; p++)
        P->cell_of[4 * v + p] = n[p];
    P->cell_of[4 * v + 3] = b;
    return NF_OK;
}

/* Node at the end of bond e of node v (in cell n), wrapped in z when
 * periodic; its z offset in *dz. -1 if outside. */
static int64_t neighbour(const sites *S, const double *X, int64_t v, const int64_t n[3],
                         int e, double *dz) {
    const nf_lattice_cell *c = &S->cell;
    int64_t m[3] = {n[0] + c->bond_di[e], n[1] + c->bond_dj[e], n[2] + c->bond_dk[e]};
    *dz = 0.0;
    if (S->periodic) {
        double z = X[3 * v + 2] + c->d[e][2];
        int64_t w = (int64_t)floor((z + S->tol) / S->t0);
        for (int p = 0; p < 3; p++)
            m[p] -= w * S->wrap[p];
        *dz = (double)w * S->t0;
    }
    for (int p = 0; p < 3; p++)
        if (m[p] <= -MAX_INDEX || m[p] >= MAX_INDEX) return -1;
    const size_t q = find(S, pack(m, c->bond_to[e]));
    return S->key[q] == EMPTY ? -1 : S->node[q];
}

int nf_lattice3d_build(const nf_lattice_params *p, nf_network **out) {
    *out = NULL;
    double R[3][3], period;
    NF_TRY(validate(p, R, &period));
    sites S;
    memset(&S, 0, sizeof S);
    const double L0 = p->L0, a = nf_lattice_cube_edge(p->kind, L0);
    const double s = nf_lattice_layer_spacing(p->kind, L0);
    const int plain = nf_lattice_about_z(p) && fmod(p->angle, 360.0) == 0.0;
    nf_lattice3d_cell(p->kind, L0, R, &S.cell);
    S.h0 = (double)p->layers * s;
    S.w0 = p->width_ratio * S.h0;
    S.t0 = (double)p->thickness * period;
    S.tol = TOL_CLIP * L0;
    S.periodic = p->z_faces == NF_Z_PERIODIC;
    {
        int t[3];
        reduce3(front_of(p), t);
        for (int q = 0; q < 3; q++)
            S.wrap[q] = p->thickness * t[q];
    }
    if (!plain) tilted_origin(R, S.w0, S.h0, S.origin);
    int64_t n = 0;
    nf_network *net = NULL;
    placing P = {NULL, 0, NULL};
    int rc = for_sites(&S, R, a, count_site, &n);
    if (rc < 0) return rc;
    size_t cap = 16;
    while (cap < 2 * (size_t)n)
        cap *= 2;
    S.mask = cap - 1;
    S.key = malloc(cap * sizeof *S.key);
    S.node = malloc(cap * sizeof *S.node);
    P.cell_of = malloc(4 * (size_t)(n ? n : 1) * sizeof *P.cell_of);
    P.X = malloc(3 * (size_t)(n ? n : 1) * sizeof *P.X);
    if (!S.key || !S.node || !P.cell_of || !P.X) {
        rc = nf_error(NF_ENOMEM, "lattice: out of memory for %lld lattice sites",
                      (long long)n);
        goto done;
    }
    for (size_t q = 0; q < cap; q++)
        S.key[q] = EMPTY;
    /* strands: each bond of each node once; counted, then made */
    for_sites(&S, R, a, place_site, &P);
    int64_t m = 0, wrapped = 0;
    for (int pass = 0; pass < 2; pass++) {
        m = 0;
        for (int64_t v = 0; v < n; v++) {
            const int64_t *nc = &P.cell_of[4 * v];
            for (int e = 0; e < S.cell.n_bonds; e++) {
                if (S.cell.bond_from[e] != nc[3]) continue;
                double dz;
                int64_t u = neighbour(&S, P.X, v, nc, e, &dz);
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
        }
        if (pass == 0) {
            rc = nf_network_create(3, n, m, &net);
            if (rc >= 0 && wrapped) rc = nf_network_offsets_alloc(net);
            if (rc < 0) goto done;
            memcpy(net->X, P.X, 3 * (size_t)n * sizeof *P.X);
        }
    }
    net->L0 = L0;
    net->h0 = S.h0;
    net->w0 = S.w0;
    net->t0 = S.t0;
    net->z_periodic = S.periodic;
    /* roles (a tilt grips the outermost atomic layer of each face) */
    const double band_y = plain ? S.tol : a - S.tol, band_x = a - S.tol;
    double grip_lo = band_y, grip_hi = S.h0 - band_y;
    if (!nf_lattice_about_z(p)) tilt_bands(p, S.h0, S.tol, &grip_lo, &grip_hi);
    for (int64_t v = 0; v < n; v++) {
        double x = net->X[3 * v], y = net->X[3 * v + 1];
        uint8_t role = 0;
        if (y < grip_lo) role |= NF_NODE_BOTTOM;
        if (y > grip_hi) role |= NF_NODE_TOP;
        if (x < band_x) role |= NF_NODE_LEFT;
        if (x > S.w0 - band_x) role |= NF_NODE_RIGHT;
        net->role[v] = role;
    }
    if (plain) {
        net->y_crack = ((double)(p->layers / 2) + 0.5) * s;
    } else if (nf_lattice_about_z(p)) {
        net->y_crack = nf_lattice_crack_plane_rotated(net, TOL_PLANE * a);
    } else {
        double M;
        nf_lattice3d_tilted_crack(p, &net->y_crack, &M);
    }
    rc = nf_lattice_finish(&net, p->notch * S.w0, out);
done:
    nf_network_destroy(&net);
    free(S.key);
    free(S.node);
    free(P.cell_of);
    free(P.X);
    return rc;
}
