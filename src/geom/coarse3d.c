/* coarse3d.c - coarse-grained 3D samples: a periodic slab one cube cell
 * thick, coarse-grained in x and y (coarse.h; methods.md §7).
 *
 * Why a one-cell slab: with periodic z faces the equilibrium is invariant
 * under the z-translation by one cube edge a (measured: the answer does not
 * depend on network.thickness, tests/test_puretest.c), so a slab of period a
 * holds the whole answer. A coarse strand of level l (m = 2^l) stands for m
 * fine strands in series; a coarse cell of edge m a in x and y replaces
 * m^2 fine cells of the slab, so its strands carry F(L) = m f(L/m) (weight
 * w = m: m^(d-1) = m^2 in parallel in a cube of edge m a, of which the slab
 * of thickness a holds 1/m). Under an affine deformation each coarse cell
 * then has exactly the energy of the m^2 fine cells it replaces.
 *
 * simple_cubic: the periodic slab is the square lattice of spacing a in x-y
 *   with the z strands joining a node to its own image (constant length a, no
 *   energy, dropped): the 2D square coarse network (coarse.c), lifted to z = 0.
 * bcc and diamond: the square cell tree of coarse.c (edge m a per leaf; 2:1
 *   balance; cells that cross a side or a grip are refined, a cell whose edge
 *   lies on one keeps its level) filled with the kind's cubic cell scaled by
 *   m, each atom one node of the slab (the atoms of a cubic cell stand in
 *   distinct x-y columns) and each bond a strand whose z component is the
 *   scaled bond's (carried by the offset). Every strand belongs to one leaf,
 *   so no weights are shared and the patch test is exact by construction.
 *   bcc: the 4 corners and the body centre; the centre is joined to each
 *   corner by two strands, with z components +-m a/2 (the two corners above
 *   and below, one node in the slab). diamond: the fcc atoms at the corners,
 *   edge midpoints and face centre of the leaf's x-y square, and the four
 *   atoms f + (1/4,1/4,1/4) m a inside it (a star centre each, as in the
 *   coarse honeycomb), each joined to its four fcc neighbours in the leaf
 *   (z components +-m a/4). Coarse nodes are fine lattice sites in x-y (the
 *   inner atoms of a coarse leaf, m >= 2, stand on fine fcc columns); bcc
 *   nodes sit at their site's z, diamond nodes all at z = 0 (site_z). A node of a finer
 * leaf at the midpoint of a coarser leaf's boundary segment (bcc: an edge; diamond: half
 * an edge, between a corner and the edge midpoint) is a hanging node tied to that
 * segment's ends. The cells on the crack plane behind the tip are fine
 *   (nf_coarse_square_leaves), so no coarse cell is cut by the notch: a tie
 *   across it would bridge the crack, and a skipped tie would leave a loose,
 *   floppy node.
 * Roles, crack plane, notch and pruning as in lattice3d.c: LEFT/RIGHT are
 * the nodes within a of a side (where a coarse cell meets the side, its
 * corners on it; the fine lattice also holds its first centres).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/memory.h"
#include "geom/builders.h"
#include "netfrac/coarse.h"
#include "netfrac/status.h"

#define TOL 1e-9 /* position tolerance / a */

static int validate(const nf_lattice_params *p) {
    if (p->kind != NF_LATTICE_SIMPLE_CUBIC && p->kind != NF_LATTICE_BCC &&
        p->kind != NF_LATTICE_DIAMOND)
        return nf_error(NF_EINVAL, "network.lattice = %s: not a 3D lattice",
                        nf_lattice_name(p->kind));
    if (p->z_faces != NF_Z_PERIODIC)
        return nf_error(
            NF_EINVAL, "network.z_faces = free with network.coarse = auto: the coarse 3D "
                       "sample is a periodic slab (network.z_faces = periodic)");
    if (p->thickness != 1)
        return nf_error(
            NF_EINVAL,
            "network.thickness = %lld with network.coarse = auto: the coarse 3D "
            "slab is one cube cell thick (a periodic answer does not depend on "
            "the thickness); set network.thickness = 1",
            (long long)p->thickness);
    if (fmod(p->angle, 360.0) != 0.0)
        return nf_error(NF_EINVAL,
                        "network.angle = %g with network.coarse = auto: coarse-graining "
                        "needs angle 0 (rotated lattices: network.coarse = off)",
                        p->angle);
    if (!nf_lattice_about_z(p))
        return nf_error(NF_EINVAL,
                        "network.crack_plane = '%d %d %d', network.crack_front = '%d %d "
                        "%d' with network.coarse = auto: coarse-graining needs the "
                        "default orientation (0 1 0), [0 0 1] (tilted lattices: "
                        "network.coarse = off)",
                        p->plane[0], p->plane[1], p->plane[2], p->front[0], p->front[1],
                        p->front[2]);
    return NF_OK;
}

