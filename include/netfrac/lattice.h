/* lattice.h - the lattices and the pure-shear sample built from them.
 *
 * 2D, default orientations (angle = 0), crack plane y = h0/2 (methods.md §2):
 *   triangular (n_loop 3): a bond family parallel to the crack plane;
 *                          layer spacing sqrt(3)/2 L0, M = 2/L0.
 *   square     (n_loop 4): bonds along x and y; layer spacing L0, M = 1/L0.
 *   hexagonal  (n_loop 6): one bond family perpendicular to the crack plane
 *                          (these strands cross it); layer spacing 3/2 L0,
 *                          M = 1/(sqrt(3) L0).
 * 3D (lattice3d.c), cubic axes along x, y, z at angle 0, cube edge a; the
 * crack plane is a cube face plane y = const between two atom layers, the
 * crack front runs along z (methods.md §7):
 *   simple_cubic (n_loop 4): a = L0, bonds along the axes; layer spacing L0,
 *                            M = 1/L0^2.
 *   bcc          (n_loop 4): a = 2 L0/sqrt3, bonds along <111>; layer
 *                            spacing a/2 = L0/sqrt3, M = 4/a^2 = 3/L0^2.
 *   diamond      (n_loop 6): a = 4 L0/sqrt3, bonds along <111>; layer
 *                            spacing a/4 = L0/sqrt3, M = 4/a^2 = 3/(4 L0^2).
 * h0 = layers * layer spacing, w0 = width_ratio * h0, t0 = thickness * a
 * (3D). A rotated lattice (angle != 0, degrees, counter-clockwise about z)
 * fills the same box.
 * 3D orientation (any): the crack plane (h k l) of the cubic axes is the
 * sample's y plane and the crack front [u v w] (in that plane) its z axis;
 * x = y cross z; then the lattice is turned by angle about z. Defaults (0 1 0)
 * and [0 0 1]. The sample repeats along z with the period a |[u v w]| (the
 * cubic lattice vector a (u, v, w), the indices reduced by their gcd), so
 * t0 = thickness * a |[u v w]|; h0 keeps the default layer spacing.
 */
#ifndef NETFRAC_LATTICE_H
#define NETFRAC_LATTICE_H

#include <stdint.h>

#include "netfrac/network.h"

typedef enum nf_lattice_kind {
    NF_LATTICE_TRIANGULAR = 0,
    NF_LATTICE_SQUARE,
    NF_LATTICE_HEXAGONAL,
    NF_LATTICE_SIMPLE_CUBIC,
    NF_LATTICE_BCC,
    NF_LATTICE_DIAMOND
} nf_lattice_kind;

/* The z faces of a 3D sample. */
typedef enum nf_z_faces {
    NF_Z_PERIODIC = 0, /* period t0: an infinitely thick sample (default) */
    NF_Z_FREE = 1      /* traction-free faces z = 0, t0 */
} nf_z_faces;

/* Largest |index| of a 3D crack plane (h k l) or front [u v w]: the
 * config's limit and the lattice builder's. */
#define NF_INDEX_MAX 1000

typedef struct nf_lattice_params {
    nf_lattice_kind kind;
    double L0;          /* strand initial length = bond length [length] */
    int64_t layers;     /* strand layers in h0 (>= 2) */
    double width_ratio; /* w0/h0 */
    double angle;       /* lattice rotation [degrees] */
    double notch;       /* crack length / w0, in [0, 1); 0 = un-notched */
    int64_t thickness;  /* 3D: periods along z (>= 1); ignored in 2D */
    int z_faces;        /* 3D: nf_z_faces */
    int plane[3];       /* 3D: crack plane (h k l); all 0 = (0 1 0) */
    int front[3];       /* 3D: crack front [u v w]; all 0 = [0 0 1] */
} nf_lattice_params;

/* 1 if p has the default orientation ((0 1 0), [0 0 1], any angle about z),
 * the one nf_lattice_cell_get and nf_lattice_M describe. */
int nf_lattice_about_z(const nf_lattice_params *p);
/* Period of a 3D sample along z, a |[u v w]| (NAN in 2D) [length]. */
double nf_lattice_z_period(const nf_lattice_params *p);

/* Name ("triangular", ...), smallest loop size and spatial dimension (2 or
 * 3; 0 for an invalid kind) of a lattice kind. */
