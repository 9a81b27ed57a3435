/* loading.c - one sample under load along its path (loading.h;
 * methods.md §3): built at rest, solved at a grip height, and the guess for
 * the next height from its history or its tangent. */
#include "protocol/loading.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/clock.h"
#include "netfrac/coarse.h"
#include "netfrac/status.h"

#define EASY_ITERATIONS 4 /* Newton iterations that count as easy */

void nf__sample_free(sample *s) {
    nf_newton_destroy(&s->nw);
    nf_system_destroy(&s->sys);
    nf_network_destroy(&s->net);
    free(s->x), free(s->x_prev), free(s->x_prev2), free(s->x_try);
    free(s->x_alt), free(s->tangent);
    memset(s, 0, sizeof *s);
}

/* Copy the current state of a sample into out. */
int nf__sample_take_state(const sample *s, nf_state *out) {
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

int nf__sample_create(const nf_case *c, const nf_strand *law, double notch, int threads,
                      const char *phase, sample *s) {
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
    int rc =
        nf_sample_build(&lp, c->coarse_mode == NF_COARSE_AUTO ? &cp : NULL, law, &s->net);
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
    nf__sample_free(s);
    return rc;
}

/* Equilibrium at grip height h from the guess in s->x_try (its free part);
 * on convergence it becomes the current state. *reason: Newton's. */
int nf__sample_solve_at(sample *s, double h, int want_tangent, int *reason) {
    nf_newton_report rep;
    nf_system_apply_grip(s->sys, h, s->x_try);
    NF_TRY(nf_newton_solve(s->nw, s->x_try, &s->np, &s->st, &rep));
    *reason = rep.reason;
    memcpy(s->detail, rep.detail, sizeof s->detail);
    if (rep.reason != NF_NEWTON_CONVERGED) {
        s->easy = 0;  /* the retry from the same history takes the line */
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
int nf__sample_predict(sample *s, double h) {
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

void nf__refine_free(refine_state *rs) {
    free(rs->xa), free(rs->xb);
    memset(rs, 0, sizeof *rs);
}