/* simple cubic: the square coarse network lifted to 3D. */
static int build_simple_cubic(const nf_lattice_params *p, const nf_coarse_params *cp,
                              nf_network **out) {
    nf_lattice_params q = *p;
    q.kind = NF_LATTICE_SQUARE;
    nf_network *flat = NULL;
    NF_TRY(nf_coarse2d_build(&q, cp, &flat));
    nf_network *net = NULL;
    int rc = nf_network_create(3, flat->n_nodes, flat->n_strands, &net);
    if (rc < 0) {
        nf_network_destroy(&flat);
        return rc;
    }
    for (int64_t i = 0; i < flat->n_nodes; i++) {
        net->X[3 * i] = flat->X[2 * i], net->X[3 * i + 1] = flat->X[2 * i + 1];
        net->role[i] = flat->role[i];
    }
    memcpy(net->master, flat->master, 2 * (size_t)flat->n_nodes * sizeof *net->master);
    nf__network_copy_strands(net, flat);
    net->L0 = flat->L0, net->h0 = flat->h0, net->w0 = flat->w0;
    net->y_crack = flat->y_crack, net->n_notched = flat->n_notched;
    net->t0 = p->L0; /* a = L0 */
    net->z_periodic = 1;
    nf_network_destroy(&flat);
    *out = net;
    return NF_OK;
}

/* ---- bcc and diamond -------------------------------------------------------- */

/* A leaf's cubic cell, in grid units of a/q (the leaf's edge is q m units):
 * node offsets (times m) from the leaf's lower-left corner, strands between
 * them with the z component of the bond (times m, in units of a), and the
 * boundary segments whose midpoints are tied where a finer leaf meets it. */
#define CELL_MAX_NODES 13
#define CELL_MAX_BONDS 16
#define CELL_MAX_SEGS  8
typedef struct cell_fill {
    int q;
    int n_nodes, n_bonds, n_segs;
    int node[CELL_MAX_NODES][2];
    int bond[CELL_MAX_BONDS][2];
    double bond_dz[CELL_MAX_BONDS];
    int seg[CELL_MAX_SEGS][2]; /* node indices of a segment's ends */
} cell_fill;

static void fill_of(nf_lattice_kind kind, cell_fill *F) {
    memset(F, 0, sizeof *F);
    if (kind == NF_LATTICE_BCC) { /* corners 0-3 (counter-clockwise), centre 4 */
        static const int nd[5][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}};
        F->q = 2, F->n_nodes = 5;
        memcpy(F->node, nd, sizeof nd);
        for (int v = 0; v < 4; v++)
            for (int sgn = 0; sgn < 2; sgn++) {
                int b = F->n_bonds++;
                F->bond[b][0] = 4, F->bond[b][1] = v, F->bond_dz[b] = sgn ? 0.5 : -0.5;
            }
        F->n_segs = 4;
        for (int v = 0; v < 4; v++)
            F->seg[v][0] = v, F->seg[v][1] = (v + 1) % 4;
        return;
    }
    /* diamond: fcc atoms on the 3 x 3 half-grid (node 3 i + j at (2i, 2j)),
     * inner atoms g = f + (1,1,1)/4 at (1,1), (1,3), (3,1), (3,3) with z
     * 1/4, 3/4, 3/4, 1/4; bonds g -> g - v/4 */
    static const int g[4][2] = {{1, 1}, {1, 3}, {3, 1}, {3, 3}};
    static const int v4[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    F->q = 4, F->n_nodes = 13;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            F->node[3 * i + j][0] = 2 * i, F->node[3 * i + j][1] = 2 * j;
    for (int k = 0; k < 4; k++) {
        F->node[9 + k][0] = g[k][0], F->node[9 + k][1] = g[k][1];
        for (int v = 0; v < 4; v++) {
            int fx = g[k][0] - v4[v][0], fy = g[k][1] - v4[v][1];
            int b = F->n_bonds++;
            F->bond[b][0] = 9 + k, F->bond[b][1] = 3 * (fx / 2) + fy / 2;
            F->bond_dz[b] = -0.25 * v4[v][2];
        }
    }
    static const int ring[9] = {0, 3, 6, 7, 8, 5, 2, 1, 0}; /* the boundary */
    F->n_segs = 8;
    for (int k = 0; k < 8; k++)
        F->seg[k][0] = ring[k], F->seg[k][1] = ring[k + 1];
}

