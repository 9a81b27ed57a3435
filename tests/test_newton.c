/* test_newton.c - nf_newton_solve on small networks of linear strands with
 * known answers: a zero-force mechanism, a von Mises truss snapping
 * through, a buckled pair from an indefinite start and from its saddle, a
 * weak saddle the convexified Hessian converges onto, a saddle too weak to
 * lower the energy beyond round-off, a stiff/soft pair 1e12 apart, and an
 * unbounded iteration budget.
 *
 * The strands are linear (k = 1 unless weighted: F(L) = w k (L - L0)),
 * in compression too, so every equilibrium is a root of a scalar equation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/assembly.h"
#include "solve/linsolve.h"
#include "netfrac/network.h"
#include "netfrac/newton.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

#define TOL_RESIDUAL 1e-11 /* Newton's force tolerance (k = 1, lengths ~1) */
#define TOL_STEP     1e-10 /* Newton's step tolerance */
#define POS_TOL      1e-8  /* a position against its analytic value: residual/k */
#define ENERGY_TOL   1e-14 /* an energy that must be zero (strands at rest) */
#define NEUTRAL      1e-10 /* newton.c's neutral shift, relative to the diagonal */

/* A linear law of stiffness 1 and rest length L0 (rupture far away). */
static nf_strand *linear_law(double L0) {
    nf_strand_params p;
    nf_strand_params_init(&p);
    p.law = NF_LAW_LINEAR;
    p.L0 = L0;
    p.L_f = 10.0 * L0;
    p.f_f = 9.0 * L0; /* k = f_f / (L_f - L0) = 1 */
    nf_strand *s = NULL;
    assert_int_equal(nf_strand_create(&p, &s), NF_OK);
    return s;
}

/* A 2D network of n nodes at X (x, y pairs) with the given roles and m
 * strands between the pairs ends. */
static nf_network *small_network(int64_t n, const double *X, const uint8_t *role,
                                 int64_t m, const int64_t *ends, double L0) {
    nf_network *net = NULL;
    assert_int_equal(nf_network_create(2, n, m, &net), NF_OK);
    memcpy(net->X, X, sizeof(double) * 2 * (size_t)n);
    memcpy(net->role, role, (size_t)n);
    memcpy(net->ends, ends, sizeof(int64_t) * 2 * (size_t)m);
    net->L0 = L0;
    net->h0 = 1.0;
    net->w0 = 2.0;
    net->y_crack = 0.5;
    return net;
}

static nf_newton_params params(void) {
    nf_newton_params p = {.tol_step = TOL_STEP,
                          .tol_residual = TOL_RESIDUAL,
                          .max_iter = 200,
                          .max_escapes = 5,
                          .escape_size = 1e-3,
                          .max_expand = 0.1};
    return p;
}

typedef struct fixture {
    nf_strand *law;
    nf_network *net;
    nf_system *sys;
    nf_newton *nw;
    double *x;
    nf_solver_stats st;
    nf_newton_report rep;
} fixture;

/* System, solver and x = the reference positions with the grip at h. */
static void setup(fixture *f, nf_strand *law, nf_network *net, double h) {
    memset(f, 0, sizeof *f);
    f->law = law, f->net = net;
    assert_int_equal(nf_system_create(net, law, 1, &f->sys), NF_OK);
    assert_int_equal(nf_newton_create(f->sys, &f->nw), NF_OK);
    f->x = malloc(sizeof(double) * (size_t)f->sys->n_full);
    assert_non_null(f->x);
    memcpy(f->x, net->X, sizeof(double) * (size_t)f->sys->n_full);
    nf_system_apply_grip(f->sys, h, f->x);
}

static void solve(fixture *f, const nf_newton_params *p) {
    assert_int_equal(nf_newton_solve(f->nw, f->x, p, &f->st, &f->rep), NF_OK);
    for (int64_t c = 0; c < f->sys->n_full; c++)
        assert_true(isfinite(f->x[c]));
    assert_true(isfinite(f->rep.energy));
    assert_true(isfinite(f->rep.residual));
}

