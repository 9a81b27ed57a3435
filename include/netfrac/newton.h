/* newton.h - one equilibrium: minimise the total strand energy over the free
 * coordinates at a fixed grip (methods.md §4).
 *
 * Damped Newton: solve (H + sigma I) dx = -g, sigma = 0 when H is positive
 * definite, else raised tenfold from a small multiple of the mean diagonal
 * until the factorisation succeeds (a shifted, Levenberg-type step that
 * always descends); far from convergence after an indefinite Hessian, the
 * convexified one; Armijo backtracking on the energy within a trust region
 * in strand geometry. A point with a small gradient is accepted only if H
 * itself factorises (a stable minimum); a saddle (e.g. a buckling flank) is
 * left along its mode of negative curvature, or kept as marginally stable
 * when that mode cannot lower the energy beyond round-off (newton.c).
 *
 * Non-convergence is an outcome (reason < 0), not an error. */
#ifndef NETFRAC_NEWTON_H
#define NETFRAC_NEWTON_H

#include <stdint.h>

#include "netfrac/assembly.h"
#include "netfrac/clock.h"
#include "netfrac/solver.h"

/* Work counters and where the time went [s]. */
typedef struct nf_solver_stats {
    int64_t load_steps; /* accepted load steps (incl. h_c refinement) */
    int64_t newton_iterations;
    int64_t factorizations; /* numeric Cholesky factorisations */
    int64_t analyses;       /* symbolic analyses */
    int64_t shifted;        /* factorisations that needed a shift */
    int64_t step_cuts;      /* load steps halved after a failure */
    int64_t saddle_escapes; /* converged points rejected as not minima */
    int64_t attained;       /* converged at Newton's attainable accuracy: a stable
                               state with a small residual from which the step
                               lowered neither the residual nor, beyond round-off,
                               the energy, or a stable floppy step whose Newton
                               decrement is below the energy's round-off with
                               max|g| <= 1e3 tol (newton.c) */
    int64_t marginal;       /* converged at a stationary state with negative
                               curvature so weak that following its mode lowers
                               the energy by no more than round-off (newton.c) */
    double t_assembly, t_factor, t_solve, t_linesearch, t_total;
} nf_solver_stats;

typedef enum nf_newton_reason {
    NF_NEWTON_CONVERGED = 1,
    NF_NEWTON_MAX_ITER = -1,   /* no convergence within max_iter */
    NF_NEWTON_NO_DESCENT = -2, /* line search could not lower the energy */
    NF_NEWTON_UNSTABLE = -3    /* kept converging to non-minima */
} nf_newton_reason;
const char *nf_newton_reason_name(int reason);

typedef struct nf_newton_params {
    double tol_step;     /* accept when max|dx| < tol_step [length] */
    double tol_residual; /* ... and max|g| < tol_residual [force] */
    int64_t max_iter;    /* iterations with a positive definite Hessian; those with an
                            indefinite one (a snap-through) get 9 x max_iter more */
    int64_t max_escapes; /* saddle escapes by a random perturbation (where no mode
                            of negative curvature is found) before giving up;
                            0: a saddle is reported at once */
    double escape_size;  /* perturbation amplitude for an escape [length] */
    double max_expand;   /* longest expanded step along negative curvature [length] */
} nf_newton_params;

typedef struct nf_newton_report {
    int reason; /* nf_newton_reason */
    int64_t iterations;
    double residual; /* max|g| over free coordinates at the end [force] */
    double step;     /* last max|dx| [length] */
    double energy;   /* total energy at the end [force*length] */
    int64_t escapes;
    int64_t
        iterations_near; /* iterations until max|g| last stood above 1e3 x tol_residual
                            (the rest: the slow tail along floppy modes) */
    char detail[160];    /* backend's own words on a failure (PETSc's KSP
                            converged reasons), "" if none */
} nf_newton_report;

typedef struct nf_newton nf_newton; /* workspace, allocated once */

/* With the CHOLMOD backend (backend.h). */
int nf_newton_create(nf_system *sys, nf_newton **out);

/* The same with the backend of sp (sp->backend, and for NF_BACKEND_PETSC
 * its petsc_* keys): every later nf_newton_solve goes to that backend. With
 * PETSc the call is collective over MPI_COMM_WORLD. NF_EINVAL if the backend
 * is not built in. */
int nf_newton_create_with(nf_system *sys, const nf_solver_params *sp, nf_newton **out);
void nf_newton_destroy(nf_newton **nw);

/* Minimise from x (size n_full; prescribed coordinates already set by
 * nf_system_apply_grip). On return x holds the last iterate; on convergence
 * sys->g, sys->f_strand, sys->L_strand are those of x. Returns NF_OK (see
 * rep->reason) or a negative status on an error. */
int nf_newton_solve(nf_newton *nw, double *x, const nf_newton_params *p,
                    nf_solver_stats *stats, nf_newton_report *rep);

/* The tangent t = dx/dh (size n_free) of the equilibrium path at x, the state
 * a solve has just converged to at grip height h: t = -(H + sigma I)^{-1}
 * dg/dh with the solve's last factorisation (the stable state's, at the
 * neutral shift, unless it ended otherwise) and dg/dh by a forward
 * difference of the grip. With CHOLMOD it leaves sys->g, f_strand and
 * L_strand those of x. The solve uses the backend's current operator: after
 * a solve that ended on a kept state (newton.c) PETSc's is the rejected
 * iterate's Hessian, so the tangent is only a worse guess there (the
 * protocol compares it with the line's). *ok = 0 if the backend's solve
 * failed. */
int nf_newton_tangent(nf_newton *nw, const double *x, double h, double *t, int *ok);

/* The residual max|g| at x (size n_full, prescribed coordinates set); the
 * system's g, f_strand and L_strand become those of x. */
int nf_newton_residual(nf_newton *nw, const double *x, double *gmax);

/* The memory a solve leaves for the next (the shift ladder's last climb,
 * newton.c): saved and restored by a checkpoint so a resumed run follows the
 * same path. */
double nf_newton_memory_get(const nf_newton *nw);
void nf_newton_memory_set(nf_newton *nw, double memory);

#endif
