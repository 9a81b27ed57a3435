/* backend.h - what Newton (newton.c) asks of a backend: evaluate the strand
 * energy, its gradient and Hessian, factor and solve with H + sigma I, and
 * measure a step (methods.md §4).
 *
 * newton.c holds the whole nonlinear method (shift ladder, line search,
 * trust region, convergence and attainable-accuracy tests, saddle escapes,
 * budgets); a backend is a table of operations on an opaque context, as
 * PETSc's ops tables or GSL's method tables:
 *  - CHOLMOD (backend_cholmod.c): nf_system_eval, nf_system_energy_along,
 *    nf_system_strand_step_max and linsolve.c's LL' factorisation, in this
 *    process;
 *  - PETSc (petsc_backend.c): each rank evaluates its own strands, the
 *    Hessian is a distributed Mat, the factorisation MUMPS's Cholesky (with
 *    its inertia) or a preconditioner set-up for CG.
 *
 * Every array an operation takes or gives is replicated: x of size n_full,
 * gradients, right-hand sides and steps of size n_free (the serial free
 * numbering of nf_system). Every value an operation returns, and every
 * array it fills, is bit-identical on all ranks (reductions are followed by
 * a broadcast of one rank's result, distributed vectors are gathered to
 * every rank), so newton.c takes the same decisions everywhere and needs no
 * MPI itself. Operations are collective over the backend's ranks. */
#ifndef NETFRAC_BACKEND_H
#define NETFRAC_BACKEND_H

#include <stddef.h>

#include "netfrac/assembly.h"
#include "netfrac/solver.h"

/* eval's hessian argument */
enum { NF_HESSIAN_NONE = 0, NF_HESSIAN_EXACT = 1, NF_HESSIAN_CONVEX = 2 };

typedef struct nf_backend_ops {
    const char *name; /* "cholmod", "petsc" */
    /* At x (size n_full, prescribed coordinates set): the total energy *U,
     * the gradient over the free coordinates gf (size n_free), and when
     * hessian != 0 the Hessian H, kept for diagonal_mean and factor
     * (hessian = NF_HESSIAN_CONVEX: convexified, assembly.h NF_EVAL_CONVEX). */
    int (*eval)(void *ctx, const double *x, int hessian, double *U, double *gf);
    /* Mean |H_ii| over the free coordinates of the last Hessian (not
     * guarded: newton.c replaces a zero or non-finite mean by 1). */
    double (*diagonal_mean)(void *ctx);
    /* Factor (or set the preconditioner up for) H + sigma I of the last
     * Hessian. *posdef = 0 if the matrix is proven not positive definite
     * (LL' failed, or MUMPS's inertia has a negative eigenvalue), then
     * solve must not be called; 1 otherwise (an iterative backend, which
     * cannot tell, always says 1 and lets solve report). */
    int (*factor)(void *ctx, double sigma, int *posdef);
    /* out = (H + sigma I)^{-1} rhs with the last factor (size n_free; may
     * alias). *failed = 1 if the solve did not deliver a step (CG met
     * negative curvature, KSP_DIVERGED_INDEFINITE_MAT, or diverged): newton.c
     * then raises sigma as for a failed factorisation. */
    int (*solve)(void *ctx, const double *rhs, double *out, int *failed);
    /* Energy at x + t dx (dx over the free coordinates, size n_free); must
     * not touch what eval keeps. */
    double (*energy_along)(void *ctx, const double *x, const double *dx, double t);
    /* nf_system_strand_step_max over all strands of the network. */
    double (*strand_step_max)(void *ctx, const double *dx);
    /* The backend's own words on why the last solve failed ("PETSc KSP
     * DIVERGED_ITS"), written into buf when newton.c reports a failure; NULL
     * if the backend has none. */
    void (*detail)(void *ctx, char *buf, size_t n);
    void (*destroy)(void *ctx);
    /* 1 if factor's *posdef = 1 proves H + sigma I positive definite (a
     * Cholesky or an LDL' with its inertia), 0 if it only means "not proven
     * otherwise" (CG's preconditioner); NULL: proven. */
    int (*proves_definite)(void *ctx);
} nf_backend_ops;

typedef struct nf_backend {
    const nf_backend_ops *ops;
    void *ctx;
} nf_backend;

/* CHOLMOD in this process on sys (which must outlive the backend). */
int nf_backend_cholmod(nf_system *sys, nf_backend *out);

/* Partition sys over the ranks and set KSP and PC up from sp (petsc_solver,
 * petsc_options) and the options taken from the command line (PETSc's own,
 * which win): the backend's operations in *out (backend.h; out->ops->destroy
 * frees it). Initialises PETSc on first use. Collective. */
int nf_backend_petsc(nf_system *sys, const nf_solver_params *sp, nf_backend *out);

#endif