static void teardown(fixture *f) {
    nf_newton_destroy(&f->nw);
    nf_system_destroy(&f->sys);
    nf_network_destroy(&f->net);
    nf_strand_destroy(&f->law);
    free(f->x);
}

/* H at x factorises at newton.c's neutral shift: a proven stable minimum. */
static void assert_stable(fixture *f) {
    nf_system *sys = f->sys;
    double U;
    nf_system_eval(sys, f->x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT | NF_EVAL_HESSIAN, &U);
    double d = 0.0;
    for (int64_t c = 0; c < sys->n_free; c++)
        d += fabs(sys->Ax[sys->Ap[c + 1] - 1]);
    d = d > 0.0 ? d / (double)sys->n_free : 1.0;
    nf_linsolve *ls = NULL;
    int posdef = 0;
    assert_int_equal(nf_linsolve_create(sys->n_free, sys->Ap, sys->Ai, sys->Ax, &ls),
                     NF_OK);
    assert_int_equal(nf_linsolve_factor(ls, NEUTRAL * d, &posdef), NF_OK);
    assert_int_equal(posdef, 1);
    nf_linsolve_destroy(&ls);
}

/* ---- (1) a zero-force mechanism -------------------------------------------
 * C between clamped A = (-1, 0) and B = (1, 0), both strands at rest
 * length 1: along y the stiffness is zero (no tension), the energy quartic. */
static nf_network *mechanism(void) {
    const double X[] = {-1.0, 0.0, 1.0, 0.0, 0.0, 0.0};
    const uint8_t role[] = {NF_NODE_BOTTOM, NF_NODE_BOTTOM, 0};
    const int64_t ends[] = {0, 2, 2, 1};
    return small_network(3, X, role, 2, ends, 1.0);
}

static void test_mechanism_at_rest(void **state) {
    (void)state;
    fixture f;
    setup(&f, linear_law(1.0), mechanism(), 1.0);
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    assert_true(f.rep.residual == 0.0);
    assert_true(f.rep.energy == 0.0);
    assert_true(f.x[4] == 0.0 && f.x[5] == 0.0); /* not moved along the mechanism */
    assert_int_equal(f.rep.escapes, 0);
    teardown(&f);
}

/* Off the line by 0.05: the quartic energy goes down to its floor, where the
 * force k y^3 is below the tolerance: |y| <= (tol/k)^(1/3). */
static void test_mechanism_quartic(void **state) {
    (void)state;
    fixture f;
    setup(&f, linear_law(1.0), mechanism(), 1.0);
    f.x[5] = 0.05;
    double U0;
    nf_system_eval(f.sys, f.x, NF_EVAL_ENERGY, &U0);
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    assert_true(f.rep.residual <= TOL_RESIDUAL);
    assert_true(fabs(f.x[5]) <= 2.0 * cbrt(TOL_RESIDUAL));
    assert_true(fabs(f.x[4]) <= POS_TOL);
    assert_true(f.rep.energy < 1e-6 * U0);
    teardown(&f);
}

/* ---- (2) snap-through of a von Mises truss ---------------------------------
 * Apex C at (0, a) on bars from A = (-1, 0), B = (1, 0) (rest L0 =
 * sqrt(1 + a^2)); a soft spring (weight W_SPRING, rest L0) from C down to the
 * grip D. Pulling D down by PULL exceeds the truss's largest resistance
 * (at y = a / sqrt 3): the apex snaps to the inverted branch, y < -a, where
 *   dU/dy = 2 (L - L0) y / L + W (y - y_D - L0) = 0,  L = sqrt(1 + y^2). */
#define APEX     0.5
#define W_SPRING 0.01
#define PULL     8.0

static double truss_dU(double y, double yD, double L0) {
    double L = sqrt(1.0 + y * y);
    return 2.0 * (L - L0) * y / L + W_SPRING * (y - yD - L0);
}

