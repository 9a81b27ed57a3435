/* coarse.h - coarse-grained pure-shear samples (methods.md §5).
 *
 * Far from the crack tip the network deforms almost homogeneously, so it is
 * replaced by coarser copies of the same lattice (spacing m L0, m = 2^l),
 * in levels growing outward from the tip. A coarse strand stands for m in
 * series and m^(d-1) in parallel: F(L) = m f(L/m) in 2D.
 *
 * Construction: a tree of lattice cells (triangles of the triangular
 * lattice and of the honeycomb's B sublattice, squares of the square
 * lattice), each split into 4 children of half
 * the size. A cell of level l is kept whole when its distance from the tip is
 * at least R_l (R_1 = fine_radius, R_{l+1} = R_l + level_width 2^l L0) and,
 * with bands, when it is not within band_along R_l along and band_across R_l
 * across one of the tip's rays (the bond directions from the tip that lean
 * back over the crack: 120 and 240 degrees on the triangular lattice, 90 and
 * 270 on the square one; methods.md §5), when
 * it does not cross the top or bottom edge, and when no neighbour is more
 * than one level finer (2:1 balance). Every cell contributes half of each of
 * its edges, at its own level, so every bulk strand has weight 1 of its level
 * and the energy of an affine deformation is exact (a patch test). Edges on
 * the sample boundary get the half of the fine boundary row they replace. A
 * fine node on the edge of a coarser neighbour (a hanging node) is tied to
 * the midpoint of that edge, so the transition has no free hanging nodes and
 * no spurious soft modes. doc/methods.md §5 has a picture.
 *
 * The honeycomb: cells are triangles of its B sublattice (a triangular
 * lattice of spacing sqrt3 L0); every leaf holds a star, a centre node at its
 * centroid joined to its three corners by strands of span m and weight
 * (m+1)/2 (up cells) or (m-1)/2 (down cells; none at level 0), so each cell
 * counts its fine stars exactly and the relaxed homogeneous state (the
 * sublattice shift) is an equilibrium at every transition. Its crack faces
 * behind the tip are kept fine, like the sides.
 *
 * 3D (coarse3d.c, reached through nf_coarse_build): the periodic one-cell
 * slab of simple cubic, bcc or diamond, coarse-grained in x and y.
 *
 * Limits: angle 0. */
#ifndef NETFRAC_COARSE_H
#define NETFRAC_COARSE_H

#include <stdint.h>

#include "netfrac/lattice.h"
#include "netfrac/network.h"
#include "netfrac/strand.h"

typedef struct nf_coarse_params {
    double fine_radius;  /* half-size of the fully resolved box around the tip [L0] */
    double level_width;  /* cells of each coarse level between transitions */
                         /* either NAN: not chosen (the builders take the base
                            layout, the pure-shear test nf_coarse_auto_layout) */
    double band_along;   /* 2D triangular and square: the bands along the crack tip's */
    double band_across;  /* rays (below), in units of R_l: reach along a ray and */
                         /* half-width across it; 0 = no bands (either NAN: not */
                         /* chosen, nf_coarse_auto_layout; the builders take 0) */
    int64_t max_level;   /* coarsest level (spacing 2^max_level L0); 0 = no coarsening */
    double tip_fraction; /* the layout's crack tip at x = tip_fraction * w0 (the
                            notched sample's notch; the un-notched twin keeps it) */
} nf_coarse_params;

/* Build the sample of lattice parameters p with the coarse layout c. Same
 * conventions as nf_lattice_build (roles, crack plane, notch, pruning); with
 * c->max_level = 0 it builds exactly the full network. NF_EINVAL for an
 * unsupported lattice or angle, naming the key. */
int nf_coarse_build(const nf_lattice_params *p, const nf_coarse_params *c,
                    nf_network **out);

/* The sample of a case: with cp NULL the full network (nf_lattice_build),
 * else the coarse one (nf_coarse_build) with the layout `auto` takes for
 * law where cp leaves it open (NAN; nf_coarse_auto_layout); cp->tip_fraction
 * places the layout's tip (the notched sample's notch, which its un-notched
 * twin keeps). */
int nf_sample_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                    const nf_strand *law, nf_network **out);

