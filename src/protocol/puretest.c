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
#define _GNU_SOURCE /* open_memstream */
#include "netfrac/puretest.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "netfrac/assembly.h"
#include "netfrac/coarse.h"
#include "netfrac/atomic_file.h"
#include "netfrac/lattice.h"
#include "netfrac/newton.h"
#include "netfrac/status.h"
#include "netfrac/unitcell.h"
#include "netfrac/version.h"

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
    double *x_alt;   /* the other predictor's guess, size n_full */
    double *tangent; /* dx/dh of the free coordinates at x, size n_free */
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

static void sample_free(sample *s) {
    nf_newton_destroy(&s->nw);
    nf_system_destroy(&s->sys);
    nf_network_destroy(&s->net);
    free(s->x), free(s->x_prev), free(s->x_prev2), free(s->x_try);
    free(s->x_alt), free(s->tangent);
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
    /* the un-notched twin keeps the notched sample's layout; what the user did
       not choose is auto's (nf_puretest_run has resolved it already; identify's
       un-notched runs come here directly) */
    nf_coarse_params cp = c->coarse;
    cp.tip_fraction = c->lattice.notch;
    int rc = nf_sample_build(&lp, c->coarse_mode == NF_COARSE_AUTO ? &cp : NULL, law,
                             &s->net);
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
    s->x_alt = malloc(n * sizeof *s->x_alt);
    s->tangent = calloc((size_t)s->sys->n_free + 1, sizeof *s->tangent);
    if (!s->x || !s->x_prev || !s->x_prev2 || !s->x_try || !s->x_alt || !s->tangent) {
        rc = nf_error(NF_ENOMEM, "out of memory for the %s sample state", phase);
        goto fail;
    }
    memcpy(s->x, s->net->X, n * sizeof *s->x);
    memcpy(s->x_prev, s->net->X, n * sizeof *s->x);  /* not yet used: defined */
    memcpy(s->x_prev2, s->net->X, n * sizeof *s->x); /* contents for a checkpoint */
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
static int solve_at(sample *s, double h, int want_tangent, int *reason) {
    nf_newton_report rep;
    nf_system_apply_grip(s->sys, h, s->x_try);
    NF_TRY(nf_newton_solve(s->nw, s->x_try, &s->np, &s->st, &rep));
    *reason = rep.reason;
    memcpy(s->detail, rep.detail, sizeof s->detail);
    if (rep.reason != NF_NEWTON_CONVERGED) {
        s->easy = 0; /* the retry from the same history takes the line */
        return NF_OK; /* x, and its tangent, unchanged */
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
    /* where the next guess will not be the parabola, the path's tangent at
       the new state, from the solve's last factorisation */
    s->have_tangent = 0;
    if (want_tangent && !(s->easy && s->easy_prev && s->have_prev2))
        NF_TRY(nf_newton_tangent(s->nw, s->x, s->h, s->tangent, &s->have_tangent));
    return s->easy ? 1 : 2; /* 1 easy, 2 hard */
}

/* Guess for height h: after two easy solves in a row (and no failure
 * since), the parabola through the last three states, unless the step is
 * over twice the last one (a short step that landed on a target height
 * would amplify the noise of the states); otherwise the line through the
 * last two (a snap between them makes the parabola a worse guess: the
 * honeycomb took four times the iterations with it ungated); at the first
 * step, the affine increment of the grip added to the current state. */
static int predict_history(sample *s, double h) {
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
        return 2;
    } else if (s->have_prev && s->h != s->h_prev) {
        double w = (h - s->h) / (s->h - s->h_prev);
        for (int64_t k = 0; k < sys->n_free; k++) {
            int64_t c = sys->free_coord[k];
            s->x_try[c] += w * (s->x[c] - s->x_prev[c]);
        }
        return 1;
    }
    for (int64_t k = 0; k < sys->n_free; k++) {
        int64_t c = sys->free_coord[k];
        if (c % sys->dim == 1) s->x_try[c] += (h - s->h) * X[c] / s->net->h0;
    }
    return 0;
}

/* Guess for height h: the parabola where predict_history takes it, else the
 * line's guess or the tangent's, x + (h - s->h) dx/dh, whichever leaves the
 * smaller residual max|g| at h (methods.md §3: the tangent alone amplified
 * the honeycomb's soft modes; the lower energy chose worse on the triangular
 * lattice at K2/K1 = 1e4). */
static int predict(sample *s, double h) {
    const nf_system *sys = s->sys;
    if (predict_history(s, h) == 2 || !s->have_tangent) return NF_OK;
    double *xt = s->x_alt; /* the tangent's guess */
    memcpy(xt, s->x, (size_t)sys->n_full * sizeof *xt);
    for (int64_t k = 0; k < sys->n_free; k++)
        xt[sys->free_coord[k]] += (h - s->h) * s->tangent[k];
    nf_system_apply_grip(sys, h, xt);
    nf_system_apply_grip(sys, h, s->x_try);
    double g_tan, g_hist;
    NF_TRY(nf_newton_residual(s->nw, xt, &g_tan));
    NF_TRY(nf_newton_residual(s->nw, s->x_try, &g_hist));
    if (g_tan < g_hist) s->x_alt = s->x_try, s->x_try = xt; /* both scratch: swapped */
    return NF_OK;
}

/* ---- checkpoints (puretest.h; methods.md §3) ------------------------------------
 *
 * DIR/checkpoint.bin, native byte order, every field 8 bytes:
 *   header: magic "NFCHKPT\0", format version, the case hash (case_hash:
 *     the caller's nf_case_hash, the version, the strand table's size and time), coarse attempt,
 *     phase (1 notched loading, 2 locating h_c, 3 un-notched loading), n_full
 *     of the notched sample, n_full of the un-notched sample (phase 3, else 0),
 *     threads, body bytes, wall time so far [s];
 *   body: phase 3: U(h0), s(h0), h_c, h_c/h0, its uncertainty, the critical
 *     strand, its midpoint x, y, the coarse stretch, the notched counters, the
 *     notched state at h_c (h, x); phase 2: the regula falsi state (iteration,
 *     side, a, r(a), b, r(b), the two weights, the bracket states x_a, x_b);
 *     then the load step dh, the notched and the un-notched curves (n, then
 *     n values of h, force, s, stretch_max each), and the loading sample (h,
 *     h_prev, h_prev2, have_prev, have_prev2, easy, easy_prev, U, force,
 *     stretch, stretch_prev, which, coarse, the counters, Newton's memory, x,
 *     x_prev, x_prev2, have_tangent, the tangent over the free coordinates);
 *   trailer: FNV-1a 64 of header and body.
 * Checkpoints are polled between load steps and between the iterations that
 * locate h_c, where these are the whole state of the protocol. */

enum { PHASE_NONE = 0, PHASE_NOTCHED = 1, PHASE_REFINE = 2, PHASE_UNNOTCHED = 3 };
#define CKPT_MAGIC   "NFCHKPT" /* and its terminating NUL: 8 bytes */
#define CKPT_VERSION 3
#define CKPT_HEADER  (10 * 8) /* bytes */
#define CKPT_BODY_AT (8 * 8)  /* offset of the body size in the header */
#define FNV_BASIS    14695981039346656037ULL
#define FNV_PRIME    1099511628211ULL

static const char *phase_name(int64_t phase) {
    return phase == PHASE_NOTCHED     ? "notched sample"
           : phase == PHASE_REFINE    ? "notched sample, locating h_c,"
           : phase == PHASE_UNNOTCHED ? "un-notched sample"
                                      : "none";
}

static uint64_t fnv1a(uint64_t h, const unsigned char *p, size_t n) {
    for (size_t i = 0; i < n; i++)
        h = (h ^ p[i]) * FNV_PRIME;
    return h;
}

/* The regula falsi of refine(): its whole state between iterations. */
typedef struct refine_state {
    int64_t it, side; /* iteration; Illinois: which end was kept twice */
    double a, ra, b, rb, fa_w, fb_w;
    double *xa, *xb; /* bracket states, size n_full */
} refine_state;

static void refine_free(refine_state *rs) {
    free(rs->xa), free(rs->xb);
    memset(rs, 0, sizeof *rs);
}

/* What a run knows of its checkpoints besides the loading sample. */
typedef struct ckpt {
    nf_checkpoint *opt;
    uint64_t hash;
    int64_t attempt, threads, phase;
    double t_start, wall_before, t_last; /* [s] */
    int64_t steps_start;                 /* load steps of both samples at the start */
    const nf_curve *notched;             /* NULL: not kept (output.curves = false) */
    const nf_puretest_result *r;         /* the notched results (phase 3) */
    int64_t n_notched;                   /* n_full of the notched sample */
    const double *x_crit;                /* phase 3: the notched state at h_c */
    double h_crit, U0, s0;
} ckpt;

/* The checkpoint file, read whole and checked (ckpt_read). */
typedef struct ckpt_file {
    unsigned char *data;
    size_t size;
    char path[NF_PATH_MAX];
    int64_t attempt, phase, n_notched, n_unnotched, threads, body;
    double wall;
} ckpt_file;

/* A growing byte buffer, and a bounded reader. */
typedef struct wbuf {
    unsigned char *p;
    size_t n, cap;
    int oom;
} wbuf;

static void w_raw(wbuf *w, const void *v, size_t n) {
    if (w->oom || n == 0) return;
    if (w->n + n > w->cap) {
        size_t cap = w->cap ? w->cap : 4096;
        while (cap < w->n + n)
            cap *= 2;
        unsigned char *p = realloc(w->p, cap);
        if (!p) {
            w->oom = 1;
            return;
        }
        w->p = p, w->cap = cap;
    }
    memcpy(w->p + w->n, v, n);
    w->n += n;
}
static void w_i64(wbuf *w, int64_t v) {
    w_raw(w, &v, sizeof v);
}
static void w_f64(wbuf *w, double v) {
    w_raw(w, &v, sizeof v);
}
static void w_arr(wbuf *w, const double *v, int64_t n) {
    w_raw(w, v, (size_t)n * sizeof *v);
}

typedef struct rbuf {
    const unsigned char *p;
    size_t n, at; /* size, position */
    int bad;      /* a read past the end was refused */
} rbuf;

static void r_raw(rbuf *r, void *v, size_t n) {
    if (r->bad || n > r->n - r->at) {
        r->bad = 1;
        return;
    }
    memcpy(v, r->p + r->at, n);
    r->at += n;
}
static int64_t r_i64(rbuf *r) {
    int64_t v = 0;
    r_raw(r, &v, sizeof v);
    return v;
}
static double r_f64(rbuf *r) {
    double v = 0.0;
    r_raw(r, &v, sizeof v);
    return v;
}
static void r_arr(rbuf *r, double *v, int64_t n) {
    if (n < 0 || (uint64_t)n > (r->n - r->at) / sizeof *v) {
        r->bad = 1;
        return;
    }
    r_raw(r, v, (size_t)n * sizeof *v);
}

static void w_stats(wbuf *w, const nf_solver_stats *st) {
    const int64_t i[9] = {st->load_steps,     st->newton_iterations, st->factorizations,
                          st->analyses,       st->shifted,           st->step_cuts,
                          st->saddle_escapes, st->attained,          st->marginal};
    const double t[5] = {st->t_assembly, st->t_factor, st->t_solve, st->t_linesearch,
                         st->t_total};
    for (int q = 0; q < 9; q++)
        w_i64(w, i[q]);
    for (int q = 0; q < 5; q++)
        w_f64(w, t[q]);
}
static void r_stats(rbuf *r, nf_solver_stats *st) {
    int64_t *i[9] = {&st->load_steps,     &st->newton_iterations, &st->factorizations,
                     &st->analyses,       &st->shifted,           &st->step_cuts,
                     &st->saddle_escapes, &st->attained,          &st->marginal};
    double *t[5] = {&st->t_assembly, &st->t_factor, &st->t_solve, &st->t_linesearch,
                    &st->t_total};
    for (int q = 0; q < 9; q++)
        *i[q] = r_i64(r);
    for (int q = 0; q < 5; q++)
        *t[q] = r_f64(r);
}

static void w_curve(wbuf *w, const nf_curve *c) {
    const int64_t n = c ? c->n : 0;
    w_i64(w, n);
    if (n == 0) return;
    w_arr(w, c->h, n), w_arr(w, c->force, n), w_arr(w, c->s, n);
    w_arr(w, c->stretch_max, n);
}
/* Into c (may be NULL: skipped). */
static int r_curve(rbuf *r, nf_curve *c) {
    const int64_t n = r_i64(r);
    if (r->bad || n < 0 || (uint64_t)n > (r->n - r->at) / (4 * sizeof(double))) {
        r->bad = 1;
        return NF_OK;
    }
    if (c) {
        c->n = 0;
        const unsigned char *base = r->p + r->at;
        for (int64_t k = 0; k < n; k++) {
            double v[4];
            for (int q = 0; q < 4; q++)
                memcpy(&v[q], base + ((size_t)q * (size_t)n + (size_t)k) * sizeof(double),
                       sizeof(double));
            NF_TRY(nf_curve_push(c, v[0], v[1], v[2], v[3]));
        }
    }
    r->at += (size_t)n * 4 * sizeof(double);
    return NF_OK;
}

static void w_sample(wbuf *w, const sample *s) {
    const int64_t n = s->sys->n_full;
    w_f64(w, s->h), w_f64(w, s->h_prev), w_f64(w, s->h_prev2);
    w_i64(w, s->have_prev), w_i64(w, s->have_prev2);
    w_i64(w, s->easy), w_i64(w, s->easy_prev);
    w_f64(w, s->U), w_f64(w, s->force), w_f64(w, s->stretch), w_f64(w, s->stretch_prev);
    w_i64(w, s->which), w_f64(w, s->coarse);
    w_stats(w, &s->st);
    w_f64(w, nf_newton_memory_get(s->nw));
    w_arr(w, s->x, n), w_arr(w, s->x_prev, n), w_arr(w, s->x_prev2, n);
    w_i64(w, s->have_tangent), w_arr(w, s->tangent, s->sys->n_free);
}
static void r_sample(rbuf *r, sample *s) {
    const int64_t n = s->sys->n_full;
    s->h = r_f64(r), s->h_prev = r_f64(r), s->h_prev2 = r_f64(r);
    s->have_prev = (int)r_i64(r), s->have_prev2 = (int)r_i64(r);
    s->easy = (int)r_i64(r), s->easy_prev = (int)r_i64(r);
    s->U = r_f64(r), s->force = r_f64(r), s->stretch = r_f64(r);
    s->stretch_prev = r_f64(r);
    s->which = r_i64(r), s->coarse = r_f64(r);
    r_stats(r, &s->st);
    nf_newton_memory_set(s->nw, r_f64(r));
    r_arr(r, s->x, n), r_arr(r, s->x_prev, n), r_arr(r, s->x_prev2, n);
    s->have_tangent = (int)r_i64(r), r_arr(r, s->tangent, s->sys->n_free);
}

/* The case a checkpoint belongs to: the caller's hash of every key that can
 * change the path (ck->case_hash; solver.threads: see puretest.h), the
 * netfrac version, and the strand table's size and modification time. */
static int case_hash(const nf_case *c, uint64_t keys, uint64_t *out) {
    uint64_t h = keys;
    h = fnv1a(h, (const unsigned char *)NF_VERSION, strlen(NF_VERSION));
    /* a strand table edited since the checkpoint is another law: its size and
       modification time are part of the case */
    struct stat sb;
    if (c->table_path[0] && stat(c->table_path, &sb) == 0) {
        int64_t id[3] = {(int64_t)sb.st_size, (int64_t)sb.st_mtim.tv_sec,
                         (int64_t)sb.st_mtim.tv_nsec};
        h = fnv1a(h, (const unsigned char *)id, sizeof id);
    }
    *out = h;
    return NF_OK;
}

/* Write DIR/checkpoint.bin from the state of the run: the loading sample s,
 * the driver's step, and rs in phase 2. */
static int ckpt_write(ckpt *k, const nf_curve *unnotched_curve, double dh,
                      const sample *s, const refine_state *rs) {
    wbuf w = {0};
    w_raw(&w, CKPT_MAGIC, 8);
    w_i64(&w, CKPT_VERSION);
    w_i64(&w, (int64_t)k->hash);
    w_i64(&w, k->attempt), w_i64(&w, k->phase), w_i64(&w, k->n_notched);
    w_i64(&w, k->phase == PHASE_UNNOTCHED ? s->sys->n_full : 0);
    w_i64(&w, k->threads);
    w_i64(&w, 0); /* body bytes: below */
    w_f64(&w, k->wall_before + (nf_clock() - k->t_start));
    if (k->phase == PHASE_UNNOTCHED) {
        const nf_puretest_result *r = k->r;
        w_f64(&w, k->U0), w_f64(&w, k->s0);
        w_f64(&w, r->h_c), w_f64(&w, r->h_c_over_h0), w_f64(&w, r->h_c_rel_uncertainty);
        w_i64(&w, r->critical_strand), w_f64(&w, r->critical_x), w_f64(&w, r->critical_y);
        w_f64(&w, r->coarse_stretch_max);
        w_stats(&w, &r->notched_stats);
        w_f64(&w, k->h_crit);
        w_arr(&w, k->x_crit, k->n_notched);
    } else if (k->phase == PHASE_REFINE) {
        w_i64(&w, rs->it), w_i64(&w, rs->side);
        w_f64(&w, rs->a), w_f64(&w, rs->ra), w_f64(&w, rs->b), w_f64(&w, rs->rb);
        w_f64(&w, rs->fa_w), w_f64(&w, rs->fb_w);
        w_arr(&w, rs->xa, k->n_notched), w_arr(&w, rs->xb, k->n_notched);
    }
    w_f64(&w, dh);
    w_curve(&w, k->notched);
    w_curve(&w, k->phase == PHASE_UNNOTCHED ? unnotched_curve : NULL);
    w_sample(&w, s);
    if (w.oom) {
        free(w.p);
        return nf_error(NF_ENOMEM, "out of memory writing a checkpoint");
    }
    const int64_t body = (int64_t)(w.n - CKPT_HEADER);
    memcpy(w.p + CKPT_BODY_AT, &body, sizeof body);
    const uint64_t sum = fnv1a(FNV_BASIS, w.p, w.n);
    w_raw(&w, &sum, sizeof sum);
    if (w.oom) {
        free(w.p);
        return nf_error(NF_ENOMEM, "out of memory writing a checkpoint");
    }
    nf_atomic_file t;
    FILE *fp;
    int rc = nf_atomic_open(k->opt->dir, NF_CHECKPOINT_FILE, &t, &fp);
    if (rc < 0) {
        free(w.p);
        return rc;
    }
    int bad = fwrite(w.p, 1, w.n, fp) != w.n || fflush(fp) != 0;
    int e = errno;
    if (!bad && fsync(fileno(fp)) != 0) bad = 1, e = errno; /* whole after a crash */
    free(w.p);
    rc = nf_atomic_close(&t, fp);
    if (bad && rc >= 0)
        rc = nf_error(NF_EIO, "cannot write '%s': %s", t.final, strerror(e));
    if (rc >= 0) rc = nf_atomic_commit(&t);
    if (rc < 0) {
        /* renamed but the folder not flushed: the file is whole, keep it */
        if (!t.renamed) nf_atomic_discard(&t);
        return rc;
    }
    k->opt->written++;
    return NF_OK;
}

/* Read DIR/checkpoint.bin whole and check it: magic, version, size, checksum,
 * the case. *found = 0 when there is none. */
static int ckpt_read(const char *dir, uint64_t hash, ckpt_file *f, int *found) {
    memset(f, 0, sizeof *f);
    *found = 0;
    if (snprintf(f->path, sizeof f->path, "%s/%s", dir, NF_CHECKPOINT_FILE) >=
        (int)sizeof f->path)
        return nf_error(NF_EINVAL, "--resume: the path '%s/%s' is too long", dir,
                        NF_CHECKPOINT_FILE);
    FILE *fp = fopen(f->path, "rb");
    if (!fp) {
        if (errno == ENOENT) return NF_OK;
        return nf_error(NF_EIO, "--resume: cannot read '%s': %s", f->path,
                        strerror(errno));
    }
    struct stat sb;
    int rc = NF_OK;
    if (fstat(fileno(fp), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        rc = nf_error(NF_EINVAL, "--resume: '%s' is not a regular file", f->path);
        goto done;
    }
    if ((uint64_t)sb.st_size < CKPT_HEADER + 8) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is truncated (%lld bytes, shorter than its "
                      "header): run without --resume to start over",
                      f->path, (long long)sb.st_size);
        goto done;
    }
    f->size = (size_t)sb.st_size;
    f->data = malloc(f->size);
    if (!f->data) {
        rc = nf_error(NF_ENOMEM, "--resume: out of memory reading '%s' (%lld bytes)",
                      f->path, (long long)sb.st_size);
        goto done;
    }
    if (fread(f->data, 1, f->size, fp) != f->size) {
        rc = nf_error(NF_EIO, "--resume: cannot read '%s'", f->path);
        goto done;
    }
    rbuf r = {f->data, CKPT_HEADER, 0, 0};
    char magic[8];
    r_raw(&r, magic, 8);
    if (memcmp(magic, CKPT_MAGIC, 8) != 0) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is not a netfrac checkpoint (no magic number): "
                      "run without --resume to start over",
                      f->path);
        goto done;
    }
    const int64_t version = r_i64(&r);
    if (version != CKPT_VERSION) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' has format version %lld, this netfrac reads %d: "
                      "run without --resume to start over",
                      f->path, (long long)version, CKPT_VERSION);
        goto done;
    }
    const uint64_t h = (uint64_t)r_i64(&r);
    f->attempt = r_i64(&r), f->phase = r_i64(&r);
    f->n_notched = r_i64(&r), f->n_unnotched = r_i64(&r);
    f->threads = r_i64(&r), f->body = r_i64(&r), f->wall = r_f64(&r);
    if (f->body < 0 || (uint64_t)f->body != f->size - CKPT_HEADER - 8) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is truncated or corrupt (%zu bytes; its header "
                      "says %lld): run without --resume to start over",
                      f->path, f->size, (long long)f->body + CKPT_HEADER + 8);
        goto done;
    }
    uint64_t sum;
    memcpy(&sum, f->data + f->size - 8, sizeof sum);
    if (fnv1a(FNV_BASIS, f->data, f->size - 8) != sum) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' is corrupt (checksum): run without --resume to "
                      "start over",
                      f->path);
        goto done;
    }
    if (h != hash) {
        rc = nf_error(NF_EINVAL,
                      "--resume: '%s' was written for another case (case hash %016llx, "
                      "this case %016llx; or by another netfrac version): resume with "
                      "the case file and --set options that wrote it, or run without "
                      "--resume to start over",
                      f->path, (unsigned long long)h, (unsigned long long)hash);
        goto done;
    }
    if (f->phase < PHASE_NOTCHED || f->phase > PHASE_UNNOTCHED || f->attempt < 0 ||
        f->attempt > COARSE_GROWTHS || f->n_notched <= 0 || f->n_unnotched < 0 ||
        !isfinite(f->wall) || f->wall < 0) {
        rc = nf_error(NF_EINVAL, "--resume: '%s' is corrupt (header fields out of range)",
                      f->path);
        goto done;
    }
    *found = 1;
