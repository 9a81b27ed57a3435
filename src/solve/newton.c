/* newton.c - damped, shifted Newton for one equilibrium (newton.h;
 * methods.md §4).
 *
 * Every factorisation is of H + sigma I with sigma >= sigma_0, a neutral
 * shift of 1e-10 of the mean diagonal stiffness: modes softer than that
 * (exactly floppy mechanisms with zero force, e.g. an unloaded honeycomb
 * region) are treated as neutral rather than unstable, and they get no
 * gradient so the tiny shift does not move the answer. Along such modes the
 * Newton step is round-off divided by the neutral shift: convergence is
 * therefore a small residual with a small step or a negligible Newton
 * decrement (-g.dx <= tol_residual * tol_step). A stable state with a
 * small residual from which the Newton step lowers neither the residual
 * nor, beyond round-off, the energy is at Newton's attainable accuracy
 * (round-off, or a mechanism whose linear step creates force at second
 * order): it is kept as the answer.
 *
 * Three safeguards for networks with mechanisms (honeycomb, diamond, the
 * floppy flanks of a notched square lattice; methods.md §4, "Floppy
 * networks"):
 *  - a trust region in strand geometry: a step is shortened so that no
 *    strand's end-to-end vector changes by more than STRAND_STEP_MAX of its
 *    rest length (nf_system_strand_step_max). Near-singular Hessians make
 *    Newton steps of several L0 along soft modes; the quadratic model of a
 *    strand is not trustworthy that far, and such steps land in indefinite
 *    regions that take tens of shifted iterations to leave. The measure is
 *    relative to each strand's own length, so coarse strands of a coarse-
 *    grained sample, and the smooth large displacements of a big load step,
 *    are not held back.
 *  - the shift ladder remembers the shift that ended the last climb from the
 *    neutral shift and, when the neutral shift fails again, starts one rung
 *    below it instead of at FIRST_SHIFT (the same rung is found in 2
 *    factorisations instead of about 6);
 *  - a stable step that lies in floppy modes (Rayleigh quotient below
 *    FLOPPY_STEP of the mean diagonal) is extrapolated to 3 or 2 times its
 *    length when that lowers the energy: along a mechanism of strands at rest
 *    length the energy is quartic, and a Newton step goes a third of the way.
 *
 * After an iteration whose Hessian was indefinite far from convergence
 * (max|g| above NEAR_CONVERGED x tol), the next ones factorise the
 * convexified Hessian (the compressed strands' geometric stiffness left out:
 * positive semidefinite, so the neutral shift factorises it) until max|g|
 * falls to NEAR_CONVERGED x tol: a large shift would shorten the step along
 * every soft mode, the crawl of a buckling fine region (methods.md §4). Such
 * iterations count as indefinite ones (the snap-through budget, the
 * expansion of a step while the energy falls), and a ladder climb on the
 * convexified Hessian (rare: it is positive semidefinite) also sets the
 * remembered climb shift. Where the convex model stalls on a saddle it
 * cannot see (convex_stalled), the exact Hessian decides: a saddle of
 * bracketed curvature above STALL_ESCAPE is left along its mode, else by
 * the shifted step; a positive definite one lets the convex model go on.
 *
 * A state with a residual below tolerance that is not a minimum (the
 * neutral shift does not factorise) is left along its mode of negative
 * curvature (curvature_escape); if following that mode cannot lower the
 * energy beyond round-off, the state is kept as marginally stable
 * (st->marginal).
 *
 * This is the only implementation of the method: the energy, gradient and
 * Hessian, the factorisations and solves and the step measures are a
 * backend's operations (backend.h: CHOLMOD in this process,
 * backend_cholmod.c; PETSc over MPI ranks, petsc_backend.c), on replicated
 * arrays whose values are the same on every rank, so every rank takes the
 * same decisions here. A backend solve that fails (CG meeting negative
 * curvature) raises the shift as a failed factorisation does. */
#include "netfrac/newton.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "solve/backend.h"
#include "solve/newton_state.h"
#include "netfrac/clock.h"
#include "netfrac/status.h"

const char *nf_newton_reason_name(int reason) {
    switch (reason) {
    case NF_NEWTON_CONVERGED:
        return "converged";
    case NF_NEWTON_MAX_ITER:
        return "maximum iterations";
    case NF_NEWTON_NO_DESCENT:
        return "no descent";
    case NF_NEWTON_UNSTABLE:
        return "no stable minimum";
    default:
        return "none";
    }
}

