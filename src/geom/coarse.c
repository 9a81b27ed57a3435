/* coarse.c - coarse-grained pure-shear samples (coarse.h; methods.md §5).
 *
 * Cells live on the level-0 lattice T: site (I, J) at I b1 + J b2 (L0 = 1
 * inside this file; positions are scaled at the end). A cell of level l
 * (m = 2^l) has integer index (i, j) and, for triangles, an orientation:
 *   up(i, j):   (mi, mj), (m(i+1), mj), (mi, m(j+1))
 *   down(i, j): (m(i+1), mj), (mi, m(j+1)), (m(i+1), m(j+1))
 *   square(i, j): (mi, mj), (m(i+1), mj), (m(i+1), m(j+1)), (mi, m(j+1))
 * Children (level l-1): up(i,j) -> up(2i,2j), up(2i+1,2j), up(2i,2j+1),
 * down(2i,2j); down(i,j) -> down(2i+1,2j), down(2i,2j+1), down(2i+1,2j+1),
 * up(2i+1,2j+1); square(i,j) -> square(2i+a, 2j+b), a, b in {0, 1}.
 * Rows are J = 0 .. layers; the bottom-left site is the full lattice's
 * origin, so a tree of level-0 cells reproduces nf_lattice_build exactly.
 *
 * Steps (1 and 2 in coarse_tree.c, 3 to 5 here): (1) refine root cells of
 * the coarsest level by the rules in coarse.h; (2) enforce 2:1 balance
 * across edges; (3) nodes = cell vertices inside the sample, hanging nodes = midpoints of
 * a leaf's edge that are vertices of finer leaves; (4) strands = leaf edges, weight m/2
 * per leaf
 * (+1/2 on the sample boundary); (5) roles, crossing, notch, pruning as in
 * lattice2d.c. Cells that cross the left or right edge are refined to level
 * SIDE_MAX_LEVEL (0: the full lattice's own zigzag side), and cells that
 * cross the top or bottom edge until they fit, so the grips are whole rows
 * and the sides are the full network's.
 * The honeycomb (methods.md §5): the same tree on its B sublattice (b1 =
 * (sqrt3, 0), b2 = (sqrt3/2, 3/2), rows at the B rows y = 1.5 J); step (4)
 * makes one star per leaf instead of edges: a centre node at the centroid
 * (the A atom of a level-0 up cell) joined to the corners, span m, weight
 * (m+1)/2 up, (m-1)/2 down (level-0 down cells hold none). Cells straddling
 * the crack plane behind the tip are refined to level 0 (free faces). */
#include "netfrac/coarse.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/memory.h"
#include "geom/builders.h"
#include "geom/coarse_tree.h"
#include "netfrac/status.h"

#define SQRT3 1.7320508075688772935

/* ---- the network ------------------------------------------------------------ */

typedef struct edge_acc {
    int64_t a, b; /* nodes, a < b */
    int level;
    double w;  /* weight so far (level units: bulk w = m) */
    int cells; /* leaves that contributed */
} edge_acc;

