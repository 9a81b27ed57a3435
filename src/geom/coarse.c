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
 * Steps: (1) refine root cells of the coarsest level by the rules in
 * coarse.h; (2) enforce 2:1 balance across edges; (3) nodes = cell vertices
 * inside the sample, hanging nodes = midpoints of a leaf's edge that are
 * vertices of finer leaves; (4) strands = leaf edges, weight m/2 per leaf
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
#include "netfrac/status.h"

#define SQRT3     1.7320508075688772935
#define TOL       1e-9 /* position tolerance / L0 */
#define MAX_LEVEL 24   /* cell index packing allows levels 0..31 */
#define OFFSET    (INT64_C(1) << 28)
/* Cells crossing a side (x = 0 or w0) are kept up to this level. A coarse
 * zigzag side of spacing m misses a strip of about m/4 L0 of the fine one:
 * unbounded levels cost 1% of gamma0 at 320 layers, m = 2 or 4 still broke
 * the patch test by 0.15% at 192 layers; fine sides (0) keep it exact, for
 * 29k instead of 16k nodes in the 4000-layer triangular reference case. */
#define SIDE_MAX_LEVEL 0

/* ---- a small open-addressing map from 64-bit keys to int64 ------------- */

typedef struct hmap {
    uint64_t *key; /* 0 = empty; stored keys are key + 1 */
    int64_t *val;
    size_t cap, n;
} hmap;

static uint64_t mix(uint64_t k) {
    k ^= k >> 33, k *= 0xff51afd7ed558ccdull, k ^= k >> 33, k *= 0xc4ceb9fe1a85ec53ull;
    return k ^ (k >> 33);
}

static int hmap_init(hmap *m, size_t expected) {
    m->cap = 64;
    while (m->cap < 2 * expected)
        m->cap *= 2;
    m->n = 0;
    m->key = calloc(m->cap, sizeof *m->key);
    m->val = malloc(m->cap * sizeof *m->val);
    return m->key && m->val ? NF_OK : NF_ENOMEM;
}

static void hmap_free(hmap *m) {
    free(m->key), free(m->val);
    memset(m, 0, sizeof *m);
}

static int64_t *hmap_get(const hmap *m, uint64_t k) {
    size_t mask = m->cap - 1;
    for (size_t h = mix(k) & mask;; h = (h + 1) & mask) {
        if (m->key[h] == 0) return NULL;
        if (m->key[h] == k + 1) return &m->val[h];
    }
}

static int hmap_put(hmap *m, uint64_t k, int64_t v) {
    if (2 * (m->n + 1) > m->cap) {
        hmap g;
        g.cap = 2 * m->cap, g.n = 0;
        g.key = calloc(g.cap, sizeof *g.key);
        g.val = malloc(g.cap * sizeof *g.val);
        if (!g.key || !g.val) {
            free(g.key), free(g.val);
            return NF_ENOMEM;
        }
        for (size_t h = 0; h < m->cap; h++)
            if (m->key[h]) {
                size_t mask = g.cap - 1, q = mix(m->key[h] - 1) & mask;
                while (g.key[q])
                    q = (q + 1) & mask;
                g.key[q] = m->key[h], g.val[q] = m->val[h], g.n++;
            }
        hmap_free(m);
        *m = g;
    }
    size_t mask = m->cap - 1;
    for (size_t h = mix(k) & mask;; h = (h + 1) & mask) {
        if (m->key[h] == k + 1) {
            m->val[h] = v;
            return NF_OK;
        }
        if (m->key[h] == 0) {
            m->key[h] = k + 1, m->val[h] = v, m->n++;
            return NF_OK;
        }
    }
}

/* ---- cells --------------------------------------------------------------- */

typedef struct cell {
    int level, up; /* up: 1 for up-triangles and squares, 0 for down-triangles */
    int64_t i, j;
} cell;

