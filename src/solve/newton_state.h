/* newton_state.h - the Newton solver's state and constants (private to
 * solve/): newton.c, the method, and saddle.c, the ways off a saddle. */
#ifndef NETFRAC_SOLVE_NEWTON_STATE_H
#define NETFRAC_SOLVE_NEWTON_STATE_H

#include <stdint.h>

#include "netfrac/assembly.h"
#include "netfrac/newton.h"
#include "solve/backend.h"

#define NEUTRAL_SHIFT   1e-10 /* relative to the mean diagonal: "zero" stiffness */
#define FIRST_SHIFT     1e-6  /* first shift tried when H is indefinite (relative) */
#define MAX_SHIFT_TRIES 24    /* x10 each: from 1e-6 to 1e18 of the diagonal */
#define ARMIJO          1e-4  /* sufficient decrease constant */
#define MAX_BACKTRACK   40
#define ENERGY_ROUNDOFF 1e-13 /* energy changes below this (relative) are noise */
#define NEAR_CONVERGED  1e3   /* residual within this factor of tol: test stability */
/* A residual this far below tol is round-off: the step it still asks for
 * lies along modes softer than residual/tol_step (near-mechanisms of a
 * stress-free honeycomb next to a coarse region, ~1e-4 of the diagonal) and
 * changes the energy by ~residual^2/stiffness, nothing. */
#define ROUNDOFF_RESIDUAL 1e-5
/* Trust region: the largest change of a strand's end-to-end vector in one
 * step, relative to its rest length (chosen by measurement, methods.md §4). */
#define STRAND_STEP_MAX 0.5
/* A step whose Rayleigh quotient dx'H dx / |dx|^2 is below this fraction of
   the mean diagonal lies in floppy modes (measured: the steps of triangular,
   square and honeycomb samples stay above 2e-5, diamond's slack-strand tail
   lies at 1e-9 - 1e-5; methods.md §4). */
#define FLOPPY_STEP 1e-5
/* Leaving a saddle along its mode of negative curvature: bisections of the
   shift (in log scale) between the largest that failed and the first that
   factorised, inverse iterations on H + sigma I, and the energy fall (in
   units of its round-off) that the quadratic model predicts for the first
   trial displacement along the mode. */
#define MODE_BISECTIONS 6
#define MODE_ITERATIONS 30
#define MODE_FIRST_FALL 1e3
/* The convex model has stalled when two iterations in a row lower the
   energy by less than STALL_FALL (relative: 1e3 round-offs) and the
   residual by less than half; its saddle is left along its mode if the shift
   ladder brackets a curvature above STALL_ESCAPE of the mean diagonal
   (measured: the honeycomb's buckling flanks, 2e-3 - 5e-3; a simple cubic
   slab's slack columns, 1e-10 - 3e-7, whose escapes cost more than they
   save; methods.md §4). */
#define STALL_FALL   (1e3 * ENERGY_ROUNDOFF)
#define STALL_ESCAPE 1e-4

struct nf_newton {
    nf_system *sys;
    nf_backend be;       /* evaluation, factorisation and solves (backend.h) */
    double *gf;          /* gradient over free coordinates, size n_free */
    double *dx;          /* Newton step, size n_free */
    double *x_kept;      /* a stable state with a small residual, size n_full */
    double *x_probe;     /* the state with the grip moved, for the tangent, n_full */
    double *v, *w;       /* negative-curvature mode and its inverse iterate, n_free */
    double climb_shift;  /* sigma / mean diagonal that ended the last climb from
                            the neutral shift, 0 if none yet */
    double failed_shift; /* the largest sigma / mean diagonal of the last
                            shifted_step whose factorisation failed, 0 if none */
};

/* Factor H + sigma I with the backend, counted and timed in st. */
int nf__newton_factor(nf_newton *nw, double sigma, nf_solver_stats *st, int *posdef);
/* Leave a stationary point along its mode of most negative curvature
 * (saddle.c: the bracket sigma_failed < |lambda| <= sigma_ok relative to the
 * mean diagonal dscale; *lambda its curvature relative to dscale; *moved = 1
 * if x moved and the energy U fell beyond round-off). */
int nf__newton_curvature_escape(nf_newton *nw, double *x, double U, double dscale,
                                double sigma_failed, double sigma_ok, nf_solver_stats *st,
                                double *lambda, int *moved);
/* A deterministic pseudo-random perturbation of the free coordinates of x,
 * each by at most size (an iterative backend's way off a saddle). */
void nf__newton_perturb(const nf_system *sys, double *x, double size, int64_t seed);

#endif