/* A workspace over the backend be (taken over: destroyed with nw, or here
 * on failure). */
static int newton_over(nf_system *sys, nf_backend be, nf_newton **out) {
    *out = NULL;
    nf_newton *nw = calloc(1, sizeof *nw);
    if (!nw) {
        be.ops->destroy(be.ctx);
        return nf_error(NF_ENOMEM, "out of memory creating the Newton solver");
    }
    nw->sys = sys;
    nw->be = be;
    size_t n = (size_t)sys->n_free + 1;
    nw->gf = malloc(n * sizeof *nw->gf);
    nw->dx = malloc(n * sizeof *nw->dx);
    nw->x_kept = malloc(((size_t)sys->n_full + 1) * sizeof *nw->x_kept);
    nw->x_probe = malloc(((size_t)sys->n_full + 1) * sizeof *nw->x_probe);
    nw->v = malloc(n * sizeof *nw->v);
    nw->w = malloc(n * sizeof *nw->w);
    if (!nw->gf || !nw->dx || !nw->x_kept || !nw->x_probe || !nw->v || !nw->w) {
        nf_newton_destroy(&nw);
        return nf_error(NF_ENOMEM, "out of memory creating the Newton solver");
    }
    *out = nw;
    return NF_OK;
}

int nf_newton_create(nf_system *sys, nf_newton **out) {
    nf_backend be;
    *out = NULL;
    NF_TRY(nf_backend_cholmod(sys, &be));
    return newton_over(sys, be, out);
}

int nf_newton_create_with(nf_system *sys, const nf_solver_params *sp, nf_newton **out) {
    if (!sp || sp->backend == NF_BACKEND_CHOLMOD) return nf_newton_create(sys, out);
    nf_backend be;
    *out = NULL;
    NF_TRY(nf_backend_petsc(sys, sp, &be));
    return newton_over(sys, be, out);
}

void nf_newton_destroy(nf_newton **p) {
    if (!p || !*p) return;
    nf_newton *nw = *p;
    if (nw->be.ops) nw->be.ops->destroy(nw->be.ctx);
    free(nw->gf);
    free(nw->dx);
    free(nw->x_kept);
    free(nw->x_probe);
    free(nw->v);
    free(nw->w);
    free(nw);
    *p = NULL;
}

/* The grip's probe for the tangent's forward difference, relative to L0:
   its truncation error is ~1e-7 of the tangent; the probe itself is rounded
   to the grip height's ulp (h ~ 1e4 L0 at 4,000 layers: ~2e-5 of the probe),
   harmless in a predictor */
#define TANGENT_PROBE 1e-7

int nf_newton_tangent(nf_newton *nw, const double *x, double h, double *t, int *ok) {
    const nf_backend_ops *ops = nw->be.ops;
    void *be = nw->be.ctx;
    nf_system *sys = nw->sys;
    const int64_t n = sys->n_free;
    const double dh = TANGENT_PROBE * sys->net->L0;
    double U;
    *ok = 0;
    memcpy(nw->x_probe, x, (size_t)sys->n_full * sizeof *x);
    nf_system_apply_grip(sys, h + dh, nw->x_probe); /* hanging nodes placed too */
    NF_TRY(ops->eval(be, nw->x_probe, NF_HESSIAN_NONE, &U, nw->w));
    NF_TRY(ops->eval(be, x, NF_HESSIAN_NONE, &U, nw->v)); /* sys at x again */
    for (int64_t k = 0; k < n; k++)
        t[k] = -(nw->w[k] - nw->v[k]) / dh;
    int failed = 0;
    NF_TRY(ops->solve(be, t, t, &failed));
    *ok = !failed;
    return NF_OK;
}

int nf_newton_residual(nf_newton *nw, const double *x, double *gmax) {
    double U;
    NF_TRY(nw->be.ops->eval(nw->be.ctx, x, NF_HESSIAN_NONE, &U, nw->v));
    *gmax = 0.0;
    for (int64_t k = 0; k < nw->sys->n_free; k++)
        *gmax = fmax(*gmax, fabs(nw->v[k]));
    if (!isfinite(U)) *gmax = INFINITY;
    return NF_OK;
}

