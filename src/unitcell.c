/* unitcell.c - strain energy density of the infinite lattice under pure shear
 * (unitcell.h; methods.md §3).
 *
 * The periodic cell of nf_lattice_cell_get (rotated by angle) is deformed by
 * F = diag(1, lambda) in the sample frame. Bond b, from basis atom i to atom j,
 * has the vector r_b = F d_b + (t_j - t_i), where t are the internal shifts of
 * the basis atoms (t_0 = 0). Energy per cell and per reference area:
 *   E(t) = sum_b u(|r_b|),   W = min_t E(t) / A_cell.
 * Triangular and square lattices are Bravais (no shifts: the affine
 * deformation is exact). The hexagonal lattice has one free shift t = t_B
 * (2 unknowns), relaxed by Newton's method on
 *   g = dE/dt = sum_b f_b n_b,   H = sum_b k_b n n^T + (f_b/L_b)(I - n n^T)
 * (signs: every bond runs A -> B, so r_b grows with t). H is shifted to be
 * positive definite when it is not (compressed bonds below L0 make it
 * indefinite), steps are capped at L0/2 and backtracked (Armijo) on E, and a
 * converged point with a negative Hessian eigenvalue is left along that
 * eigenvector (a saddle is not accepted).
 * Nominal stress: at the relaxed shifts dE/dt = 0, so (envelope theorem)
 *   s = dW/dlambda = (1/A_cell) sum_b f_b (n_b . e_y)(d_b . e_y),
 * since dr_b/dlambda = e_y (d_b . e_y).
 * Failure: NF_EINVAL for a bad kind, strand or lambda <= 0; NF_ESOLVER if the
 * relaxation does not converge (W and s_nominal are then NAN).
 */
#include "netfrac/unitcell.h"

#include <math.h>
#include <stddef.h>

#include "netfrac/status.h"

#define MAX_NEWTON   200
#define MAX_HALVINGS 60
#define MAX_ESCAPES  5
/* |g| <= GTOL * sum_b |f_b|: ~1e4 above the round-off of the force sum. */
#define GTOL 1e-12
/* Newton steps shorter than STEP_TOL * L0 end the iteration. */
#define STEP_TOL 1e-14
/* Smallest Hessian eigenvalue kept, relative to its size (shift otherwise). */
#define HESS_FLOOR 1e-8
/* Bonds shorter than this / L0 are outside the law's domain (L > 0). */
#define L_MIN 1e-12

typedef struct cellstate {
    const nf_lattice_cell *cell;
    const nf_strand *s;
    double lambda, L0;
} cellstate;

/* E(t), g, H, dE/dlambda and sum |f| at shift t (of atom 1). Returns 0, or -1
 * if a bond length leaves the domain. g, H may be NULL. */
static int eval(const cellstate *cs, const double t[2], double *E, double g[2],
                double H[3], double *dE_dlambda, double *fsum) {
    const nf_lattice_cell *c = cs->cell;
    double e = 0, de = 0, fs = 0, G[2] = {0, 0}, K[3] = {0, 0, 0};
    for (int b = 0; b < c->n_bonds; b++) {
        double sh[2] = {0, 0};
        int sign = (c->bond_to[b] == 1) - (c->bond_from[b] == 1);
        if (c->n_basis > 1) sh[0] = sign * t[0], sh[1] = sign * t[1];
        double r[2] = {c->d[b][0] + sh[0], cs->lambda * c->d[b][1] + sh[1]};
        double L = hypot(r[0], r[1]);
        if (!(L > L_MIN * cs->L0)) return -1;
        double f, k, u;
        nf_strand_eval(cs->s, L, &f, &k, &u);
        double n[2] = {r[0] / L, r[1] / L};
        e += u;
        fs += fabs(f);
        de += f * n[1] * c->d[b][1];                      /* f (n.e_y)(d.e_y) */
        G[0] += sign * f * n[0], G[1] += sign * f * n[1]; /* dE/dt */
        double a = f / L;                                 /* K = k nn^T + a(I - nn^T) */
        K[0] += k * n[0] * n[0] + a * (1 - n[0] * n[0]);
        K[1] += (k - a) * n[0] * n[1];
        K[2] += k * n[1] * n[1] + a * (1 - n[1] * n[1]);
    }
    *E = e;
    if (g) g[0] = G[0], g[1] = G[1];
    if (H) H[0] = K[0], H[1] = K[1], H[2] = K[2];
    if (dE_dlambda) *dE_dlambda = de;
    if (fsum) *fsum = fs;
    return 0;
}