static void test_snap_through(void **state) {
    (void)state;
    const double L0 = sqrt(1.0 + APEX * APEX);
    const double X[] = {-1.0, 0.0, 1.0, 0.0, 0.0, APEX, 0.0, APEX - L0};
    const uint8_t role[] = {NF_NODE_BOTTOM, NF_NODE_BOTTOM, 0, NF_NODE_TOP};
    const int64_t ends[] = {0, 2, 2, 1, 3, 2};
    nf_network *net = small_network(4, X, role, 3, ends, L0);
    net->weight[2] = W_SPRING;
    fixture f;
    setup(&f, linear_law(L0), net, net->h0 - PULL);
    const double yD = f.x[7];
    assert_true(fabs(yD - (APEX - L0 - PULL)) < 1e-15);
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    /* the root on the inverted branch, by bisection */
    double lo = -10.0, hi = -APEX;
    assert_true(truss_dU(lo, yD, L0) < 0.0 && truss_dU(hi, yD, L0) > 0.0);
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (truss_dU(mid, yD, L0) < 0.0)
            lo = mid;
        else
            hi = mid;
    }
    double y_star = 0.5 * (lo + hi);
    assert_true(y_star < -APEX);
    assert_true(fabs(f.x[5] - y_star) <= POS_TOL);
    assert_true(fabs(f.x[4]) <= POS_TOL);
    double Ls = sqrt(1.0 + y_star * y_star), e = y_star - yD - L0;
    double U_star = (Ls - L0) * (Ls - L0) + 0.5 * W_SPRING * e * e;
    assert_true(fabs(f.rep.energy - U_star) <= 1e-12 * U_star);
    assert_true(f.st.shifted > 0); /* it went through the indefinite region */
    assert_stable(&f);
    teardown(&f);
}

/* ---- (3), (4) a buckled pair ------------------------------------------------
 * C between clamped A = (-1, 0) and B = (1, 0) on strands of rest length
 * 1.2: on the line both are compressed (H indefinite along y; (0, 0) is a
 * saddle of the energy), the minima are at (0, +-sqrt(1.2^2 - 1)) with both
 * strands at rest. */
#define BUCKLE_L0 1.2

static nf_network *buckled(void) {
    const double X[] = {-1.0, 0.0, 1.0, 0.0, 0.0, 0.0};
    const uint8_t role[] = {NF_NODE_BOTTOM, NF_NODE_BOTTOM, 0};
    const int64_t ends[] = {0, 2, 2, 1};
    return small_network(3, X, role, 2, ends, BUCKLE_L0);
}

static void test_indefinite_start(void **state) {
    (void)state;
    fixture f;
    setup(&f, linear_law(BUCKLE_L0), buckled(), 1.0);
    f.x[4] = 0.05, f.x[5] = 0.02; /* compressed, negative curvature along y */
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    const double y_min = sqrt(BUCKLE_L0 * BUCKLE_L0 - 1.0);
    assert_true(fabs(f.x[4]) <= POS_TOL);
    assert_true(fabs(f.x[5] - y_min) <= POS_TOL); /* the side it started on */
    assert_true(f.rep.energy <= ENERGY_TOL);
    assert_true(f.st.shifted > 0);
    assert_stable(&f);
    teardown(&f);
}

static void test_saddle_escape(void **state) {
    (void)state;
    fixture f;
    setup(&f, linear_law(BUCKLE_L0), buckled(), 1.0);
    double U0;
    nf_system_eval(f.sys, f.x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U0);
    assert_true(f.sys->g[4] == 0.0 && f.sys->g[5] == 0.0); /* exactly stationary */
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    assert_int_equal(f.rep.escapes, 1); /* along the mode of negative curvature */
    assert_true(f.st.saddle_escapes == f.rep.escapes);
    assert_int_equal(f.st.marginal, 0);
    const double y_min = sqrt(BUCKLE_L0 * BUCKLE_L0 - 1.0);
    assert_true(fabs(f.x[4]) <= POS_TOL);
    assert_true(fabs(fabs(f.x[5]) - y_min) <= POS_TOL);
    assert_true(f.rep.energy <= ENERGY_TOL && U0 > 0.01);
    assert_stable(&f);
    teardown(&f);
}

