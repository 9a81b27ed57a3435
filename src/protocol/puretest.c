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
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/assembly.h"
#include "netfrac/clock.h"
#include "netfrac/coarse.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/status.h"
#include "netfrac/unitcell.h"

#include "protocol/checkpoint.h"
#include "protocol/loading.h"

#define GROW            1.5  /* load-step growth after an easy step */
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
    case NF_OUTCOME_INTERRUPTED:
        return "interrupted";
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

typedef struct driver {
    const nf_case *c;
    nf_curve *curve;
    nf_progress_fn progress;
    void *ctx;
    double dh; /* current load step [length] */
    ckpt *ck;  /* NULL: no checkpoints */
} driver;

/* Between load steps (and h_c iterations): a checkpoint when one is due or a
 * stop was asked; *stop = 1: the run ends here, interrupted (outcome, msg). */
static int ckpt_poll(driver *d, const sample *s, const refine_state *rs, int *outcome,
                     char *msg, size_t msg_len, int *stop) {
    *stop = 0;
    ckpt *k = d->ck;
    if (!k) return NF_OK;
    const nf_checkpoint *o = k->opt;
    const int64_t total =
        s->st.load_steps +
        (k->phase == PHASE_UNNOTCHED ? k->r->notched_stats.load_steps : 0);
    const int want =
        (o->stop && *o->stop) || (o->stop_after_steps > 0 &&
                                  total >= o->stop_after_steps && total > k->steps_start);
    if (!want && !(o->every_s > 0 && nf_clock() - k->t_last >= o->every_s)) return NF_OK;
    int rc = nf__ckpt_write(k, d->curve, d->dh, s, rs);
    k->t_last = nf_clock();
    if (!want) { /* a timed checkpoint that failed (a full disk): the run goes on,
                    the next one is tried a period later */
        if (rc < 0) nf_error_clear();
        return NF_OK;
    }
    NF_TRY(rc);
    *stop = 1;
    *outcome = NF_OUTCOME_INTERRUPTED;
    snprintf(msg, msg_len,
             "at h/h0 = %.9g (%s sample%s); the state is in %s/%s: continue "
             "with the same command and --resume",
             s->h / s->net->h0, s->phase,
             k->phase == PHASE_REFINE ? ", locating h_c" : "", o->dir,
             NF_CHECKPOINT_FILE);
    return NF_OK;
}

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
        NF_TRY(nf__sample_predict(s, s->h + dh));
        int reason;
        int rc = nf__sample_solve_at(s, s->h + dh, 1, &reason);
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
        int stop;
        NF_TRY(ckpt_poll(d, s, NULL, outcome, msg, msg_len, &stop));
        if (stop) return NF_OK;
    }
    return NF_OK;
}

/* The bracket [s->h_prev, s->h] of h_c, where the longest fine strand
 * reaches L_f, as the start of refine(). */
static int refine_begin(const sample *s, refine_state *rs) {
    const size_t bytes = (size_t)s->sys->n_full * sizeof(double);
    memset(rs, 0, sizeof *rs);
    rs->xa = malloc(bytes), rs->xb = malloc(bytes);
    if (!rs->xa || !rs->xb) {
        nf__refine_free(rs);
        return nf_error(NF_ENOMEM, "out of memory refining h_c");
    }
    rs->a = s->h_prev, rs->ra = s->stretch_prev - 1.0;
    rs->b = s->h, rs->rb = s->stretch - 1.0;
    memcpy(rs->xa, s->x_prev, bytes);
    memcpy(rs->xb, s->x, bytes);
    rs->side = 0; /* Illinois: which end was kept twice */
    rs->fa_w = rs->fb_w = 1.0;
    return NF_OK;
}

/* Locate h_c in the bracket rs (refine_begin, or a checkpoint's) by regula
 * falsi. Keeps the bracket states in xa (below) and xb (above). */