/* Eigenvalues (e0 <= e1) and the unit eigenvector v0 of e0 of [H0 H1; H1 H2]. */
static void eig2(const double H[3], double *e0, double *e1, double v0[2]) {
    double m = 0.5 * (H[0] + H[2]), d = 0.5 * (H[0] - H[2]);
    double r = hypot(d, H[1]);
    *e0 = m - r;
    *e1 = m + r;
    /* (H - e0 I) v = 0: v = (H1, e0 - H0) or (e0 - H2, H1) */
    double a[2] = {H[1], *e0 - H[0]}, b[2] = {*e0 - H[2], H[1]};
    double na = hypot(a[0], a[1]), nb = hypot(b[0], b[1]);
    if (na < nb) a[0] = b[0], a[1] = b[1], na = nb;
    if (na > 0)
        v0[0] = a[0] / na, v0[1] = a[1] / na;
    else
        v0[0] = 1, v0[1] = 0; /* H = e0 I */
}

/* Relax the shift t (in/out) to a stable minimum of E. */
static int relax(const cellstate *cs, double t[2]) {
    double E, g[2], H[3], fs;
    int escapes = 0;
    double last_step = INFINITY;
    for (int it = 0; it < MAX_NEWTON; it++) {
        if (eval(cs, t, &E, g, H, NULL, &fs) < 0) return -1;
        double e0, e1, v0[2];
        eig2(H, &e0, &e1, v0);
        double hs = fabs(e0) + fabs(e1);
        int converged = hypot(g[0], g[1]) <= GTOL * fs || last_step <= STEP_TOL * cs->L0;
        if (converged) {
            if (e0 >= -HESS_FLOOR * hs) return 0;
            if (escapes++ >= MAX_ESCAPES) return -1;
            /* a saddle: leave it downhill along the negative curvature */
            double step = 1e-3 * cs->L0, sgn = g[0] * v0[0] + g[1] * v0[1] > 0 ? -1 : 1;
            t[0] += sgn * step * v0[0];
            t[1] += sgn * step * v0[1];
            last_step = INFINITY;
            continue;
        }
        /* shifted Newton: (H + mu I) dt = -g with min eig >= HESS_FLOOR hs */
        double mu = 0;
        if (e0 < HESS_FLOOR * hs) mu = HESS_FLOOR * hs - e0;
        if (hs == 0) mu = 1e-300 + hypot(g[0], g[1]) / cs->L0; /* no curvature */
        double a = H[0] + mu, b = H[1], d = H[2] + mu, det = a * d - b * b;
        double dt[2] = {-(d * g[0] - b * g[1]) / det, -(a * g[1] - b * g[0]) / det};
        double nrm = hypot(dt[0], dt[1]), cap = 0.5 * cs->L0;
        if (nrm > cap) dt[0] *= cap / nrm, dt[1] *= cap / nrm;
        double slope = g[0] * dt[0] + g[1] * dt[1], alpha = 1, Et;
        int accepted = 0;
        for (int h = 0; h < MAX_HALVINGS; h++, alpha *= 0.5) {
            double tt[2] = {t[0] + alpha * dt[0], t[1] + alpha * dt[1]};
            if (eval(cs, tt, &Et, NULL, NULL, NULL, NULL) < 0) continue;
            /* Armijo, or no change beyond round-off near the minimum */
            if (Et <= E + 1e-4 * alpha * slope || fabs(Et - E) <= 1e-14 * fabs(E)) {
                accepted = 1;
                break;
            }
        }
        if (!accepted) return -1;
        t[0] += alpha * dt[0];
        t[1] += alpha * dt[1];
        last_step = alpha * hypot(dt[0], dt[1]);
    }
    return -1;
}

int nf_unitcell_energy(nf_lattice_kind kind, double angle, const nf_strand *s,
                       double lambda, double *W, double *s_nominal) {
    if (W) *W = NAN;
    if (s_nominal) *s_nominal = NAN;
    if (!s) return nf_error(NF_EINVAL, "unitcell: no strand law given");
    if (!(isfinite(lambda) && lambda > 0))
        return nf_error(NF_EINVAL, "unitcell: lambda = %g: must be finite and > 0",
                        lambda);
    if (!isfinite(angle))
        return nf_error(NF_EINVAL, "network.angle = %g: must be a finite angle [degrees]",
                        angle);
    nf_strand_info info;
    nf_strand_get_info(s, &info);
    nf_lattice_cell cell;
    nf_lattice_cell_get(kind, info.L0, angle, &cell);
    if (cell.n_basis == 0)
        return nf_error(NF_EINVAL,
                        "network.lattice = %d: allowed triangular, square, hexagonal",
                        (int)kind);
    cellstate cs = {&cell, s, lambda, info.L0};
    double t[2] = {0, 0}, E, dE;
    if (cell.n_basis > 1 && relax(&cs, t) < 0)
        return nf_error(NF_ESOLVER,
                        "unitcell: internal relaxation of the %s cell did not converge "
                        "at lambda = %.17g, angle = %g",
                        nf_lattice_name(kind), lambda, angle);
    if (eval(&cs, t, &E, NULL, NULL, &dE, NULL) < 0)
        return nf_error(NF_ESOLVER,
                        "unitcell: a bond of the %s cell collapsed at lambda = %.17g",
                        nf_lattice_name(kind), lambda);
    if (W) *W = E / cell.area;
    if (s_nominal) *s_nominal = dE / cell.area;
    return NF_OK;
}
