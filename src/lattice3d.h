/* lattice3d.h - the 3D lattices behind lattice.h (private to src/): the
 * cubic cells and the sample builder, and the two steps the 2D and 3D
 * builders share (lattice.c). */
#ifndef NETFRAC_LATTICE3D_H
#define NETFRAC_LATTICE3D_H

#include "netfrac/lattice.h"
#include "netfrac/network.h"

/* The conventional cubic cell of a 3D kind, rotated by angle about z. */
void nf_lattice3d_cell(nf_lattice_kind kind, double L0, double angle,
                       nf_lattice_cell *cell);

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