/* With no escapes allowed the saddle is reported, not accepted. */
static void test_saddle_no_escape(void **state) {
    (void)state;
    fixture f;
    setup(&f, linear_law(BUCKLE_L0), buckled(), 1.0);
    nf_newton_params p = params();
    p.max_escapes = 0;
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_UNSTABLE);
    assert_true(f.x[4] == 0.0 && f.x[5] == 0.0);
    teardown(&f);
}

/* ---- (4b) a weak saddle beside a loaded strand -------------------------------
 * The buckled pair with rest length 1 + eps, beside a strand between two
 * clamped nodes that holds energy 1: on the line y = 0 the curvature along y
 * is -2 eps (a saddle), and buckling lowers the energy by eps^2. With eps =
 * 2e-7 that is 4e-14 of the total, below the energy's round-off (1e-13
 * relative): the state is marginally stable and is kept where it is; with
 * eps = 1e-3 (a fall of 1e-6) Newton leaves the saddle along its mode and
 * ends at the buckled minimum y = sqrt((1 + eps)^2 - 1). */
static nf_network *weak_saddle(double L0) {
    const double X[] = {-1.0, 0.0, 1.0, 0.0, 0.0, 0.0, -2.0, -5.0, 2.0, -5.0};
    const uint8_t role[] = {NF_NODE_BOTTOM, NF_NODE_BOTTOM, 0, NF_NODE_BOTTOM,
                            NF_NODE_BOTTOM};
    const int64_t ends[] = {0, 2, 2, 1, 3, 4};
    nf_network *net = small_network(5, X, role, 3, ends, L0);
    net->weight[2] = 2.0 / ((4.0 - L0) * (4.0 - L0)); /* energy 1 at length 4 */
    return net;
}

static void run_weak_saddle(double eps, int marginal) {
    const double L0 = 1.0 + eps;
    fixture f;
    setup(&f, linear_law(L0), weak_saddle(L0), 1.0);
    double U0;
    nf_system_eval(f.sys, f.x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &U0);
    assert_true(fabs(U0 - 1.0 - eps * eps) <= 1e-15);
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    assert_true(fabs(f.x[4]) <= POS_TOL);
    if (marginal) {
        assert_int_equal(f.st.marginal, 1);
        assert_int_equal(f.rep.escapes, 0);
        assert_true(f.x[5] == 0.0);
        assert_true(f.rep.energy == U0);
    } else {
        assert_int_equal(f.st.marginal, 0);
        assert_int_equal(f.rep.escapes, 1); /* one step along the mode */
        assert_true(fabs(fabs(f.x[5]) - sqrt(L0 * L0 - 1.0)) <= POS_TOL);
        assert_true(fabs(f.rep.energy - 1.0) <= 1e-15);
        assert_stable(&f);
    }
    teardown(&f);
}

static void test_weak_saddle_marginal(void **state) {
    (void)state;
    run_weak_saddle(2e-7, 1);
}

static void test_weak_saddle_left(void **state) {
    (void)state;
    run_weak_saddle(1e-3, 0);
}

/* ---- converged at the energy's round-off -----------------------------------
 * The zero-force mechanism of (1), C off the line by y0 = 5e-4, beside a
 * strand between clamped nodes that holds energy 1 (weak_saddle's third
 * strand at L0 = 1). The residual k y0^3 = 1.25e-10 is above the tolerance
 * (1e-11), the step lies in the floppy mode (Rayleigh quotient 3 y0^2 of the
 * diagonal), and its Newton decrement y0^4 / 3 = 2.1e-14 is below the
 * energy's round-off (1e-13 of 1): Newton stops there, at once, without the
 * step; the state's energy is the minimum's to y0^4 / 4 = 1.6e-14. Without
 * the loaded strand the energy is the quartic alone, the same decrement is
 * measurable, and Newton goes on until the residual is below tolerance. */