/* z of the node at grid point (P, Q) [units of a]: bcc (q = 2) fine centres
 * (odd) at 1/2, the rest at 0 (a hanging node is a corner, at z = 0 like
 * the corners it is tied to). Diamond (q = 4): every node at z = 0, the bond
 * z components all in the offsets: a hanging fcc node at a quarter point of
 * a coarse edge sits on a fine column whose z differs by a/2 from its
 * masters', and a tie of positions would shift it. */
static double site_z(int q, int64_t P) {
    return q == 2 && (P & 1) ? 0.5 : 0.0;
}

/* Sites of the grid (P, Q) of spacing a/q. */
typedef struct sites {
    int64_t P0, Q0, nP, nQ; /* the index box */
    int64_t *node;          /* node of (P, Q) or -1 */
} sites;

static int64_t *site(sites *S, int64_t P, int64_t Q) {
    if (P < S->P0 || P >= S->P0 + S->nP || Q < S->Q0 || Q >= S->Q0 + S->nQ) return NULL;
    return &S->node[(Q - S->Q0) * S->nP + (P - S->P0)];
}

typedef struct strands {
    int64_t n, cap;
    int64_t *ends;
    int *level;
    double *dz; /* z component of the strand vector / a */
} strands;

static int strand_add(strands *T, int64_t a, int64_t b, int level, double dz) {
    if (T->n == T->cap) {
        int64_t cap = T->cap ? 2 * T->cap : 4096;
        int64_t *e = realloc(T->ends, 2 * (size_t)cap * sizeof *e);
        if (!e) return NF_ENOMEM;
        T->ends = e;
        int *l = realloc(T->level, (size_t)cap * sizeof *l);
        if (!l) return NF_ENOMEM;
        T->level = l;
        double *z = realloc(T->dz, (size_t)cap * sizeof *z);
        if (!z) return NF_ENOMEM;
        T->dz = z;
        T->cap = cap;
    }
    T->ends[2 * T->n] = a, T->ends[2 * T->n + 1] = b;
    T->level[T->n] = level, T->dz[T->n] = dz;
    T->n++;
    return NF_OK;
}

/* The slab in units of the cube edge a: its cell fill, height, width and
 * crack plane (between two atom layers). */
typedef struct slab {
    cell_fill F;
    int q;
    double a, H, W, y_crack;
} slab;

static void slab_of(const nf_lattice_params *p, slab *g) {
    fill_of(p->kind, &g->F);
    g->q = g->F.q;
    g->a = nf_lattice_cube_edge(p->kind, p->L0);
    const double s = nf_lattice_layer_spacing(p->kind, p->L0) / g->a;
    g->H = s * (double)p->layers, g->W = p->width_ratio * g->H;
    g->y_crack = s * ((double)(p->layers / 2) + 0.5);
}

/* The leaves of the square layout over the slab, once the memory they will
 * take is known to fit: per leaf, bcc 2 nodes (4 shared corners, the centre)
 * and 8 strands, diamond 8 nodes (corners, edge midpoints, the face centre, 4
 * inner atoms) and 16 strands; the site grid, 8 bytes a point of the box the
 * leaves span (the sample and its level-0 sides). */
static int grow_leaves(const nf_lattice_params *p, const nf_coarse_params *cp,
                       const slab *g, nf_coarse_leaf **L, int64_t *nL) {
    nf_coarse_params tree = *cp; /* the tree's unit is a; fine_radius is in L0 */
    tree.fine_radius = cp->fine_radius * p->L0 / g->a;
    char keys[300];
    snprintf(keys, sizeof keys,
             "network.layers = %lld, network.width_ratio = %g with network.coarse = auto "
             "(network.lattice = %s, network.coarse_fine_radius = %g, "
             "network.coarse_level_width = %g, network.coarse_max_level = %lld)",
             (long long)p->layers, p->width_ratio, nf_lattice_name(p->kind),
             cp->fine_radius, cp->level_width, (long long)cp->max_level);
    const int bcc = p->kind == NF_LATTICE_BCC;
    const double grid = 8.0 * ((g->W + 2) * g->q + 1) * ((g->H + 2) * g->q + 1);
    const char *what;
    double lim = nf_memory_limit(&what);
    if (grid > lim)
        return nf_error(NF_EINVAL,
                        "%s: the coarse builder's grid of sites (8 bytes for each site "
                        "of the fine lattice in x-y) would take about %.4g GB, more than "
                        "the %.4g GB of %s; refused before building it (make the sample "
                        "smaller)",
                        keys, grid / 1e9, lim / 1e9, what);
    const nf_coarse_budget budget = {3, bcc ? 2.0 : 8.0, bcc ? 4.0 : 2.0, grid, keys};
    return nf_coarse_square_leaves(g->W, g->H, cp->tip_fraction * g->W, g->y_crack, &tree,
                                   &budget, L, nL);
}

