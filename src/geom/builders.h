/* builders.h - the sample builders behind nf_lattice_build and
 * nf_coarse_build (sample.c dispatches on the dimension), the 3D crystal
 * frames, and the steps the builders share (private to src/geom/).
 *
 * Files, each using only those above it in this list:
 *   network.c       networks (network.h), strands copied between them
 *   kind.c          kinds and orientations as parameters
 *   sample_steps.c  size checks, the rotated crack plane, crossing and notch
 *   lattice3d.c     3D crystal frames and cells, tilted cracks, the 3D sample
 *   lattice.c       cells and M at any orientation (lattice.h)
 *   lattice2d.c     the 2D sample
 *   coarse_tree.c   the tree of cells of a 2D coarse layout (coarse_tree.h)
 *   coarse.c        the coarse layouts (auto, square leaves), the 2D coarse sample
 *   coarse3d.c      the coarse 3D slab
 *   sample.c        nf_lattice_build, nf_coarse_build */
#ifndef NETFRAC_GEOM_BUILDERS_H
#define NETFRAC_GEOM_BUILDERS_H

#include "netfrac/coarse.h"
#include "netfrac/lattice.h"
#include "netfrac/network.h"

/* ---- kind.c ---- */
/* A tilt (crack plane or front other than the default) needs a 3D lattice:
 * NF_EINVAL naming network.crack_plane and crack_front otherwise. */
int nf_lattice_check_orientation(const nf_lattice_params *p);

/* ---- network.c ---- */
/* The strands of src (ends, level, span, weight, broken, crossing; not the
 * offsets) into d, which has as many. */
void nf__network_copy_strands(nf_network *d, const nf_network *src);

/* ---- sample_steps.c ---- */
/* The checks every sample shares: L0, layers, width_ratio, angle, notch
 * (NF_EINVAL naming network.<key>, the value and what is allowed). */
int nf_lattice_check_sample(const nf_lattice_params *p);
/* The crack plane of a rotated sample: h0/2, moved to the middle of the gap
 * to the next node level above while a node lies within eps of it. */
double nf_lattice_crack_plane_rotated(const nf_network *net, double eps);
/* Mark the strands crossing y = net->y_crack (crossing flags) and break those
 * whose crossing point has x < x_notch (the notch); counts n_notched. */
void nf_lattice_mark_crack(nf_network *net, double x_notch);
/* The last step of a builder: the crack marked (nf_lattice_mark_crack),
 * the nodes no strand holds pruned (nf_network_prune), and *net handed to
 * *out; on failure *net is destroyed. *net is NULL after. */
int nf_lattice_finish(nf_network **net, double x_notch, nf_network **out);

/* ---- lattice3d.c ---- */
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

/* ---- lattice.c ---- */
/* angle reduced to (-360, 360): angle 360 is exactly angle 0 */
double nf_lattice_reduce_angle(double angle);
/* out = the rotation (cos c, sin s) of v. */
void nf_lattice_rotate(double c, double s, const double v[2], double out[2]);

/* ---- lattice2d.c ---- */
/* nf_lattice_build for a 2D kind. */
int nf_lattice2d_build(const nf_lattice_params *p, nf_network **out);

/* ---- coarse.c ---- */
/* The layout with what is not chosen (NAN) set to the base layout. */
nf_coarse_params nf_coarse_base_filled(const nf_coarse_params *c);
/* nf_coarse_build for a 2D kind, cp already filled. */
int nf_coarse2d_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                      nf_network **out);

/* ---- coarse3d.c ---- */
/* nf_coarse_build for the 3D lattices: a periodic slab one cube cell thick,
 * coarse-grained in x and y (simple_cubic, bcc, diamond); NF_EINVAL for free
 * z faces or a thickness other than 1, naming the key. cp already filled. */
int nf_coarse3d_build(const nf_lattice_params *p, const nf_coarse_params *cp,
                      nf_network **out);

#endif