static int validate(const nf_lattice_params *p, const nf_coarse_params *c) {
    if (p->kind != NF_LATTICE_TRIANGULAR && p->kind != NF_LATTICE_SQUARE &&
        p->kind != NF_LATTICE_HEXAGONAL)
        return nf_error(NF_EINVAL, "network.lattice = %d: unknown", (int)p->kind);
    if (fmod(p->angle, 360.0) != 0.0)
        return nf_error(NF_EINVAL,
                        "network.angle = %g with network.coarse = auto: coarse-graining "
                        "needs angle 0 (rotated lattices: network.coarse = off)",
                        p->angle);
    if (!(c->fine_radius >= 1))
        return nf_error(NF_EINVAL, "network.coarse_fine_radius = %g: must be >= 1 [L0]",
                        c->fine_radius);
    if (!(c->level_width >= 2))
        return nf_error(NF_EINVAL, "network.coarse_level_width = %g: must be >= 2 cells",
                        c->level_width);
    int band = c->band_along > 0 || c->band_across > 0;
    if (band && !(c->band_along > 0 && c->band_across > 0))
        return nf_error(
            NF_EINVAL,
            "network.coarse_band_along = %g, network.coarse_band_across = %g: "
            "both > 0 (bands) or both 0 (none)",
            c->band_along, c->band_across);
    if (band && p->kind == NF_LATTICE_HEXAGONAL)
        return nf_error(NF_EINVAL,
                        "network.coarse_band_along = %g: bands only on the "
                        "triangular and square lattices",
                        c->band_along);
    if (c->max_level < 0 || c->max_level > COARSE_MAX_LEVEL)
        return nf_error(NF_EINVAL, "network.coarse_max_level = %lld: must be in [0, %d]",
                        (long long)c->max_level, COARSE_MAX_LEVEL);
    double span =
        (double)p->layers * p->width_ratio; /* cell indices are packed in 29 bits */
    if (span > 1e8)
        return nf_error(
            NF_EINVAL,
            "network.layers = %lld, network.width_ratio = %g: the coarse layout "
            "holds samples up to 1e8 layers x width_ratio",
            (long long)p->layers, p->width_ratio);
    if (!(p->L0 > 0) || p->layers < 2 || !(p->width_ratio > 0) ||
        !(p->notch >= 0 && p->notch < 1))
        return nf_error(NF_EINVAL, "network: L0 > 0, layers >= 2, width_ratio > 0, notch "
                                   "in [0, 1) required");
    return NF_OK;
}

/* R_l and the coarsest level L of a layout centred at (g->tipx, g->tipy). */

nf_coarse_params nf_coarse_base_filled(const nf_coarse_params *c) {
    nf_coarse_params b = *c;
    if (isnan(b.fine_radius)) b.fine_radius = NF_COARSE_BASE_RADIUS;
    if (isnan(b.level_width)) b.level_width = NF_COARSE_BASE_WIDTH;
    if (isnan(b.band_along)) b.band_along = 0.0;
    if (isnan(b.band_across)) b.band_across = 0.0;
    return b;
}

int nf_coarse_square_leaves(double W, double H, double tipx, double tipy,
                            const nf_coarse_params *cp_in, const nf_coarse_budget *budget,
                            nf_coarse_leaf **out, int64_t *n) {
    *out = NULL, *n = 0;
    const nf_coarse_params filled = nf_coarse_base_filled(cp_in);
    const nf_coarse_params *cp = &filled;
    geom g;
    memset(&g, 0, sizeof g);
    g.square = 1;
    g.b1[0] = 1, g.b2[1] = 1;
    g.W = W, g.H = H, g.tipx = tipx, g.tipy = tipy;
    g.fine_faces = 1;
    nf__coarse_layout_levels(&g, cp);
    leaves lv = {0};
    int rc = nf__coarse_hmap_init(&lv.map, 1024);
    if (rc >= 0) rc = nf__coarse_grow_tree(&g, &lv, 0, 1.0, budget);
    nf_coarse_leaf *L = rc >= 0 ? malloc(((size_t)lv.n + 1) * sizeof *L) : NULL;
    if (rc == NF_EINVAL) {
        /* the budget's message stands */
    } else if (!L) {
        rc = nf_error(NF_ENOMEM, "out of memory building the coarse layout");
    } else {
        for (int64_t k = 0; k < lv.n; k++)
            if (lv.alive[k])
                L[(*n)++] = (nf_coarse_leaf){lv.c[k].level, lv.c[k].i, lv.c[k].j};
        *out = L;
    }
    free(lv.c), free(lv.alive);
    nf__coarse_hmap_free(&lv.map);
    return rc < 0 ? rc : NF_OK;
}

int nf_coarse_stiffening(const nf_strand *law) {
    nf_strand_info in;
    nf_strand_get_info(law, &in);
    double f0, k0, u0, ff, kf, uf;
    nf_strand_eval(law, in.L0, &f0, &k0, &u0);
    nf_strand_eval(law, in.L_f, &ff, &kf, &uf);
    return k0 > 0 && kf > NF_COARSE_AUTO_STIFFENING * k0;
}