/* The layout `auto` takes where network.coarse_fine_radius,
 * coarse_level_width or the bands are not given (NAN; methods.md §5): the
 * base layout, fine radius 24 L0 and 8 cells per level, no bands, or for a
 * strand that stiffens more than NF_COARSE_AUTO_STIFFENING-fold from L0 to
 * L_f (k(L_f)/k(L0), nf_coarse_stiffening; the m-FJC with K2/K1 = 100
 * stiffens 33-fold, with 1e4 3,333-fold) more, as measured at K2/K1 = 1e4
 * (benchmarks §2):
 * - triangular and square, neither the radius nor the width given: the base
 *   box and bands along the tip's rays, NF_COARSE_BAND_ALONG R_l along and
 *   NF_COARSE_BAND_ACROSS_{TRI,SQUARE} R_l across. The strand stretch jumps
 *   across the bond chain that runs from the tip back over the crack (loaded
 *   chains ahead of it, the cut, relaxed flank behind), a line as long as
 *   the sample is high; the base box alone leaves gamma0 +3 % off at 4,000
 *   layers, the same nodes as bands along other directions +3-4 %, the
 *   bands -3e-5 (43,188 nodes, 96 L0 / 32 cells: 143,892). Validated to
 *   8,000 triangular and 640 square layers; at 16,000 the crack faces
 *   matter too (+1.4 %, no face band found that holds at every size);
 * - triangular and square with a radius or width given, or a band key given
 *   as 0 (no bands), and simple cubic
 *   (whose coarse slab is the square one, not measured with bands): 4x
 *   (96 L0, 32), no bands unless given;
 * - the honeycomb: the width doubled only (24 L0, 16): with a larger fine box
 *   its floppy fine region (z = 3, central forces) needs more than the
 *   default 100 Newton iterations per load step (160 layers: no equilibrium
 *   at h/h0 = 1.04), and the width alone keeps it within 0.3 % at 80 and 160
 *   layers;
 * - bcc and diamond: 2x (48 L0, 16): a 4x fine box there costs ~1e5 nodes
 *   of a slow, floppy slab; at 256 bcc layers 2x moved alpha by +0.4 % from
 *   the base. */
#define NF_COARSE_AUTO_STIFFENING    100.0
#define NF_COARSE_BASE_RADIUS        24.0
#define NF_COARSE_BASE_WIDTH         8.0
#define NF_COARSE_BAND_ALONG         8.0
#define NF_COARSE_BAND_ACROSS_TRI    0.25
#define NF_COARSE_BAND_ACROSS_SQUARE 0.5
/* the coarsest level of every layout checked (benchmarks §2); a case may not
 * choose a layout finer-graded than the base one or coarser than this
 * (nf_case_validate) */
#define NF_COARSE_VALIDATED_LEVEL 12
int nf_coarse_stiffening(const nf_strand *law);
void nf_coarse_auto_layout(nf_lattice_kind kind, const nf_strand *law,
                           nf_coarse_params *c);

/* The leaves of the square cell tree of a layout: cell (i, j) of level l
 * spans [m i, m (i+1)] x [m j, m (j+1)], m = 2^l, in units of the level-0
 * spacing, over a sample [0, W] x [0, H] with the crack tip at (tipx, tipy)
 * (same refinement and 2:1 balance as nf_coarse_build; the cells on the
 * crack plane y = tipy behind the tip, x < tipx, are refined to level 0, so
 * no coarse cell is cut by the notch). The 3D builder
 * (coarse3d.c) fills these cells with its own lattice. *out is malloc'd. */
typedef struct nf_coarse_leaf {
    int level;
    int64_t i, j;
} nf_coarse_leaf;
/* What a tree's leaves will cost once filled (nf_memory_sample): the check
 * runs before the tree is stored (its leaves counted, up to what the memory
 * allows) and again on the balanced tree; NF_EINVAL names `keys`. */
typedef struct nf_coarse_budget {
    int dim;
    double nodes_per_leaf, strands_per_node;
    double extra_bytes; /* the builder's own arrays beyond the network [bytes] */
    const char *keys;   /* the keys and values that set the size */
} nf_coarse_budget;
int nf_coarse_square_leaves(double W, double H, double tipx, double tipy,
                            const nf_coarse_params *cp, const nf_coarse_budget *budget,
                            nf_coarse_leaf **out, int64_t *n);

#endif