static int refine(driver *d, sample *s, refine_state *rs, double *h_c, double *rel_width,
                  int *outcome, char *msg, size_t msg_len) {
    const nf_solver_params *sp = &d->c->solver;
    const size_t bytes = (size_t)s->sys->n_full * sizeof(double);
    *outcome = 0;
    for (; rs->it < MAX_REFINE && (rs->b - rs->a) > sp->hc_tol * rs->b; rs->it++) {
        int stop;
        NF_TRY(ckpt_poll(d, s, rs, outcome, msg, msg_len, &stop));
        if (stop) return NF_OK;
        const double a = rs->a, b = rs->b;
        double ga = rs->ra * rs->fa_w, gb = rs->rb * rs->fb_w;
        double hm = a - ga * (b - a) / (gb - ga);
        double lo = a + 1e-3 * (b - a), hi = b - 1e-3 * (b - a);
        hm = fmin(fmax(hm, lo), hi);
        /* guess: interpolate the bracket states */
        double w = (hm - a) / (b - a);
        for (int64_t k = 0; k < s->sys->n_full; k++)
            s->x_try[k] = rs->xa[k] + w * (rs->xb[k] - rs->xa[k]);
        int reason;
        NF_TRY(nf__sample_solve_at(s, hm, 0, &reason)); /* the bracket's guesses take no tangent */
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
            rs->a = hm, rs->ra = rm;
            memcpy(rs->xa, s->x, bytes);
            rs->fb_w = rs->side == -1 ? 0.5 * rs->fb_w : 1.0, rs->fa_w = 1.0,
            rs->side = -1;
        } else {
            rs->b = hm, rs->rb = rm;
            memcpy(rs->xb, s->x, bytes);
            rs->fa_w = rs->side == 1 ? 0.5 * rs->fa_w : 1.0, rs->fb_w = 1.0, rs->side = 1;
        }
        if (rm == 0.0) rs->a = rs->b = hm;
    }
    const double a = rs->a, ra = rs->ra, b = rs->b, rb = rs->rb;
    *h_c = (rb == ra) ? b : a - ra * (b - a) / (rb - ra);
    *rel_width = (b - a) / *h_c;
    /* leave the sample at the state just above h_c (its critical strand) */
    memcpy(s->x, rs->xb, bytes);
    s->h = b;
    s->have_tangent = 0; /* x is a bracket state, not the last solve's */
    /* forces, lengths, the critical strand and the coarse check of that state */
    nf_system_eval(s->sys, s->x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &s->U);
    s->force = nf_system_grip_force(s->sys);
    s->stretch = nf_system_stretch_max(s->sys, &s->which, &s->coarse);
    return NF_OK;
}

/* The equilibrium of s at h0 (it matters when prestressed: the crack faces
 * retract), the start of its loading. 1 if found; 0 with *outcome and msg set
 * if not; a negative status on an error. */
static int settle_at_h0(sample *s, double h0, int *outcome, char *msg, size_t msg_len) {
    int reason;
    NF_TRY(nf__sample_predict(s, h0));
    NF_TRY(nf__sample_solve_at(s, h0, 1, &reason));
    if (reason != NF_NEWTON_CONVERGED) {
        *outcome = NF_OUTCOME_DIVERGED;
        snprintf(msg, msg_len, "%s sample: no equilibrium at h0 (Newton: %s%s%s)",
                 s->phase, nf_newton_reason_name(reason), s->detail[0] ? "; " : "",
                 s->detail);
        return 0;
    }
    s->have_prev = s->have_prev2 = 0;
    return 1;
}

static double trapezoid(const nf_curve *c, double h0, double s0) {
    double sum = 0.0, hp = h0, sp = s0;
    for (int64_t k = 0; k < c->n; k++) {
        sum += 0.5 * (c->s[k] + sp) * (c->h[k] - hp);
        hp = c->h[k], sp = c->s[k];
    }
    return sum;
}