done:
    fclose(fp);
    if (rc < 0) {
        free(f->data);
        f->data = NULL;
    }
    return rc;
}

/* The sample just built must be the one the checkpoint was written for. */
static int ckpt_same_size(const ckpt_file *f, const char *phase, int64_t want,
                          int64_t have) {
    if (want == have) return NF_OK;
    return nf_error(NF_EINVAL,
                    "--resume: '%s' was written for a %s sample of %lld coordinates, "
                    "this case builds %lld: run without --resume to start over",
                    f->path, phase, (long long)want, (long long)have);
}

static int ckpt_body_end(const ckpt_file *f, const rbuf *r) {
    if (!r->bad && r->at == r->n) return NF_OK;
    return nf_error(NF_EINVAL,
                    "--resume: '%s' is corrupt (its body does not fit this case's %s): "
                    "run without --resume to start over",
                    f->path, phase_name(f->phase));
}

int nf_checkpoint_remove(const char *dir) {
    char path[NF_PATH_MAX];
    if (snprintf(path, sizeof path, "%s/%s", dir, NF_CHECKPOINT_FILE) >= (int)sizeof path)
        return nf_error(NF_EIO, "the path '%s/%s' is too long", dir, NF_CHECKPOINT_FILE);
    if (unlink(path) != 0 && errno != ENOENT)
        return nf_error(NF_EIO, "cannot remove '%s': %s", path, strerror(errno));
    return NF_OK;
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
    int rc = ckpt_write(k, d->curve, d->dh, s, rs);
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
        NF_TRY(predict(s, s->h + dh));
        int reason;
        int rc = solve_at(s, s->h + dh, 1, &reason);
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
        refine_free(rs);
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
        NF_TRY(solve_at(s, hm, 0, &reason)); /* the bracket's guesses take no tangent */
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
    NF_TRY(predict(s, h0));
    NF_TRY(solve_at(s, h0, 1, &reason));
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

/* The notched sample's results at h_c from a phase-3 checkpoint into r, and
 * its state at h_c into x (size n_full of the notched sample), *h. */
static void r_notched(rbuf *rb, nf_puretest_result *r, ckpt *k, double *x, double *h) {
    k->U0 = r_f64(rb), k->s0 = r_f64(rb);
    r->h_c = r_f64(rb), r->h_c_over_h0 = r_f64(rb), r->h_c_rel_uncertainty = r_f64(rb);
    r->critical_strand = r_i64(rb), r->critical_x = r_f64(rb), r->critical_y = r_f64(rb);
    r->coarse_stretch_max = r_f64(rb);
    r_stats(rb, &r->notched_stats);
    *h = r_f64(rb);
    r_arr(rb, x, k->n_notched);
}

/* One test. k: checkpoints (NULL: none); from: continue from this checkpoint
 * (NULL: from the start). */
static int run_once(const nf_case *c, const nf_strand *law, nf_puretest_result *r,
                    nf_curve *notched_curve, nf_curve *unnotched_curve,
                    nf_state *critical, nf_progress_fn progress, void *ctx, ckpt *k,
                    const ckpt_file *from) {
    double t_start = nf_clock();
    memset(r, 0, sizeof *r);
    nf_strand_info info;
    nf_strand_get_info(law, &info);
    const int threads = nf_system_threads(c->solver.threads);
    sample N, U;
    memset(&U, 0, sizeof U);
    refine_state rs = {0};
    double *x_crit = NULL; /* the notched state at h_c, for checkpoints */
    nf_curve own = {0};    /* un-notched curve when the caller wants none */
    const int64_t phase0 = from ? from->phase : PHASE_NONE;
    rbuf rb = {from ? from->data : NULL, from ? CKPT_HEADER + (size_t)from->body : 0,
               CKPT_HEADER, 0};
    int rc = sample_create(c, law, c->lattice.notch, threads, "notched", &N);
    if (rc < 0) return rc;
    driver d = {c, notched_curve, progress, ctx, c->solver.dh_initial * N.net->h0, k};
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
    if (k) {
        k->phase = PHASE_NOTCHED, k->threads = threads, k->r = r;
        k->notched = notched_curve, k->n_notched = N.sys->n_full;
        k->x_crit = NULL, k->steps_start = 0;
    }
    if (from &&
        (rc = ckpt_same_size(from, "notched", from->n_notched, N.sys->n_full)) < 0)
        goto done;
    int outcome;
    double U0 = 0.0, s0 = 0.0;
    if (phase0 == PHASE_NONE) {
        if ((rc = settle_at_h0(&N, h0, &r->outcome, r->message, sizeof r->message)) <= 0)
            goto done;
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
    } else if (phase0 == PHASE_NOTCHED || phase0 == PHASE_REFINE) {
        if (phase0 == PHASE_REFINE) {
            const size_t bytes = (size_t)N.sys->n_full * sizeof(double);
            rs.xa = malloc(bytes), rs.xb = malloc(bytes);
            if (!rs.xa || !rs.xb) {
                rc = nf_error(NF_ENOMEM, "out of memory refining h_c");
                goto done;
            }
            rs.it = r_i64(&rb), rs.side = r_i64(&rb);
            rs.a = r_f64(&rb), rs.ra = r_f64(&rb), rs.b = r_f64(&rb), rs.rb = r_f64(&rb);
            rs.fa_w = r_f64(&rb), rs.fb_w = r_f64(&rb);
            r_arr(&rb, rs.xa, N.sys->n_full), r_arr(&rb, rs.xb, N.sys->n_full);
        }
        d.dh = r_f64(&rb);
        if ((rc = r_curve(&rb, notched_curve)) < 0 || (rc = r_curve(&rb, NULL)) < 0)
            goto done;
        r_sample(&rb, &N);
        if ((rc = ckpt_body_end(from, &rb)) < 0) goto done;
        k->steps_start = N.st.load_steps;
        k->opt->resumed_h_over_h0 = N.h / h0;
    }
    if (phase0 == PHASE_NONE || phase0 == PHASE_NOTCHED) {
        rc = load(&d, &N, c->solver.h_max_over_h0 * h0, 1, &outcome, r->message,
                  sizeof r->message);
        if (rc < 0) goto done;
        if (outcome < 0) {
            r->outcome = outcome;
            goto done;
        }
        if (N.stretch < 1.0) {
            r->outcome = NF_OUTCOME_NO_RUPTURE;
            snprintf(
                r->message, sizeof r->message,
                "no strand reached L_f up to h/h0 = %.6g (solver.h_max_over_h0); the "
                "longest is at %.6g L_f",
                N.h / h0, N.stretch);
            goto done;
        }
        if ((rc = refine_begin(&N, &rs)) < 0) goto done;
    }
    if (phase0 != PHASE_UNNOTCHED) {
        if (k) k->phase = PHASE_REFINE;
        rc = refine(&d, &N, &rs, &r->h_c, &r->h_c_rel_uncertainty, &outcome, r->message,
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
                "a coarse strand reached %.4g L_f at h_c (more than 1 - %.2g): the "
                "fully resolved region is too small; raise network.coarse_fine_radius "
                "(now %g L0%s)",
                N.coarse, COARSE_MARGIN, c->coarse.fine_radius,
                c->coarse.band_along > 0
                    ? "; once it is given, auto's bands give way to the quadrupled "
                      "layout unless network.coarse_level_width, coarse_band_along "
                      "and coarse_band_across are given too"
                    : "");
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
    } else {
        /* the notched results and the notched state at h_c from the checkpoint */
        x_crit = malloc((size_t)N.sys->n_full * sizeof *x_crit);
        if (!x_crit) {
            rc = nf_error(NF_ENOMEM, "out of memory reading a checkpoint");
            goto done;
        }
        r_notched(&rb, r, k, x_crit, &N.h);
        if (rb.bad) {
            rc = ckpt_body_end(from, &rb);
            goto done;
        }
        memcpy(N.x, x_crit, (size_t)N.sys->n_full * sizeof *x_crit);
    }
    if (k && !x_crit) { /* the notched state at h_c, kept for checkpoints */
        x_crit = malloc((size_t)N.sys->n_full * sizeof *x_crit);
        if (!x_crit) {
            rc = nf_error(NF_ENOMEM, "out of memory for the checkpoint state");
            goto done;
        }
        memcpy(x_crit, N.x, (size_t)N.sys->n_full * sizeof *x_crit);
    }
    if (k) k->x_crit = x_crit, k->h_crit = N.h;
    if (critical && (rc = state_take(&N, critical)) < 0) goto done;
    sample_free(&N);

    /* the un-notched twin, loaded to exactly h_c */
    rc = sample_create(c, law, 0.0, threads, "un-notched", &U);
    if (rc < 0) goto done;
    d.curve = unnotched_curve ? unnotched_curve : &own; /* the trapezoid check needs it */
    d.dh = c->solver.dh_initial * h0;
    if (k) k->phase = PHASE_UNNOTCHED;
    if (phase0 != PHASE_UNNOTCHED) {
        if ((rc = settle_at_h0(&U, h0, &r->outcome, r->message, sizeof r->message)) <= 0)
            goto done;
        U0 = U.U, s0 = U.force / area;
        if ((rc = record(&d, &U)) < 0) goto done;
        if (k) k->U0 = U0, k->s0 = s0;
    } else {
        if ((rc = ckpt_same_size(from, "un-notched", from->n_unnotched, U.sys->n_full)) <
            0)
            goto done;
        d.dh = r_f64(&rb);
        if ((rc = r_curve(&rb, notched_curve)) < 0 || (rc = r_curve(&rb, d.curve)) < 0)
            goto done;
        r_sample(&rb, &U);
        if ((rc = ckpt_body_end(from, &rb)) < 0) goto done;
        U0 = k->U0, s0 = k->s0;
        k->steps_start = r->notched_stats.load_steps + U.st.load_steps;
        k->opt->resumed_h_over_h0 = U.h / h0;
    }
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
    refine_free(&rs);
    free(x_crit);
    if (k) k->x_crit = NULL;
    nf_curve_free(&own);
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
        NF_TRY(case_hash(c, opt->case_hash, &k.hash));
        k.opt = opt, k.t_start = k.t_last = t_start;
        if (opt->resume) NF_TRY(ckpt_read(opt->dir, k.hash, &f, &have));
        if (have) {
            first = (int)f.attempt, k.wall_before = f.wall;
            opt->resumed = 1, opt->resumed_phase = phase_name(f.phase);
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
        sample_create(c, law, 0.0, nf_system_threads(c->solver.threads), "un-notched", U);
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
    sample_free(&U);
    nf_curve_free(&own);
    return rc < 0 ? rc : NF_OK;
}