double nf_newton_memory_get(const nf_newton *nw) {
    return nw->climb_shift;
}

void nf_newton_memory_set(nf_newton *nw, double memory) {
    nw->climb_shift = memory;
}

/* The Newton step dx = -(H + sigma I)^{-1} g with the first sigma of the
 * ladder whose factorisation and solve work: start (the neutral shift, or a
 * guess from the previous iteration), then FIRST_SHIFT*d or 10x start, and
 * 10x from there; after a failed neutral shift, one rung below the shift
 * that ended the last such climb (if that is above FIRST_SHIFT). *sigma is
 * the one used. *solved = 0 (an outcome, not an error) if the backend's
 * solve failed at every rung; a factorisation never positive definite is an
 * error. */
static int shifted_step(nf_newton *nw, double dscale, double start, double *sigma,
                        nf_solver_stats *st, int *solved) {
    const nf_backend_ops *ops = nw->be.ops;
    const int64_t n = nw->sys->n_free;
    double s = fmax(start, NEUTRAL_SHIFT * dscale);
    int ok = 0, solve_failed = 0;
    const int from_neutral = s <= NEUTRAL_SHIFT * dscale;
    *solved = 0;
    nw->failed_shift = 0.0;
    for (int tries = 0; tries <= MAX_SHIFT_TRIES; tries++) {
        int posdef = 0;
        int rc = nf__newton_factor(nw, s, st, &posdef);
        if (rc < 0) return rc;
        solve_failed = 0;
        if (!posdef) nw->failed_shift = s / dscale;
        if (posdef) {
            double t0 = nf_clock();
            for (int64_t k = 0; k < n; k++)
                nw->dx[k] = -nw->gf[k];
            rc = ops->solve(nw->be.ctx, nw->dx, nw->dx, &solve_failed); /* -(H+sI)\g */
            st->t_solve += nf_clock() - t0;
            if (rc < 0) return rc;
            if (!solve_failed) {
                ok = 1;
                break;
            }
        }
        if (tries == 0 && from_neutral)
            s = fmax(FIRST_SHIFT, 0.1 * nw->climb_shift) * dscale;
        else
            s = fmax(FIRST_SHIFT * dscale, 10.0 * s);
    }
    if (ok && from_neutral && s > NEUTRAL_SHIFT * dscale) nw->climb_shift = s / dscale;
    if (!ok) {
        if (solve_failed) return NF_OK; /* the backend's solver gave up */
        return nf_error(NF_ESOLVER, "Hessian not positive definite even with shift %g",
                        s);
    }
    if (s > NEUTRAL_SHIFT * dscale) st->shifted++;
    *sigma = s;
    *solved = 1;
    return NF_OK;
}

/* The step from a kept stable state (residual g_kept, energy U_kept) reached
 * residual g and energy U and lowered neither the residual nor, beyond
 * round-off, the energy: the kept state is the answer. */
static int kept_stands(double g, double g_kept, double U, double U_kept) {
    return !(g < g_kept) && !(U_kept - U > ENERGY_ROUNDOFF * fabs(U_kept));
}

/* One iteration's numbers: at x, the energy, the residual and the mean
 * diagonal of H; the step's shift, whether H was convexified and whether the
 * step proves stability; the step's max|dx|, slope g.dx and |dx|^2. */
typedef struct iterate {
    double U, gmax, dscale;
    double sigma;
    int convex, stable;
    double dmax, slope, dd;
} iterate;

/* The step lies in floppy modes: its Rayleigh quotient dx'H dx / |dx|^2 is
 * below FLOPPY_STEP of the mean diagonal. */
static int floppy_step(const iterate *s) {
    return -s->slope - s->sigma * s->dd < FLOPPY_STEP * s->dscale * s->dd;
}

/* Energy, gradient and Hessian at x: the convexified Hessian if convex is
 * asked and the residual is still above NEAR_CONVERGED x tol, else the exact
 * one (near convergence it proves stability and finds saddles). */