void nf_coarse_auto_layout(nf_lattice_kind kind, const nf_strand *law,
                           nf_coarse_params *c) {
    double r_scale = 1.0, w_scale = 1.0; /* on the base layout (see coarse.h) */
    int stiff = nf_coarse_stiffening(law);
    /* a band key given as 0 turns the bands off (the other one too): then
       the box alone, quadrupled for such strands */
    const int bands_off = c->band_along == 0.0 || c->band_across == 0.0;
    if (bands_off) c->band_along = c->band_across = 0.0;
    if (stiff && (kind == NF_LATTICE_TRIANGULAR || kind == NF_LATTICE_SQUARE) &&
        isnan(c->fine_radius) && isnan(c->level_width) && !bands_off) {
        /* the base box and bands along the tip's rays */
        if (isnan(c->band_along)) c->band_along = NF_COARSE_BAND_ALONG;
        if (isnan(c->band_across))
            c->band_across = kind == NF_LATTICE_TRIANGULAR ? NF_COARSE_BAND_ACROSS_TRI
                                                           : NF_COARSE_BAND_ACROSS_SQUARE;
        stiff = 0;
    }
    if (isnan(c->band_along)) c->band_along = 0.0;
    if (isnan(c->band_across)) c->band_across = 0.0;
    if (stiff) {
        if (kind == NF_LATTICE_HEXAGONAL)
            w_scale = 2.0;
        else if (nf_lattice_dim(kind) == 3 && kind != NF_LATTICE_SIMPLE_CUBIC)
            r_scale = w_scale = 2.0; /* bcc, diamond */
        else /* triangular, square and the simple cubic slab (the square one) */
            r_scale = w_scale = 4.0;
    }
    if (isnan(c->fine_radius)) c->fine_radius = r_scale * NF_COARSE_BASE_RADIUS;
    if (isnan(c->level_width)) c->level_width = w_scale * NF_COARSE_BASE_WIDTH;
}

/* Append node (x, y) of the given level to the growing arrays; NF_ENOMEM
 * when out of memory (the arrays stay valid, the count unchanged). */
static int push_node(double **X, int **level, int64_t *n, double x, double y, int lev) {
    double *nx = realloc(*X, 2 * ((size_t)*n + 1) * sizeof *nx);
    if (!nx) return NF_ENOMEM;
    *X = nx;
    int *nl = realloc(*level, ((size_t)*n + 1) * sizeof *nl);
    if (!nl) return NF_ENOMEM;
    *level = nl;
    nx[2 * *n] = x, nx[2 * *n + 1] = y;
    nl[*n] = lev;
    ++*n;
    return NF_OK;
}

/* The 2D coarse sample under construction: the leaf layout, its nodes (with
 * hanging nodes' masters and the honeycomb's star centres), its strands
 * (accumulated weights), the notch and the node roles. Positions in L0 = 1
 * until build_network scales them. */
typedef struct coarse2d {
    geom g;
    int hex, tri;
    double s, d_row, y_crack; /* layer spacing, in-row spacing, crack plane */
    leaves lv;
    hmap sites, emap;
    double *X;       /* node positions, size 2 nN */
    int *node_level; /* coarsest leaf touching each node */
    int64_t nN, nB;  /* nodes; nodes before the star centres */
    uint8_t *centre; /* honeycomb: 1 for the centre of a star */
    int64_t *master; /* hanging nodes' two masters, -1 if none */
    edge_acc *E;     /* strands */
    int64_t nE, capE;
    uint8_t *broken, *crossing, *role;
    int64_t *keep, *deg; /* pruning: kept flag, then new index; degrees */
    int64_t n_kept;      /* nodes kept */
} coarse2d;

