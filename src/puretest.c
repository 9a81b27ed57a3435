/* puretest.c - the pure-shear fracture test (puretest.h; methods.md §3).
 *
 * Notched sample: load in adaptive increments of the grip height h, each
 * equilibrated by Newton from an extrapolated guess, until the longest fine
 * strand passes L_f; then locate h_c inside the last bracket by regula falsi
 * (Illinois variant) on r(h) = max L/L_f - 1, each trial solved from the
 * lower bracket state with an interpolated guess, until the bracket is below
 * solver.hc_tol * h_c.
 * Un-notched sample: load to exactly h_c; gamma0 = (U(h_c) - U(h0))/w0 by
 * energy conservation (the work of the grip per unit width), checked by the
 * trapezoid rule on s dh and by the periodic unit cell.
 */
#include "netfrac/puretest.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "netfrac/assembly.h"
#include "netfrac/coarse.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/status.h"
#include "netfrac/unitcell.h"

#define GROW            1.5  /* load-step growth after an easy step */
#define EASY_ITERATIONS 4    /* Newton iterations that count as easy */
#define OVERSHOOT       1.05 /* aim this far past the predicted rupture */
#define MAX_REFINE      200  /* regula falsi iterations (never reached in practice) */
#define COARSE_MARGIN                                                                    \
    0.1 /* a coarse strand beyond (1 - margin) L_f: fine region too small */
#define COARSE_GROWTHS 3 /* times the fine region is doubled before giving up */

const char *nf_outcome_name(int outcome) {
    switch (outcome) {
    case NF_OUTCOME_RUPTURE:
        return "rupture";
    case NF_OUTCOME_BROKEN_AT_H0:
        return "broken at h0";
    case NF_OUTCOME_NO_RUPTURE:
        return "no rupture";
    case NF_OUTCOME_DIVERGED:
        return "diverged";
    case NF_OUTCOME_NO_STABLE_MINIMUM:
        return "no stable minimum";
    case NF_OUTCOME_FINE_REGION_TOO_SMALL:
        return "fine region too small";
    default:
        return "none";
    }
}

int nf_curve_push(nf_curve *c, double h, double force, double s, double stretch_max) {
    if (!c) return NF_OK;
    if (c->n == c->cap) {
        int64_t cap = c->cap ? 2 * c->cap : 64;
        double *a[4] = {c->h, c->force, c->s, c->stretch_max};
        for (int k = 0; k < 4; k++) {
            double *p = realloc(a[k], (size_t)cap * sizeof *p);
            if (!p) return nf_error(NF_ENOMEM, "out of memory growing a curve");
            a[k] = p;
        }
        c->h = a[0], c->force = a[1], c->s = a[2], c->stretch_max = a[3];
        c->cap = cap;
    }
    c->h[c->n] = h, c->force[c->n] = force, c->s[c->n] = s;
    c->stretch_max[c->n] = stretch_max;
    c->n++;
    return NF_OK;
}

void nf_state_free(nf_state *st) {
    if (!st) return;
    nf_network_destroy(&st->net);
    free(st->x);
    memset(st, 0, sizeof *st);
}

void nf_curve_free(nf_curve *c) {
    if (!c) return;
    free(c->h), free(c->force), free(c->s), free(c->stretch_max);
    memset(c, 0, sizeof *c);
}