static int evaluate(nf_newton *nw, const double *x, int convex, const nf_newton_params *p,
                    nf_solver_stats *st, iterate *s) {
    const nf_backend_ops *ops = nw->be.ops;
    const int64_t n = nw->sys->n_free;
    double t0 = nf_clock();
    NF_TRY(ops->eval(nw->be.ctx, x, convex ? NF_HESSIAN_CONVEX : NF_HESSIAN_EXACT, &s->U,
                     nw->gf));
    s->gmax = 0.0;
    for (int64_t k = 0; k < n; k++)
        s->gmax = fmax(s->gmax, fabs(nw->gf[k]));
    if (convex && !(s->gmax > NEAR_CONVERGED * p->tol_residual)) {
        convex = 0;
        NF_TRY(ops->eval(nw->be.ctx, x, NF_HESSIAN_EXACT, &s->U, nw->gf));
    }
    s->convex = convex;
    st->t_assembly += nf_clock() - t0;
    return NF_OK;
}

/* The iteration budget: max_iter, and as many more as iterations have had an
 * indefinite Hessian (a snap-through, shifted steps along negative curvature,
 * may take many while the energy keeps falling), at most 9 x max_iter more. */
static int64_t iteration_budget(const nf_newton_params *p, int64_t escaping) {
    const int64_t cap = INT64_MAX / 10;
    const int64_t base = p->max_iter > cap ? cap : p->max_iter;
    const int64_t extra = p->max_iter > cap ? cap : 9 * p->max_iter;
    return base + (escaping < extra ? escaping : extra);
}

/* Converged at the energy's round-off: a stable state near convergence whose
 * step lies in floppy modes and whose Newton decrement -g.dx (twice the
 * energy the quadratic model still expects to gain) is below the energy's
 * round-off. Nothing measurable is left to gain: the residual left lies
 * along mechanisms of slack strands, whose energy is quartic, where Newton
 * converges only linearly and the energy cannot rank the steps (methods.md
 * §4). Only where stability is proven (not with CG). */
static int converged_at_roundoff(const nf_newton *nw, const nf_newton_params *p,
                                 const iterate *s) {
    const nf_backend_ops *ops = nw->be.ops;
    return s->stable && s->gmax <= NEAR_CONVERGED * p->tol_residual &&
           -s->slope <= ENERGY_ROUNDOFF * fabs(s->U) && floppy_step(s) &&
           (!ops->proves_definite || ops->proves_definite(nw->be.ctx));
}

/* A stationary point that is not a minimum (shifted steps from it crawl
 * along the weak negative curvature: 800 iterations of 1e-15 |U| each on a
 * simple cubic slab): leave it along its mode of negative curvature; if that
 * cannot lower the energy beyond round-off, the state is a marginally stable
 * minimum; if no negative mode was found, by a small perturbation, at most
 * max_escapes times. Sets rep->reason when the solve ends here; else x has
 * moved and Newton goes on. */
static int leave_saddle(nf_newton *nw, double *x, const nf_newton_params *p,
                        const iterate *s, int64_t *perturbations, nf_solver_stats *st,
                        nf_newton_report *rep) {
    if (p->max_escapes <= 0) {
        rep->reason = NF_NEWTON_UNSTABLE;
        return NF_OK;
    }
    double lambda = 0.0;
    int moved = 0;
    NF_TRY(nf__newton_curvature_escape(nw, x, s->U, s->dscale, nw->failed_shift, s->sigma / s->dscale,
                            st, &lambda, &moved));
    if (!moved && lambda < 0.0) {
        rep->step = 0.0;
        rep->reason = NF_NEWTON_CONVERGED;
        st->marginal++;
        return NF_OK;
    }
    if (!moved && *perturbations >= p->max_escapes) {
        rep->reason = NF_NEWTON_UNSTABLE;
        return NF_OK;
    }
    rep->escapes++;
    st->saddle_escapes++;
    if (!moved) nf__newton_perturb(nw->sys, x, p->escape_size, ++*perturbations);
    return NF_OK;
}

/* Watching the convexified iterations for a stall: the convex model has
 * converged onto a stationary point when two iterations in a row lowered
 * the energy by less than STALL_FALL and the residual by less than half (a
 * stall iteration counts as one of them for the next). If
 * that point is a saddle the convex model cannot see its mode (it leaves it
 * by a factor 1 + |lambda| / c a step, c the convexified curvature: 30 - 60
 * iterations on a buckling honeycomb flank); the exact Hessian decides. If
 * it is positive definite the convex model hid nothing and goes on (the
 * exact step is taken and counted as a convexified one: without that, the
 * slack tails of a coarse diamond slab ran out of their budget, 4,390 ->
 * 29,236 factorisations). */