typedef struct geom {
    int square;          /* 1 square cells, 0 triangles */
    int hex;             /* 1 honeycomb: triangles of its B sublattice hold stars */
    int fine_faces;      /* 1: cells on the crack plane behind the tip are fine */
    double b1[2], b2[2]; /* level-0 lattice vectors (L0 = 1) */
    double W, H;         /* sample width, height (L0 = 1) */
    double tipx, tipy;   /* layout centre */
    double R[MAX_LEVEL + 2];
    int n_ray;            /* bands: rays from the tip (0: none) */
    double ray[2][2];     /* their unit directions */
    double along, across; /* a band's reach along and across its ray / R_l */
    int L;                /* coarsest level */
} geom;

static uint64_t cell_key(const cell *c) {
    return ((uint64_t)c->level << 59) | ((uint64_t)c->up << 58) |
           ((uint64_t)(c->i + OFFSET) << 29) | (uint64_t)(c->j + OFFSET);
}

static uint64_t site_key(int64_t I, int64_t J) {
    return ((uint64_t)(I + (INT64_C(1) << 31)) << 32) |
           (uint64_t)(J + (INT64_C(1) << 31));
}

static void site_pos(const geom *g, int64_t I, int64_t J, double *x, double *y) {
    *x = (double)I * g->b1[0] + (double)J * g->b2[0];
    *y = (double)I * g->b1[1] + (double)J * g->b2[1];
}

/* Vertices of c in level-0 site coordinates, counter-clockwise; returns 3 or 4. */
static int cell_vertices(const geom *g, const cell *c, int64_t *I, int64_t *J) {
    int64_t m = INT64_C(1) << c->level, i = c->i, j = c->j;
    if (g->square) {
        I[0] = m * i, J[0] = m * j, I[1] = m * (i + 1), J[1] = m * j;
        I[2] = m * (i + 1), J[2] = m * (j + 1), I[3] = m * i, J[3] = m * (j + 1);
        return 4;
    }
    if (c->up) {
        I[0] = m * i, J[0] = m * j, I[1] = m * (i + 1), J[1] = m * j;
        I[2] = m * i, J[2] = m * (j + 1);
    } else {
        I[0] = m * (i + 1), J[0] = m * j, I[1] = m * (i + 1), J[1] = m * (j + 1);
        I[2] = m * i, J[2] = m * (j + 1);
    }
    return 3;
}

static int cell_children(const geom *g, const cell *c, cell *ch) {
    int l = c->level - 1;
    int64_t i = 2 * c->i, j = 2 * c->j;
    if (g->square) {
        for (int k = 0; k < 4; k++)
            ch[k] = (cell){l, 1, i + (k & 1), j + (k >> 1)};
    } else if (c->up) {
        ch[0] = (cell){l, 1, i, j}, ch[1] = (cell){l, 1, i + 1, j};
        ch[2] = (cell){l, 1, i, j + 1}, ch[3] = (cell){l, 0, i, j};
    } else {
        ch[0] = (cell){l, 0, i + 1, j}, ch[1] = (cell){l, 0, i, j + 1};
        ch[2] = (cell){l, 0, i + 1, j + 1}, ch[3] = (cell){l, 1, i + 1, j + 1};
    }
    return 4;
}

/* The level-l cell containing point (x, y). */
static cell cell_at(const geom *g, int l, double x, double y) {
    double det = g->b1[0] * g->b2[1] - g->b1[1] * g->b2[0];
    double u = (x * g->b2[1] - y * g->b2[0]) / det,
           v = (g->b1[0] * y - g->b1[1] * x) / det;
    double m = ldexp(1.0, l);
    u /= m, v /= m;
    double fi = floor(u), fj = floor(v);
    cell c = {l, 1, (int64_t)fi, (int64_t)fj};
    if (!g->square && (u - fi) + (v - fj) > 1.0) c.up = 0;
    return c;
}

