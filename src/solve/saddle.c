/* saddle.c - the ways off a stationary point that is not a minimum
 * (newton_state.h; methods.md §4, the curvature escape): along its mode of
 * most negative curvature, found by bisecting the shift and by inverse
 * iteration, or (an iterative backend, which cannot tell definiteness) by a
 * small perturbation; and the counted factorisation both use. */
#include "solve/newton_state.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "netfrac/clock.h"
#include "netfrac/status.h"

/* Factor H + sigma I with the backend, counted and timed in st. */
int nf__newton_factor(nf_newton *nw, double sigma, nf_solver_stats *st, int *posdef) {
    double t0 = nf_clock();
    int rc = nw->be.ops->factor(nw->be.ctx, sigma, posdef);
    st->factorizations++;
    st->t_factor += nf_clock() - t0;
    return rc;
}

/* The mode of most negative curvature of the Hessian held by the backend (at
 * x, whose energy is U, mean diagonal dscale), where the shift sigma_failed
 * (or the neutral one) does not factorise and sigma_ok (both relative to
 * dscale) does: the shift is
 * bisected (log scale) down towards the lowest eigenvalue's magnitude, then
 * inverse iteration on H + sigma I, whose largest eigenvalue 1/(sigma +
 * lambda_min) belongs to that mode, gives v in nw->v and *lambda (relative
 * to dscale; >= 0 if the iteration did not find negative curvature). The
 * energy is then followed along +v and -v from the displacement where the
 * quadratic model falls by MODE_FIRST_FALL round-offs, halved while the
 * energy rises, then doubled while it does not, up to the trust region (its
 * longest step is STRAND_STEP_MAX). *moved = 1 and x moved if that
 * lowers U by more than round-off; otherwise U is the lowest energy within
 * reach along the mode (the state is marginally stable: the negative
 * curvature is too weak to lower the energy measurably before the quartic
 * terms stop it). */
int nf__newton_curvature_escape(nf_newton *nw, double *x, double U, double dscale,
                                double sigma_failed, double sigma_ok, nf_solver_stats *st,
                                double *lambda, int *moved) {
    const nf_backend_ops *ops = nw->be.ops;
    void *be = nw->be.ctx;
    nf_system *sys = nw->sys;
    const int64_t n = sys->n_free;
    double *v = nw->v, *w = nw->w;
    *moved = 0;
    *lambda = 0.0;
    double lo = log10(fmax(NEUTRAL_SHIFT, sigma_failed)), hi = log10(sigma_ok);
    for (int b = 0; b < MODE_BISECTIONS && hi - lo > 0.25; b++) {
        double mid = 0.5 * (lo + hi);
        int posdef = 0;
        int rc = nf__newton_factor(nw, pow(10.0, mid) * dscale, st, &posdef);
        if (rc < 0) return rc;
        if (posdef)
            hi = mid;
        else
            lo = mid;
    }
    const double sigma = pow(10.0, hi) * dscale;
    int posdef = 0;
    int rc = nf__newton_factor(nw, sigma, st, &posdef);
    if (rc < 0) return rc;
    if (!posdef) return NF_OK;
    double t0;
    /* a deterministic start with a component along every mode */
    uint64_t r = 0x2545F4914F6CDD1Dull;
    for (int64_t k = 0; k < n; k++) {
        r = r * 6364136223846793005ull + 1442695040888963407ull;
        v[k] = (double)(r >> 11) * (1.0 / 9007199254740992.0) - 0.5;
    }
    double mu = 0.0; /* 1 / (sigma + lambda_min), estimated */
    for (int it = 0; it < MODE_ITERATIONS; it++) {
        double vv = 0.0;
        for (int64_t k = 0; k < n; k++)
            vv += v[k] * v[k];
        if (!(vv > 0.0)) return NF_OK;
        double inv = 1.0 / sqrt(vv);
        for (int64_t k = 0; k < n; k++)
            v[k] *= inv;
        int failed = 0;
        t0 = nf_clock();
        rc = ops->solve(be, v, w, &failed);
        st->t_solve += nf_clock() - t0;
        if (rc < 0) return rc;
        if (failed) return NF_OK;
        double vw = 0.0;
        for (int64_t k = 0; k < n; k++)
            vw += v[k] * w[k];
        double mu_prev = mu;
        mu = vw;
        memcpy(v, w, (size_t)n * sizeof *v);
        if (it > 2 && fabs(mu - mu_prev) <= 1e-3 * fabs(mu)) break;
    }
    double vv = 0.0;
    for (int64_t k = 0; k < n; k++)
        vv += v[k] * v[k];
    if (!(vv > 0.0) || !(mu > 0.0)) return NF_OK;
    for (int64_t k = 0; k < n; k++)
        v[k] /= sqrt(vv);
    *lambda = (1.0 / mu - sigma) / dscale;
    if (!(*lambda < 0.0)) return NF_OK;
    /* v scaled so that t = STRAND_STEP_MAX is the trust region's longest
       step; the first trial t is where the quadratic model's fall
       |lambda| d t^2 / 2 is MODE_FIRST_FALL times the energy's round-off */
    double ss = ops->strand_step_max(be, v);
    if (!(ss > 0.0 && isfinite(ss))) {
        *lambda = 0.0; /* no mode to follow: not a marginal state (perturbed instead) */
        return NF_OK;
    }
    for (int64_t k = 0; k < n; k++)
        v[k] /= ss;
    const double noise = ENERGY_ROUNDOFF * fabs(U) + 1e-300;
    double t_first = sqrt(2.0 * MODE_FIRST_FALL * noise / (-*lambda * dscale)) * ss;
    t_first = fmin(fmax(t_first, 1e-12 * STRAND_STEP_MAX), STRAND_STEP_MAX);
    double best = U, t_best = 0.0;
    t0 = nf_clock();
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        /* from t_first: halve while the energy rises beyond round-off (the
           quartic terms, or the rest of an inexact mode, already win), then
           double while it does not */
        double t = t_first, Ut = ops->energy_along(be, x, v, sgn * t);
        for (int h = 0; h < 40 && !(Ut <= U + noise); h++) {
            t *= 0.5;
            Ut = ops->energy_along(be, x, v, sgn * t);
        }
        if (!(Ut <= U + noise)) continue;
        if (Ut < best) best = Ut, t_best = sgn * t;
        for (double Uprev = Ut; 2.0 * t <= STRAND_STEP_MAX * (1 + 1e-12);) {
            t *= 2.0;
            Ut = ops->energy_along(be, x, v, sgn * t);
            if (!(Ut <= Uprev + noise)) break;
            Uprev = fmin(Uprev, Ut);
            if (Ut < best) best = Ut, t_best = sgn * t;
        }
    }
    st->t_linesearch += nf_clock() - t0;
    if (U - best > ENERGY_ROUNDOFF * fabs(U)) {
        for (int64_t k = 0; k < n; k++)
            x[sys->free_coord[k]] += t_best * v[k];
        *moved = 1;
    }
    return NF_OK;
}

/* Deterministic pseudo-random perturbation of the free coordinates. */
void nf__newton_perturb(const nf_system *sys, double *x, double size, int64_t seed) {
    uint64_t r = 0x9E3779B97F4A7C15ull ^ (uint64_t)seed;
    for (int64_t k = 0; k < sys->n_free; k++) {
        r = r * 6364136223846793005ull + 1442695040888963407ull;
        double u = (double)(r >> 11) * (1.0 / 9007199254740992.0); /* [0,1) */
        x[sys->free_coord[k]] += size * (2.0 * u - 1.0);
    }
}