typedef struct stall_watch {
    double g, U; /* the last iteration's residual and energy */
    int convex;  /* ... whether its Hessian was convexified */
    int slow;    /* ... and whether it was slow */
} stall_watch;

static int convex_stalled(stall_watch *w, const iterate *s) {
    int slow = s->convex && w->convex && w->U - s->U <= STALL_FALL * fabs(s->U) &&
               s->gmax >= 0.5 * w->g;
    /* the last one slow too; after a stall, that one may be the stall's own
       (one slow iteration more then suffices: measured, waiting for two
       again cost 20 % more on the simple cubic slab, 919 against 763
       factorisations, and 9 % on the coarse diamond at 32 layers) */
    int stalled = slow && w->slow;
    w->slow = slow, w->g = s->gmax, w->U = s->U, w->convex = s->convex;
    return stalled;
}

/* At a stall whose exact Hessian is indefinite: a curvature of at least
 * STALL_ESCAPE of the mean diagonal is left along its mode (*moved = 1,
 * counted as an iteration and an escape); a weaker one by the shifted step.
 * The shift ladder brackets |lambda| between the largest shift that failed
 * and the one that factorised (a climb that started from the remembered
 * rung may leave the bracket open below): where the bracket straddles
 * STALL_ESCAPE, one factorisation there decides. */
static int leave_stall(nf_newton *nw, double *x, const iterate *s, nf_solver_stats *st,
                       nf_newton_report *rep, int *moved) {
    *moved = 0;
    double lo = nw->failed_shift;
    const double hi = s->sigma / s->dscale;
    if (!(hi > STALL_ESCAPE)) return NF_OK;
    if (lo < STALL_ESCAPE) {
        int posdef = 0;
        NF_TRY(nf__newton_factor(nw, STALL_ESCAPE * s->dscale, st, &posdef));
        if (posdef) return NF_OK; /* weaker than STALL_ESCAPE: the step stands */
        lo = STALL_ESCAPE;
    }
    double lambda = 0.0;
    NF_TRY(nf__newton_curvature_escape(nw, x, s->U, s->dscale, lo, hi, st, &lambda, moved));
    if (*moved) {
        st->newton_iterations++;
        rep->iterations++;
        rep->escapes++;
        st->saddle_escapes++;
    }
    return NF_OK;
}

/* The step length t along nw->dx from x: Armijo backtracking on the energy
 * from the longest step the trust region allows; a whole shifted step (near a
 * saddle: a short step along negative curvature) expanded while the energy
 * keeps falling, which leaves the saddle in a few iterations instead of
 * creeping away geometrically; a whole stable floppy step (strands at rest
 * length rotating, energy quartic, the Newton step a third of the way)
 * tried at 3 and 2 times. *accepted = 0 if no step lowered the energy. */
static void line_search(nf_newton *nw, const double *x, const nf_newton_params *p,
                        const iterate *s, nf_solver_stats *st, double *t_out,
                        int *accepted) {
    const nf_backend_ops *ops = nw->be.ops;
    void *be = nw->be.ctx;
    double t0 = nf_clock();
    const double strand_step = ops->strand_step_max(be, nw->dx);
    double t = strand_step > STRAND_STEP_MAX ? STRAND_STEP_MAX / strand_step : 1.0;
    *accepted = 0;
    for (int b = 0; b < MAX_BACKTRACK; b++, t *= 0.5) {
        double Ut = ops->energy_along(be, x, nw->dx, t);
        if (!isfinite(Ut)) continue;
        if (Ut <= s->U + ARMIJO * t * s->slope ||
            fabs(Ut - s->U) <= ENERGY_ROUNDOFF * fabs(s->U) + 1e-300) {
            *accepted = 1;
            break;
        }
    }
    if (*accepted && t == 1.0 && !s->stable) {
        double Ubest = ops->energy_along(be, x, nw->dx, 1.0);
        for (double tt = 2.0; tt * s->dmax <= p->max_expand; tt *= 2.0) {
            double Ut = ops->energy_along(be, x, nw->dx, tt);
            if (!(Ut < Ubest)) break;
            Ubest = Ut, t = tt;
        }
    }
    if (*accepted && t == 1.0 && s->stable && floppy_step(s)) {
        double Ubest = ops->energy_along(be, x, nw->dx, 1.0);
        for (double tt = 3.0; tt >= 2.0; tt -= 1.0) {
            if (tt * strand_step > STRAND_STEP_MAX || tt * s->dmax > p->max_expand)
                continue;
            double Ut = ops->energy_along(be, x, nw->dx, tt);
            if (Ut < Ubest) Ubest = Ut, t = tt;
        }
    }
    st->t_linesearch += nf_clock() - t0;
    *t_out = t;
}