enum { OUTSIDE = 0, INSIDE = 1, CUT_X = 2, CUT_Y = 4 };

static int classify(const geom *g, const cell *c, double box[4]) {
    int64_t I[4], J[4];
    int n = cell_vertices(g, c, I, J), f = INSIDE;
    box[0] = box[2] = INFINITY, box[1] = box[3] = -INFINITY;
    for (int k = 0; k < n; k++) {
        double x, y;
        site_pos(g, I[k], J[k], &x, &y);
        box[0] = fmin(box[0], x), box[1] = fmax(box[1], x);
        box[2] = fmin(box[2], y), box[3] = fmax(box[3], y);
        if (x < -TOL || x > g->W + TOL) f |= CUT_X;
        if (y < -TOL || y > g->H + TOL) f |= CUT_Y;
    }
    /* no area inside (a cell touching the sample along an edge is outside) */
    if (box[1] < TOL || box[0] > g->W - TOL || box[3] < TOL || box[2] > g->H - TOL)
        return OUTSIDE;
    return f;
}

/* infinity-norm distance from the layout centre to a box */
static double box_distance(const geom *g, const double box[4]) {
    double dx = fmax(0.0, fmax(box[0] - g->tipx, g->tipx - box[1]));
    double dy = fmax(0.0, fmax(box[2] - g->tipy, g->tipy - box[3]));
    return fmax(dx, dy);
}

/* The band gauge of a point (s along the ray from the tip, t across it):
 * max(s / along, |t| / across) ahead on the ray (s > 0), max(|s|, |t|) /
 * across behind the tip. Convex and piecewise linear. */
static double band_gauge(const geom *g, double s, double t) {
    double a = s > 0 ? s / g->along : -s / g->across;
    return fmax(a, fabs(t) / g->across);
}

/* The least band gauge over cell c (a convex polygon) for ray r: 0 if the
 * tip is inside, else the least over its vertices and the points of its
 * edges where the gauge bends (s = 0, t = 0, and where the two terms of the
 * max are equal), which is where a convex piecewise-linear function has its
 * least on a segment. */
static double band_distance(const geom *g, const cell *c, int r) {
    int64_t I[4], J[4];
    int nv = cell_vertices(g, c, I, J);
    double s[4], t[4];
    for (int k = 0; k < nv; k++) {
        double x, y;
        site_pos(g, I[k], J[k], &x, &y);
        x -= g->tipx, y -= g->tipy;
        s[k] = x * g->ray[r][0] + y * g->ray[r][1];
        t[k] = -x * g->ray[r][1] + y * g->ray[r][0];
    }
    int pos = 0, neg = 0; /* the tip inside: every edge turns the same way */
    for (int k = 0; k < nv; k++) {
        int k2 = (k + 1) % nv;
        double cr = s[k] * t[k2] - s[k2] * t[k];
        pos |= cr > 0, neg |= cr < 0;
    }
    if (!(pos && neg)) return 0.0;
    double best = INFINITY;
    for (int k = 0; k < nv; k++) {
        int k2 = (k + 1) % nv;
        double ds = s[k2] - s[k], dt = t[k2] - t[k], u[6];
        int nu = 0;
        best = fmin(best, band_gauge(g, s[k], t[k]));
        if (ds != 0) u[nu++] = -s[k] / ds;                          /* s = 0 */
        if (dt != 0) u[nu++] = -t[k] / dt;                          /* t = 0 */
        const double scale[2] = {1.0 / g->along, -1.0 / g->across}; /* s > 0, s < 0 */
        for (int q = 0; q < 2; q++)
            for (int sg = -1; sg <= 1; sg += 2) { /* scale s = sg t / across */
                double den = scale[q] * ds - sg * dt / g->across;
                if (den != 0) u[nu++] = -(scale[q] * s[k] - sg * t[k] / g->across) / den;
            }
        for (int q = 0; q < nu; q++)
            if (u[q] > 0 && u[q] < 1)
                best = fmin(best, band_gauge(g, s[k] + u[q] * ds, t[k] + u[q] * dt));
    }
    return best;
}