static void run_roundoff_stop(int loaded) {
    fixture f;
    nf_network *net = weak_saddle(1.0);
    if (!loaded) net->weight[2] = 0.0;
    setup(&f, linear_law(1.0), net, 1.0);
    const double y0 = 5e-4;
    f.x[5] = y0;
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    if (loaded) {
        assert_int_equal(f.st.attained, 1);
        assert_int_equal(f.rep.iterations, 1);
        assert_true(f.x[5] == y0); /* the step is not taken */
        assert_true(f.rep.residual > TOL_RESIDUAL);
        assert_true(f.rep.energy - 1.0 <= 1e-13);
    } else {
        assert_int_equal(f.st.attained, 0);
        assert_true(f.rep.iterations > 1);
        assert_true(f.rep.residual <= TOL_RESIDUAL);
        assert_true(fabs(f.x[5]) < y0);
    }
    teardown(&f);
}

static void test_roundoff_stop(void **state) {
    (void)state;
    run_roundoff_stop(1);
}

static void test_roundoff_stop_measurable(void **state) {
    (void)state;
    run_roundoff_stop(0);
}

/* The convexified Hessian (NF_EVAL_CONVEX) of the buckled pair on the line:
 * both strands compressed, f = L - 1.2 = -0.2: the exact H_yy of C is
 * 2 f / L = -0.4, the convexified one leaves the compressive geometric
 * stiffness out (0); H_xx = 2 k = 2 in both. */
static void test_convex_hessian(void **state) {
    (void)state;
    fixture f;
    setup(&f, linear_law(BUCKLE_L0), buckled(), 1.0);
    nf_system *sys = f.sys;
    assert_int_equal(sys->n_free, 2);
    double U;
    for (int convex = 0; convex <= 1; convex++) {
        nf_system_eval(sys, f.x,
                       NF_EVAL_ENERGY | NF_EVAL_GRADIENT | NF_EVAL_HESSIAN |
                           (convex ? NF_EVAL_CONVEX : 0),
                       &U);
        double hxx = sys->Ax[sys->Ap[1] - 1], hyy = sys->Ax[sys->Ap[2] - 1];
        assert_true(fabs(hxx - 2.0) <= 1e-15);
        assert_true(fabs(hyy - (convex ? 0.0 : 2.0 * (1.0 - BUCKLE_L0))) <= 1e-15);
        assert_true(fabs(U - (BUCKLE_L0 - 1.0) * (BUCKLE_L0 - 1.0)) <= 1e-15);
    }
    teardown(&f);
}

/* A weak saddle that the convexified Hessian cannot see: the buckled pair
 * with C also held from below by D = (0, -1.2), a strand at rest of
 * weight W_HOLD. On the line H_yy = W_HOLD - 0.4 = -0.01 (exact) but
 * W_HOLD (convexified), so the convex model converges onto the saddle and
 * leaves it only by a factor 1 + 0.01 / W_HOLD a step. A and B are also
 * joined by a strand of weight W_LOADED stretched from 1.2 to 2, which
 * moves nothing but holds most of the energy, as the loaded part of a
 * large sample does: the energy the saddle's neighbourhood releases per
 * step is then below 1e3 round-offs. Started off centre, far from
 * convergence (so the convexified Hessian is used), the solve must find
 * the convex model stalled and leave the saddle along its mode to the
 * minimum (0, sqrt(L^2 - 1)), L = 2.4 / (2 + W_HOLD): there the compressed
 * pair's push 2 (L - 1.2) y / L balances D's pull W_HOLD y. Without the
 * stall test the convex model creeps off the saddle: 63 iterations. */
#define W_HOLD   0.39
#define W_LOADED 1e4

