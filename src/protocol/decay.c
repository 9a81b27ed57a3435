/* decay.c - the post-rupture force-decay protocol (decay.h; methods.md §6).
 *
 * Method. A copy of the notched sample at h_c has its bridging strand, and
 * every strand equivalent to it (decay.h), marked broken and an artificial
 * spring u = k/2 (D - rest)^2 put on each, between the strand's ends (with
 * its periodic offset), with k = decay.stiffness * dF/dL of the bridging
 * strand at h_c and rest_q = L_q - f_q/k: at the critical positions each
 * spring pulls exactly as its strand did, so the first state is the critical
 * one. The grip stays at h_c. Each step lengthens every rest by the same dr
 * and re-equilibrates by Newton from a linear extrapolation of the last two
 * states. dr adapts to the force change: a step is retried smaller when
 * max_q |dF_q| > REJECT * df_max * scale, and the next step is scaled by
 * SAFETY * df_max * scale / max_q |dF_q| (limited to [SHRINK_MIN, GROW_MAX]
 * and to decay.step_max * L_f), scale = max(|F|, FORCE_FLOOR * f_f), F the
 * mean tension: relative control where the force is large, absolute below
 * FORCE_FLOOR * f_f, so the approach to F = 0 takes finitely many steps.
 * Newton failures halve dr; below decay.step_min * L_f the protocol stops
 * (an outcome). It ends when max_q F_q < decay.force_tol * f_f or the mean
 * D >= decay.max_distance * L_f.
 *
 * Energies. U_nonlocal = sum_q trapezoid of F_q dD_q / n (the springs' work
 * per strand); the strand energy of the network U_net = U_all - sum_q
 * F_q^2/(2k) drops by n times that (dU_net/dD_q = -F_q at equilibrium),
 * which is checked. Finally the springs are removed and the network relaxed
 * from the last state (U_cut): (U_intact - sum_q u(L_q) - U_cut) / n is the
 * nonlocal release per strand of a full relaxation, the area plus the tail
 * below force_tol.
 */
#include "netfrac/decay.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/assembly.h"
#include "netfrac/lattice.h"
#include "netfrac/status.h"

#define FIRST_STEP   1e-4   /* first rest-length step / L_f; adapts from there */
#define FORCE_FLOOR  0.05   /* below this F/f_f the force change is absolute */
#define REJECT       1.5    /* retry a step whose |dF| exceeds this x the target */
#define SAFETY       0.8    /* aim the next step at this fraction of the target */
#define GROW_MAX     2.0    /* largest growth of the step from one step to the next */
#define SHRINK_MIN   0.1    /* largest shrink of a retried step */
#define MAX_STEPS    200000 /* a runaway guard, never reached by a sane case */
#define POSITION_TOL 1e-6   /* / L0: reference positions of images agree to round-off */

/* The name of each end of a decay (nf_decay_end_name); any other: "none". */
static const struct {
    int end;
    const char *name;
} end_names[] = {{NF_DECAY_FORCE_TOL, "force tolerance"},
                 {NF_DECAY_MAX_DISTANCE, "max distance"},
                 {NF_DECAY_DIVERGED, "diverged"},
                 {NF_DECAY_NO_STABLE_MINIMUM, "no stable minimum"}};

const char *nf_decay_end_name(int end) {
    for (size_t i = 0; i < sizeof end_names / sizeof end_names[0]; i++)
        if (end_names[i].end == end) return end_names[i].name;
    return "none";
}

void nf_decay_curve_free(nf_decay_curve *c) {
    if (!c) return;
    free(c->D), free(c->F), free(c->U_net), free(c->U_all), free(c->rest);
    free(c->stretch_max), free(c->work), free(c->spread);
    memset(c, 0, sizeof *c);
}

static int curve_push(nf_decay_curve *c, double D, double F, double U_net, double U_all,
                      double rest, double stretch_max, double work, double spread) {
    if (c->n == c->cap) {
        int64_t cap = c->cap ? 2 * c->cap : 256;
        double *a[8] = {c->D,    c->F,           c->U_net, c->U_all,
                        c->rest, c->stretch_max, c->work,  c->spread};
        for (int k = 0; k < 8; k++) {
            double *p = realloc(a[k], (size_t)cap * sizeof *p);
            if (!p) return nf_error(NF_ENOMEM, "out of memory growing the decay curve");
            a[k] = p;
        }
        c->D = a[0], c->F = a[1], c->U_net = a[2], c->U_all = a[3], c->rest = a[4];
        c->stretch_max = a[5], c->work = a[6], c->spread = a[7];
        c->cap = cap;
    }
    c->D[c->n] = D, c->F[c->n] = F, c->U_net[c->n] = U_net, c->U_all[c->n] = U_all;
    c->rest[c->n] = rest, c->stretch_max[c->n] = stretch_max;
    c->work[c->n] = work, c->spread[c->n] = spread;
    c->n++;
    return NF_OK;
}