/* One test in the making: what run_once's phases share. */
typedef struct run {
    const nf_case *c;
    const nf_strand *law;
    nf_strand_info info;
    nf_lattice_params lp; /* the case's lattice with the strand's L0 */
    nf_puretest_result *r;
    nf_curve *notched_curve, *unnotched_curve;
    nf_state *critical;
    ckpt *k;               /* checkpoints (NULL: none) */
    const ckpt_file *from; /* continue from this checkpoint (NULL: the start) */
    int64_t phase0;        /* its phase (PHASE_NONE from the start) */
    rbuf rb;               /* its body */
    int threads;
    driver d;
    sample N, U;        /* the notched sample, then its un-notched twin */
    refine_state rs;    /* the regula falsi that locates h_c */
    double *x_crit;     /* the notched state at h_c, for checkpoints */
    nf_curve own;       /* the un-notched curve when the caller wants none */
    double h0, area;    /* the samples' height and crack-plane area */
    double U0, s0;      /* the un-notched sample's energy and stress at h0 */
    int ended;          /* the test ended with r->outcome set (no rupture) */
} run;

/* The notched sample, and what its geometry tells the results. */
static int notched_begin(run *t) {
    const nf_case *c = t->c;
    nf_puretest_result *r = t->r;
    NF_TRY(nf__sample_create(c, t->law, c->lattice.notch, t->threads, "notched", &t->N));
    const sample *N = &t->N;
    t->d = (driver){c, t->notched_curve, t->d.progress, t->d.ctx,
                    c->solver.dh_initial * N->net->h0, t->k};
    t->h0 = N->net->h0, t->area = nf_network_section(N->net);
    r->nodes = N->net->n_nodes;
    r->strands = N->net->n_strands;
    r->dofs = N->sys->n_free;
    r->notched_strands = N->net->n_notched;
    r->h0 = t->h0, r->w0 = N->net->w0, r->t0 = N->net->t0, r->section = t->area;
    r->M = nf_lattice_M_of(&t->lp);
    r->M_counted = nf_lattice_M_counted(N->net);
    r->U_strand = t->info.U_strand;
    if (t->k) {
        ckpt *k = t->k;
        k->phase = PHASE_NOTCHED, k->threads = t->threads, k->r = r;
        k->notched = t->notched_curve, k->n_notched = N->sys->n_full;
        k->x_crit = NULL, k->steps_start = 0;
    }
    if (t->from) NF_TRY(nf__ckpt_same_size(t->from, "notched", t->from->n_notched,
                                           N->sys->n_full));
    return NF_OK;
}

/* The notched sample at the start of its loading: at rest at h0 (a
 * prestressed one may break there), or as the checkpoint left it. */
static int notched_start(run *t) {
    nf_puretest_result *r = t->r;
    sample *N = &t->N;
    if (t->phase0 == PHASE_NONE) {
        int rc = settle_at_h0(N, t->h0, &r->outcome, r->message, sizeof r->message);
        if (rc <= 0) return t->ended = 1, rc;
        NF_TRY(record(&t->d, N));
        if (N->stretch >= 1.0) {
            r->outcome = NF_OUTCOME_BROKEN_AT_H0;
            snprintf(
                r->message, sizeof r->message,
                "the prestressed notched sample breaks already at h0: its longest strand "
                "reaches %.6g L_f before loading",
                N->stretch);
            r->h_c = t->h0, r->h_c_over_h0 = 1.0;
            t->ended = 1;
        }
    } else if (t->phase0 == PHASE_NOTCHED || t->phase0 == PHASE_REFINE) {
        if (t->phase0 == PHASE_REFINE)
            NF_TRY(nf__ckpt_read_refine(&t->rb, &t->rs, N->sys->n_full));
        NF_TRY(nf__ckpt_read_loading(&t->rb, &t->d.dh, t->notched_curve, NULL, N));
        NF_TRY(nf__ckpt_body_end(t->from, &t->rb));
        t->k->steps_start = N->st.load_steps;
        t->k->opt->resumed_h_over_h0 = N->h / t->h0;
    }
    return NF_OK;
}