static void test_convex_stall(void **state) {
    (void)state;
    const double X[] = {-1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -BUCKLE_L0};
    const uint8_t role[] = {NF_NODE_BOTTOM, NF_NODE_BOTTOM, 0, NF_NODE_BOTTOM};
    const int64_t ends[] = {0, 2, 2, 1, 2, 3, 0, 1};
    nf_network *net = small_network(4, X, role, 4, ends, BUCKLE_L0);
    net->weight[2] = W_HOLD;
    net->weight[3] = W_LOADED;
    fixture f;
    setup(&f, linear_law(BUCKLE_L0), net, 1.0);
    f.x[4] = 0.3, f.x[5] = 1e-6;
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    const double L = 2.0 * BUCKLE_L0 / (2.0 + W_HOLD);
    const double y_min = sqrt(L * L - 1.0);
    assert_true(fabs(f.x[4]) <= POS_TOL);
    assert_true(fabs(f.x[5] - y_min) <= POS_TOL);
    const double U = (L - BUCKLE_L0) * (L - BUCKLE_L0) + 0.5 * W_HOLD * y_min * y_min +
                     0.5 * W_LOADED * (2.0 - BUCKLE_L0) * (2.0 - BUCKLE_L0);
    assert_true(fabs(f.rep.energy - U) <= 1e-12 * U);
    /* the stall is found and the saddle, |lambda| = 0.01 of the diagonal, left
       along its mode: 22 iterations (63 without the stall test) */
    assert_int_equal(f.st.saddle_escapes, 1);
    assert_true(f.rep.iterations <= 30);
    assert_stable(&f);
    teardown(&f);
}

/* ---- (5) stiff and soft in series, 1e12 apart -------------------------------
 * A (clamped) - C - D (grip) vertically, rest 1: A-C of weight STIFF, C-D of
 * weight 1. Moving the grip up by PULL_SOFT: C rises by PULL_SOFT/(1 +
 * STIFF), the force is PULL_SOFT STIFF/(1 + STIFF). */
#define STIFF     1e12
#define PULL_SOFT 0.5

static void run_stiff_soft(int64_t max_iter) {
    const double X[] = {0.0, 0.0, 0.0, 1.0, 0.0, 2.0};
    const uint8_t role[] = {NF_NODE_BOTTOM, 0, NF_NODE_TOP};
    const int64_t ends[] = {0, 1, 1, 2};
    nf_network *net = small_network(3, X, role, 2, ends, 1.0);
    net->h0 = 2.0;
    net->weight[0] = STIFF;
    fixture f;
    setup(&f, linear_law(1.0), net, net->h0 + PULL_SOFT);
    nf_newton_params p = params();
    p.max_iter = max_iter;
    /* the stiff strand's force is quantised by STIFF x ulp(L) ~ 2e-4: that
       is the attainable residual, and C's position is then exact to
       tol/STIFF, about an ulp */
    p.tol_residual = 4.0 * STIFF * DBL_EPSILON;
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    assert_true(f.rep.iterations < 50);
    const double e_stiff = PULL_SOFT / (1.0 + STIFF);
    assert_true(fabs(f.x[3] - (1.0 + e_stiff)) <=
                2.0 * DBL_EPSILON + p.tol_residual / STIFF);
    assert_true(fabs(f.x[2]) <= POS_TOL);
    const double F = PULL_SOFT * STIFF / (1.0 + STIFF);
    assert_true(fabs(nf_system_grip_force(f.sys) - F) <= 1e-9 * F);
    const double U =
        0.5 * F * F / STIFF + 0.5 * (PULL_SOFT - e_stiff) * (PULL_SOFT - e_stiff);
    assert_true(fabs(f.rep.energy - U) <= 1e-12 * U);
    assert_stable(&f);
    teardown(&f);
}

/* ---- (6) the path's tangent dx/dh ------------------------------------------
 * In series, A (clamped) - C - D (grip), weights 3 and 1: C follows the grip
 * at a quarter of its speed. Then a tent, C held by A and B below and pulled
 * by the grip D above (the geometric stiffness of three tensed strands): the
 * tangent against the difference of two equilibria. */
static void test_tangent_series(void **state) {
    (void)state;
    const double X[] = {0.0, 0.0, 0.0, 1.0, 0.0, 2.0};
    const uint8_t role[] = {NF_NODE_BOTTOM, 0, NF_NODE_TOP};
    const int64_t ends[] = {0, 1, 1, 2};
    nf_network *net = small_network(3, X, role, 2, ends, 1.0);
    net->h0 = 2.0;
    net->weight[0] = 3.0;
    fixture f;
    setup(&f, linear_law(1.0), net, net->h0 + 0.2);
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    double t[2];
    int ok = 0;
    assert_int_equal(nf_newton_tangent(f.nw, f.x, net->h0 + 0.2, t, &ok), NF_OK);
    assert_int_equal(ok, 1);
    assert_true(fabs(t[1] - 0.25) <= 1e-6); /* free coordinates: x_C, y_C */
    assert_true(fabs(t[0]) <= 1e-12);
    teardown(&f);
}