/* The distance that sets a cell's level: to the tip (its box), or, nearer,
 * a band's gauge. */
static double layout_distance(const geom *g, const cell *c, const double box[4]) {
    double d = box_distance(g, box);
    for (int r = 0; r < g->n_ray; r++)
        d = fmin(d, band_distance(g, c, r));
    return d;
}

typedef struct leaves {
    cell *c;
    uint8_t *alive;
    int64_t n, cap;
    hmap map; /* cell key -> index in c */
} leaves;

static int leaf_add(leaves *lv, const cell *c) {
    if (lv->n == lv->cap) {
        int64_t cap = lv->cap ? 2 * lv->cap : 1024;
        cell *nc = realloc(lv->c, (size_t)cap * sizeof *nc);
        if (!nc) return NF_ENOMEM;
        lv->c = nc;
        uint8_t *na = realloc(lv->alive, (size_t)cap);
        if (!na) return NF_ENOMEM;
        lv->alive = na;
        lv->cap = cap;
    }
    lv->c[lv->n] = *c;
    lv->alive[lv->n] = 1;
    if (hmap_put(&lv->map, cell_key(c), lv->n) < 0) return NF_ENOMEM;
    lv->n++;
    return NF_OK;
}

/* The layout rules for cell c: -1 outside the sample, 1 split it, 0 a leaf. */
static int split_rule(const geom *g, const cell *c) {
    double box[4];
    int f = classify(g, c, box);
    if (f == OUTSIDE) return -1;
    /* honeycomb and 3D bcc: the crack faces behind the tip are free edges
       like the sides, kept fine (coarse honeycomb faces buckled for many load
       steps; a coarse bcc cell cut by the notch leaves an untied, floppy
       midpoint node) */
    int face = g->fine_faces && box[2] < g->tipy && box[3] > g->tipy && box[0] < g->tipx;
    return c->level > 0 &&
           ((f & CUT_Y) || face || ((f & CUT_X) && c->level > SIDE_MAX_LEVEL) ||
            layout_distance(g, c, box) < g->R[c->level]);
}

/* Insert c as leaves, refined by the layout rules. */
static int refine(const geom *g, leaves *lv, const cell *c) {
    int rule = split_rule(g, c);
    if (rule < 0) return NF_OK;
    if (rule) {
        cell ch[4];
        cell_children(g, c, ch);
        for (int k = 0; k < 4; k++)
            NF_TRY(refine(g, lv, &ch[k]));
        return NF_OK;
    }
    return leaf_add(lv, c);
}

/* Level of the leaf containing (x, y), or -1. */
static int leaf_level_at(const geom *g, const leaves *lv, double x, double y) {
    for (int l = 0; l <= g->L; l++) {
        cell c = cell_at(g, l, x, y);
        int64_t *v = hmap_get(&lv->map, cell_key(&c));
        if (v && *v >= 0 && lv->alive[*v]) return l;
    }
    return -1;
}

/* 2:1 balance: split every leaf that has a neighbour across an edge more
 * than one level finer, until none has. */