static void coarse2d_free(coarse2d *b) {
    free(b->lv.c), free(b->lv.alive);
    nf__coarse_hmap_free(&b->lv.map);
    nf__coarse_hmap_free(&b->sites);
    nf__coarse_hmap_free(&b->emap);
    free(b->E), free(b->master), free(b->keep), free(b->deg), free(b->X);
    free(b->node_level), free(b->centre);
    free(b->broken), free(b->crossing), free(b->role);
}

/* The geometry of the sample and its crack plane, and the leaf layout (1, 2). */
static int coarse2d_layout(coarse2d *b, const nf_lattice_params *p,
                           const nf_coarse_params *cp) {
    geom *g = &b->g;
    b->hex = p->kind == NF_LATTICE_HEXAGONAL;
    b->tri = p->kind == NF_LATTICE_TRIANGULAR || b->hex;
    const int hex = b->hex, tri = b->tri;
    g->square = !tri;
    g->hex = hex;
    g->fine_faces = hex;
    /* the honeycomb's cells are triangles of its B sublattice, a triangular
       lattice of spacing sqrt3 L0 with rows at the B rows y = 1.5 J */
    const double sp = hex ? SQRT3 : 1.0;
    g->b1[0] = sp, g->b1[1] = 0;
    g->b2[0] = tri ? 0.5 * sp : 0.0, g->b2[1] = tri ? 0.5 * SQRT3 * sp : 1.0;
    b->s = g->b2[1]; /* layer spacing (L0 = 1) */
    b->d_row = sp;   /* in-row spacing of the level-0 nodes */
    g->H = (double)p->layers * b->s;
    g->W = p->width_ratio * g->H;
    b->y_crack = ((double)(p->layers / 2) + 0.5) * b->s;
    if (hex) { /* the vertical-bond midplane nearest h0/2, as lattice2d.c */
        int64_t mid = p->layers % 2 ? (p->layers - 1) / 2 : p->layers / 2 - 1;
        b->y_crack = 1.5 * (double)mid + 1.0;
    }
    g->tipx = cp->tip_fraction * g->W, g->tipy = b->y_crack;
    /* bands: the bond directions from the tip that lean back over the crack,
       b2 - b1 (120 degrees) on the triangular lattice, b2 (90) on the square
       one, and their mirror images below the crack plane */
    if (cp->band_along > 0 && cp->band_across > 0 && !hex) {
        double dx = tri ? g->b2[0] - g->b1[0] : g->b2[0], dy = g->b2[1];
        double n = hypot(dx, dy);
        g->n_ray = 2;
        g->ray[0][0] = dx / n, g->ray[0][1] = dy / n;
        g->ray[1][0] = dx / n, g->ray[1][1] = -dy / n;
        g->along = cp->band_along, g->across = cp->band_across;
    }
    /* R_l: the distance from the tip beyond which level l is allowed */
    nf__coarse_layout_levels(g, cp);
    if (nf__coarse_hmap_init(&b->lv.map, 1024) < 0) return NF_ENOMEM;
    /* the memory it will take: triangles share a vertex among 6, squares
       among 4; the honeycomb's leaves hold a star centre each */
    char keys[300];
    snprintf(keys, sizeof keys,
             "network.layers = %lld, network.width_ratio = %g with network.coarse = auto "
             "(network.coarse_fine_radius = %g, network.coarse_level_width = %g, "
             "network.coarse_max_level = %lld)",
             (long long)p->layers, p->width_ratio, cp->fine_radius, cp->level_width,
             (long long)cp->max_level);
    const nf_coarse_budget budget = {2,
                                     hex   ? 1.0
                                     : tri ? 0.5
                                           : 1.0,
                                     hex   ? 1.5
                                     : tri ? 3.0
                                           : 2.0,
                                     0.0, keys};
    return nf__coarse_grow_tree(g, &b->lv, tri, b->s, &budget);
}

/* (3) Nodes: the vertices of live leaves inside the sample; the honeycomb's
 * star centres; the masters of hanging nodes (midpoints of a leaf's edges
 * that are nodes). */
