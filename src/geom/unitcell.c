/* unitcell.c - strain energy density of the infinite lattice under pure shear
 * (unitcell.h; methods.md §3, §7).
 *
 * The periodic cell of nf_lattice_cell_get (rotated by angle) is deformed by
 * F = diag(1, lambda) (2D) or diag(1, lambda, 1) (3D: plane strain, the
 * pure-shear test holds x and the thickness) in the sample frame. Bond b,
 * from basis atom i to atom j, has the vector r_b = F d_b + (t_j - t_i),
 * where t are the internal shifts of the basis atoms (t_0 = 0). Energy per
 * cell and per reference area (2D) or volume (3D):
 *   E(t) = sum_b u(|r_b|),   W = min_t E(t) / V_cell.
 * Triangular, square and simple cubic cells have one atom (no shifts: the
 * affine deformation is exact). The hexagonal cell (2 atoms), the
 * conventional bcc (2) and diamond (8) cells have dim (n_basis - 1) free
 * shifts, relaxed by Newton's method on
 *   g_m = dE/dt_m = sum_b s_bm f_b n_b,
 *   H_mm' = sum_b s_bm s_bm' (k_b n n^T + (f_b/L_b)(I - n n^T)),
 * s_bm = [m = to(b)] - [m = from(b)]. H is diagonalised (LAPACK dsyev) and
 * shifted so its smallest eigenvalue is at least HESS_FLOOR of the sum of
 * |eigenvalues| (compressed bonds below L0 make it indefinite; the floppy
 * modes of the honeycomb and of diamond make it singular), steps are capped
 * at L0/2 and backtracked (Armijo) on E, and a converged point with a
 * negative eigenvalue is left along its eigenvector (a saddle is not
 * accepted). A zero eigenvalue (a floppy mode) is accepted.
 * Nominal stress: at the relaxed shifts dE/dt = 0, so (envelope theorem)
 *   s = dW/dlambda = (1/V_cell) sum_b f_b (n_b . e_y)(d_b . e_y),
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

/* Shifts: atoms 1 .. n_basis-1, dim components each. */
#define MAX_T ((NF_LATTICE_MAX_BASIS - 1) * 3)

/* LAPACK: eigenvalues (ascending, in w) and eigenvectors (columns of a). */
extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a,
                   const int *lda, double *w, double *work, const int *lwork, int *info);

typedef struct cellstate {
    const nf_lattice_cell *cell;
    const nf_strand *s;
    double lambda, L0;
    int dim, nt; /* dimension, number of shift unknowns */
} cellstate;

/* E(t), g, H (nt x nt, column-major), dE/dlambda and sum |f| at shifts t.
 * Returns 0, or -1 if a bond length leaves the domain. g, H may be NULL. */
static int eval(const cellstate *cs, const double *t, double *E, double *g, double *H,
                double *dE_dlambda, double *fsum) {
    const nf_lattice_cell *c = cs->cell;
    const int d = cs->dim, nt = cs->nt;
    double e = 0, de = 0, fs = 0;
    if (g)
        for (int i = 0; i < nt; i++)
            g[i] = 0.0;
    if (H)
        for (int i = 0; i < nt * nt; i++)
            H[i] = 0.0;
    for (int b = 0; b < c->n_bonds; b++) {
        const int from = c->bond_from[b], to = c->bond_to[b];
        double r[3];
        for (int p = 0; p < d; p++) {
            r[p] = (p == 1 ? cs->lambda : 1.0) * c->d[b][p];
            if (to > 0) r[p] += t[(to - 1) * d + p];
            if (from > 0) r[p] -= t[(from - 1) * d + p];
        }
        double L2 = 0;
        for (int p = 0; p < d; p++)
            L2 += r[p] * r[p];
        double L = sqrt(L2);
        if (!(L > L_MIN * cs->L0)) return -1;
        double f, k, u, n[3];
        nf_strand_eval(cs->s, L, &f, &k, &u);
        for (int p = 0; p < d; p++)
            n[p] = r[p] / L;
        e += u;
        fs += fabs(f);
        de += f * n[1] * c->d[b][1]; /* f (n.e_y)(d.e_y) */
        if (from == to) continue;    /* a bond to the atom's own image: no shift */
        const int atom[2] = {to, from};
        const double sgn[2] = {1.0, -1.0};
        double a = f / L; /* B = k nn^T + a (I - nn^T) */
        for (int x = 0; x < 2; x++) {
            if (atom[x] == 0) continue;
            const int ox = (atom[x] - 1) * d;
            if (g)
                for (int p = 0; p < d; p++)
                    g[ox + p] += sgn[x] * f * n[p];
            if (!H) continue;
            for (int y = 0; y < 2; y++) {
                if (atom[y] == 0) continue;
                const int oy = (atom[y] - 1) * d;
                for (int p = 0; p < d; p++)
                    for (int q = 0; q < d; q++)
                        H[(oy + q) * nt + ox + p] +=
                            sgn[x] * sgn[y] * ((k - a) * n[p] * n[q] + (p == q ? a : 0));
            }
        }
    }
    *E = e;
    if (dE_dlambda) *dE_dlambda = de;
    if (fsum) *fsum = fs;
    return 0;
}

/* Eigen-decomposition of H (nt x nt): eigenvalues ev ascending, eigenvectors
 * as the columns of V. Returns 0, or -1 if LAPACK fails. */
static int eig(const double *H, int nt, double *ev, double *V) {
    double work[8 * MAX_T + 64];
    int n = nt, lwork = (int)(sizeof work / sizeof work[0]), info = 0;
    for (int i = 0; i < nt * nt; i++)
        V[i] = H[i];
    dsyev_("V", "U", &n, V, &n, ev, work, &lwork, &info);
    return info == 0 ? 0 : -1;
}