static int balance(const geom *g, leaves *lv) {
    for (int changed = 1; changed;) {
        changed = 0;
        int64_t n = lv->n;
        for (int64_t k = 0; k < n; k++) {
            if (!lv->alive[k] || lv->c[k].level < 2) continue;
            cell c = lv->c[k];
            int64_t I[4], J[4];
            int nv = cell_vertices(g, &c, I, J);
            double cx = 0, cy = 0, px[4], py[4];
            for (int v = 0; v < nv; v++) {
                site_pos(g, I[v], J[v], &px[v], &py[v]);
                cx += px[v] / nv, cy += py[v] / nv;
            }
            int split = 0;
            for (int e = 0; e < nv && !split; e++) {
                int e2 = (e + 1) % nv;
                for (int q = 1; q <= 3 && !split; q++) { /* points at 1/4, 1/2, 3/4 */
                    double t = 0.25 * q;
                    double x = px[e] + t * (px[e2] - px[e]),
                           y = py[e] + t * (py[e2] - py[e]);
                    x += 1e-3 * (x - cx), y += 1e-3 * (y - cy); /* just across the edge */
                    int l = leaf_level_at(g, lv, x, y);
                    if (l >= 0 && l < c.level - 1) split = 1;
                }
            }
            if (!split) continue;
            lv->alive[k] = 0;
            int64_t *slot = hmap_get(&lv->map, cell_key(&c));
            if (slot) *slot = -1;
            cell ch[4];
            cell_children(g, &c, ch);
            for (int q = 0; q < 4; q++) {
                double box[4];
                if (classify(g, &ch[q], box) != OUTSIDE) NF_TRY(leaf_add(lv, &ch[q]));
            }
            changed = 1;
        }
    }
    return NF_OK;
}

/* Honeycomb: does leaf c hold a star, and where is its centre (the centroid;
 * for a level-0 up cell the full lattice's A atom)? Only centres inside the
 * sample count. */
static int star_centre(const geom *g, const cell *c, double *x, double *y) {
    if (c->level == 0 && !c->up) return 0; /* the honeycomb's own down cells */
    int64_t I[4], J[4];
    cell_vertices(g, c, I, J);
    *x = *y = 0;
    for (int v = 0; v < 3; v++) {
        double px, py;
        site_pos(g, I[v], J[v], &px, &py);
        *x += px / 3, *y += py / 3;
    }
    return *x >= -TOL && *x <= g->W + TOL && *y >= -TOL && *y <= g->H + TOL;
}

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
    if (c->max_level < 0 || c->max_level > MAX_LEVEL)
        return nf_error(NF_EINVAL, "network.coarse_max_level = %lld: must be in [0, %d]",
                        (long long)c->max_level, MAX_LEVEL);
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
static void layout_levels(geom *g, const nf_coarse_params *cp) {
    g->R[0] = 0, g->R[1] = cp->fine_radius;
    for (int l = 1; l <= MAX_LEVEL; l++)
        g->R[l + 1] = g->R[l] + cp->level_width * ldexp(1.0, l);
    double far = fmax(fmax(g->tipx, g->W - g->tipx), fmax(g->tipy, g->H - g->tipy));
    g->L = 0;
    while (g->L < cp->max_level && g->R[g->L + 1] < far)
        g->L++;
}

/* Step (1) without storing: add to *n the leaves refine(c) makes, stopping
 * once *n exceeds cap. */
static void count_leaves(const geom *g, const cell *c, double cap, double *n) {
    if (*n > cap) return;
    int rule = split_rule(g, c);
    if (rule < 0) return;
    if (rule) {
        cell ch[4];
        cell_children(g, c, ch);
        for (int k = 0; k < 4; k++)
            count_leaves(g, &ch[k], cap, n);
        return;
    }
    *n += 1;
}

/* The memory of a tree of `leaves` leaves once filled (budget b). */
static nf_memory_need budget_need(const nf_coarse_budget *b, double n_leaves) {
    nf_memory_need need;
    double nodes = n_leaves * b->nodes_per_leaf;
    nf_memory_sample(b->dim, nodes, nodes * b->strands_per_node, 1.0, NULL, &need);
    need.bytes += b->extra_bytes;
    return need;
}

/* Steps (1) and (2): root cells of level L over the bounding box, refined,
 * then balanced. s is the layer spacing. With a budget the leaves are first
 * counted, up to the number the memory holds, and the balanced tree is
 * checked again before it is filled. */