static int coarse2d_nodes(coarse2d *b, const nf_lattice_params *p) {
    const geom *g = &b->g;
    leaves *lv = &b->lv;
    if (nf__coarse_hmap_init(&b->sites, (size_t)lv->n * 2) < 0) return NF_ENOMEM;
    for (int64_t k = 0; k < lv->n; k++) {
        if (!lv->alive[k]) continue;
        int64_t I[4], J[4];
        int nv = nf__coarse_cell_vertices(g, &lv->c[k], I, J);
        for (int v = 0; v < nv; v++) {
            double x, y;
            nf__coarse_site_pos(g, I[v], J[v], &x, &y);
            if (x < -COARSE_TOL || x > g->W + COARSE_TOL || y < -COARSE_TOL ||
                y > g->H + COARSE_TOL)
                continue;
            uint64_t key = nf__coarse_site_key(I[v], J[v]);
            int64_t *have = nf__coarse_hmap_get(&b->sites, key);
            if (have) {
                if (lv->c[k].level > b->node_level[*have])
                    b->node_level[*have] = lv->c[k].level;
                continue;
            }
            if (nf__coarse_hmap_put(&b->sites, key, b->nN) < 0) return NF_ENOMEM;
            if (push_node(&b->X, &b->node_level, &b->nN, x, y, lv->c[k].level) < 0)
                return NF_ENOMEM;
        }
    }
    /* honeycomb: the centre of every star (methods.md §5): a level-0 up cell's
       is the A atom of the full lattice; a coarse cell's is its centroid, a
       node of that cell alone. Only centres inside the sample. */
    b->nB = b->nN;
    if (b->hex) {
        for (int64_t k = 0; k < lv->n; k++) {
            double x, y;
            if (!lv->alive[k] || !nf__coarse_star_centre(g, &lv->c[k], &x, &y)) continue;
            if (push_node(&b->X, &b->node_level, &b->nN, x, y, lv->c[k].level) < 0)
                return NF_ENOMEM;
        }
    }
    const int64_t nN = b->nN;
    b->centre = calloc((size_t)nN + 1, 1);
    if (!b->centre) return NF_ENOMEM;
    for (int64_t i = b->nB; i < nN; i++)
        b->centre[i] = 1;
    b->master = malloc(2 * ((size_t)nN + 1) * sizeof *b->master);
    if (!b->master) return NF_ENOMEM;
    for (int64_t i = 0; i < 2 * nN; i++)
        b->master[i] = -1;
    for (int64_t k = 0; k < lv->n; k++) {
        if (!lv->alive[k] || lv->c[k].level == 0) continue;
        int64_t I[4], J[4];
        int nv = nf__coarse_cell_vertices(g, &lv->c[k], I, J);
        for (int e = 0; e < nv; e++) {
            int e2 = (e + 1) % nv;
            int64_t *mid = nf__coarse_hmap_get(
                &b->sites, nf__coarse_site_key((I[e] + I[e2]) / 2, (J[e] + J[e2]) / 2));
            int64_t *a = nf__coarse_hmap_get(&b->sites, nf__coarse_site_key(I[e], J[e]));
            int64_t *c =
                nf__coarse_hmap_get(&b->sites, nf__coarse_site_key(I[e2], J[e2]));
            if (!(mid && a && c)) continue;
            /* an edge cut by the notch ties nothing: its midpoint is on a
               crack face and stays free */
            const double *pa = b->X + 2 * *a, *pb = b->X + 2 * *c;
            if ((pa[1] - b->y_crack) * (pb[1] - b->y_crack) < 0) {
                double t = (b->y_crack - pa[1]) / (pb[1] - pa[1]);
                if (pa[0] + t * (pb[0] - pa[0]) < p->notch * g->W) continue;
            }
            b->master[2 * *mid] = *a, b->master[2 * *mid + 1] = *c;
        }
    }
    return NF_OK;
}

/* Room for one more strand in b->E. */
static int edge_room(coarse2d *b) {
    if (b->nE < b->capE) return NF_OK;
    int64_t cap = b->capE ? 2 * b->capE : 4096;
    edge_acc *ne = realloc(b->E, (size_t)cap * sizeof *ne);
    if (!ne) return NF_ENOMEM;
    b->E = ne, b->capE = cap;
    return NF_OK;
}