/* The site box the leaves span, every site without a node (-1); 0 when out
 * of memory. */
static int site_box(sites *S, const nf_coarse_leaf *L, int64_t nL, int q) {
    int64_t Pmin = INT64_MAX, Pmax = INT64_MIN, Qmin = INT64_MAX, Qmax = INT64_MIN;
    for (int64_t k = 0; k < nL; k++) {
        int64_t e = q * (INT64_C(1) << L[k].level); /* leaf edge in grid units */
        Pmin = L[k].i * e < Pmin ? L[k].i * e : Pmin;
        Pmax = (L[k].i + 1) * e > Pmax ? (L[k].i + 1) * e : Pmax;
        Qmin = L[k].j * e < Qmin ? L[k].j * e : Qmin;
        Qmax = (L[k].j + 1) * e > Qmax ? (L[k].j + 1) * e : Qmax;
    }
    S->P0 = Pmin, S->Q0 = Qmin, S->nP = Pmax - Pmin + 1, S->nQ = Qmax - Qmin + 1;
    S->node = malloc((size_t)(S->nP * S->nQ) * sizeof *S->node);
    if (!S->node) return 0;
    for (int64_t k = 0; k < S->nP * S->nQ; k++)
        S->node[k] = -1;
    return 1;
}

/* Nodes: the atoms of the leaves inside the sample, numbered in a first
 * pass, placed (*X, size 3 nN) in a second; *master (size 2 nN) all -1. 0 when
 * out of memory. */
static int place_nodes(const slab *g, sites *S, const nf_coarse_leaf *L, int64_t nL,
                       double **X, int64_t **master, int64_t *n_nodes) {
    const cell_fill *F = &g->F;
    const int q = g->q;
    const double a = g->a;
    int64_t nN = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int64_t k = 0; k < nL; k++) {
            int64_t m = INT64_C(1) << L[k].level, P = q * m * L[k].i, Q = q * m * L[k].j;
            for (int v = 0; v < F->n_nodes; v++) {
                int64_t cP = P + m * F->node[v][0], cQ = Q + m * F->node[v][1];
                double x = (double)cP / q, y = (double)cQ / q;
                if (x < -TOL || x > g->W + TOL || y < -TOL || y > g->H + TOL) continue;
                int64_t *n = site(S, cP, cQ);
                if (pass == 0) {
                    if (*n < 0) *n = nN++;
                } else {
                    (*X)[3 * *n] = x * a, (*X)[3 * *n + 1] = y * a;
                    (*X)[3 * *n + 2] = site_z(q, cP) * a;
                }
            }
        }
        if (pass == 0) {
            *X = calloc(3 * ((size_t)nN + 1), sizeof **X);
            *master = malloc(2 * ((size_t)nN + 1) * sizeof **master);
            if (!*X || !*master) return 0;
            for (int64_t i = 0; i < 2 * nN; i++)
                (*master)[i] = -1;
        }
    }
    *n_nodes = nN;
    return 1;
}

/* The strands of each leaf, and the ties of its boundary segments: a
 * hanging midpoint follows the segment's ends (master), but not across the
 * notch. 0 when out of memory. */
