/* identify.h - the inverse method (methods.md §8): the m-FJC strand law whose
 * simulated un-notched pure-shear response matches a measured one.
 *
 * Measured: the grip force F at heights h of an un-notched sample of height
 * h0 and width w0, i.e. the nominal stress s_i = F_i / w0 at the stretches
 * lambda_i = h_i / h0. Simulated: the periodic unit cell of the lattice
 * (unitcell.h) under F = diag(1, lambda), s(lambda) = dW/dlambda. The unit
 * cell is the large-sample limit of the un-notched sample (the finite
 * sample's boundary layers change Gamma0 by 0.05-1% at 40-320 layers,
 * doc/benchmarks.md §1), costs microseconds instead of seconds per curve,
 * and does not depend on the sample size the user simulates later.
 * Least squares on r_i = (s(lambda_i) - s_i) / max s over u = (ln K1, ln K2,
 * ln Lx) with L0 (the lattice spacing) fixed, several starts (lsq.h).
 */
#ifndef NETFRAC_IDENTIFY_H
#define NETFRAC_IDENTIFY_H

#include <stdint.h>

#include "netfrac/config.h"
#include "netfrac/lattice.h"
#include "netfrac/lsq.h"
#include "netfrac/strand.h"

typedef struct nf_identify_input {
    nf_lattice_kind kind;
    double angle;             /* lattice rotation [degrees] */
    nf_reference reference;   /* of the strand law */
    double L0;                /* lattice spacing = strand length at h0 [length] */
    double f_f;               /* rupture force (kept in the law; not fitted) [force] */
    const double *lambda, *s; /* size n: measured h/h0 [-], F/w0 [force/length] */
    int64_t n;
} nf_identify_input;

typedef struct nf_identify_result {
    double K1, K2, Lx;          /* identified law [force], [force], [length] */
    double K1_sd, K2_sd, Lx_sd; /* standard errors */
    double rms_rel, max_rel;    /* rms, max |s(lambda_i) - s_i| / max s [-] */
    double r2;                  /* 1 - SS_res / SS_tot of s */
    int starts;
    nf_lsq_result lsq;
} nf_identify_result;

/* Identify K1, K2, Lx. NF_OK with r filled (r->lsq.reason: converged or
 * not); NF_EINVAL for bad input (n < 4, lambda not > 1 somewhere, L0 or f_f
 * not positive) or when no start can be evaluated; NF_ENOMEM. */
int nf_identify_mfjc(const nf_identify_input *in, nf_identify_result *r);

/* Refine r (from nf_identify_mfjc) on the finite un-notched sample of case c
 * (its network and solver keys; the strand comes from the parameters): the
 * same least squares with s(lambda_i) from nf_puretest_unnotched_at, one
 * start at r's law. Removes the unit cell's finite-size bias when c has the
 * measured sample's layers; costs one sample loading per evaluation. NF_OK
 * with r replaced when the run converged to a lower cost (r->lsq.reason
 * says), NF_ESOLVER if the sample has no equilibrium at r's law. */
int nf_identify_refine_sample(const nf_identify_input *in, const nf_case *c,
                              nf_identify_result *r);

/* The unit-cell nominal stress s(lambda) [force/length] of a law (for the
 * curves written by identify). NF_ESOLVER if the cell does not relax. */
int nf_identify_cell_stress(nf_lattice_kind kind, double angle, const nf_strand *s,
                            double lambda, double *stress);

#endif
