/* lattice3d.h - the 3D lattices behind lattice.h (private to src/): the
 * cubic cells and the sample builder, and the two steps the 2D and 3D
 * builders share (lattice.c). */
#ifndef NETFRAC_LATTICE3D_H
#define NETFRAC_LATTICE3D_H

#include "netfrac/lattice.h"
#include "netfrac/network.h"

/* The rotation R (sample = R crystal) and z period [length] of a 3D
 * sample's orientation (lattice.h); NF_EINVAL naming network.crack_plane /
 * crack_front for an impossible one. */
int nf_lattice3d_frame(const nf_lattice_params *p, double R[3][3], double *period);
/* The conventional cubic cell of a 3D kind, rotated by R. */
void nf_lattice3d_cell(nf_lattice_kind kind, double L0, const double R[3][3],
                       nf_lattice_cell *cell);

/* A tilted sample's crack plane and M in closed form: of the atom planes
 * parallel to (h k l) the crack runs in the widest gap (the cleavage gap:
 * fewest strands cut), the one nearest h0/2; *M counts the strands across
 * it per unit area in the infinite lattice. */
int nf_lattice3d_tilted_crack(const nf_lattice_params *p, double *y_crack, double *M);
/* nf_lattice_build for a 3D kind. */
int nf_lattice3d_build(const nf_lattice_params *p, nf_network **out);

/* Shared with lattice.c. The crack plane of a rotated sample: h0/2, moved to
 * the middle of the gap to the next node level above while a node lies
 * within eps of it. */
double nf_lattice_crack_plane_rotated(const nf_network *net, double eps);
/* The checks every sample shares: L0, layers, width_ratio, angle, notch
 * (NF_EINVAL naming network.<key>, the value and what is allowed). */
int nf_lattice_check_sample(const nf_lattice_params *p);
/* Mark the strands crossing y = net->y_crack (crossing flags) and break those
 * whose crossing point has x < x_notch (the notch); counts n_notched. */
void nf_lattice_mark_crack(nf_network *net, double x_notch);

#endif