/* Check the [decay] controls (also when set directly in C). */
static int check_params(const nf_decay_params *p) {
    const struct {
        const char *key;
        double v, lo, hi;
        int hi_incl;
    } k[] = {{"stiffness", p->stiffness, 0, INFINITY, 0},
             {"force_tol", p->force_tol, 0, 1, 0},
             {"max_distance", p->max_distance, 1, INFINITY, 0},
             {"df_max", p->df_max, 0, 0.5, 1},
             {"step_max", p->step_max, 0, INFINITY, 0},
             {"step_min", p->step_min, 0, INFINITY, 0}};
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        double v = k[i].v;
        if (isfinite(v) && v > k[i].lo && (k[i].hi_incl ? v <= k[i].hi : v < k[i].hi))
            continue;
        char hi[64] = "";
        if (isfinite(k[i].hi))
            snprintf(hi, sizeof hi, " and %s %g", k[i].hi_incl ? "<=" : "<", k[i].hi);
        return nf_error(NF_EINVAL, "decay.%s = %g: out of range (expected > %g%s)",
                        k[i].key, v, k[i].lo, hi);
    }
    if (!(p->step_min <= p->step_max))
        return nf_error(NF_EINVAL,
                        "decay.step_min = %g: must not exceed decay.step_max = %g",
                        p->step_min, p->step_max);
    return NF_OK;
}

/* Force, stiffness and energy of strand s of net at length L: F = w f(L/m),
 * dF/dL = (w/m) f'(L/m), U = w m u(L/m) (methods.md §5). */
static void strand_law_at(const nf_network *net, const nf_strand *law, int64_t s,
                          double L, double *F, double *K, double *U) {
    const double m = net->span[s], wt = net->weight[s];
    double f1, k1, u1;
    nf_strand_eval(law, L / m, &f1, &k1, &u1);
    if (F) *F = wt * f1;
    if (K) *K = (wt / m) * k1;
    if (U) *U = wt * m * u1;
}

/* The protocol's working state. */
typedef struct work {
    nf_network *net; /* owned copy, the equivalent strands broken */
    nf_system *sys;
    nf_newton *nw;
    double *x, *x_prev, *x_try; /* size n_full each */
    int64_t n_eq;               /* the equivalent strands, critical first */
    int64_t *eq;                /* size n_eq */
    double *k, *rest;           /* their springs, size n_eq each */
    double *F, *D;              /* tension and length at the last accepted state */
} work;

static void work_free(work *w) {
    nf_newton_destroy(&w->nw);
    nf_system_destroy(&w->sys);
    nf_network_destroy(&w->net);
    free(w->x), free(w->x_prev), free(w->x_try);
    free(w->eq), free(w->k), free(w->rest), free(w->F), free(w->D);
    memset(w, 0, sizeof *w);
}

/* Reference x, y of the midpoint of strand s and of its end-to-end vector,
 * the latter with its sign fixed (first nonzero component positive). */
static void strand_xy(const nf_network *net, int64_t s, double mid[2], double v[2]) {
    const int d = net->dim;
    const double *Xa = net->X + d * net->ends[2 * s],
                 *Xb = net->X + d * net->ends[2 * s + 1];
    for (int p = 0; p < 2; p++) {
        v[p] = Xb[p] - Xa[p] + (net->offset ? net->offset[d * s + p] : 0.0);
        mid[p] = Xa[p] + 0.5 * v[p];
    }
    const double L0 = net->L0;
    if (v[0] < -POSITION_TOL * L0 || (fabs(v[0]) <= POSITION_TOL * L0 && v[1] < 0))
        v[0] = -v[0], v[1] = -v[1];
}

/* The strands equivalent to the critical strand b at the state last
 * evaluated (L_strand): b first, then every other intact fine strand that
 * is an image of b under the z-symmetries of the slab (translation along z,
 * mirror z -> -z: the same reference x, y of the midpoint and of the
 * end-to-end vector, to POSITION_TOL L0), so it crosses the crack plane if
 * b does, with |L - L_b| <= NF_DECAY_EQUIVALENT_TOL * L_f. In 2D only b
 * itself has its x, y. Allocates w->eq and the per-spring arrays. */
