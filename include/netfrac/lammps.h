/* lammps.h - a network state and its strand law for LAMMPS: a data file
 * (atom_style bond), a bond_style table file and an input script that
 * minimises the state with the grips held, so a user can rerun a netfrac
 * network there.
 *
 * Conventions of the files:
 *  - units lj (netfrac is unit-free: lengths and forces keep their values),
 *    dimension 2, every atom of mass 1.
 *  - atom types: 1 free node, 2 bottom (clamped), 3 top (clamped at the grip
 *    height of the state), 4 left/right side (x fixed, y free); a node with
 *    several roles takes the first of bottom, top, side.
 *  - one bond type per distinct (span m, weight w) of the intact strands;
 *    bond type k is table section STRAND_k with F(r) = w f(r/m) and
 *    E(r) = w m u(r/m) (methods.md §5), sampled evenly in r from
 *    lo_over_L0 * m L0 to hi_over_Lf * m L_f. LAMMPS's table force is
 *    -dE/dr (positive = repulsive), so a stretched strand (tension f > 0)
 *    is written with force -w f; FP gives dF/dr = -(w/m) k at both ends.
 *  - broken strands (the notch, ruptures) are left out.
 *  - hanging nodes of a coarse-grained network (network.h master) cannot be
 *    tied to their masters' midpoint by a LAMMPS minimisation: they are
 *    exported as free atoms and the input script says so (export a network
 *    built with network.coarse = off for an exact comparison).
 */
#ifndef NETFRAC_LAMMPS_H
#define NETFRAC_LAMMPS_H

#include <stdint.h>
#include <stdio.h>

#include "netfrac/puretest.h"
#include "netfrac/strand.h"

#define NF_LAMMPS_MAX_TYPES 64 /* bond types (distinct span, weight) */

typedef struct nf_lammps_options {
    int64_t table_points; /* rows of each table, >= 10 (default 5000) */
    double lo_over_L0;    /* first table length / (m L0), in (0, 1) (default 0.05) */
    double hi_over_Lf;    /* last table length / (m L_f), > 1 (default 1.5) */
    int affine_start;     /* 1: atoms at the affine stretch of the reference to
                             the state's h (LAMMPS finds the equilibrium
                             itself); 0: at the state's positions */
    double U_ref;         /* netfrac's energy of the state [force*length], NAN:
                             unknown; printed next to LAMMPS's by the script */
} nf_lammps_options;

void nf_lammps_options_default(nf_lammps_options *o);

/* The bond types of a network: (span, weight) of each type (size
 * NF_LAMMPS_MAX_TYPES) and the type of each strand (size n_strands, 0 for a
 * broken strand). NF_EINVAL if there are more than NF_LAMMPS_MAX_TYPES. */
int nf_lammps_bond_types(const nf_network *net, double *span, double *weight,
                         int *n_types, int *type_of);

/* The three files, each to its stream. */
int nf_lammps_write_data(const nf_state *st, const nf_strand *s,
                         const nf_lammps_options *o, const char *title, FILE *fp);
int nf_lammps_write_table(const nf_network *net, const nf_strand *s,
                          const nf_lammps_options *o, FILE *fp);
int nf_lammps_write_input(const nf_state *st, const nf_strand *s,
                          const nf_lammps_options *o, const char *data_name,
                          const char *table_name, FILE *fp);

/* DIR/network.data, DIR/strand.table and DIR/in.minimize, each written to a
 * temporary name and renamed; on failure none of them is left. */
int nf_lammps_export(const char *dir, const nf_state *st, const nf_strand *s,
                     const nf_lammps_options *o, const char *title);

/* netfrac's energy of a state, sum over intact strands of w m u(L/m)
 * [force*length]. */
double nf_lammps_state_energy(const nf_state *st, const nf_strand *s);

#endif
