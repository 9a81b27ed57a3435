/* coarse_tree.h - private to geom/: the tree of cells of a 2D coarse layout
 * (coarse_tree.c), which the 2D coarse sample (coarse.c) fills with nodes and
 * strands. Cells live on the level-0 lattice (L0 = 1); coarse.c says how
 * they are indexed. Errors follow status.h.
 */
#ifndef NF_GEOM_COARSE_TREE_H
#define NF_GEOM_COARSE_TREE_H

#include <stddef.h>
#include <stdint.h>

#include "netfrac/coarse.h"

#define COARSE_TOL       1e-9 /* position tolerance / L0 */
#define COARSE_MAX_LEVEL 24   /* cell index packing allows levels 0..31 */

/* A small open-addressing map from 64-bit keys to int64. */
typedef struct hmap {
    uint64_t *key; /* 0 = empty; stored keys are key + 1 */
    int64_t *val;
    size_t cap, n;
} hmap;

/* A cell of level `level` at index (i, j). */
typedef struct cell {
    int level, up; /* up: 1 for up-triangles and squares, 0 for down-triangles */
    int64_t i, j;
} cell;

/* The lattice, the sample and the layout a tree is grown for. */
typedef struct geom {
    int square;          /* 1 square cells, 0 triangles */
    int hex;             /* 1 honeycomb: triangles of its B sublattice hold stars */
    int fine_faces;      /* 1: cells on the crack plane behind the tip are fine */
    double b1[2], b2[2]; /* level-0 lattice vectors (L0 = 1) */
    double W, H;         /* sample width, height (L0 = 1) */
    double tipx, tipy;   /* layout centre */
    double R[COARSE_MAX_LEVEL + 2];
    int n_ray;            /* bands: rays from the tip (0: none) */
    double ray[2][2];     /* their unit directions */
    double along, across; /* a band's reach along and across its ray / R_l */
    int L;                /* coarsest level */
} geom;

/* The cells of a tree; a split cell stays, not alive. */
typedef struct leaves {
    cell *c;
    uint8_t *alive;
    int64_t n, cap;
    hmap map; /* cell key -> index in c */
} leaves;

int nf__coarse_hmap_init(hmap *m, size_t expected);
void nf__coarse_hmap_free(hmap *m);
/* The value stored for k, or NULL. */
int64_t *nf__coarse_hmap_get(const hmap *m, uint64_t k);
int nf__coarse_hmap_put(hmap *m, uint64_t k, int64_t v);

/* The key of level-0 site (I, J), and its position. */
uint64_t nf__coarse_site_key(int64_t I, int64_t J);
void nf__coarse_site_pos(const geom *g, int64_t I, int64_t J, double *x, double *y);
/* Vertices of c in level-0 site coordinates, counter-clockwise; returns 3 or 4. */
int nf__coarse_cell_vertices(const geom *g, const cell *c, int64_t *I, int64_t *J);
/* Honeycomb: 1 if leaf c holds a star, its centre at (*x, *y). */
int nf__coarse_star_centre(const geom *g, const cell *c, double *x, double *y);

/* R_l and the coarsest level L of a layout centred at (g->tipx, g->tipy). */
void nf__coarse_layout_levels(geom *g, const nf_coarse_params *cp);
/* Steps (1) and (2) of coarse.c: the tree refined and balanced (s: the layer
 * spacing; a budget checks the memory first; NULL: none). */
int nf__coarse_grow_tree(const geom *g, leaves *lv, int tri, double s,
                         const nf_coarse_budget *b);

#endif