static int grow_tree(const geom *g, leaves *lv, int tri, double s,
                     const nf_coarse_budget *b) {
    double M = ldexp(1.0, g->L);
    int64_t j1 = (int64_t)ceil(g->H / (s * M)) + 1;
    int64_t i0 = (int64_t)floor(-0.5 * (double)j1 * (tri ? 1.0 : 0.0)) - 2;
    int64_t i1 = (int64_t)ceil(g->W / M) + 2;
    if (b) {
        double lim = nf_memory_limit(NULL), cap = 1024, n = 0;
        while (cap < 1e15 && !(budget_need(b, cap).bytes > lim))
            cap *= 2; /* the leaves that no longer fit, to a factor 2 */
        for (int64_t j = -1; j <= j1 && n <= cap; j++)
            for (int64_t i = i0; i <= i1 && n <= cap; i++)
                for (int up = 1; up >= (tri ? 0 : 1); up--) {
                    cell c = {g->L, up, i, j};
                    count_leaves(g, &c, cap, &n);
                }
        nf_memory_need need = budget_need(b, n);
        need.at_least = n > cap;
        NF_TRY(nf_memory_check(&need, b->keys));
    }
    for (int64_t j = -1; j <= j1; j++)
        for (int64_t i = i0; i <= i1; i++)
            for (int up = 1; up >= (tri ? 0 : 1); up--) {
                cell c = {g->L, up, i, j};
                NF_TRY(refine(g, lv, &c));
            }
    NF_TRY(balance(g, lv));
    if (b) { /* balance splits leaves: the tree as it will be filled */
        double alive = 0;
        for (int64_t k = 0; k < lv->n; k++)
            alive += lv->alive[k];
        nf_memory_need need = budget_need(b, alive);
        NF_TRY(nf_memory_check(&need, b->keys));
    }
    return NF_OK;
}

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
    layout_levels(&g, cp);
    leaves lv = {0};
    int rc = hmap_init(&lv.map, 1024);
    if (rc >= 0) rc = grow_tree(&g, &lv, 0, 1.0, budget);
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
    hmap_free(&lv.map);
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
    double *X;              /* node positions, size 2 nN */
    int *node_level;        /* coarsest leaf touching each node */
    int64_t nN, nB;         /* nodes; nodes before the star centres */
    uint8_t *centre;        /* honeycomb: 1 for the centre of a star */
    int64_t *master;        /* hanging nodes' two masters, -1 if none */
    edge_acc *E;            /* strands */
    int64_t nE, capE;
    uint8_t *broken, *crossing, *role;
    int64_t *keep, *deg;    /* pruning: kept flag, then new index; degrees */
    int64_t n_kept;         /* nodes kept */
} coarse2d;

static void coarse2d_free(coarse2d *b) {
    free(b->lv.c), free(b->lv.alive);
    hmap_free(&b->lv.map);
    hmap_free(&b->sites);
    hmap_free(&b->emap);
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
    layout_levels(g, cp);
    if (hmap_init(&b->lv.map, 1024) < 0) return NF_ENOMEM;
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
    return grow_tree(g, &b->lv, tri, b->s, &budget);
}

/* (3) Nodes: the vertices of live leaves inside the sample; the honeycomb's
 * star centres; the masters of hanging nodes (midpoints of a leaf's edges
 * that are nodes). */