/* max|dx|, g.dx and |dx|^2 of the step nw->dx. */
static void measure_step(const nf_newton *nw, iterate *s) {
    s->dmax = 0.0, s->slope = 0.0, s->dd = 0.0;
    for (int64_t k = 0; k < nw->sys->n_free; k++) {
        s->dmax = fmax(s->dmax, fabs(nw->dx[k]));
        s->slope += nw->gf[k] * nw->dx[k];
        s->dd += nw->dx[k] * nw->dx[k];
    }
}

/* After the solve: the backend's words on a failure; hanging nodes at their
 * masters' midpoints; on convergence g, f, L consistent with x (on every
 * rank: the protocol reads them). */
static void finish(nf_newton *nw, double *x, nf_solver_stats *st, nf_newton_report *rep) {
    const nf_backend_ops *ops = nw->be.ops;
    if (rep->reason < 0 && ops->detail)
        ops->detail(nw->be.ctx, rep->detail, sizeof rep->detail);
    nf_system_place_hanging(nw->sys, x);
    if (rep->reason == NF_NEWTON_CONVERGED) {
        double t0 = nf_clock();
        nf_system_eval(nw->sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &rep->energy);
        st->t_assembly += nf_clock() - t0;
    }
}

/* The iteration's step in nw->dx by the shift ladder: far from convergence
 * after a shifted step it starts near the last shift *sigma; close to
 * convergence, after a convexified or a stalled iteration, at the neutral
 * shift, since only that proves a stable minimum. Sets s->dscale, s->sigma,
 * s->stable (the exact Hessian factorised at the neutral shift) and counts
 * an indefinite one in *escaping. *solved = 0: the backend's linear solver
 * failed at every shift. */
static int newton_step(nf_newton *nw, const nf_newton_params *p, int stalled,
                       double *sigma, int64_t *escaping, nf_solver_stats *st, iterate *s,
                       int *solved) {
    s->dscale = nw->be.ops->diagonal_mean(nw->be.ctx);
    if (!(isfinite(s->dscale) && s->dscale > 0)) s->dscale = 1.0; /* unloaded floppy */
    const double start = (!s->convex && !stalled && *sigma > NEUTRAL_SHIFT * s->dscale &&
                          s->gmax > NEAR_CONVERGED * p->tol_residual)
                             ? 0.1 * *sigma
                             : 0.0;
    NF_TRY(shifted_step(nw, s->dscale, start, sigma, st, solved));
    if (!*solved) return NF_OK;
    s->sigma = *sigma;
    s->stable = *sigma <= NEUTRAL_SHIFT * s->dscale && !s->convex;
    if (!s->stable) ++*escaping;
    return NF_OK;
}