/* Load the notched sample until its longest fine strand passes L_f: the
 * bracket of h_c. */
static int notched_load(run *t) {
    nf_puretest_result *r = t->r;
    sample *N = &t->N;
    int outcome;
    NF_TRY(load(&t->d, N, t->c->solver.h_max_over_h0 * t->h0, 1, &outcome, r->message,
                sizeof r->message));
    if (outcome < 0) return r->outcome = outcome, t->ended = 1, NF_OK;
    if (N->stretch < 1.0) {
        r->outcome = NF_OUTCOME_NO_RUPTURE;
        snprintf(r->message, sizeof r->message,
                 "no strand reached L_f up to h/h0 = %.6g (solver.h_max_over_h0); the "
                 "longest is at %.6g L_f",
                 N->h / t->h0, N->stretch);
        return t->ended = 1, NF_OK;
    }
    return refine_begin(N, &t->rs);
}

/* h_c in the bracket, the critical strand, and the check that the coarse
 * strands stayed far from L_f. */
static int locate_h_c(run *t) {
    const nf_case *c = t->c;
    nf_puretest_result *r = t->r;
    sample *N = &t->N;
    int outcome;
    if (t->k) t->k->phase = PHASE_REFINE;
    NF_TRY(refine(&t->d, N, &t->rs, &r->h_c, &r->h_c_rel_uncertainty, &outcome, r->message,
                  sizeof r->message));
    if (outcome < 0) return r->outcome = outcome, t->ended = 1, NF_OK;
    r->h_c_over_h0 = r->h_c / t->h0;
    r->coarse_stretch_max = N->coarse;
    if (c->coarse_mode == NF_COARSE_AUTO && N->coarse > 1.0 - COARSE_MARGIN) {
        r->outcome = NF_OUTCOME_FINE_REGION_TOO_SMALL;
        snprintf(r->message, sizeof r->message,
                 "a coarse strand reached %.4g L_f at h_c (more than 1 - %.2g): the "
                 "fully resolved region is too small; raise network.coarse_fine_radius "
                 "(now %g L0%s)",
                 N->coarse, COARSE_MARGIN, c->coarse.fine_radius,
                 c->coarse.band_along > 0
                     ? "; once it is given, auto's bands give way to the quadrupled "
                       "layout unless network.coarse_level_width, coarse_band_along "
                       "and coarse_band_across are given too"
                     : "");
        return t->ended = 1, NF_OK;
    }
    r->critical_strand = N->which;
    if (N->which >= 0) {
        const int64_t *e = N->net->ends + 2 * N->which;
        const int dim = N->net->dim;
        r->critical_x = 0.5 * (N->net->X[dim * e[0]] + N->net->X[dim * e[1]]);
        r->critical_y = 0.5 * (N->net->X[dim * e[0] + 1] + N->net->X[dim * e[1] + 1]);
    }
    r->notched_stats = N->st;
    return NF_OK;
}

/* The notched state at h_c: from a phase-3 checkpoint (with the notched
 * results), kept for the checkpoints to come, given to the caller; then the
 * notched sample is freed. */
static int notched_end(run *t) {
    sample *N = &t->N;
    const size_t bytes = (size_t)N->sys->n_full * sizeof(double);
    if (t->phase0 == PHASE_UNNOTCHED || t->k) {
        t->x_crit = malloc(bytes);
        if (!t->x_crit)
            return nf_error(NF_ENOMEM, t->phase0 == PHASE_UNNOTCHED
                                           ? "out of memory reading a checkpoint"
                                           : "out of memory for the checkpoint state");
    }
    if (t->phase0 == PHASE_UNNOTCHED) {
        nf__ckpt_read_notched(&t->rb, t->r, t->k, t->x_crit, &N->h);
        if (t->rb.bad) return nf__ckpt_body_end(t->from, &t->rb);
        memcpy(N->x, t->x_crit, bytes);
    } else if (t->k) {
        memcpy(t->x_crit, N->x, bytes);
    }
    if (t->k) t->k->x_crit = t->x_crit, t->k->h_crit = N->h;
    if (t->critical) NF_TRY(nf__sample_take_state(N, t->critical));
    nf__sample_free(N);
    return NF_OK;
}