static int find_equivalents(work *w, int64_t b, double L_f) {
    const nf_network *net = w->net;
    const double *L = w->sys->L_strand, tol = POSITION_TOL * net->L0;
    double mb[2], vb[2];
    strand_xy(net, b, mb, vb);
    int64_t n = 1;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            const size_t sz = (size_t)n;
            w->eq = malloc(sz * sizeof *w->eq);
            w->k = malloc(sz * sizeof *w->k), w->rest = malloc(sz * sizeof *w->rest);
            w->F = malloc(sz * sizeof *w->F), w->D = malloc(sz * sizeof *w->D);
            if (!w->eq || !w->k || !w->rest || !w->F || !w->D)
                return nf_error(NF_ENOMEM, "out of memory for %lld decay springs",
                                (long long)n);
            w->eq[0] = b;
        }
        n = 1;
        for (int64_t s = 0; s < net->n_strands; s++) {
            if (s == b || net->broken[s] || net->level[s] != 0 ||
                net->crossing[s] != net->crossing[b] ||
                !(fabs(L[s] - L[b]) <= NF_DECAY_EQUIVALENT_TOL * L_f))
                continue;
            double ms[2], vs[2];
            strand_xy(net, s, ms, vs);
            if (!(fabs(ms[0] - mb[0]) <= tol && fabs(ms[1] - mb[1]) <= tol &&
                  fabs(vs[0] - vb[0]) <= tol && fabs(vs[1] - vb[1]) <= tol))
                continue;
            if (pass == 1) w->eq[n] = s;
            n++;
        }
    }
    w->n_eq = n;
    return NF_OK;
}

/* The springs' state after an evaluation: mean tension and length, the
 * largest tension and the largest |D_q - D|. */
static void spring_state(const nf_system *sys, double *F, double *D, double *F_max,
                         double *spread) {
    const int64_t n = sys->n_springs;
    double sf = 0.0, sd = 0.0, fm = -INFINITY, sp = 0.0;
    for (int64_t q = 0; q < n; q++) {
        sf += sys->springs[q].f, sd += sys->springs[q].L;
        fm = fmax(fm, sys->springs[q].f);
    }
    sf /= (double)n, sd /= (double)n;
    for (int64_t q = 0; q < n; q++)
        sp = fmax(sp, fabs(sys->springs[q].L - sd));
    *F = sf, *D = sd, *F_max = fm, *spread = sp;
}

/* The springs' total energy sum_q F_q^2 / (2 k_q). */
static double spring_energy(const nf_system *sys) {
    double e = 0.0;
    for (int64_t q = 0; q < sys->n_springs; q++)
        e += 0.5 * sys->springs[q].f * sys->springs[q].f / sys->springs[q].k;
    return e;
}

/* The walk along the decay: the springs' state at the last accepted step and
 * the step of their rest lengths. */
typedef struct walk {
    double F, D, F_max;    /* the springs' mean force, mean distance, largest force */
    double rest;           /* the bridging strand's spring rest length */
    double dr, dr_prev;    /* the next step of the rest lengths, the last accepted */
    double dr_min, dr_max; /* the step's bounds [length] */
    double work_sum;       /* the springs' work per strand so far */
    double L_f, f_f;       /* the strand's rupture length and force */
    nf_newton_params np;   /* Newton's tolerances for every state */
} walk;

/* The working copy of the critical state: its network, system, Newton and
 * coordinates, the grips at h_c. */
static int set_up(work *w, const nf_state *critical, const nf_strand *law,
                  const nf_case *c, nf_decay_result *r) {
    NF_TRY(nf_network_copy(critical->net, &w->net));
    NF_TRY(nf_system_create(w->net, law, nf_system_threads(c->solver.threads), &w->sys));
    NF_TRY(nf_newton_create(w->sys, &w->nw));
    const size_t bytes = (size_t)w->sys->n_full * sizeof(double);
    w->x = malloc(bytes), w->x_prev = malloc(bytes), w->x_try = malloc(bytes);
    if (!w->x || !w->x_prev || !w->x_try)
        return nf_error(NF_ENOMEM, "out of memory for the force-decay state");
    memcpy(w->x, critical->x, bytes);
    r->h = critical->h;
    nf_system_apply_grip(w->sys, r->h, w->x);
    return NF_OK;
}