int nf_newton_solve(nf_newton *nw, double *x, const nf_newton_params *p,
                    nf_solver_stats *st, nf_newton_report *rep) {
    nf_system *sys = nw->sys;
    const int64_t n = sys->n_free;
    memset(rep, 0, sizeof *rep);
    double t_start = nf_clock();
    double sigma = 0.0;        /* the last step's shift */
    int64_t escaping = 0;      /* iterations so far with an indefinite Hessian */
    int64_t perturbations = 0; /* escapes by a random perturbation */
    int indefinite_far = 0;    /* the last iteration's Hessian was indefinite while
                                  max|g| > NEAR_CONVERGED * tol_residual */
    stall_watch watch = {.g = -1.0};
    double g_kept = -1.0; /* residual of x_kept, or < 0: none kept */
    double U_kept = 0.0;  /* energy of x_kept */
    iterate s;
    for (int64_t it = 0;; it++) {
        /* far from convergence after an indefinite Hessian, the convexified
           one (methods.md §4): no shift ladder, no crawl at a large shift */
        NF_TRY(evaluate(nw, x, indefinite_far, p, st, &s));
        const int stalled = convex_stalled(&watch, &s);
        if (stalled) NF_TRY(evaluate(nw, x, 0, p, st, &s)); /* the exact one decides */
        rep->residual = s.gmax;
        rep->energy = s.U;
        if (s.gmax > NEAR_CONVERGED * p->tol_residual) rep->iterations_near = it + 1;
        /* the step from the kept state lowered neither the residual nor,
           beyond round-off, the energy: that state is as converged as Newton
           can make it */
        if (g_kept >= 0.0 && kept_stands(s.gmax, g_kept, s.U, U_kept)) {
            memcpy(x, nw->x_kept, (size_t)sys->n_full * sizeof *x);
            rep->residual = g_kept;
            rep->step = 0.0;
            rep->reason = NF_NEWTON_CONVERGED;
            st->attained++;
            break;
        }
        g_kept = -1.0;
        if (!isfinite(s.U) || !isfinite(s.gmax)) {
            rep->reason = NF_NEWTON_NO_DESCENT;
            break;
        }
        if (it >= iteration_budget(p, escaping)) {
            rep->reason = NF_NEWTON_MAX_ITER;
            break;
        }
        int solved = 0;
        NF_TRY(newton_step(nw, p, stalled, &sigma, &escaping, st, &s, &solved));
        if (!solved) { /* the backend's linear solver failed at every shift */
            rep->reason = NF_NEWTON_NO_DESCENT;
            break;
        }
        if (stalled && !s.stable) {
            int moved = 0;
            NF_TRY(leave_stall(nw, x, &s, st, rep, &moved));
            if (moved) {
                indefinite_far = 1;
                continue;
            }
        }
        indefinite_far = !s.stable && s.gmax > NEAR_CONVERGED * p->tol_residual;
        if (stalled && s.stable) {
            /* no saddle: the convex model goes on, and this iteration
               counts as one of its own (the budget) */
            escaping++;
            indefinite_far = s.gmax > NEAR_CONVERGED * p->tol_residual;
        }
        measure_step(nw, &s);
        st->newton_iterations++;
        rep->iterations++;
        /* converged: a small residual and either a small step or no energy
           left to gain: when the step is long only along floppy modes (H
           nearly singular, so the round-off left in g is divided by the
           neutral shift), the Newton decrement -g.dx is below tol_residual *
           tol_step, or the residual is at round-off level. Such a step is
           not taken (it moves along the floppy modes), nor is the step of a
           state converged at the energy's round-off. */
        int small_step = s.dmax <= p->tol_step;
        int no_gain = -s.slope <= p->tol_residual * p->tol_step ||
                      s.gmax <= ROUNDOFF_RESIDUAL * p->tol_residual;
        if (converged_at_roundoff(nw, p, &s)) {
            rep->step = 0.0;
            rep->reason = NF_NEWTON_CONVERGED;
            st->attained++;
            break;
        }
        if (s.gmax <= p->tol_residual && (small_step || no_gain || !s.stable)) {
            if (s.stable) {
                if (small_step)
                    for (int64_t k = 0; k < n; k++)
                        x[sys->free_coord[k]] += nw->dx[k];
                rep->step = small_step ? s.dmax : 0.0;
                rep->reason = NF_NEWTON_CONVERGED;
                break;
            }
            NF_TRY(leave_saddle(nw, x, p, &s, &perturbations, st, rep));
            if (rep->reason) break;
            continue;
        }
        if (s.gmax <= p->tol_residual && s.stable) {
            memcpy(nw->x_kept, x, (size_t)sys->n_full * sizeof *x);
            g_kept = s.gmax, U_kept = s.U;
        }
        double t;
        int accepted;
        line_search(nw, x, p, &s, st, &t, &accepted);
        if (!accepted) {
            /* no lower energy along the step from a kept state: it stands */
            rep->reason = g_kept >= 0.0 ? NF_NEWTON_CONVERGED : NF_NEWTON_NO_DESCENT;
            if (g_kept >= 0.0) st->attained++, rep->step = 0.0;
            break;
        }
        for (int64_t k = 0; k < n; k++)
            x[sys->free_coord[k]] += t * nw->dx[k];
        rep->step = t * s.dmax;
    }
    finish(nw, x, st, rep);
    st->t_total += nf_clock() - t_start;
    return NF_OK;
}