/* The un-notched twin, loaded to exactly h_c from rest at h0 or from where
 * the checkpoint left it. */
static int unnotched_load(run *t) {
    const nf_case *c = t->c;
    nf_puretest_result *r = t->r;
    sample *U = &t->U;
    ckpt *k = t->k;
    NF_TRY(nf__sample_create(c, t->law, 0.0, t->threads, "un-notched", U));
    t->d.curve = t->unnotched_curve ? t->unnotched_curve : &t->own; /* the trapezoid */
    t->d.dh = c->solver.dh_initial * t->h0;
    if (k) k->phase = PHASE_UNNOTCHED;
    if (t->phase0 != PHASE_UNNOTCHED) {
        int rc = settle_at_h0(U, t->h0, &r->outcome, r->message, sizeof r->message);
        if (rc <= 0) return t->ended = 1, rc;
        t->U0 = U->U, t->s0 = U->force / t->area;
        NF_TRY(record(&t->d, U));
        if (k) k->U0 = t->U0, k->s0 = t->s0;
    } else {
        NF_TRY(nf__ckpt_same_size(t->from, "un-notched", t->from->n_unnotched,
                                  U->sys->n_full));
        NF_TRY(nf__ckpt_read_loading(&t->rb, &t->d.dh, t->notched_curve, t->d.curve, U));
        NF_TRY(nf__ckpt_body_end(t->from, &t->rb));
        t->U0 = k->U0, t->s0 = k->s0;
        k->steps_start = r->notched_stats.load_steps + U->st.load_steps;
        k->opt->resumed_h_over_h0 = U->h / t->h0;
    }
    int outcome;
    NF_TRY(load(&t->d, U, r->h_c, 0, &outcome, r->message, sizeof r->message));
    if (outcome < 0) r->outcome = outcome, t->ended = 1;
    return NF_OK;
}

/* gamma0 by energy conservation, its two checks, alpha. */
static void results_at_h_c(run *t) {
    nf_puretest_result *r = t->r;
    const nf_strand_info *info = &t->info;
    r->gamma0 = (t->U.U - t->U0) / t->area;
    r->gamma0_integrated = trapezoid(t->d.curve, t->h0, t->s0);
    double Wc, W1, sc;
    nf_lattice_cell cell;
    if (nf_lattice_cell_of(&t->lp, &cell) == NF_OK &&
        nf_unitcell_energy_cell(&cell, t->law, r->h_c_over_h0, &Wc, &sc) == NF_OK &&
        nf_unitcell_energy_cell(&cell, t->law, 1.0, &W1, &sc) == NF_OK)
        r->gamma0_cell = t->h0 * (Wc - W1);
    else
        r->gamma0_cell = NAN;
    r->unnotched_stats = t->U.st;
    r->gamma0_over_M = r->gamma0 / r->M;
    r->alpha = r->gamma0_over_M / (info->f_f * info->L_f);
    r->lake_thomas_ratio = r->gamma0_over_M / info->U_strand;
    r->outcome = NF_OUTCOME_RUPTURE;
    snprintf(r->message, sizeof r->message, "h_c located to %.2g relative",
             r->h_c_rel_uncertainty);
}

/* One test. k: checkpoints (NULL: none); from: continue from this checkpoint
 * (NULL: from the start). Its phases in turn, each of which may end it. */