/* The intact state at h_c (its energy, the bridging strand), then a spring
 * in place of the bridging strand and of every strand equivalent to it, all
 * lengthened together (methods.md §6); *u_sum: the stored energy of the
 * strands replaced. */
static int attach_springs(work *w, int64_t strand, const nf_strand *law,
                          const nf_decay_params *p, walk *k, nf_decay_result *r,
                          double *u_sum) {
    nf_system *sys = w->sys;
    nf_system_eval(sys, w->x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &r->U_intact);
    r->node_i = w->net->ends[2 * strand], r->node_j = w->net->ends[2 * strand + 1];
    r->L_start = sys->L_strand[strand];
    strand_law_at(w->net, law, strand, r->L_start, &r->f_start, &r->k_strand,
                  &r->u_start);
    r->k_spring = p->stiffness * (r->k_strand > 0 ? r->k_strand : k->f_f / k->L_f);
    k->rest = r->L_start - r->f_start / r->k_spring; /* spring force = f_start */
    if (!(k->rest > 0))
        return nf_error(NF_EINVAL,
                        "decay.stiffness = %g: the spring would need a negative rest "
                        "length to carry the strand's force (use a stiffer spring, e.g. "
                        ">= 10)",
                        p->stiffness);
    NF_TRY(find_equivalents(w, strand, k->L_f));
    const int64_t n_eq = w->n_eq;
    r->n_springs = n_eq;
    *u_sum = 0.0;
    for (int64_t q = 0; q < n_eq; q++) {
        const int64_t s = w->eq[q];
        double Fq, uq;
        strand_law_at(w->net, law, s, sys->L_strand[s], &Fq, NULL, &uq);
        w->k[q] = r->k_spring;
        w->rest[q] = q == 0 ? k->rest : sys->L_strand[s] - Fq / r->k_spring;
        *u_sum += uq;
        w->net->broken[s] = 1;
    }
    return nf_system_springs_on(sys, n_eq, w->eq, w->k, w->rest);
}

/* The first state: the critical one, with the springs; its point of the
 * curve. r->end is set when it has no equilibrium. */
static int first_state(work *w, walk *k, nf_decay_result *r, nf_decay_curve *cv) {
    nf_system *sys = w->sys;
    const size_t bytes = (size_t)sys->n_full * sizeof(double);
    nf_newton_report rep;
    memcpy(w->x_try, w->x, bytes);
    NF_TRY(nf_newton_solve(w->nw, w->x_try, &k->np, &r->stats, &rep));
    if (rep.reason != NF_NEWTON_CONVERGED) {
        r->end = rep.reason == NF_NEWTON_UNSTABLE ? NF_DECAY_NO_STABLE_MINIMUM
                                                  : NF_DECAY_DIVERGED;
        snprintf(r->message, sizeof r->message,
                 "no equilibrium with the spring at the critical state (Newton: %s)",
                 nf_newton_reason_name(rep.reason));
        return NF_OK;
    }
    double *t = w->x;
    w->x = w->x_try, w->x_try = t;
    double spread;
    spring_state(sys, &k->F, &k->D, &k->F_max, &spread);
    for (int64_t q = 0; q < w->n_eq; q++)
        w->F[q] = sys->springs[q].f, w->D[q] = sys->springs[q].L;
    double stretch = nf_system_stretch_max(sys, NULL, NULL);
    k->work_sum = 0.0;
    r->stretch_max_other = stretch;
    r->D_spread = spread;
    return curve_push(cv, k->D, k->F, rep.energy - spring_energy(sys), rep.energy,
                      k->rest, stretch, 0.0, spread);
}

/* One step of the springs' rest lengths by k->dr: accepted (a point of the
 * curve, the next step grown or shrunk by the force change), retried
 * smaller, or the end of the decay (r->end). */