/* (4) Strands: every leaf gives m/2 to each of its edges; honeycomb: every
 * leaf holds a star of span m whose weight counts the fine stars in it. */
static int coarse2d_strands(coarse2d *b) {
    const geom *g = &b->g;
    const leaves *lv = &b->lv;
    if (nf__coarse_hmap_init(&b->emap, (size_t)lv->n * 3) < 0) return NF_ENOMEM;
    for (int64_t k = 0, q = b->nB; b->hex && k < lv->n; k++) {
        double x, y;
        if (!lv->alive[k] || !nf__coarse_star_centre(g, &lv->c[k], &x, &y)) continue;
        const cell *c = &lv->c[k];
        int64_t I[4], J[4];
        nf__coarse_cell_vertices(g, c, I, J);
        int64_t ctr = q++; /* centres were numbered in this same order */
        double m = ldexp(1.0, c->level);
        /* m(m+1)/2 fine stars in an up cell, m(m-1)/2 in a down cell: each
           one's energy is m w W(F) */
        double w = c->up ? 0.5 * (m + 1) : 0.5 * (m - 1);
        for (int v = 0; v < 3; v++) {
            int64_t *pv = nf__coarse_hmap_get(&b->sites, nf__coarse_site_key(I[v], J[v]));
            if (!pv) continue;
            if (edge_room(b) < 0) return NF_ENOMEM;
            b->E[b->nE++] =
                (edge_acc){*pv < ctr ? *pv : ctr, *pv < ctr ? ctr : *pv, c->level, w, 0};
        }
    }
    for (int64_t k = 0; !b->hex && k < lv->n; k++) {
        if (!lv->alive[k]) continue;
        const cell *c = &lv->c[k];
        int64_t I[4], J[4];
        int nv = nf__coarse_cell_vertices(g, c, I, J);
        for (int e = 0; e < nv; e++) {
            int e2 = (e + 1) % nv;
            int64_t *pa = nf__coarse_hmap_get(&b->sites, nf__coarse_site_key(I[e], J[e]));
            int64_t *pb =
                nf__coarse_hmap_get(&b->sites, nf__coarse_site_key(I[e2], J[e2]));
            if (!pa || !pb) continue;
            int64_t a = *pa < *pb ? *pa : *pb, z = *pa < *pb ? *pb : *pa;
            uint64_t key = ((uint64_t)a << 32) | (uint64_t)z;
            int64_t *idx = nf__coarse_hmap_get(&b->emap, key);
            if (!idx) {
                if (edge_room(b) < 0) return NF_ENOMEM;
                b->E[b->nE] = (edge_acc){a, z, c->level, 0.0, 0};
                if (nf__coarse_hmap_put(&b->emap, key, b->nE) < 0) return NF_ENOMEM;
                idx = nf__coarse_hmap_get(&b->emap, key);
                b->nE++;
            }
            b->E[*idx].w += 0.5 * ldexp(1.0, c->level);
            b->E[*idx].cells++;
        }
    }
    /* edges on the sample boundary with one cell: + the fine boundary row's half */
    for (int64_t e = 0; e < b->nE; e++) {
        if (b->E[e].cells != 1) continue;
        const double *pa = b->X + 2 * b->E[e].a, *pb = b->X + 2 * b->E[e].b;
        int on = (fabs(pa[0]) < COARSE_TOL && fabs(pb[0]) < COARSE_TOL) ||
                 (fabs(pa[0] - g->W) < COARSE_TOL && fabs(pb[0] - g->W) < COARSE_TOL) ||
                 (fabs(pa[1]) < COARSE_TOL && fabs(pb[1]) < COARSE_TOL) ||
                 (fabs(pa[1] - g->H) < COARSE_TOL && fabs(pb[1] - g->H) < COARSE_TOL);
        if (on) b->E[e].w += 0.5;
    }
    return NF_OK;
}