/* One sample under load and its solver state. */
typedef struct sample {
    const char *phase;
    nf_network *net;
    nf_system *sys;
    nf_newton *nw;
    double *x;       /* current equilibrium, size n_full */
    double *x_prev;  /* the one before (for extrapolation) */
    double *x_prev2; /* and the one before that */
    double *x_try;   /* trial state */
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

static void sample_free(sample *s) {
    nf_newton_destroy(&s->nw);
    nf_system_destroy(&s->sys);
    nf_network_destroy(&s->net);
    free(s->x), free(s->x_prev), free(s->x_prev2), free(s->x_try);
    memset(s, 0, sizeof *s);
}

/* Copy the current state of a sample into out. */
static int state_take(const sample *s, nf_state *out) {
    nf_state_free(out);
    int rc = nf_network_copy(s->net, &out->net);
    if (rc < 0) return rc;
    size_t bytes = (size_t)s->sys->n_full * sizeof(double);
    out->x = malloc(bytes);
    if (!out->x) {
        nf_state_free(out);
        return nf_error(NF_ENOMEM, "out of memory copying the critical state");
    }
    memcpy(out->x, s->x, bytes);
    out->h = s->h;
    return NF_OK;
}

static int sample_create(const nf_case *c, const nf_strand *law, double notch,
                         int threads, const char *phase, sample *s) {
    memset(s, 0, sizeof *s);
    s->phase = phase;
    nf_strand_info info;
    nf_strand_get_info(law, &info);
    nf_lattice_params lp = c->lattice;
    lp.L0 = info.L0;
    lp.notch = notch;
    int rc;
    if (c->coarse_mode == NF_COARSE_AUTO) {
        nf_coarse_params cp = c->coarse;
        cp.tip_fraction = c->lattice.notch; /* the un-notched twin keeps the layout */
        /* what the user did not choose (nf_puretest_run has resolved it already;
           identify's un-notched runs come here directly) */
        nf_coarse_auto_layout(c->lattice.kind, law, &cp);
        rc = nf_coarse_build(&lp, &cp, &s->net);
    } else {
        rc = nf_lattice_build(&lp, &s->net);
    }
    if (rc < 0) return rc;
    double t0 = nf_clock();
    rc = nf_system_create(s->net, law, threads, &s->sys);
    if (rc < 0) goto fail;
    rc = nf_newton_create_with(s->sys, &c->solver, &s->nw);
    if (rc < 0) goto fail;
    s->st.analyses = 1;
    s->st.t_factor += nf_clock() - t0; /* the symbolic analysis */
    size_t n = (size_t)s->sys->n_full;
    s->x = malloc(n * sizeof *s->x);
    s->x_prev = malloc(n * sizeof *s->x_prev);
    s->x_prev2 = malloc(n * sizeof *s->x_prev2);
    s->x_try = malloc(n * sizeof *s->x_try);
    if (!s->x || !s->x_prev || !s->x_prev2 || !s->x_try) {
        rc = nf_error(NF_ENOMEM, "out of memory for the %s sample state", phase);
        goto fail;
    }
    memcpy(s->x, s->net->X, n * sizeof *s->x);
    s->h = s->net->h0;
    s->np.tol_step = c->solver.newton_tol * info.L0;
    s->np.tol_residual = c->solver.residual_tol * info.f_f;
    s->np.max_iter = c->solver.max_newton;
    s->np.max_escapes = 5;
    s->np.escape_size = 1e-3 * info.L0;
    s->np.max_expand = 0.1 * info.L0;
    return NF_OK;
fail:
    sample_free(s);
    return rc;
}

/* Equilibrium at grip height h from the guess in s->x_try (its free part);
 * on convergence it becomes the current state. *reason: Newton's. */
static int solve_at(sample *s, double h, int *reason) {
    nf_newton_report rep;
    nf_system_apply_grip(s->sys, h, s->x_try);
    NF_TRY(nf_newton_solve(s->nw, s->x_try, &s->np, &s->st, &rep));
    *reason = rep.reason;
    memcpy(s->detail, rep.detail, sizeof s->detail);
    if (rep.reason != NF_NEWTON_CONVERGED) {
        s->easy = 0; /* the retry from the same history takes the line */
        return NF_OK;
    }
    double *t = s->x_prev2;
    s->x_prev2 = s->x_prev, s->x_prev = s->x, s->x = s->x_try, s->x_try = t;
    s->have_prev2 = s->have_prev, s->have_prev = 1;
    s->h_prev2 = s->h_prev, s->h_prev = s->h, s->h = h;
    s->stretch_prev = s->stretch;
    s->U = rep.energy;
    s->force = nf_system_grip_force(s->sys);
    s->stretch = nf_system_stretch_max(s->sys, &s->which, &s->coarse);
    s->st.load_steps++;
    /* easy: few iterations to near convergence; the slow tail along floppy
       modes that may follow does not grow with the load step */
    s->easy_prev = s->easy, s->easy = rep.iterations_near <= EASY_ITERATIONS;
    return s->easy ? 1 : 2; /* 1 easy, 2 hard */
}

/* Guess for height h: after two easy solves in a row (and no failure
 * since), the parabola through the last three states, unless the step is
 * over twice the last one (a short step that landed on a target height
 * would amplify the noise of the states); otherwise the line through the
 * last two (a snap between them makes the parabola a worse guess: the
 * honeycomb took four times the iterations with it ungated); at the first
 * step, the affine increment of the grip added to the current state. */
static void predict(sample *s, double h) {
    const nf_system *sys = s->sys;
    const double *X = s->net->X;
    memcpy(s->x_try, s->x, (size_t)sys->n_full * sizeof *s->x);
    if (s->easy && s->easy_prev && s->have_prev2 && s->h != s->h_prev &&
        s->h_prev != s->h_prev2 && h - s->h <= 2.0 * (s->h - s->h_prev)) {
        const double h0 = s->h, h1 = s->h_prev, h2 = s->h_prev2;
        double l0 = (h - h1) * (h - h2) / ((h0 - h1) * (h0 - h2));
        double l1 = (h - h0) * (h - h2) / ((h1 - h0) * (h1 - h2));
        double l2 = (h - h0) * (h - h1) / ((h2 - h0) * (h2 - h1));
        for (int64_t k = 0; k < sys->n_free; k++) {
            int64_t c = sys->free_coord[k];
            s->x_try[c] = l0 * s->x[c] + l1 * s->x_prev[c] + l2 * s->x_prev2[c];
        }
    } else if (s->have_prev && s->h != s->h_prev) {
        double w = (h - s->h) / (s->h - s->h_prev);
        for (int64_t k = 0; k < sys->n_free; k++) {
            int64_t c = sys->free_coord[k];
            s->x_try[c] += w * (s->x[c] - s->x_prev[c]);
        }
    } else {
        for (int64_t k = 0; k < sys->n_free; k++) {
            int64_t c = sys->free_coord[k];
            if (c % sys->dim == 1) s->x_try[c] += (h - s->h) * X[c] / s->net->h0;
        }
    }
}

typedef struct driver {
    const nf_case *c;
    nf_curve *curve;
    nf_progress_fn progress;
    void *ctx;
    double dh; /* current load step [length] */
} driver;

static int record(driver *d, sample *s) {
    if (d->progress) d->progress(d->ctx, s->phase, s->h / s->net->h0, s->stretch);
    return nf_curve_push(d->curve, s->h, s->force, s->force / nf_network_section(s->net),
                         s->stretch);
}

/* Load s from its current height towards h_stop. With stop_at_rupture, stop
 * after the first state whose longest fine strand reaches L_f.
 * Returns NF_OK with *outcome = 0 (reached h_stop or rupture) or a negative
 * nf_outcome. */
static int load(driver *d, sample *s, double h_stop, int stop_at_rupture, int *outcome,
                char *msg, size_t msg_len) {
    const nf_solver_params *sp = &d->c->solver;
    const double h0 = s->net->h0;
    *outcome = 0;
    while (s->h < h_stop * (1 - 1e-15)) {
        if (stop_at_rupture && s->stretch >= 1.0) return NF_OK;
        double dh = d->dh;
        if (stop_at_rupture && s->have_prev && s->stretch > 0) {
            double slope = (s->stretch - s->stretch_prev) / (s->h - s->h_prev);
            if (slope > 0)
                dh = fmin(dh, OVERSHOOT * (1.0 - s->stretch) / slope + 1e-9 * h0);
        }
        if (s->h + dh > h_stop) dh = h_stop - s->h;
        if (!(s->h + dh > s->h)) /* below the resolution of h: it would never move */
            return nf_error(
                NF_EINVAL,
                "%s sample: the load step %.3g h0 does not change h/h0 = "
                "%.17g in double precision (solver.dh_initial, dh_min, dh_max "
                "must be at least about 1e-15 of h/h0)",
                s->phase, dh / h0, s->h / h0);
        predict(s, s->h + dh);
        int reason;
        int rc = solve_at(s, s->h + dh, &reason);
        if (rc < 0) return rc;
        if (reason != NF_NEWTON_CONVERGED) {
            s->st.step_cuts++;
            d->dh = 0.5 * dh;
            if (d->dh < sp->dh_min * h0) {
                *outcome = reason == NF_NEWTON_UNSTABLE ? NF_OUTCOME_NO_STABLE_MINIMUM
                                                        : NF_OUTCOME_DIVERGED;
                snprintf(msg, msg_len,
                         "%s sample: no equilibrium at h/h0 = %.9g (Newton: %s%s%s) with "
                         "the load step cut to %.3g h0 < solver.dh_min = %.3g",
                         s->phase, (s->h + dh) / h0, nf_newton_reason_name(reason),
                         s->detail[0] ? "; " : "", s->detail, d->dh / h0, sp->dh_min);
                return NF_OK;
            }
            continue;
        }
        if (rc == 1 && dh >= 0.999 * d->dh) d->dh = fmin(GROW * d->dh, sp->dh_max * h0);
        NF_TRY(record(d, s));
        if (s->h > sp->h_max_over_h0 * h0) break;
    }
    return NF_OK;
}

/* Locate h_c in [s->h_prev, s->h] where the longest fine strand reaches L_f.
 * Keeps the bracket states in a (below) and b (above). */
static int refine(driver *d, sample *s, double *h_c, double *rel_width, int *outcome,
                  char *msg, size_t msg_len) {
    const nf_solver_params *sp = &d->c->solver;
    const size_t bytes = (size_t)s->sys->n_full * sizeof(double);
    double *xa = malloc(bytes), *xb = malloc(bytes);
    if (!xa || !xb) {
        free(xa), free(xb);
        return nf_error(NF_ENOMEM, "out of memory refining h_c");
    }
    double a = s->h_prev, ra = s->stretch_prev - 1.0;
    double b = s->h, rb = s->stretch - 1.0;
    memcpy(xa, s->x_prev, bytes);
    memcpy(xb, s->x, bytes);
    int side = 0; /* Illinois: which end was kept twice */
    double fa_w = 1.0, fb_w = 1.0;
    *outcome = 0;
    for (int it = 0; it < MAX_REFINE && (b - a) > sp->hc_tol * b; it++) {
        double ga = ra * fa_w, gb = rb * fb_w;
        double hm = a - ga * (b - a) / (gb - ga);
        double lo = a + 1e-3 * (b - a), hi = b - 1e-3 * (b - a);
        hm = fmin(fmax(hm, lo), hi);
        /* guess: interpolate the bracket states */
        double w = (hm - a) / (b - a);
        for (int64_t k = 0; k < s->sys->n_full; k++)
            s->x_try[k] = xa[k] + w * (xb[k] - xa[k]);
        int reason;
        int rc = solve_at(s, hm, &reason);
        if (rc < 0) {
            free(xa), free(xb);
            return rc;
        }
        if (reason != NF_NEWTON_CONVERGED) {
            *outcome = NF_OUTCOME_DIVERGED;
            snprintf(msg, msg_len,
                     "notched sample: no equilibrium at h/h0 = %.12g while "
                     "locating h_c (Newton: %s%s%s)",
                     hm / s->net->h0, nf_newton_reason_name(reason),
                     s->detail[0] ? "; " : "", s->detail);
            break;
        }
        double rm = s->stretch - 1.0;
        if (rm < 0) {
            a = hm, ra = rm;
            memcpy(xa, s->x, bytes);
            fb_w = side == -1 ? 0.5 * fb_w : 1.0, fa_w = 1.0, side = -1;
        } else {
            b = hm, rb = rm;
            memcpy(xb, s->x, bytes);
            fa_w = side == 1 ? 0.5 * fa_w : 1.0, fb_w = 1.0, side = 1;
        }
        if (rm == 0.0) a = b = hm;
    }
    *h_c = (rb == ra) ? b : a - ra * (b - a) / (rb - ra);
    *rel_width = (b - a) / *h_c;
    /* leave the sample at the state just above h_c (its critical strand) */
    memcpy(s->x, xb, bytes);
    s->h = b;
    /* forces, lengths, the critical strand and the coarse check of that state */
    nf_system_eval(s->sys, s->x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &s->U);
    s->force = nf_system_grip_force(s->sys);
    s->stretch = nf_system_stretch_max(s->sys, &s->which, &s->coarse);
    free(xa), free(xb);
    return NF_OK;
}

static int resolve_threads(int64_t threads) {
    if (threads > 0) return (int)threads;
#ifdef _OPENMP
    return omp_get_num_procs();
#else
    return 1;
#endif
}

static double trapezoid(const nf_curve *c, double h0, double s0) {
    double sum = 0.0, hp = h0, sp = s0;
    for (int64_t k = 0; k < c->n; k++) {
        sum += 0.5 * (c->s[k] + sp) * (c->h[k] - hp);
        hp = c->h[k], sp = c->s[k];
    }
    return sum;
}

static int run_once(const nf_case *c, const nf_strand *law, nf_puretest_result *r,
                    nf_curve *notched_curve, nf_curve *unnotched_curve,
                    nf_state *critical, nf_progress_fn progress, void *ctx) {
    double t_start = nf_clock();
    memset(r, 0, sizeof *r);
    nf_strand_info info;
    nf_strand_get_info(law, &info);
    const int threads = resolve_threads(c->solver.threads);
    sample N, U;
    memset(&U, 0, sizeof U);
    nf_curve own = {0}; /* un-notched curve when the caller wants none */
    int rc = sample_create(c, law, c->lattice.notch, threads, "notched", &N);
    if (rc < 0) return rc;
    driver d = {c, notched_curve, progress, ctx, c->solver.dh_initial * N.net->h0};
    const double h0 = N.net->h0, area = nf_network_section(N.net);
    r->nodes = N.net->n_nodes;
    r->strands = N.net->n_strands;
    r->dofs = N.sys->n_free;
    r->notched_strands = N.net->n_notched;
    r->h0 = h0, r->w0 = N.net->w0, r->t0 = N.net->t0, r->section = area;
    nf_lattice_params lp = c->lattice;
    lp.L0 = info.L0;
    r->M = nf_lattice_M_of(&lp);
    r->M_counted = nf_lattice_M_counted(N.net);
    r->U_strand = info.U_strand;

    /* equilibrium at h0 (matters when prestressed: the crack faces retract) */
    predict(&N, h0);
    int reason;
    rc = solve_at(&N, h0, &reason);
    if (rc < 0) goto done;
    if (reason != NF_NEWTON_CONVERGED) {
        r->outcome = NF_OUTCOME_DIVERGED;
        snprintf(r->message, sizeof r->message,
                 "notched sample: no equilibrium at h0 (Newton: %s%s%s)",
                 nf_newton_reason_name(reason), N.detail[0] ? "; " : "", N.detail);
        goto done;
    }
    N.have_prev = N.have_prev2 = 0;
    if ((rc = record(&d, &N)) < 0) goto done;
    if (N.stretch >= 1.0) {
        r->outcome = NF_OUTCOME_BROKEN_AT_H0;
        snprintf(
            r->message, sizeof r->message,
            "the prestressed notched sample breaks already at h0: its longest strand "
            "reaches %.6g L_f before loading",
            N.stretch);
        r->h_c = h0, r->h_c_over_h0 = 1.0;
        goto done;
    }
    int outcome;
    rc = load(&d, &N, c->solver.h_max_over_h0 * h0, 1, &outcome, r->message,
              sizeof r->message);
    if (rc < 0) goto done;
    if (outcome < 0) {
        r->outcome = outcome;
        goto done;
    }
    if (N.stretch < 1.0) {
        r->outcome = NF_OUTCOME_NO_RUPTURE;
        snprintf(r->message, sizeof r->message,
                 "no strand reached L_f up to h/h0 = %.6g (solver.h_max_over_h0); the "
                 "longest is at %.6g L_f",
                 N.h / h0, N.stretch);
        goto done;
    }
    rc = refine(&d, &N, &r->h_c, &r->h_c_rel_uncertainty, &outcome, r->message,
                sizeof r->message);
    if (rc < 0) goto done;
    if (outcome < 0) {
        r->outcome = outcome;
        goto done;
    }
    r->h_c_over_h0 = r->h_c / h0;
    r->coarse_stretch_max = N.coarse;
    if (c->coarse_mode == NF_COARSE_AUTO && N.coarse > 1.0 - COARSE_MARGIN) {
        r->outcome = NF_OUTCOME_FINE_REGION_TOO_SMALL;
        snprintf(
            r->message, sizeof r->message,
            "a coarse strand reached %.4g L_f at h_c (more than 1 - %.2g): the fully "
            "resolved region is too small; raise network.coarse_fine_radius (now %g L0)",
            N.coarse, COARSE_MARGIN, c->coarse.fine_radius);
        goto done;
    }
    r->critical_strand = N.which;
    if (N.which >= 0) {
        const int64_t *e = N.net->ends + 2 * N.which;
        const int dim = N.net->dim;
        r->critical_x = 0.5 * (N.net->X[dim * e[0]] + N.net->X[dim * e[1]]);
        r->critical_y = 0.5 * (N.net->X[dim * e[0] + 1] + N.net->X[dim * e[1] + 1]);
    }
    r->notched_stats = N.st;
    if (critical && (rc = state_take(&N, critical)) < 0) goto done;
    sample_free(&N);

    /* the un-notched twin, loaded to exactly h_c */
    rc = sample_create(c, law, 0.0, threads, "un-notched", &U);
    if (rc < 0) goto done;
    d.curve = unnotched_curve ? unnotched_curve : &own; /* the trapezoid check needs it */
    d.dh = c->solver.dh_initial * h0;
    predict(&U, h0);
    rc = solve_at(&U, h0, &reason);
    if (rc < 0) goto done;
    if (reason != NF_NEWTON_CONVERGED) {
        r->outcome = NF_OUTCOME_DIVERGED;
        snprintf(r->message, sizeof r->message,
                 "un-notched sample: no equilibrium at h0 (Newton: %s%s%s)",
                 nf_newton_reason_name(reason), U.detail[0] ? "; " : "", U.detail);
        goto done;
    }
    U.have_prev = U.have_prev2 = 0;
    double U0 = U.U, s0 = U.force / area;
    if ((rc = record(&d, &U)) < 0) goto done;
    rc = load(&d, &U, r->h_c, 0, &outcome, r->message, sizeof r->message);
    if (rc < 0) goto done;
    if (outcome < 0) {
        r->outcome = outcome;
        goto done;
    }
    r->gamma0 = (U.U - U0) / area;
    r->gamma0_integrated = trapezoid(d.curve, h0, s0);
    double Wc, W1, sc;
    nf_lattice_cell cell;
    if (nf_lattice_cell_of(&lp, &cell) == NF_OK &&
        nf_unitcell_energy_cell(&cell, law, r->h_c_over_h0, &Wc, &sc) == NF_OK &&
        nf_unitcell_energy_cell(&cell, law, 1.0, &W1, &sc) == NF_OK)
        r->gamma0_cell = h0 * (Wc - W1);
    else
        r->gamma0_cell = NAN;
    r->unnotched_stats = U.st;
    r->gamma0_over_M = r->gamma0 / r->M;
    r->alpha = r->gamma0_over_M / (info.f_f * info.L_f);
    r->lake_thomas_ratio = r->gamma0_over_M / info.U_strand;
    r->outcome = NF_OUTCOME_RUPTURE;
    snprintf(r->message, sizeof r->message, "h_c located to %.2g relative",
             r->h_c_rel_uncertainty);
done:
    if (N.net) r->notched_stats = N.st;
    if (U.net) r->unnotched_stats = U.st;
    if (critical && r->outcome != NF_OUTCOME_RUPTURE)
        nf_state_free(critical); /* outcome > 0 only */
    sample_free(&N);
    sample_free(&U);
    nf_curve_free(&own);
    r->wall_time_s = nf_clock() - t_start;
    return rc < 0 ? rc : NF_OK;
}

/* With coarse-graining, a fine region too small for the case is doubled and
 * the test rerun (COARSE_GROWTHS times at most); the result says which fine
 * radius it used. */
int nf_puretest_run(const nf_case *c, const nf_strand *law, nf_puretest_result *r,
                    nf_curve *notched_curve, nf_curve *unnotched_curve,
                    nf_state *critical, nf_progress_fn progress, void *ctx) {
    double t_start = nf_clock();
    nf_case cc = *c;
    nf_coarse_auto_layout(c->lattice.kind, law, &cc.coarse); /* may grow below */
    int rc = NF_OK;
    for (int attempt = 0;; attempt++) {
        if (notched_curve) notched_curve->n = 0;
        if (unnotched_curve) unnotched_curve->n = 0;
        rc = run_once(&cc, law, r, notched_curve, unnotched_curve, critical, progress,
                      ctx);
        r->coarse_fine_radius =
            cc.coarse_mode == NF_COARSE_AUTO ? cc.coarse.fine_radius : NAN;
        r->coarse_level_width =
            cc.coarse_mode == NF_COARSE_AUTO ? cc.coarse.level_width : NAN;
        if (rc < 0 || r->outcome != NF_OUTCOME_FINE_REGION_TOO_SMALL ||
            attempt == COARSE_GROWTHS)
            break;
        cc.coarse.fine_radius *= 2.0;
    }
    r->wall_time_s = nf_clock() - t_start;
    return rc;
}

/* The un-notched sample of c, in equilibrium at h0 (the start of identify's
 * loadings). On NF_OK with *outcome < 0 (no equilibrium) msg says why; the
 * sample is then still to be freed. */
static int unnotched_at_rest(const nf_case *c, const nf_strand *law, sample *U,
                             int *outcome, char *msg, size_t msg_len) {
    *outcome = NF_OUTCOME_NONE;
    msg[0] = '\0';
    int rc =
        sample_create(c, law, 0.0, resolve_threads(c->solver.threads), "un-notched", U);
    if (rc < 0) return rc;
    const double h0 = U->net->h0;
    int reason;
    predict(U, h0);
    rc = solve_at(U, h0, &reason);
    if (rc < 0) return rc;
    if (reason != NF_NEWTON_CONVERGED) {
        *outcome = NF_OUTCOME_DIVERGED;
        snprintf(msg, msg_len, "un-notched sample: no equilibrium at h0 (Newton: %s)",
                 nf_newton_reason_name(reason));
    }
    U->have_prev = U->have_prev2 = 0;
    return NF_OK;
}

/* The un-notched sample alone, loaded from h0 to h_stop (identify's check of
 * an identified law against the measured curve, methods.md §8). */
int nf_puretest_unnotched(const nf_case *c, const nf_strand *law, double h_stop_over_h0,
                          nf_curve *curve, int *outcome, char *msg, size_t msg_len) {
    sample U = {0};
    int rc = unnotched_at_rest(c, law, &U, outcome, msg, msg_len);
    if (rc < 0 || *outcome < 0) goto done;
    driver d = {c, curve, NULL, NULL, c->solver.dh_initial * U.net->h0};
    const double h0 = U.net->h0;
    if ((rc = record(&d, &U)) < 0) goto done;
    rc = load(&d, &U, h_stop_over_h0 * h0, 0, outcome, msg, msg_len);
    if (rc >= 0 && *outcome == 0) *outcome = 1; /* reached h_stop */
done:
    sample_free(&U);
    return rc < 0 ? rc : NF_OK;
}

/* The un-notched sample loaded through the stretches lambda[0..n-1]
 * (increasing, >= 1) in turn, each an equilibrium at exactly that height;
 * s[i] = grip force / w0 there (identify --model sample, methods.md §8). */
int nf_puretest_unnotched_at(const nf_case *c, const nf_strand *law, const double *lambda,
                             int64_t n, double *s, int *outcome, char *msg,
                             size_t msg_len) {
    sample U = {0};
    nf_curve own = {0};
    int rc = unnotched_at_rest(c, law, &U, outcome, msg, msg_len);
    if (rc < 0 || *outcome < 0) goto done;
    driver d = {c, &own, NULL, NULL, c->solver.dh_initial * U.net->h0};
    const double h0 = U.net->h0, w0 = U.net->w0;
    for (int64_t i = 0; i < n; i++) {
        if (lambda[i] * h0 > U.h) {
            rc = load(&d, &U, lambda[i] * h0, 0, outcome, msg, msg_len);
            if (rc < 0 || *outcome < 0) goto done;
        }
        s[i] = U.force / w0;
    }
    *outcome = 1;
done:
    sample_free(&U);
    nf_curve_free(&own);
    return rc < 0 ? rc : NF_OK;
}