static int take_step(work *w, walk *k, const nf_decay_params *p, nf_decay_result *r,
                     nf_decay_curve *cv) {
    nf_system *sys = w->sys;
    const size_t bytes = (size_t)sys->n_full * sizeof(double);
    const int64_t n_eq = w->n_eq;
    const double L_f = k->L_f, f_f = k->f_f;
    nf_newton_report rep;
    if (r->steps >= MAX_STEPS) {
        r->end = NF_DECAY_DIVERGED;
        snprintf(r->message, sizeof r->message,
                 "%d steps without reaching the force tolerance (D = %.6g L_f, F = "
                 "%.3g f_f)",
                 MAX_STEPS, k->D / L_f, k->F / f_f);
        return NF_OK;
    }
    /* guess: extrapolate the last two states */
    memcpy(w->x_try, w->x, bytes);
    if (k->dr_prev > 0) {
        double a = k->dr / k->dr_prev;
        for (int64_t i = 0; i < sys->n_free; i++) {
            int64_t q = sys->free_coord[i];
            w->x_try[q] += a * (w->x[q] - w->x_prev[q]);
        }
    }
    for (int64_t q = 0; q < n_eq; q++)
        nf_system_spring_rest(sys, q, w->rest[q] + k->dr);
    nf_system_apply_grip(sys, r->h, w->x_try);
    NF_TRY(nf_newton_solve(w->nw, w->x_try, &k->np, &r->stats, &rep));
    if (rep.reason != NF_NEWTON_CONVERGED) {
        r->rejected++;
        r->stats.step_cuts++;
        if (k->dr <= k->dr_min) {
            r->end = rep.reason == NF_NEWTON_UNSTABLE ? NF_DECAY_NO_STABLE_MINIMUM
                                                      : NF_DECAY_DIVERGED;
            snprintf(r->message, sizeof r->message,
                     "no equilibrium at D = %.9g L_f (Newton: %s) with the step cut "
                     "to decay.step_min = %.3g L_f",
                     k->D / L_f, nf_newton_reason_name(rep.reason), p->step_min);
            return NF_OK;
        }
        k->dr = fmax(0.5 * k->dr, k->dr_min);
        return NF_OK;
    }
    double F_new, D_new, F_max_new, spread_new, dF = 0.0;
    spring_state(sys, &F_new, &D_new, &F_max_new, &spread_new);
    for (int64_t q = 0; q < n_eq; q++)
        dF = fmax(dF, fabs(sys->springs[q].f - w->F[q]));
    double target = p->df_max * fmax(fabs(k->F), FORCE_FLOOR * f_f);
    if (dF > REJECT * target && k->dr > k->dr_min) {
        r->rejected++;
        k->dr = fmax(k->dr * fmax(SHRINK_MIN, SAFETY * target / dF), k->dr_min);
        return NF_OK;
    }
    /* accept */
    double *t = w->x_prev;
    w->x_prev = w->x, w->x = w->x_try, w->x_try = t;
    double dW = 0.0; /* the springs' work over the step, trapezoid each */
    for (int64_t q = 0; q < n_eq; q++) {
        const nf_spring *sp = sys->springs + q;
        dW += 0.5 * (sp->f + w->F[q]) * (sp->L - w->D[q]);
        w->F[q] = sp->f, w->D[q] = sp->L;
        w->rest[q] += k->dr;
    }
    k->work_sum += dW / (double)n_eq; /* per strand */
    k->rest += k->dr, k->dr_prev = k->dr;
    k->F = F_new, k->D = D_new, k->F_max = F_max_new;
    double stretch = nf_system_stretch_max(sys, NULL, NULL);
    r->stretch_max_other = fmax(r->stretch_max_other, stretch);
    r->D_spread = fmax(r->D_spread, spread_new);
    r->steps++;
    r->stats.load_steps++;
    NF_TRY(curve_push(cv, k->D, k->F, rep.energy - spring_energy(sys), rep.energy,
                      k->rest, stretch, k->work_sum, spread_new));
    if (k->F_max < p->force_tol * f_f) {
        r->end = NF_DECAY_FORCE_TOL;
    } else if (k->D >= p->max_distance * L_f) {
        r->end = NF_DECAY_MAX_DISTANCE;
        snprintf(r->message, sizeof r->message,
                 "the ends reached decay.max_distance = %g L_f with F = %.3g f_f > "
                 "decay.force_tol = %g",
                 p->max_distance, k->F / f_f, p->force_tol);
    }
    double grow = dF > 0 ? SAFETY * target / dF : GROW_MAX;
    k->dr = fmin(fmax(k->dr * fmin(grow, GROW_MAX), k->dr_min), k->dr_max);
    return NF_OK;
}

/* A decay that ended (r->end > 0): the non-local energy and the balance, the
 * end distance where the force crossed the tolerance, and the cut network
 * fully relaxed from the last state (U_cut, the direct release). */