/* (5) The notch (strands crossing the crack plane, broken behind the tip)
 * and the roles: bottom and top rows; the first and last free node of every
 * row, if it is within one cell (of the coarsest level touching it) of the
 * side: a row that exists only inside a finer region does not reach a side. */
static int coarse2d_notch_roles(coarse2d *b, const nf_lattice_params *p) {
    const geom *g = &b->g;
    const int64_t nN = b->nN, nE = b->nE;
    const double *X = b->X;
    b->broken = calloc((size_t)nE + 1, 1), b->crossing = calloc((size_t)nE + 1, 1);
    b->role = calloc((size_t)nN + 1, 1);
    if (!b->broken || !b->crossing || !b->role) return NF_ENOMEM;
    for (int64_t e = 0; e < nE; e++) {
        const double *pa = X + 2 * b->E[e].a, *pb = X + 2 * b->E[e].b;
        if ((pa[1] - b->y_crack) * (pb[1] - b->y_crack) < 0) {
            b->crossing[e] = 1;
            double t = (b->y_crack - pa[1]) / (pb[1] - pa[1]);
            if (pa[0] + t * (pb[0] - pa[0]) < p->notch * g->W) b->broken[e] = 1;
        }
    }
    /* rows of equal y; the honeycomb's B and A rows are 1 and 1/2 L0 apart */
    const double row_unit = b->hex ? 0.5 : b->s;
    int64_t rows = (int64_t)llround(g->H / row_unit) + 1;
    int64_t *first = malloc((size_t)rows * sizeof *first),
            *last = malloc((size_t)rows * sizeof *last);
    if (!first || !last) {
        free(first), free(last);
        return NF_ENOMEM;
    }
    for (int64_t r = 0; r < rows; r++)
        first[r] = last[r] = -1;
    for (int64_t i = 0; i < nN; i++) {
        if (b->master[2 * i] >= 0 || (b->centre[i] && b->node_level[i] > 0)) continue;
        int64_t r = (int64_t)llround(X[2 * i + 1] / row_unit);
        if (r < 0 || r >= rows) continue;
        if (first[r] < 0 || X[2 * i] < X[2 * first[r]]) first[r] = i;
        if (last[r] < 0 || X[2 * i] > X[2 * last[r]]) last[r] = i;
        if (X[2 * i + 1] < COARSE_TOL) b->role[i] |= NF_NODE_BOTTOM;
        if (X[2 * i + 1] > g->H - COARSE_TOL) b->role[i] |= NF_NODE_TOP;
    }
    for (int64_t r = 0; r < rows; r++) {
        int64_t a = first[r], z = last[r];
        if (a >= 0 && X[2 * a] < b->d_row * ldexp(1.0, b->node_level[a]) - COARSE_TOL)
            b->role[a] |= NF_NODE_LEFT;
        if (z >= 0 &&
            X[2 * z] > g->W - b->d_row * ldexp(1.0, b->node_level[z]) + COARSE_TOL)
            b->role[z] |= NF_NODE_RIGHT;
    }
    free(first), free(last);
    return NF_OK;
}

/* Pruning: free nodes with fewer than 2 intact strands go (repeatedly); the
 * masters of hanging nodes carry the hanging nodes' strands and stay. Then
 * b->keep holds each node's new index, -1 if pruned. */
