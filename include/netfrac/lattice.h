/* lattice.h - 2D lattices and the pure-shear sample built from them.
 *
 * Default orientations (angle = 0), crack plane y = h0/2 (methods.md §2):
 *   triangular (n_loop 3): a bond family parallel to the crack plane;
 *                          layer spacing sqrt(3)/2 L0, M = 2/L0.
 *   square     (n_loop 4): bonds along x and y; layer spacing L0, M = 1/L0.
 *   hexagonal  (n_loop 6): one bond family perpendicular to the crack plane
 *                          (these strands cross it); layer spacing 3/2 L0,
 *                          M = 1/(sqrt(3) L0).
 * h0 = layers * layer spacing, w0 = width_ratio * h0. A rotated lattice
 * (angle != 0, degrees, counter-clockwise) fills the same rectangle.
 */
#ifndef NETFRAC_LATTICE_H
#define NETFRAC_LATTICE_H

#include <stdint.h>

#include "netfrac/network.h"

typedef enum nf_lattice_kind {
    NF_LATTICE_TRIANGULAR = 0,
    NF_LATTICE_SQUARE,
    NF_LATTICE_HEXAGONAL
} nf_lattice_kind;

typedef struct nf_lattice_params {
    nf_lattice_kind kind;
    double L0;          /* strand initial length = bond length [length] */
    int64_t layers;     /* strand layers in h0 (>= 2) */
    double width_ratio; /* w0/h0 */
    double angle;       /* lattice rotation [degrees] */
    double notch;       /* crack length / w0, in [0, 1); 0 = un-notched */
} nf_lattice_params;

/* Name ("triangular", ...) and smallest loop size of a lattice kind. */
const char *nf_lattice_name(nf_lattice_kind kind);
int nf_lattice_n_loop(nf_lattice_kind kind);
/* Layer spacing (height of one strand layer) at angle 0 [length]. */
double nf_lattice_layer_spacing(nf_lattice_kind kind, double L0);
/* M, strands crossing the crack plane per unit reference length, closed form
 * [1/length]. angle = 0: the exact count for the default crack plane; other
 * angles: the average over plane positions, sum_b |b . e_y| / A_cell. */
double nf_lattice_M(nf_lattice_kind kind, double L0, double angle);

/* Build the pure-shear sample: nodes of the lattice inside [0,w0] x [0,h0],
 * strands between nearest neighbours, node roles, the crossing flags, and the
 * notch (strands crossing the crack plane at x < notch*w0 marked broken).
 * Nodes left with no path to a grip are not created. */
int nf_lattice_build(const nf_lattice_params *p, nf_network **out);

/* Strands crossing the crack plane, intact and notched, per unit width: the
 * counted M of a built sample. */
double nf_lattice_M_counted(const nf_network *net);

/* The periodic cell of a lattice kind rotated by angle [degrees]: lattice
 * vectors, basis atoms and the bonds of one cell, each bond once. Bond b joins
 * basis atom bond_from[b] of cell (i, j) to basis atom bond_to[b] of cell
 * (i + bond_di[b], j + bond_dj[b]); d[b] is its vector (length L0). The cell
 * of the built sample is this cell, placed as documented in lattice.c. */
#define NF_LATTICE_MAX_BASIS 2
#define NF_LATTICE_MAX_BONDS 3
typedef struct nf_lattice_cell {
    int n_basis;                           /* atoms per cell */
    int n_bonds;                           /* bonds per cell */
    double a1[2], a2[2];                   /* lattice vectors [length] */
    double basis[NF_LATTICE_MAX_BASIS][2]; /* atom offsets in the cell [length] */
    int bond_from[NF_LATTICE_MAX_BONDS];   /* basis atom in cell (i, j) */
    int bond_to[NF_LATTICE_MAX_BONDS];     /* basis atom in the neighbour cell */
    int bond_di[NF_LATTICE_MAX_BONDS];     /* neighbour cell offset along a1 */
    int bond_dj[NF_LATTICE_MAX_BONDS];     /* neighbour cell offset along a2 */
    double d[NF_LATTICE_MAX_BONDS][2];     /* bond vectors, from -> to [length] */
    double area;                           /* cell area [length^2] */
} nf_lattice_cell;
/* Fill *cell for kind (an invalid kind gives n_basis = 0). */
void nf_lattice_cell_get(nf_lattice_kind kind, double L0, double angle,
                         nf_lattice_cell *cell);
/* In-row node spacing at angle 0 [length]: L0 (triangular, square),
 * sqrt(3) L0 (hexagonal). Also the width of the LEFT/RIGHT role bands. */
double nf_lattice_row_spacing(nf_lattice_kind kind, double L0);

#endif