static int coarse2d_nodes(coarse2d *b, const nf_lattice_params *p) {
    const geom *g = &b->g;
    leaves *lv = &b->lv;
    if (hmap_init(&b->sites, (size_t)lv->n * 2) < 0) return NF_ENOMEM;
    for (int64_t k = 0; k < lv->n; k++) {
        if (!lv->alive[k]) continue;
        int64_t I[4], J[4];
        int nv = cell_vertices(g, &lv->c[k], I, J);
        for (int v = 0; v < nv; v++) {
            double x, y;
            site_pos(g, I[v], J[v], &x, &y);
            if (x < -TOL || x > g->W + TOL || y < -TOL || y > g->H + TOL) continue;
            uint64_t key = site_key(I[v], J[v]);
            int64_t *have = hmap_get(&b->sites, key);
            if (have) {
                if (lv->c[k].level > b->node_level[*have])
                    b->node_level[*have] = lv->c[k].level;
                continue;
            }
            if (hmap_put(&b->sites, key, b->nN) < 0) return NF_ENOMEM;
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
            if (!lv->alive[k] || !star_centre(g, &lv->c[k], &x, &y)) continue;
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
        int nv = cell_vertices(g, &lv->c[k], I, J);
        for (int e = 0; e < nv; e++) {
            int e2 = (e + 1) % nv;
            int64_t *mid =
                hmap_get(&b->sites, site_key((I[e] + I[e2]) / 2, (J[e] + J[e2]) / 2));
            int64_t *a = hmap_get(&b->sites, site_key(I[e], J[e]));
            int64_t *c = hmap_get(&b->sites, site_key(I[e2], J[e2]));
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
    if (hmap_init(&b->emap, (size_t)lv->n * 3) < 0) return NF_ENOMEM;
    for (int64_t k = 0, q = b->nB; b->hex && k < lv->n; k++) {
        double x, y;
        if (!lv->alive[k] || !star_centre(g, &lv->c[k], &x, &y)) continue;
        const cell *c = &lv->c[k];
        int64_t I[4], J[4];
        cell_vertices(g, c, I, J);
        int64_t ctr = q++; /* centres were numbered in this same order */
        double m = ldexp(1.0, c->level);
        /* m(m+1)/2 fine stars in an up cell, m(m-1)/2 in a down cell: each
           one's energy is m w W(F) */
        double w = c->up ? 0.5 * (m + 1) : 0.5 * (m - 1);
        for (int v = 0; v < 3; v++) {
            int64_t *pv = hmap_get(&b->sites, site_key(I[v], J[v]));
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
        int nv = cell_vertices(g, c, I, J);
        for (int e = 0; e < nv; e++) {
            int e2 = (e + 1) % nv;
            int64_t *pa = hmap_get(&b->sites, site_key(I[e], J[e]));
            int64_t *pb = hmap_get(&b->sites, site_key(I[e2], J[e2]));
            if (!pa || !pb) continue;
            int64_t a = *pa < *pb ? *pa : *pb, z = *pa < *pb ? *pb : *pa;
            uint64_t key = ((uint64_t)a << 32) | (uint64_t)z;
            int64_t *idx = hmap_get(&b->emap, key);
            if (!idx) {
                if (edge_room(b) < 0) return NF_ENOMEM;
                b->E[b->nE] = (edge_acc){a, z, c->level, 0.0, 0};
                if (hmap_put(&b->emap, key, b->nE) < 0) return NF_ENOMEM;
                idx = hmap_get(&b->emap, key);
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
        int on = (fabs(pa[0]) < TOL && fabs(pb[0]) < TOL) ||
                 (fabs(pa[0] - g->W) < TOL && fabs(pb[0] - g->W) < TOL) ||
                 (fabs(pa[1]) < TOL && fabs(pb[1]) < TOL) ||
                 (fabs(pa[1] - g->H) < TOL && fabs(pb[1] - g->H) < TOL);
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
        if (X[2 * i + 1] < TOL) b->role[i] |= NF_NODE_BOTTOM;
        if (X[2 * i + 1] > g->H - TOL) b->role[i] |= NF_NODE_TOP;
    }
    for (int64_t r = 0; r < rows; r++) {
        int64_t a = first[r], z = last[r];
        if (a >= 0 && X[2 * a] < b->d_row * ldexp(1.0, b->node_level[a]) - TOL)
            b->role[a] |= NF_NODE_LEFT;
        if (z >= 0 && X[2 * z] > g->W - b->d_row * ldexp(1.0, b->node_level[z]) + TOL)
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