static int coarse2d_prune(coarse2d *b) {
    const int64_t nN = b->nN, nE = b->nE;
    const int64_t *master = b->master;
    uint8_t *role = b->role;
    b->keep = malloc(((size_t)nN + 1) * sizeof *b->keep);
    b->deg = calloc((size_t)nN + 1, sizeof *b->deg);
    if (!b->keep || !b->deg) return NF_ENOMEM;
    int64_t *keep = b->keep, *deg = b->deg;
    for (int64_t i = 0; i < nN; i++)
        keep[i] = 1;
    for (int64_t i = 0; i < nN; i++)
        if (master[2 * i] >= 0)
            role[master[2 * i]] |= 0x80, role[master[2 * i + 1]] |= 0x80;
    for (int changed = 1; changed;) {
        changed = 0;
        memset(deg, 0, (size_t)nN * sizeof *deg);
        for (int64_t e = 0; e < nE; e++)
            if (!b->broken[e] && keep[b->E[e].a] && keep[b->E[e].b])
                deg[b->E[e].a]++, deg[b->E[e].b]++;
        for (int64_t i = 0; i < nN; i++) {
            if (!keep[i]) continue;
            int hanging = master[2 * i] >= 0;
            if ((deg[i] == 0 && !(role[i] & 0x80)) ||
                (!hanging && !role[i] && deg[i] < 2)) {
                keep[i] = 0;
                changed = 1;
            }
        }
    }
    /* a master of a kept hanging node is always kept */
    for (int64_t i = 0; i < nN; i++)
        if (keep[i] && master[2 * i] >= 0)
            keep[master[2 * i]] = keep[master[2 * i + 1]] = 1;
    for (int64_t i = 0; i < nN; i++)
        role[i] &= 0x7f; /* drop the master mark */
    int64_t nk = 0;
    for (int64_t i = 0; i < nN; i++)
        keep[i] = keep[i] ? nk++ : -1;
    b->n_kept = nk;
    return NF_OK;
}

/* The network of the kept nodes and strands, positions scaled by L0. */
static int coarse2d_network(const coarse2d *b, const nf_lattice_params *p,
                            nf_network **out) {
    const int64_t *keep = b->keep;
    int64_t nk = b->n_kept, sk = 0;
    for (int64_t e = 0; e < b->nE; e++)
        sk += keep[b->E[e].a] >= 0 && keep[b->E[e].b] >= 0;
    nf_network *net = NULL;
    NF_TRY(nf_network_create(2, nk, sk, &net));
    for (int64_t i = 0; i < b->nN; i++) {
        int64_t q = keep[i];
        if (q < 0) continue;
        net->X[2 * q] = b->X[2 * i] * p->L0, net->X[2 * q + 1] = b->X[2 * i + 1] * p->L0;
        net->role[q] = b->master[2 * i] >= 0 ? 0 : b->role[i];
        if (b->master[2 * i] >= 0)
            net->master[2 * q] = keep[b->master[2 * i]],
                            net->master[2 * q + 1] = keep[b->master[2 * i + 1]];
    }
    int64_t q = 0;
    net->n_notched = 0;
    for (int64_t e = 0; e < b->nE; e++) {
        const edge_acc *E = &b->E[e];
        if (keep[E->a] < 0 || keep[E->b] < 0) continue;
        net->ends[2 * q] = keep[E->a], net->ends[2 * q + 1] = keep[E->b];
        net->level[q] = E->level;
        net->span[q] = ldexp(1.0, E->level);
        net->weight[q] = E->w;
        net->broken[q] = b->broken[e];
        net->crossing[q] = b->crossing[e];
        net->n_notched += b->broken[e];
        q++;
    }
    net->L0 = p->L0;
    net->h0 = b->g.H * p->L0;
    net->w0 = b->g.W * p->L0;
    net->y_crack = b->y_crack * p->L0;
    *out = net;
    return NF_OK;
}

int nf_coarse2d_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                      nf_network **out) {
    *out = NULL;
    NF_TRY(validate(p, cp));
    coarse2d b;
    memset(&b, 0, sizeof b);
    int rc = coarse2d_layout(&b, p, cp);
    if (rc >= 0) rc = coarse2d_nodes(&b, p);
    if (rc >= 0) rc = coarse2d_strands(&b);
    if (rc >= 0) rc = coarse2d_notch_roles(&b, p);
    if (rc >= 0) rc = coarse2d_prune(&b);
    if (rc == NF_ENOMEM) /* the budget's NF_EINVAL stands */
        rc = nf_error(NF_ENOMEM, "out of memory building the coarse-grained sample");
    if (rc >= 0) rc = coarse2d_network(&b, p, out);
    coarse2d_free(&b);
    return rc;
}