static void test_tangent_tent(void **state) {
    (void)state;
    const double X[] = {0.0, 0.0, 2.0, 0.0, 1.0, 0.5, 1.0, 1.5};
    const uint8_t role[] = {NF_NODE_BOTTOM, NF_NODE_BOTTOM, 0, NF_NODE_TOP};
    const int64_t ends[] = {0, 2, 1, 2, 2, 3};
    nf_network *net = small_network(4, X, role, 3, ends, 1.0);
    net->h0 = 1.5;
    fixture f;
    const double h = net->h0 + 0.3, dh = 1e-5;
    setup(&f, linear_law(1.0), net, h);
    nf_newton_params p = params();
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    const int64_t n = f.sys->n_free;
    double t[2], x1[2];
    int ok = 0;
    assert_int_equal(nf_newton_tangent(f.nw, f.x, h, t, &ok), NF_OK);
    assert_int_equal(ok, 1);
    for (int64_t k = 0; k < n; k++)
        x1[k] = f.x[f.sys->free_coord[k]];
    nf_system_apply_grip(f.sys, h + dh, f.x);
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    double tmax = 0.0;
    for (int64_t k = 0; k < n; k++)
        tmax = fmax(tmax, fabs(t[k]));
    assert_true(tmax > 0.1); /* C rises with the grip */
    for (int64_t k = 0; k < n; k++) {
        double fd = (f.x[f.sys->free_coord[k]] - x1[k]) / dh;
        assert_true(fabs(fd - t[k]) <= 1e-4 * tmax);
    }
    teardown(&f);
}

static void test_stiff_soft(void **state) {
    (void)state;
    run_stiff_soft(200);
}

/* max_iter = INT64_MAX: the budget (max_iter + 9 x max_iter of escaping
 * iterations) does not overflow into a negative limit. */
static void test_unbounded_budget(void **state) {
    (void)state;
    run_stiff_soft(INT64_MAX);
    fixture f;
    setup(&f, linear_law(BUCKLE_L0), buckled(), 1.0);
    f.x[4] = 0.05, f.x[5] = 0.02;
    nf_newton_params p = params();
    p.max_iter = INT64_MAX;
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_CONVERGED);
    assert_true(fabs(f.x[5] - sqrt(BUCKLE_L0 * BUCKLE_L0 - 1.0)) <= POS_TOL);
    teardown(&f);
}

/* A budget of one iteration is one iteration. */
static void test_budget_exhausted(void **state) {
    (void)state;
    fixture f;
    setup(&f, linear_law(BUCKLE_L0), buckled(), 1.0);
    f.x[4] = 0.05, f.x[5] = 0.3;
    nf_newton_params p = params();
    p.max_iter = 1;
    solve(&f, &p);
    assert_int_equal(f.rep.reason, NF_NEWTON_MAX_ITER);
    assert_true(f.rep.iterations >= 1 && f.rep.iterations <= 10); /* 1 + 9 x 1 */
    teardown(&f);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mechanism_at_rest),
        cmocka_unit_test(test_mechanism_quartic),
        cmocka_unit_test(test_snap_through),
        cmocka_unit_test(test_indefinite_start),
        cmocka_unit_test(test_saddle_escape),
        cmocka_unit_test(test_saddle_no_escape),
        cmocka_unit_test(test_weak_saddle_marginal),
        cmocka_unit_test(test_weak_saddle_left),
        cmocka_unit_test(test_roundoff_stop),
        cmocka_unit_test(test_roundoff_stop_measurable),
        cmocka_unit_test(test_convex_hessian),
        cmocka_unit_test(test_convex_stall),
        cmocka_unit_test(test_tangent_series),
        cmocka_unit_test(test_tangent_tent),
        cmocka_unit_test(test_stiff_soft),
        cmocka_unit_test(test_unbounded_budget),
        cmocka_unit_test(test_budget_exhausted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