static int leaf_strands(const slab *g, const nf_lattice_params *p, sites *S,
                        const nf_coarse_leaf *L, int64_t nL, strands *T,
                        int64_t *master) {
    const cell_fill *F = &g->F;
    const int q = g->q;
    for (int64_t k = 0; k < nL; k++) {
        int64_t m = INT64_C(1) << L[k].level, P = q * m * L[k].i, Q = q * m * L[k].j;
        int64_t *nd[CELL_MAX_NODES];
        for (int v = 0; v < F->n_nodes; v++) {
            nd[v] = site(S, P + m * F->node[v][0], Q + m * F->node[v][1]);
            if (nd[v] && *nd[v] < 0) nd[v] = NULL;
        }
        for (int b = 0; b < F->n_bonds; b++) {
            int64_t *u = nd[F->bond[b][0]], *w = nd[F->bond[b][1]];
            if (u && w &&
                strand_add(T, *u, *w, L[k].level, F->bond_dz[b] * (double)m) < 0)
                return 0;
        }
        if (L[k].level == 0) continue;
        for (int s = 0; s < F->n_segs; s++) {
            const int *A = F->node[F->seg[s][0]], *B = F->node[F->seg[s][1]];
            int64_t *ea = nd[F->seg[s][0]], *eb = nd[F->seg[s][1]];
            int64_t *mid = site(S, P + m * (A[0] + B[0]) / 2, Q + m * (A[1] + B[1]) / 2);
            if (!ea || !eb || !mid || *mid < 0) continue;
            double ya = (double)(Q + m * A[1]) / q, yb = (double)(Q + m * B[1]) / q;
            double xa = (double)(P + m * A[0]) / q;
            if ((ya - g->y_crack) * (yb - g->y_crack) < 0 && xa < p->notch * g->W)
                continue; /* across the notch: the midpoint is on a crack face */
            master[2 * *mid] = *ea, master[2 * *mid + 1] = *eb;
        }
    }
    return 1;
}

/* The network of nodes X (with their masters) and strands T: spans and
 * weights of their level, z offsets, roles, the crack, pruned. */
static int fill_network(const slab *g, const nf_lattice_params *p, const double *X,
                        const int64_t *master, int64_t nN, const strands *T,
                        nf_network **out) {
    const double a = g->a, W = g->W, H = g->H;
    nf_network *net = NULL;
    int rc = nf_network_create(3, nN, T->n, &net);
    if (rc >= 0) rc = nf_network_offsets_alloc(net);
    if (rc < 0) {
        nf_network_destroy(&net);
        return rc;
    }
    memcpy(net->X, X, 3 * (size_t)nN * sizeof *X);
    memcpy(net->master, master, 2 * (size_t)nN * sizeof *master);
    for (int64_t t = 0; t < T->n; t++) {
        int64_t i = T->ends[2 * t], j = T->ends[2 * t + 1];
        double m = ldexp(1.0, T->level[t]);
        net->ends[2 * t] = i, net->ends[2 * t + 1] = j;
        net->level[t] = T->level[t];
        net->span[t] = m, net->weight[t] = m;
        /* the strand vector's z is dz a: offset = dz a - (z_j - z_i) */
        net->offset[3 * t + 2] = T->dz[t] * a - (X[3 * j + 2] - X[3 * i + 2]);
    }
    net->L0 = p->L0;
    net->h0 = H * a, net->w0 = W * a, net->t0 = a;
    net->z_periodic = 1;
    net->y_crack = g->y_crack * a;
    for (int64_t v = 0; v < nN; v++) {
        if (master[2 * v] >= 0) continue; /* hanging nodes follow their masters */
        double x = X[3 * v] / a, y = X[3 * v + 1] / a;
        uint8_t role = 0;
        if (y < TOL) role |= NF_NODE_BOTTOM;
        if (y > H - TOL) role |= NF_NODE_TOP;
        if (x < 1.0 - TOL) role |= NF_NODE_LEFT;
        if (x > W - 1.0 + TOL) role |= NF_NODE_RIGHT;
        net->role[v] = role;
    }
    return nf_lattice_finish(&net, p->notch * W * a, out);
}

static int build_cells(const nf_lattice_params *p, const nf_coarse_params *cp,
                       nf_network **out) {
    slab g;
    slab_of(p, &g);
    nf_coarse_leaf *L = NULL;
    int64_t nL = 0;
    NF_TRY(grow_leaves(p, cp, &g, &L, &nL));
    sites S = {0};
    strands T = {0};
    double *X = NULL;
    int64_t *master = NULL, nN = 0;
    int rc;
    if (!site_box(&S, L, nL, g.q) || !place_nodes(&g, &S, L, nL, &X, &master, &nN) ||
        !leaf_strands(&g, p, &S, L, nL, &T, master))
        rc = nf_error(NF_ENOMEM, "out of memory building the coarse-grained %s sample",
                      nf_lattice_name(p->kind));
    else
        rc = fill_network(&g, p, X, master, nN, &T, out);
    free(L), free(S.node), free(T.ends), free(T.level), free(T.dz), free(X), free(master);
    return rc;
}

int nf_coarse3d_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                      nf_network **out) {
    *out = NULL;
    NF_TRY(validate(p));
    if (p->kind == NF_LATTICE_SIMPLE_CUBIC) return build_simple_cubic(p, cp, out);
    return build_cells(p, cp, out);
}
