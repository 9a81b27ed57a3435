/* coarse_tree.c - the tree of cells of a 2D coarse layout (coarse_tree.h;
 * methods.md §5): root cells of the coarsest level refined by the rules of
 * coarse.h, then balanced 2:1 across edges. How cells are indexed: coarse.c.
 */
#include "geom/coarse_tree.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/memory.h"
#include "netfrac/status.h"

#define OFFSET (INT64_C(1) << 28)
/* Cells crossing a side (x = 0 or w0) are kept up to this level. A coarse
 * zigzag side of spacing m misses a strip of about m/4 L0 of the fine one:
 * unbounded levels cost 1% of gamma0 at 320 layers, m = 2 or 4 still broke
 * the patch test by 0.15% at 192 layers; fine sides (0) keep it exact, for
 * 29k instead of 16k nodes in the 4000-layer triangular reference case. */
#define SIDE_MAX_LEVEL 0

/* ---- a small open-addressing map from 64-bit keys to int64 ------------- */

static uint64_t mix(uint64_t k) {
    k ^= k >> 33, k *= 0xff51afd7ed558ccdull, k ^= k >> 33, k *= 0xc4ceb9fe1a85ec53ull;
    return k ^ (k >> 33);
}

int nf__coarse_hmap_init(hmap *m, size_t expected) {
    m->cap = 64;
    while (m->cap < 2 * expected)
        m->cap *= 2;
    m->n = 0;
    m->key = calloc(m->cap, sizeof *m->key);
    m->val = malloc(m->cap * sizeof *m->val);
    return m->key && m->val ? NF_OK : NF_ENOMEM;
}

void nf__coarse_hmap_free(hmap *m) {
    free(m->key), free(m->val);
    memset(m, 0, sizeof *m);
}

int64_t *nf__coarse_hmap_get(const hmap *m, uint64_t k) {
    size_t mask = m->cap - 1;
    for (size_t h = mix(k) & mask;; h = (h + 1) & mask) {
        if (m->key[h] == 0) return NULL;
        if (m->key[h] == k + 1) return &m->val[h];
    }
}

int nf__coarse_hmap_put(hmap *m, uint64_t k, int64_t v) {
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
        nf__coarse_hmap_free(m);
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

static uint64_t cell_key(const cell *c) {
    return ((uint64_t)c->level << 59) | ((uint64_t)c->up << 58) |
           ((uint64_t)(c->i + OFFSET) << 29) | (uint64_t)(c->j + OFFSET);
}

uint64_t nf__coarse_site_key(int64_t I, int64_t J) {
    return ((uint64_t)(I + (INT64_C(1) << 31)) << 32) |
           (uint64_t)(J + (INT64_C(1) << 31));
}

void nf__coarse_site_pos(const geom *g, int64_t I, int64_t J, double *x, double *y) {
    *x = (double)I * g->b1[0] + (double)J * g->b2[0];
    *y = (double)I * g->b1[1] + (double)J * g->b2[1];
}

/* Vertices of c in level-0 site coordinates, counter-clockwise; returns 3 or 4. */
int nf__coarse_cell_vertices(const geom *g, const cell *c, int64_t *I, int64_t *J) {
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
    int n = nf__coarse_cell_vertices(g, c, I, J), f = INSIDE;
    box[0] = box[2] = INFINITY, box[1] = box[3] = -INFINITY;
    for (int k = 0; k < n; k++) {
        double x, y;
        nf__coarse_site_pos(g, I[k], J[k], &x, &y);
        box[0] = fmin(box[0], x), box[1] = fmax(box[1], x);
        box[2] = fmin(box[2], y), box[3] = fmax(box[3], y);
        if (x < -COARSE_TOL || x > g->W + COARSE_TOL) f |= CUT_X;
        if (y < -COARSE_TOL || y > g->H + COARSE_TOL) f |= CUT_Y;
    }
    /* no area inside (a cell touching the sample along an edge is outside) */
    if (box[1] < COARSE_TOL || box[0] > g->W - COARSE_TOL || box[3] < COARSE_TOL ||
        box[2] > g->H - COARSE_TOL)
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
    int nv = nf__coarse_cell_vertices(g, c, I, J);
    double s[4], t[4];
    for (int k = 0; k < nv; k++) {
        double x, y;
        nf__coarse_site_pos(g, I[k], J[k], &x, &y);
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
    if (nf__coarse_hmap_put(&lv->map, cell_key(c), lv->n) < 0) return NF_ENOMEM;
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
        int64_t *v = nf__coarse_hmap_get(&lv->map, cell_key(&c));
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
            int nv = nf__coarse_cell_vertices(g, &c, I, J);
            double cx = 0, cy = 0, px[4], py[4];
            for (int v = 0; v < nv; v++) {
                nf__coarse_site_pos(g, I[v], J[v], &px[v], &py[v]);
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
            int64_t *slot = nf__coarse_hmap_get(&lv->map, cell_key(&c));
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
int nf__coarse_star_centre(const geom *g, const cell *c, double *x, double *y) {
    if (c->level == 0 && !c->up) return 0; /* the honeycomb's own down cells */
    int64_t I[4], J[4];
    nf__coarse_cell_vertices(g, c, I, J);
    *x = *y = 0;
    for (int v = 0; v < 3; v++) {
        double px, py;
        nf__coarse_site_pos(g, I[v], J[v], &px, &py);
        *x += px / 3, *y += py / 3;
    }
    return *x >= -COARSE_TOL && *x <= g->W + COARSE_TOL && *y >= -COARSE_TOL &&
           *y <= g->H + COARSE_TOL;
}

void nf__coarse_layout_levels(geom *g, const nf_coarse_params *cp) {
    g->R[0] = 0, g->R[1] = cp->fine_radius;
    for (int l = 1; l <= COARSE_MAX_LEVEL; l++)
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
int nf__coarse_grow_tree(const geom *g, leaves *lv, int tri, double s,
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
