/* assembly.h - total strand energy, its gradient and Hessian on a network
 * with the pure-shear boundary conditions (methods.md §4).
 *
 *   U = sum_s u_s(L_s),  dU/dx_j = f n  (n = (x_j - x_i)/L),
 *   Hessian block of a strand  B = k n n^T + (f/L)(I - n n^T),
 *   [H_ii, H_jj, H_ij] += [B, B, -B].
 * A strand of span m and weight w (network.h) carries F(L) = w f(L/m): a
 * coarse strand of level l in the bulk has m = 2^l, w = m^(d-1)
 * (methods.md §5). Artificial linear springs, each on the geometry of a
 * strand (its ends and periodic offset), can be added (the force-decay
 * protocol, methods.md §6).
 *
 * The unknowns are the free node coordinates (dof map from the node roles).
 * The Hessian's sparsity pattern (upper triangle, compressed columns) is
 * built once from every strand, broken ones included: rupture writes
 * explicit zeros and never changes the pattern.
 */
#ifndef NETFRAC_ASSEMBLY_H
#define NETFRAC_ASSEMBLY_H

#include <stdint.h>

#include "netfrac/network.h"
#include "netfrac/strand.h"

/* An artificial linear spring u = k/2 (L - rest)^2 on the geometry of strand
 * `strand`: L = |sum_k a_k x_k + o_s| over the strand's terms and periodic
 * offset, so it joins the strand's ends (across a periodic boundary when the
 * strand does) and uses the strand's Hessian slots. */
typedef struct nf_spring {
    int64_t strand; /* the strand whose ends it joins */
    double k;       /* stiffness [force/length] */
    double rest;    /* rest length [length] */
    double L, f;    /* length [length] and tension [force] at the last evaluation */
} nf_spring;

typedef struct nf_system {
    const nf_network *net; /* not owned */
    const nf_strand *law;  /* the fine strand law, not owned */
    int dim;
    int64_t n_full;      /* dim * n_nodes */
    int64_t n_free;      /* unknowns */
    int64_t *dof;        /* free index of each coordinate or -1, size n_full */
    int64_t *free_coord; /* coordinate of each unknown, size n_free */
    /* Hessian pattern, upper triangle, CSC, sorted rows */
    int64_t *Ap; /* size n_free+1 */
    int64_t *Ai; /* size nnz */
    double *Ax;  /* size nnz */
    int64_t nnz;
    int64_t *term_ptr;  /* strand s has terms term_ptr[s] .. term_ptr[s+1]-1 */
    int64_t *term_node; /* node of each term, size term_ptr[n_strands] */
    double *term_coef;  /* coefficient a_k of each term */
    int64_t *slot_ptr;  /* strand s owns slot[slot_ptr[s] .. slot_ptr[s+1]-1] */
    int64_t *slot;      /* position in Ax of each Hessian entry of a strand, in
                           the order of term pairs k <= l (k = l: upper
                           triangle of the block), -1 if absent */
    int64_t n_hanging;  /* hanging nodes, their positions from their masters */
    int64_t *hang_node; /* size n_hanging */
    int64_t *hang_ptr;  /* expansion of hanging node h over free nodes:
                           hang_ptr[h] .. hang_ptr[h+1]-1 */
    int64_t *hang_master;
    double *hang_coef;
    int64_t n_springs;  /* active artificial springs */
    int64_t spring_cap; /* allocated */
    nf_spring *springs; /* size spring_cap */
    int64_t n_top_y;    /* coordinates moved by the grip */
    int64_t *top_y;     /* size n_top_y */
    double *g;          /* gradient workspace over all coordinates, size n_full */
    double *f_strand;   /* force of each strand at the last evaluation, size n_strands */
    double *L_strand;   /* length of each strand at the last evaluation, size n_strands */
    double *k_strand; /* stiffness df/dL at the last Hessian evaluation, size n_strands */
    int threads;      /* OpenMP threads for assembly (1 = serial) */
} nf_system;

/* Build the dof map and the Hessian pattern of net with the pure-shear roles.
 * The system keeps pointers to net and law; they must outlive it. */
int nf_system_create(const nf_network *net, const nf_strand *law, int threads,
                     nf_system **out);