static int run_once(const nf_case *c, const nf_strand *law, nf_puretest_result *r,
                    nf_curve *notched_curve, nf_curve *unnotched_curve,
                    nf_state *critical, nf_progress_fn progress, void *ctx, ckpt *k,
                    const ckpt_file *from) {
    double t_start = nf_clock();
    memset(r, 0, sizeof *r);
    run *t = calloc(1, sizeof *t);
    if (!t) return nf_error(NF_ENOMEM, "out of memory starting the test");
    t->c = c, t->law = law, t->r = r, t->k = k, t->from = from;
    t->notched_curve = notched_curve, t->unnotched_curve = unnotched_curve;
    t->critical = critical;
    t->d.progress = progress, t->d.ctx = ctx;
    nf_strand_get_info(law, &t->info);
    t->lp = c->lattice;
    t->lp.L0 = t->info.L0;
    t->threads = nf_system_threads(c->solver.threads);
    t->phase0 = from ? from->phase : PHASE_NONE;
    t->rb = nf__ckpt_body(from);
    int rc = notched_begin(t);
    if (rc >= 0 && !t->ended) rc = notched_start(t);
    if (rc >= 0 && !t->ended && (t->phase0 == PHASE_NONE || t->phase0 == PHASE_NOTCHED))
        rc = notched_load(t);
    if (rc >= 0 && !t->ended && t->phase0 != PHASE_UNNOTCHED) rc = locate_h_c(t);
    if (rc >= 0 && !t->ended) rc = notched_end(t);
    if (rc >= 0 && !t->ended) rc = unnotched_load(t);
    if (rc >= 0 && !t->ended) results_at_h_c(t);
    if (t->N.net) r->notched_stats = t->N.st;
    if (t->U.net) r->unnotched_stats = t->U.st;
    if (critical && r->outcome != NF_OUTCOME_RUPTURE)
        nf_state_free(critical); /* outcome > 0 only */
    nf__sample_free(&t->N);
    nf__sample_free(&t->U);
    nf__refine_free(&t->rs);
    free(t->x_crit);
    if (k) k->x_crit = NULL;
    nf_curve_free(&t->own);
    free(t);
    r->wall_time_s = nf_clock() - t_start;
    return rc < 0 ? rc : NF_OK;
}

/* With coarse-graining, a fine region too small for the case is doubled and
 * the test rerun (COARSE_GROWTHS times at most); the result says which fine
 * radius it used. */