static int summarise(work *w, const walk *k, const nf_decay_params *p, double u_sum,
                     nf_decay_result *r, const nf_decay_curve *cv) {
    const int64_t n = cv->n, n_eq = w->n_eq;
    const double area = k->work_sum, L_f = k->L_f, f_f = k->f_f;
    r->U_nonlocal = area;
    r->U_net_drop = (cv->U_net[0] - cv->U_net[n - 1]) / (double)n_eq;
    r->balance_error = area != 0 ? fabs(r->U_net_drop - area) / fabs(area) : NAN;
    r->D_last = cv->D[n - 1], r->F_last = cv->F[n - 1];
    if (r->end == NF_DECAY_FORCE_TOL) {
        double tol = p->force_tol * f_f, Da = cv->D[n - 1];
        if (n >= 2) {
            double Fa = cv->F[n - 2], Fb = cv->F[n - 1];
            Da = cv->D[n - 2] + (Fa - tol) / (Fa - Fb) * (cv->D[n - 1] - cv->D[n - 2]);
        }
        r->end_distance = Da;
        r->relaxation_length = Da - L_f;
        snprintf(r->message, sizeof r->message,
                 "the force fell below %g f_f at D = %.6g L_f after %lld steps",
                 p->force_tol, Da / L_f, (long long)r->steps);
    }
    /* the cut network, fully relaxed from the last state */
    nf_newton_report rep;
    nf_system_springs_off(w->sys);
    memcpy(w->x_try, w->x, (size_t)w->sys->n_full * sizeof(double));
    NF_TRY(nf_newton_solve(w->nw, w->x_try, &k->np, &r->stats, &rep));
    if (rep.reason == NF_NEWTON_CONVERGED) {
        r->U_cut = rep.energy;
        r->U_release_direct = (r->U_intact - u_sum - r->U_cut) / (double)n_eq;
    }
    return NF_OK;
}

int nf_decay_run(const nf_state *critical, int64_t strand, const nf_strand *law,
                 const nf_case *c, nf_decay_result *r, nf_decay_curve *curve) {
    double t_start = nf_clock();
    nf_decay_curve local = {0};
    nf_decay_curve *cv = curve ? curve : &local;
    cv->n = 0; /* a reused curve keeps its capacity */
    work w = {0};
    walk k = {0};
    nf_strand_info in;
    int rc;
    memset(r, 0, sizeof *r);
    r->end = NF_DECAY_NONE;
    r->strand = strand;
    r->end_distance = r->relaxation_length = r->U_cut = r->U_release_direct = NAN;
    nf_strand_get_info(law, &in);
    r->U_strand = in.U_strand;
    if (!critical || !critical->net || !critical->x)
        return nf_error(NF_EINVAL, "force decay: no critical state (the pure-shear test "
                                   "gave no rupture)");
    if (strand < 0 || strand >= critical->net->n_strands || critical->net->broken[strand])
        return nf_error(
            NF_EINVAL,
            "force decay: bridging strand %lld is not an intact strand of the "
            "critical network (%lld strands)",
            (long long)strand, (long long)critical->net->n_strands);
    NF_TRY(check_params(&c->decay));
    const nf_decay_params *p = &c->decay;
    k.L_f = in.L_f, k.f_f = in.f_f;
    k.np.tol_step = c->solver.newton_tol * in.L0;
    k.np.tol_residual = c->solver.residual_tol * in.f_f;
    k.np.max_iter = c->solver.max_newton;
    k.np.max_escapes = 5;
    k.np.escape_size = 1e-3 * in.L0;
    k.np.max_expand = 0.1 * in.L0;
    double u_sum = 0.0;
    if ((rc = set_up(&w, critical, law, c, r)) < 0 ||
        (rc = attach_springs(&w, strand, law, p, &k, r, &u_sum)) < 0 ||
        (rc = first_state(&w, &k, r, cv)) < 0)
        goto done;
    k.dr_min = p->step_min * k.L_f, k.dr_max = p->step_max * k.L_f;
    k.dr = fmin(fmax(FIRST_STEP * k.L_f, k.dr_min), k.dr_max);
    while (r->end == NF_DECAY_NONE)
        if ((rc = take_step(&w, &k, p, r, cv)) < 0) goto done;
    if (r->end > 0 && (rc = summarise(&w, &k, p, u_sum, r, cv)) < 0) goto done;
    rc = NF_OK;
done:
    work_free(&w);
    nf_decay_curve_free(&local);
    r->wall_time_s = nf_clock() - t_start;
    return rc;
}