static double norm(const double *v, int n) {
    double s = 0;
    for (int i = 0; i < n; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

/* Relax the shifts t (in/out) to a stable minimum of E. */
static int relax(const cellstate *cs, double *t) {
    const int nt = cs->nt;
    double E, fs, g[MAX_T], H[MAX_T * MAX_T], ev[MAX_T], V[MAX_T * MAX_T];
    int escapes = 0;
    double last_step = INFINITY;
    for (int it = 0; it < MAX_NEWTON; it++) {
        if (eval(cs, t, &E, g, H, NULL, &fs) < 0) return -1;
        if (eig(H, nt, ev, V) < 0) return -1;
        double hs = 0;
        for (int i = 0; i < nt; i++)
            hs += fabs(ev[i]);
        int converged = norm(g, nt) <= GTOL * fs || last_step <= STEP_TOL * cs->L0;
        if (converged) {
            if (ev[0] >= -HESS_FLOOR * hs) return 0;
            if (escapes++ >= MAX_ESCAPES) return -1;
            /* a saddle: leave it downhill along the negative curvature */
            double gv = 0;
            for (int i = 0; i < nt; i++)
                gv += g[i] * V[i];
            double step = 1e-3 * cs->L0, sgn = gv > 0 ? -1 : 1;
            for (int i = 0; i < nt; i++)
                t[i] += sgn * step * V[i];
            last_step = INFINITY;
            continue;
        }
        /* shifted Newton: (H + mu I) dt = -g with min eig >= HESS_FLOOR hs */
        double mu = 0;
        if (ev[0] < HESS_FLOOR * hs) mu = HESS_FLOOR * hs - ev[0];
        if (hs == 0) mu = 1e-300 + norm(g, nt) / cs->L0; /* no curvature */
        double dt[MAX_T] = {0};
        for (int j = 0; j < nt; j++) { /* dt = -V diag(1/(ev + mu)) V^T g */
            double c = 0;
            for (int i = 0; i < nt; i++)
                c += V[j * nt + i] * g[i];
            c /= ev[j] + mu;
            for (int i = 0; i < nt; i++)
                dt[i] -= c * V[j * nt + i];
        }
        double nrm = norm(dt, nt), cap = 0.5 * cs->L0;
        if (nrm > cap)
            for (int i = 0; i < nt; i++)
                dt[i] *= cap / nrm;
        double slope = 0, alpha = 1, Et, tt[MAX_T];
        for (int i = 0; i < nt; i++)
            slope += g[i] * dt[i];
        int accepted = 0;
        for (int h = 0; h < MAX_HALVINGS; h++, alpha *= 0.5) {
            for (int i = 0; i < nt; i++)
                tt[i] = t[i] + alpha * dt[i];
            if (eval(cs, tt, &Et, NULL, NULL, NULL, NULL) < 0) continue;
            /* Armijo, or no change beyond round-off near the minimum */
            if (Et <= E + 1e-4 * alpha * slope || fabs(Et - E) <= 1e-14 * fabs(E)) {
                accepted = 1;
                break;
            }
        }
        if (!accepted) return -1;
        for (int i = 0; i < nt; i++)
            t[i] += alpha * dt[i];
        last_step = alpha * norm(dt, nt);
    }
    return -1;
}

int nf_unitcell_energy(nf_lattice_kind kind, double angle, const nf_strand *s,
                       double lambda, double *W, double *s_nominal) {
    if (W) *W = NAN;
    if (s_nominal) *s_nominal = NAN;
    if (!isfinite(angle))
        return nf_error(NF_EINVAL, "network.angle = %g: must be a finite angle [degrees]",
                        angle);
    if (!s) return nf_error(NF_EINVAL, "unitcell: no strand law given");
    nf_strand_info info;
    nf_strand_get_info(s, &info);
    nf_lattice_cell cell;
    nf_lattice_cell_get(kind, info.L0, angle, &cell);
    if (cell.n_basis == 0)
        return nf_error(NF_EINVAL,
                        "network.lattice = %d: allowed triangular, square, hexagonal, "
                        "simple_cubic, bcc, diamond",
                        (int)kind);
    return nf_unitcell_energy_cell(&cell, s, lambda, W, s_nominal);
}

int nf_unitcell_energy_cell(const nf_lattice_cell *cell, const nf_strand *s, double lambda,
                            double *W, double *s_nominal) {
    if (W) *W = NAN;
    if (s_nominal) *s_nominal = NAN;
    if (!s) return nf_error(NF_EINVAL, "unitcell: no strand law given");
    if (!(isfinite(lambda) && lambda > 0))
        return nf_error(NF_EINVAL, "unitcell: lambda = %g: must be finite and > 0",
                        lambda);
    if (!cell || cell->n_basis == 0)
        return nf_error(NF_EINVAL, "unitcell: an empty lattice cell");
    nf_strand_info info;
    nf_strand_get_info(s, &info);
    cellstate cs = {cell, s, lambda, info.L0, cell->dim, (cell->n_basis - 1) * cell->dim};
    double t[MAX_T] = {0}, E, dE;
    if (cell->n_basis > 1 && relax(&cs, t) < 0)
        return nf_error(NF_ESOLVER,
                        "unitcell: internal relaxation of the %d-atom cell did not "
                        "converge at lambda = %.17g",
                        cell->n_basis, lambda);
    if (eval(&cs, t, &E, NULL, NULL, &dE, NULL) < 0)
        return nf_error(NF_ESOLVER,
                        "unitcell: a bond of the %d-atom cell collapsed at lambda = %.17g",
                        cell->n_basis, lambda);
    if (W) *W = E / cell->area;
    if (s_nominal) *s_nominal = dE / cell->area;
    return NF_OK;
}
