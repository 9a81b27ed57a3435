/* backend_cholmod.c - Newton's backend in this process (backend.h): the
 * nf_system evaluation of assembly.c and CHOLMOD's LL' factorisation of
 * linsolve.c. The Hessian lives in sys->Ax, which the factorisation reads. */
#include <math.h>
#include <stdlib.h>

#include "solve/backend.h"
#include "solve/linsolve.h"
#include "netfrac/status.h"

typedef struct cholmod_backend {
    nf_system *sys;
    nf_linsolve *ls;
} cholmod_backend;

static int cb_eval(void *ctx, const double *x, int hessian, double *U, double *gf) {
    cholmod_backend *b = ctx;
    nf_system *sys = b->sys;
    nf_system_eval(
        sys, x,
        NF_EVAL_ENERGY | NF_EVAL_GRADIENT | (hessian ? NF_EVAL_HESSIAN : 0) |
            (hessian == NF_HESSIAN_CONVEX ? NF_EVAL_CONVEX : 0),
        U);
    for (int64_t k = 0; k < sys->n_free; k++)
        gf[k] = sys->g[sys->free_coord[k]];
    return NF_OK;
}

/* The diagonal is the last entry of each sorted upper-triangular column. */
static double cb_diagonal_mean(void *ctx) {
    const nf_system *sys = ((cholmod_backend *)ctx)->sys;
    double sum = 0.0;
    for (int64_t c = 0; c < sys->n_free; c++)
        sum += fabs(sys->Ax[sys->Ap[c + 1] - 1]);
    return sys->n_free > 0 ? sum / (double)sys->n_free : 1.0;
}

static int cb_factor(void *ctx, double sigma, int *posdef) {
    return nf_linsolve_factor(((cholmod_backend *)ctx)->ls, sigma, posdef);
}

static int cb_solve(void *ctx, const double *rhs, double *out, int *failed) {
    *failed = 0;
    return nf_linsolve_solve(((cholmod_backend *)ctx)->ls, rhs, out);
}

static double cb_energy_along(void *ctx, const double *x, const double *dx, double t) {
    return nf_system_energy_along(((cholmod_backend *)ctx)->sys, x, dx, t);
}

static double cb_strand_step_max(void *ctx, const double *dx) {
    return nf_system_strand_step_max(((cholmod_backend *)ctx)->sys, dx);
}

static void cb_destroy(void *ctx) {
    cholmod_backend *b = ctx;
    if (!b) return;
    nf_linsolve_destroy(&b->ls);
    free(b);
}

static const nf_backend_ops cholmod_ops = {
    .name = "cholmod",
    .eval = cb_eval,
    .diagonal_mean = cb_diagonal_mean,
    .factor = cb_factor,
    .solve = cb_solve,
    .energy_along = cb_energy_along,
    .strand_step_max = cb_strand_step_max,
    .detail = NULL,
    .destroy = cb_destroy,
};

int nf_backend_cholmod(nf_system *sys, nf_backend *out) {
    out->ops = NULL, out->ctx = NULL;
    cholmod_backend *b = calloc(1, sizeof *b);
    if (!b) return nf_error(NF_ENOMEM, "out of memory creating the CHOLMOD backend");
    b->sys = sys;
    int rc = nf_linsolve_create(sys->n_free, sys->Ap, sys->Ai, sys->Ax, &b->ls);
    if (rc < 0) {
        free(b);
        return rc;
    }
    out->ops = &cholmod_ops, out->ctx = b;
    return NF_OK;
}