const char *nf_lattice_name(nf_lattice_kind kind);
/* The kind of a name (as nf_lattice_name gives it), or -1. */
int nf_lattice_by_name(const char *name);
int nf_lattice_n_loop(nf_lattice_kind kind);
int nf_lattice_dim(nf_lattice_kind kind);
/* Cube edge a of a 3D lattice (L0, 2 L0/sqrt3, 4 L0/sqrt3); NAN in 2D. */
double nf_lattice_cube_edge(nf_lattice_kind kind, double L0);
/* Layer spacing (height of one strand layer) at angle 0 [length]. */
double nf_lattice_layer_spacing(nf_lattice_kind kind, double L0);
/* M, strands crossing the crack plane per unit reference length (2D) or
 * area (3D), closed form [1/length^(d-1)]. angle = 0: the exact count for
 * the default crack plane; other angles: the average over plane positions,
 * sum_b |b . e_y| / V_cell (V the cell's area in 2D, volume in 3D). */
double nf_lattice_M(nf_lattice_kind kind, double L0, double angle);

/* Build the pure-shear sample: nodes of the lattice inside [0,w0] x [0,h0]
 * (x [0,t0] in 3D, [0,t0) with periodic z faces), strands between nearest
 * neighbours (in 3D with periodic z, strands across z = t0 wrap round and
 * carry an offset, network.h), node roles, the crossing flags, and the notch
 * (strands crossing the crack plane at x < notch*w0 marked broken; in 3D a
 * through-thickness crack). Nodes left with no path to a grip are not
 * created. */
int nf_lattice_build(const nf_lattice_params *p, nf_network **out);

/* Strands crossing the crack plane, intact and notched, per unit width (2D)
 * or area w0 t0 (3D): the counted M of a built sample. */
double nf_lattice_M_counted(const nf_network *net);

/* The periodic cell of a lattice kind rotated by angle [degrees] about z:
 * lattice vectors, basis atoms and the bonds of one cell, each bond once.
 * Bond b joins basis atom bond_from[b] of cell (i, j, k) to basis atom
 * bond_to[b] of cell (i + bond_di[b], j + bond_dj[b], k + bond_dk[b]); d[b]
 * is its vector (length L0). 2D cells have dim 2 (z components and a3, dk
 * zero); 3D cells are the conventional cubic cells (a1, a2, a3 along the
 * rotated x, y and z). The cell of the built sample is this cell, placed as
 * documented in lattice2d.c and lattice3d.c. */
#define NF_LATTICE_MAX_BASIS 8
#define NF_LATTICE_MAX_BONDS 16
typedef struct nf_lattice_cell {
    int dim;                               /* 2 or 3 */
    int n_basis;                           /* atoms per cell */
    int n_bonds;                           /* bonds per cell */
    double a1[3], a2[3], a3[3];            /* lattice vectors [length] */
    double basis[NF_LATTICE_MAX_BASIS][3]; /* atom offsets in the cell [length] */
    int bond_from[NF_LATTICE_MAX_BONDS];   /* basis atom in cell (i, j, k) */
    int bond_to[NF_LATTICE_MAX_BONDS];     /* basis atom in the neighbour cell */
    int bond_di[NF_LATTICE_MAX_BONDS];     /* neighbour cell offset along a1 */
    int bond_dj[NF_LATTICE_MAX_BONDS];     /* neighbour cell offset along a2 */
    int bond_dk[NF_LATTICE_MAX_BONDS];     /* neighbour cell offset along a3 */
    double d[NF_LATTICE_MAX_BONDS][3];     /* bond vectors, from -> to [length] */
    double area;                           /* cell area (2D) or volume (3D) */
} nf_lattice_cell;
/* Fill *cell for kind (an invalid kind gives n_basis = 0). */
void nf_lattice_cell_get(nf_lattice_kind kind, double L0, double angle,
                         nf_lattice_cell *cell);
/* The cell of the sample p describes (its kind, L0 and orientation, 3D
 * tilts included). NF_EINVAL for an impossible orientation (a zero or
 * non-integer index, a front not in the crack plane, a tilt in 2D). */
int nf_lattice_cell_of(const nf_lattice_params *p, nf_lattice_cell *cell);
/* M of the sample p describes: nf_lattice_M for the default orientation
 * (any angle); for a tilt the exact count of the infinite lattice across
 * its crack plane, which runs in the widest gap between the atom planes
 * parallel to (h k l) nearest h0/2 (NAN if the orientation is impossible). */
double nf_lattice_M_of(const nf_lattice_params *p);
/* In-row node spacing along x at angle 0 [length]: L0 (triangular, square),
 * sqrt(3) L0 (hexagonal), a (3D). Also the width of the LEFT/RIGHT role
 * bands. */
double nf_lattice_row_spacing(nf_lattice_kind kind, double L0);

#endif