int nf_puretest_run_checkpointed(const nf_case *c, const nf_strand *law,
                                 nf_puretest_result *r, nf_curve *notched_curve,
                                 nf_curve *unnotched_curve, nf_state *critical,
                                 nf_progress_fn progress, void *ctx, nf_checkpoint *opt) {
    double t_start = nf_clock();
    nf_case cc = *c;
    nf_coarse_auto_layout(c->lattice.kind, law, &cc.coarse); /* may grow below */
    ckpt k = {0};
    ckpt_file f = {0};
    int have = 0, first = 0, rc = NF_OK;
    if (opt) {
        opt->resumed = 0, opt->resumed_phase = NULL, opt->resumed_h_over_h0 = NAN;
        opt->resumed_threads = 0, opt->written = 0;
        if (!opt->dir || !opt->dir[0])
            return nf_error(NF_EINVAL, "checkpoints: no directory given");
        if (c->solver.backend != NF_BACKEND_CHOLMOD) {
            if (opt->resume)
                return nf_error(NF_EINVAL,
                                "--resume: checkpoints need solver.backend = cholmod");
            opt = NULL; /* PETSc's solver state is not saved: no checkpoints */
        }
    }
    if (opt) {
        NF_TRY(nf__ckpt_case_hash(c, opt->case_hash, &k.hash));
        k.opt = opt, k.t_start = k.t_last = t_start;
        if (opt->resume) NF_TRY(nf__ckpt_read(opt->dir, k.hash, COARSE_GROWTHS, &f, &have));
        if (have) {
            first = (int)f.attempt, k.wall_before = f.wall;
            opt->resumed = 1, opt->resumed_phase = nf__ckpt_phase_name(f.phase);
            opt->resumed_threads = f.threads;
        }
    }
    for (int g = 0; g < first; g++)
        cc.coarse.fine_radius *= 2.0;
    for (int attempt = first;; attempt++) {
        if (notched_curve) notched_curve->n = 0;
        if (unnotched_curve) unnotched_curve->n = 0;
        k.attempt = attempt;
        rc = run_once(&cc, law, r, notched_curve, unnotched_curve, critical, progress,
                      ctx, opt ? &k : NULL, have && attempt == first ? &f : NULL);
        r->coarse_fine_radius =
            cc.coarse_mode == NF_COARSE_AUTO ? cc.coarse.fine_radius : NAN;
        r->coarse_level_width =
            cc.coarse_mode == NF_COARSE_AUTO ? cc.coarse.level_width : NAN;
        r->coarse_band_along =
            cc.coarse_mode == NF_COARSE_AUTO ? cc.coarse.band_along : NAN;
        r->coarse_band_across =
            cc.coarse_mode == NF_COARSE_AUTO ? cc.coarse.band_across : NAN;
        if (rc < 0 || r->outcome != NF_OUTCOME_FINE_REGION_TOO_SMALL ||
            attempt == COARSE_GROWTHS)
            break;
        cc.coarse.fine_radius *= 2.0;
    }
    free(f.data);
    r->wall_time_s = nf_clock() - t_start + k.wall_before;
    return rc;
}

int nf_puretest_run(const nf_case *c, const nf_strand *law, nf_puretest_result *r,
                    nf_curve *notched_curve, nf_curve *unnotched_curve,
                    nf_state *critical, nf_progress_fn progress, void *ctx) {
    return nf_puretest_run_checkpointed(c, law, r, notched_curve, unnotched_curve,
                                        critical, progress, ctx, NULL);
}

/* The un-notched sample of c, in equilibrium at h0 (the start of identify's
 * loadings). On NF_OK with *outcome < 0 (no equilibrium) msg says why; the
 * sample is then still to be freed. */
static int unnotched_at_rest(const nf_case *c, const nf_strand *law, sample *U,
                             int *outcome, char *msg, size_t msg_len) {
    *outcome = NF_OUTCOME_NONE;
    msg[0] = '\0';
    int rc =
        nf__sample_create(c, law, 0.0, nf_system_threads(c->solver.threads), "un-notched", U);
    if (rc < 0) return rc;
    rc = settle_at_h0(U, U->net->h0, outcome, msg, msg_len);
    return rc < 0 ? rc : NF_OK;
}

/* The un-notched sample alone, loaded from h0 to h_stop (identify's check of
 * an identified law against the measured curve, methods.md §8). */
int nf_puretest_unnotched(const nf_case *c, const nf_strand *law, double h_stop_over_h0,
                          nf_curve *curve, int *outcome, char *msg, size_t msg_len) {
    sample U = {0};
    int rc = unnotched_at_rest(c, law, &U, outcome, msg, msg_len);
    if (rc < 0 || *outcome < 0) goto done;
    driver d = {c, curve, NULL, NULL, c->solver.dh_initial * U.net->h0, NULL};
    const double h0 = U.net->h0;
    if ((rc = record(&d, &U)) < 0) goto done;
    rc = load(&d, &U, h_stop_over_h0 * h0, 0, outcome, msg, msg_len);
    if (rc >= 0 && *outcome == 0) *outcome = 1; /* reached h_stop */
done:
    nf__sample_free(&U);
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
    driver d = {c, &own, NULL, NULL, c->solver.dh_initial * U.net->h0, NULL};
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
    nf__sample_free(&U);
    nf_curve_free(&own);
    return rc < 0 ? rc : NF_OK;
}