void nf_system_destroy(nf_system **sys);
/* The threads nf_system_create should use for solver.threads = requested:
 * that number, or with 0 every processor (1 without OpenMP). */
int nf_system_threads(int64_t requested);

/* Put the grip at height h: prescribed coordinates of x (size n_full) set to
 * their reference values, top y moved by h - h0; hanging nodes placed at
 * their masters' midpoints. Free coordinates untouched. */
void nf_system_apply_grip(const nf_system *sys, double h, double *x);

/* Place the hanging nodes of x at their masters' midpoints. */
void nf_system_place_hanging(const nf_system *sys, double *x);

/* What to compute. NF_EVAL_CONVEX (with NF_EVAL_HESSIAN): the Hessian without
 * the geometric stiffness f/L (I - n n') of strands in compression (f < 0),
 * a sum of positive semidefinite blocks (newton.c, methods.md §4). */
enum { NF_EVAL_ENERGY = 1, NF_EVAL_GRADIENT = 2, NF_EVAL_HESSIAN = 4, NF_EVAL_CONVEX = 8 };

/* Evaluate at x (size n_full). Energy returned in *U (if NF_EVAL_ENERGY),
 * gradient over all coordinates in sys->g (reactions included), Hessian
 * values in sys->Ax. Strand forces/lengths are stored in f_strand/L_strand
 * when the gradient is asked for. */
void nf_system_eval(nf_system *sys, const double *x, int what, double *U);

/* One strand's kernel, the one nf_system_eval uses (for backends that
 * assemble their own share of the strands): strand s at x (size n_full)
 * gives its unit vector n (size dim), returns its length L, and stores its
 * force f, stiffness k = dF/dL and energy u (each may be NULL). Its gradient
 * on term node t_k is a_k f n (sys->term_coef, term_node); its Hessian block
 * between terms k, l is a_k a_l B. Broken flags are not looked at. */
double nf_system_strand_eval(const nf_system *sys, const double *x, int64_t s, double *n,
                             double *f, double *k, double *u);

/* B = k n n' + (f/L)(I - n n') (d x d in the top-left of B); for the
 * convexified Hessian (NF_EVAL_CONVEX) pass f = max(f, 0). */
void nf_system_strand_block(int d, const double *n, double L, double f, double k,
                            double B[3][3]);

/* Energy only at x + t*dx over the free coordinates (dx size n_free), for the
 * line search; does not touch sys->g. */
double nf_system_energy_along(const nf_system *sys, const double *x, const double *dx,
                              double t);

/* The largest change of an intact strand's end-to-end vector under the step
 * dx (over the free coordinates, size n_free), relative to its rest length:
 * max_s |dv_s| / (m_s L0). */
double nf_system_strand_step_max(const nf_system *sys, const double *dx);
/* One strand's share of it, before the division by L0: |dv_s| / m_s (for
 * backends that measure their own share of the strands). */
double nf_system_strand_step(const nf_system *sys, int64_t s, const double *dx);

/* Put n artificial springs (replacing any before): spring q on strand
 * strand[q] (which must join two distinct nodes; it may be broken), with
 * stiffness k[q] > 0 and rest length rest[q] > 0. Storage grows only when n
 * exceeds every earlier set. NF_EINVAL naming the spring, NF_ENOMEM; on
 * failure the earlier set stays. */
int nf_system_springs_on(nf_system *sys, int64_t n, const int64_t *strand,
                         const double *k, const double *rest);
/* Move the rest length of spring q (ignored if there is no spring q). */
void nf_system_spring_rest(nf_system *sys, int64_t q, double rest);
/* Remove every artificial spring. */
void nf_system_springs_off(nf_system *sys);

/* Total force on the grip (sum of the top-y reactions) from sys->g [force]. */
double nf_system_grip_force(const nf_system *sys);

/* Largest L/L_f among intact strands of level 0 from L_strand (call after a
 * gradient evaluation); its index in *which (may be NULL). Coarse strands:
 * the largest (L/m)/L_f in *coarse_max (may be NULL). */
double nf_system_stretch_max(const nf_system *sys, int64_t *which, double *coarse_max);

#endif
