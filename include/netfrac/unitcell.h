/* unitcell.h - the periodic unit cell of a lattice under the pure-shear
 * deformation F = diag(1, lambda) (3D: diag(1, lambda, 1); rotated lattices:
 * the same F in the sample frame), with the internal (non-affine) shifts of
 * a multi-atom basis relaxed to equilibrium. Gives the strain energy density of an infinite sample, so
 * gamma0 = h0 * (W(lambda_c) - W(1)) (methods.md §3). */
#ifndef NETFRAC_UNITCELL_H
#define NETFRAC_UNITCELL_H

#include "netfrac/lattice.h"
#include "netfrac/strand.h"

/* Energy per unit reference area (2D) or volume (3D) W and nominal stress
 * s = dW/dlambda at stretch lambda = h/h0 (3D: plane strain, x and z held). Returns NF_ESOLVER
 * if the internal relaxation does not converge. */
int nf_unitcell_energy(nf_lattice_kind kind, double angle, const nf_strand *s,
                       double lambda, double *W, double *s_nominal);
/* The same for a given cell (nf_lattice_cell_of: any orientation, 3D tilts
 * included); the cell's L0 must be the strand's. */
int nf_unitcell_energy_cell(const nf_lattice_cell *cell, const nf_strand *s, double lambda,
                            double *W, double *s_nominal);

#endif
