/* loading.h - one sample under load along its path (private to protocol/,
 * puretest.c): its state and solver, its equilibrium at a grip height, the
 * guess for the next height (methods.md §3); and the regula falsi state
 * that locates h_c. */
#ifndef NETFRAC_PROTOCOL_LOADING_H
#define NETFRAC_PROTOCOL_LOADING_H

#include <stddef.h>
#include <stdint.h>

#include "netfrac/assembly.h"
#include "netfrac/newton.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

/* One sample under load and its solver state. */
typedef struct sample {
    const char *phase;
    nf_network *net;
    nf_system *sys;
    nf_newton *nw;
    double *x;        /* current equilibrium, size n_full */
    double *x_prev;   /* the one before (for extrapolation) */
    double *x_prev2;  /* and the one before that */
    double *x_try;    /* trial state */
    double *x_alt;    /* the other predictor's guess, size n_full */
    double *tangent;  /* dx/dh of the free coordinates at x, size n_free */
    int have_tangent; /* tangent is x's */
    double h, h_prev, h_prev2;
    int have_prev, have_prev2;
    int easy, easy_prev; /* the last two solves took at most EASY_ITERATIONS each */
    double U;            /* energy at x */
    double force;        /* grip force at x */
    double stretch;      /* longest fine strand / L_f at x */
    double stretch_prev; /* ... at x_prev */
    int64_t which;       /* that strand */
    double coarse;       /* longest coarse strand / (m L_f) */
    nf_solver_stats st;
    nf_newton_params np;
    char detail[160]; /* the backend's words on the last failed solve */
} sample;

/* The regula falsi of refine(): its whole state between iterations. */
typedef struct refine_state {
    int64_t it, side; /* iteration; Illinois: which end was kept twice */
    double a, ra, b, rb, fa_w, fb_w;
    double *xa, *xb; /* bracket states, size n_full */
} refine_state;

/* The sample of case c with strand law and the given notch (0: the
 * un-notched twin), at rest at h0, its solver built with threads; phase
 * names it in messages. */
int nf__sample_create(const nf_case *c, const nf_strand *law, double notch, int threads,
                      const char *phase, sample *s);
void nf__sample_free(sample *s);
/* Copy the current state of s into out. */
int nf__sample_take_state(const sample *s, nf_state *out);
/* Equilibrium at grip height h from the guess in s->x_try; on convergence it
 * becomes the current state and the result is 1 (an easy solve) or 2 (a hard
 * one), else 0 with the state unchanged; *reason: Newton's. want_tangent:
 * also the path's tangent where the next guess will need it. */
int nf__sample_solve_at(sample *s, double h, int want_tangent, int *reason);
/* The guess for height h into s->x_try. */
int nf__sample_predict(sample *s, double h);
void nf__refine_free(refine_state *rs);

#endif
