/* petsc_backend.c - SNES over MPI for one equilibrium (petsc_backend.h;
 * doc/cluster.md).
 *
 * Layout. Every rank holds the network, the nf_system (dof map, strand
 * terms) and a full coordinate array xw (size n_full) whose prescribed
 * coordinates come from the caller. The node graph is partitioned
 * (MatPartitioning: PTScotch when PETSc has it, else the current contiguous
 * split, a geometric slab split since lattices number their nodes row by
 * row), nodes are renumbered rank by rank, and a node's free coordinates
 * belong to its rank; a strand belongs to the rank of its first term node.
 * A rank gathers the free coordinates its strands touch (a VecScatter into a
 * sequential vector) into xw, evaluates its strands with
 * nf_system_strand_eval and adds their gradient and Hessian entries into the
 * distributed Vec and MPIAIJ Mat (off-rank entries travel in PETSc's stash).
 * The Hessian keeps the pattern of every strand (broken ones add zeros).
 *
 * Newton. SNESNEWTONLS; the Jacobian callback assembles H and factors
 * H + sigma I with the shift ladder of newton.c. Direct (PCCHOLESKY with
 * MUMPS): the callback sets the KSP up itself and reads the factor's
 * inertia (MUMPS ICNTL(13) = 1 so ScaLAPACK does not hide it); negative
 * eigenvalues or a failed factor raise sigma and refactor; SNES's own
 * KSPSetUp then finds the matrix unchanged and reuses that factor. Iterative
 * (CG + GAMG, or whatever -ksp_type/-pc_type say): the shift starts at the
 * one of the last iteration and is raised when the KSP fails (CG reports
 * negative curvature as KSP_DIVERGED_INDEFINITE_MAT); SNES then stops with
 * SNES_DIVERGED_LINEAR_SOLVE and is restarted from its last iterate.
 * The line search is newton.c's (a shell): Armijo backtracking on the total
 * energy with a round-off floor, and expansion of shifted steps along
 * negative curvature. The convergence test is newton.c's too: max|g| and
 * the last max|dx| under their tolerances with an unshifted last Jacobian;
 * a stationary point that needed a shift is a saddle, left by the same
 * perturbation (nf__newton_perturb) and minimised again. With direct, the
 * line search makes newton.c's attainable-accuracy test as well (a stable
 * state below the residual tolerance, kept, and restored when its step
 * lowers neither max|g| nor, beyond round-off, the energy).
 *
 * Agreement across ranks: max norms and MUMPS's inertia are exact
 * reductions; sums (energy, mean diagonal) are broadcast from rank 0 after
 * the reduction, so every branch is taken alike on every rank.
 */
#include "netfrac/petsc_backend.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/newton.h"
#include "netfrac/petsc_options.h"
#include "netfrac/status.h"

static char cli_options[4096]; /* PETSc options taken from the command line */

static int env_int(const char *const *names, int fallback) {
    for (int i = 0; names[i]; i++) {
        const char *v = getenv(names[i]);
        if (v && v[0]) return atoi(v);
    }
    return fallback;
}
static const char *const rank_env[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK",
                                       "SLURM_PROCID", NULL};
static const char *const size_env[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS",
                                       NULL};

#ifndef NF_HAVE_PETSC

int nf_petsc_available(void) {
    return 0;
}
void nf_petsc_take_options(int *argc, char **argv) {
    (void)argc, (void)argv, (void)cli_options;
}
int nf_petsc_rank(void) {
    return env_int(rank_env, 0);
}
int nf_petsc_size(void) {
    return env_int(size_env, 1);
}
void nf_petsc_finalize(void) {}
int nf_petsc_create(nf_system *sys, const nf_solver_params *sp, nf_petsc **out) {
    *out = NULL;
    return nf_error(NF_EINVAL,
                    "solver.backend = 'petsc': this netfrac was built without "
                    "PETSc (install petsc-dev and rebuild; see doc/cluster.md)");
}
void nf_petsc_destroy(nf_petsc **ps) {
    if (ps) *ps = NULL;
}
int nf_petsc_solve(nf_petsc *ps, double *x, const struct nf_newton_params *p,
                   struct nf_solver_stats *st, struct nf_newton_report *rep) {
    return nf_error(NF_EINTERNAL, "PETSc backend called without PETSc");
}
const char *nf_petsc_describe(const nf_petsc *ps) {
    return "none";
}

#else /* NF_HAVE_PETSC */

#include <petscsnes.h>

/* newton.c's constants (the same ladder, so both backends agree) */
#define NEUTRAL_SHIFT   1e-10
#define FIRST_SHIFT     1e-6
#define MAX_SHIFT_TRIES 24
#define ARMIJO          1e-4
#define MAX_BACKTRACK   40
#define ENERGY_ROUNDOFF 1e-13
#define NEAR_CONVERGED  1e3
#define MAX_RESTARTS    24 /* SNES restarts after a failed linear solve (shift x10) */

static int we_initialised; /* this process called PetscInitialize */

struct nf_petsc {
    nf_system *sys;
    int rank, size;
    int direct;      /* the PC is a MUMPS factorisation: inertia is known */
    char what[160];  /* nf_petsc_describe */
    PetscInt n_own;  /* free coordinates owned here */
    PetscInt rstart; /* first global index owned here */
    PetscInt *gidx;  /* global index of each serial free index, size n_free */
    int64_t *mine;   /* strands of this rank, size n_mine */
    int64_t n_mine;
    PetscInt n_need;  /* free coordinates the strands of this rank touch */
    PetscInt *need_k; /* their serial free indices, size n_need */
    int64_t max_terms;
    PetscInt *idx;    /* row indices of one strand's entries, size d*max_terms */
    PetscScalar *val; /* one strand's gradient or Hessian block, size (d*max_terms)^2 */
    double *xw;       /* full coordinates, size n_full */
    Vec X, R, W;      /* solution, residual, work (distributed, n_own here) */
    Vec X_kept;       /* a stable state with a small residual (newton.c's test) */
    Vec xneed;        /* sequential, size n_need */
    VecScatter to_need;
    Vec xall; /* sequential, size n_free (global order), every rank */
    VecScatter to_all;
    Mat J;
    SNES snes;
    KSP ksp;
    /* state of one solve */
    const nf_newton_params *np;
    nf_solver_stats *st;
    double sigma;       /* shift of the last Jacobian */
    double sigma_floor; /* raise the next shift to this after a failed KSP */
    int stable;         /* the last Jacobian needed no shift */
    int saddle;         /* the last SNES stopped at a stationary non-minimum */
    double g_kept;      /* max|g| at X_kept, or < 0: none kept */
    double U_kept;      /* energy at X_kept */
    int attained;       /* the step from X_kept gained nothing: X is X_kept */
    int64_t its;        /* Newton iterations of this solve (all restarts) */
    int64_t its_near;   /* ... until max|g| first fell to NEAR_CONVERGED x tol */
    int64_t escaping;   /* ... with a shifted Jacobian */
    double U;           /* energy at X */
};

/* A PETSc error inside a callback chain becomes one netfrac error. */
#define PCHK(call)                                                                       \
    do {                                                                                 \
        PetscErrorCode perr__ = (call);                                                  \
        if (perr__) {                                                                    \
            rc = nf_error(NF_ESOLVER, "PETSc error %d in %s", (int)perr__, #call);       \
            goto done;                                                                   \
        }                                                                                \
    } while (0)

int nf_petsc_available(void) {
    return 1;
}

/* PETSc option families a user may pass on the command line. */
static int is_petsc_option(const char *a) {
    static const char *const prefix[] = {"-snes_",    "-ksp_",   "-pc_",     "-mat_",
                                         "-mg_",      "-sub_",   "-log_",    "-info",
                                         "-options_", "-malloc", "-memory_", NULL};
    if (a[0] != '-' || a[1] == '-') return 0;
    for (int i = 0; prefix[i]; i++)
        if (!strncmp(a, prefix[i], strlen(prefix[i]))) return 1;
    return 0;
}

/* A value follows unless the next word is another option (numbers count as
 * values: -ksp_rtol -1 is not a thing, but 1e-12 is). */
static int is_value(const char *a) {
    if (!a) return 0;
    size_t n = strlen(a);
    if (n > 4 && !strcmp(a + n - 4, ".ini")) return 0; /* the case file */
    if (a[0] != '-') return 1;
    return (a[1] >= '0' && a[1] <= '9') || a[1] == '.';
}

void nf_petsc_take_options(int *argc, char **argv) {
    int w = 0;
    size_t used = strlen(cli_options);
    for (int i = 0; i < *argc; i++) {
        if (!is_petsc_option(argv[i])) {
            argv[w++] = argv[i];
            continue;
        }
        int take = 1 + (i + 1 < *argc && is_value(argv[i + 1]));
        for (int k = 0; k < take; k++)
            used += (size_t)snprintf(cli_options + used,
                                     used < sizeof cli_options ? sizeof cli_options - used
                                                               : 0,
                                     " %s", argv[i + k]);
        i += take - 1;
    }
    *argc = w;
}

int nf_petsc_rank(void) {
    PetscBool init = PETSC_FALSE;
    PetscInitialized(&init);
    if (init) {
        int r;
        MPI_Comm_rank(PETSC_COMM_WORLD, &r);
        return r;
    }
    return env_int(rank_env, 0);
}

int nf_petsc_size(void) {
    PetscBool init = PETSC_FALSE;
    PetscInitialized(&init);
    if (init) {
        int s;
        MPI_Comm_size(PETSC_COMM_WORLD, &s);
        return s;
    }
    return env_int(size_env, 1);
}

void nf_petsc_finalize(void) {
    if (we_initialised) PetscFinalize();
    we_initialised = 0;
}

/* PetscInitialize with an argv made of the case's petsc_options and the
 * command line's (later words win; -log_view and friends must be there at
 * initialisation). PETSC_OPTIONS is read by PETSc itself. */
static int initialise(const nf_solver_params *sp) {
    PetscBool init = PETSC_FALSE;
    PetscInitialized(&init);
    if (init) return NF_OK;
    char why[2560]; /* the case's options were checked at parsing: again, in case */
    if (nf_petsc_options_check(sp->petsc_options, why, sizeof why) < 0)
        return nf_error(NF_EINVAL, "solver.petsc_options = '%s': %s", sp->petsc_options,
                        why);
    static char words[sizeof cli_options + sizeof sp->petsc_options + 2];
    static char *args[512];
    int n = 0;
    snprintf(words, sizeof words, "%s %s", sp->petsc_options, cli_options);
    args[n++] = "netfrac";
    for (char *w = strtok(words, " \t"); w && n < 511; w = strtok(NULL, " \t"))
        args[n++] = w;
    args[n] = NULL;
    int argc = n;
    char **argv = args;
    if (PetscInitialize(&argc, &argv, NULL, NULL))
        return nf_error(NF_ESOLVER, "PETSc could not be initialised (MPI)");
    we_initialised = 1;
    return NF_OK;
}

/* Same value on every rank: rank 0's. */
static double agree(double v) {
    MPI_Bcast(&v, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    return v;
}

static double global_sum(double v) {
    double s = 0.0;
    MPI_Allreduce(&v, &s, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    return agree(s);
}

/* Scatter the free coordinates of X that this rank's strands touch into xw. */
static PetscErrorCode gather_needed(nf_petsc *ps, Vec X) {
    const PetscScalar *a;
    PetscFunctionBeginUser;
    PetscCall(VecScatterBegin(ps->to_need, X, ps->xneed, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(ps->to_need, X, ps->xneed, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecGetArrayRead(ps->xneed, &a));
    for (PetscInt j = 0; j < ps->n_need; j++)
        ps->xw[ps->sys->free_coord[ps->need_k[j]]] = a[j];
    PetscCall(VecRestoreArrayRead(ps->xneed, &a));
    PetscFunctionReturn(0);
}

/* Energy of this rank's strands at xw, summed over the ranks. */
static double energy_here(nf_petsc *ps) {
    const nf_system *sys = ps->sys;
    double e = 0.0, n[3], u;
    for (int64_t m = 0; m < ps->n_mine; m++) {
        int64_t s = ps->mine[m];
        if (sys->net->broken[s]) continue;
        nf_system_strand_eval(sys, ps->xw, s, n, NULL, NULL, &u);
        e += u;
    }
    return global_sum(e);
}

static PetscErrorCode energy_at(nf_petsc *ps, Vec X, double *U) {
    PetscFunctionBeginUser;
    PetscCall(gather_needed(ps, X));
    *U = energy_here(ps);
    PetscFunctionReturn(0);
}

/* Global row indices of strand s's terms (d per term; -1 = prescribed, which
 * MatSetValues and VecSetValues skip). Returns the count. */
static PetscInt strand_rows(const nf_petsc *ps, int64_t s) {
    const nf_system *sys = ps->sys;
    const int d = sys->dim;
    PetscInt m = 0;
    for (int64_t t = sys->term_ptr[s]; t < sys->term_ptr[s + 1]; t++)
        for (int p = 0; p < d; p++) {
            int64_t k = sys->dof[d * sys->term_node[t] + p];
            ps->idx[m++] = k >= 0 ? ps->gidx[k] : -1;
        }
    return m;
}

/* F = dU/dx over the free coordinates. */
static PetscErrorCode form_function(SNES snes, Vec X, Vec F, void *ctx) {
    nf_petsc *ps = ctx;
    const nf_system *sys = ps->sys;
    const int d = sys->dim;
    double t0 = nf_clock();
    PetscFunctionBeginUser;
    PetscCall(gather_needed(ps, X));
    PetscCall(VecZeroEntries(F));
    for (int64_t m = 0; m < ps->n_mine; m++) {
        int64_t s = ps->mine[m];
        if (sys->net->broken[s]) continue;
        double n[3], f;
        nf_system_strand_eval(sys, ps->xw, s, n, &f, NULL, NULL);
        PetscInt nr = strand_rows(ps, s), r = 0;
        for (int64_t t = sys->term_ptr[s]; t < sys->term_ptr[s + 1]; t++)
            for (int p = 0; p < d; p++)
                ps->val[r++] = sys->term_coef[t] * f * n[p]; /* a_k f n */
        PetscCall(VecSetValues(F, nr, ps->idx, ps->val, ADD_VALUES));
    }
    PetscCall(VecAssemblyBegin(F));
    PetscCall(VecAssemblyEnd(F));
    if (ps->st) ps->st->t_assembly += nf_clock() - t0;
    PetscFunctionReturn(0);
}

/* H over the free coordinates into J (pattern of every strand, zeros for
 * broken ones; the diagonal always present for MatShift). */
static PetscErrorCode assemble_hessian(nf_petsc *ps, Mat J) {
    const nf_system *sys = ps->sys;
    const int d = sys->dim;
    PetscFunctionBeginUser;
    PetscCall(MatZeroEntries(J));
    for (PetscInt i = ps->rstart; i < ps->rstart + ps->n_own; i++)
        PetscCall(MatSetValue(J, i, i, 0.0, ADD_VALUES));
    for (int64_t m = 0; m < ps->n_mine; m++) {
        int64_t s = ps->mine[m];
        PetscInt nr = strand_rows(ps, s);
        const int64_t t0 = sys->term_ptr[s], T = sys->term_ptr[s + 1] - t0;
        if (sys->net->broken[s]) {
            memset(ps->val, 0, (size_t)(nr * nr) * sizeof *ps->val);
        } else {
            double n[3], f, k, B[3][3];
            double L = nf_system_strand_eval(sys, ps->xw, s, n, &f, &k, NULL);
            nf_system_strand_block(d, n, L, f, k, B);
            for (int64_t a = 0; a < T; a++)
                for (int64_t b = 0; b < T; b++) {
                    double c = sys->term_coef[t0 + a] * sys->term_coef[t0 + b];
                    for (int p = 0; p < d; p++)
                        for (int q = 0; q < d; q++)
                            ps->val[(d * a + p) * nr + d * b + q] =
                                c * B[p][q]; /* a_k a_l B */
                }
        }
        PetscCall(MatSetValues(J, nr, ps->idx, nr, ps->idx, ps->val, ADD_VALUES));
    }
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
    PetscFunctionReturn(0);
}

/* Set the KSP up on J (factorise, for a direct PC) and say whether the
 * factor proves J positive definite. */
static PetscErrorCode factor_check(nf_petsc *ps, Mat J, int *posdef) {
    PC pc;
    Mat F;
    PCFailedReason why;
    PetscInt nneg = 0;
    PetscFunctionBeginUser;
    PetscCall(KSPSetOperators(ps->ksp, J, J));
    PetscCall(KSPSetUp(ps->ksp));
    PetscCall(KSPGetPC(ps->ksp, &pc));
    PetscCall(PCGetFailedReasonRank(pc, &why));
    int failed = why != PC_NOERROR, any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
    if (any) {
        *posdef = 0;
        PetscFunctionReturn(0);
    }
    PetscCall(PCFactorGetMatrix(pc, &F));
    /* negative pivots only: zero ones would need ICNTL(24), and the neutral
       shift already makes exactly floppy modes slightly positive */
    PetscCall(MatGetInertia(F, &nneg, NULL, NULL));
    *posdef = nneg == 0;
    PetscFunctionReturn(0);
}

static PetscErrorCode form_jacobian(SNES snes, Vec X, Mat J, Mat P, void *ctx) {
    nf_petsc *ps = ctx;
    nf_solver_stats *st = ps->st;
    Vec F, diag;
    PetscReal gmax, dsum;
    double t0 = nf_clock();
    PetscFunctionBeginUser;
    PetscCall(gather_needed(ps, X));
    PetscCall(assemble_hessian(ps, J));
    st->t_assembly += nf_clock() - t0;
    t0 = nf_clock();
    /* mean |diagonal| scales the shifts, as in newton.c */
    PetscCall(MatCreateVecs(J, &diag, NULL));
    PetscCall(MatGetDiagonal(J, diag));
    PetscCall(VecNorm(diag, NORM_1, &dsum));
    PetscCall(VecDestroy(&diag));
    PetscInt N;
    PetscCall(MatGetSize(J, &N, NULL));
    double dscale = agree(N > 0 ? (double)dsum / (double)N : 1.0);
    if (!(isfinite(dscale) && dscale > 0)) dscale = 1.0;
    PetscCall(SNESGetFunction(snes, &F, NULL, NULL));
    PetscCall(VecNorm(F, NORM_INFINITY, &gmax));
    if (gmax > NEAR_CONVERGED * ps->np->tol_residual) ps->its_near = ps->its + 1;
    const double neutral = NEUTRAL_SHIFT * dscale;
    double s = (ps->sigma > neutral && gmax > NEAR_CONVERGED * ps->np->tol_residual)
                   ? 0.1 * ps->sigma
                   : 0.0;
    s = fmax(fmax(s, neutral), ps->sigma_floor);
    ps->sigma_floor = 0.0;
    PetscCall(MatShift(J, s)); /* J = H + s I */
    if (ps->direct) {
        int posdef = 0;
        for (int tries = 0; tries <= MAX_SHIFT_TRIES; tries++) {
            PetscCall(factor_check(ps, J, &posdef));
            st->factorizations++;
            if (posdef) break;
            double s_new = fmax(FIRST_SHIFT * dscale, 10.0 * s);
            PetscCall(MatShift(J, s_new - s));
            s = s_new;
        }
        /* not posdef even at the top of the ladder: let SNES take the step
           anyway; the point cannot be accepted (stable = 0) */
    } else {
        st->factorizations++; /* a preconditioner set-up, in SNES's KSPSolve */
    }
    st->t_factor += nf_clock() - t0;
    if (s > neutral) st->shifted++;
    ps->sigma = s;
    ps->stable = s <= neutral;
    if (!ps->stable) ps->escaping++;
    ps->its++;
    st->newton_iterations++;
    PetscFunctionReturn(0);
}

/* newton.c's line search: X <- X - t Y (SNES's Y is the negated step). */
static PetscErrorCode line_search(SNESLineSearch ls, void *ctx) {
    nf_petsc *ps = ctx;
    Vec X, F, Y, W, G;
    SNES snes;
    PetscReal ymax, slope, xnorm, fnorm, ynorm;
    double t0 = nf_clock();
    PetscFunctionBeginUser;
    PetscCall(SNESLineSearchGetSNES(ls, &snes));
    PetscCall(SNESLineSearchGetVecs(ls, &X, &F, &Y, &W, &G));
    PetscCall(VecNorm(Y, NORM_INFINITY, &ymax));
    PetscCall(VecDot(F, Y, &slope));
    slope = -agree((double)slope); /* g . dx with dx = -Y */
    double U = ps->U, Ut = 0.0, t = 1.0;
    int accepted = 0;
    /* newton.c's attainable-accuracy test: keep a stable state with a small
       residual whose step is not small (with a direct factorisation, where
       stable is proven); a small step is newton.c's plain convergence */
    ps->g_kept = -1.0;
    if (ps->direct && ps->stable && ymax > ps->np->tol_step) {
        PetscReal g0;
        PetscCall(VecNorm(F, NORM_INFINITY, &g0));
        if (g0 <= ps->np->tol_residual) {
            PetscCall(VecCopy(X, ps->X_kept));
            ps->g_kept = g0, ps->U_kept = U;
        }
    }
    for (int b = 0; b < MAX_BACKTRACK; b++, t *= 0.5) {
        PetscCall(VecWAXPY(W, -t, Y, X));
        PetscCall(energy_at(ps, W, &Ut));
        if (!isfinite(Ut)) continue;
        if (Ut <= U + ARMIJO * t * slope ||
            fabs(Ut - U) <= ENERGY_ROUNDOFF * fabs(U) + 1e-300) {
            accepted = 1;
            break;
        }
    }
    if (accepted && t == 1.0 && !ps->stable) {
        double Ubest = Ut;
        for (double tt = 2.0; tt * ymax <= ps->np->max_expand; tt *= 2.0) {
            double Uw;
            PetscCall(VecWAXPY(W, -tt, Y, X));
            PetscCall(energy_at(ps, W, &Uw));
            if (!(Uw < Ubest)) break;
            Ubest = Uw, t = tt;
        }
        Ut = Ubest;
    }
    ps->st->t_linesearch += nf_clock() - t0;
    if (!accepted && ps->g_kept >= 0.0) { /* no lower energy from a kept state */
        PetscCall(VecSet(Y, 0.0));
        ps->attained = 1;
        accepted = 1, t = 0.0, Ut = U;
    }
    if (!accepted) {
        PetscCall(SNESLineSearchSetReason(ls, SNES_LINESEARCH_FAILED_REDUCT));
        PetscFunctionReturn(0);
    }
    PetscCall(VecAXPY(X, -t, Y));
    PetscCall(VecScale(Y, t)); /* the update taken, for the convergence test */
    ps->U = Ut;
    PetscCall(SNESComputeFunction(snes, X, F));
    if (ps->g_kept >= 0.0 && t > 0.0) {
        PetscReal g1;
        PetscCall(VecNorm(F, NORM_INFINITY, &g1));
        if (nf__newton_kept_stands(g1, ps->g_kept, Ut, ps->U_kept)) {
            PetscCall(VecCopy(ps->X_kept, X));
            PetscCall(VecSet(Y, 0.0));
            ps->U = ps->U_kept;
            ps->attained = 1;
            PetscCall(SNESComputeFunction(snes, X, F));
        }
    }
    PetscCall(VecNorm(X, NORM_2, &xnorm));
    PetscCall(VecNorm(F, NORM_2, &fnorm));
    PetscCall(VecNorm(Y, NORM_2, &ynorm));
    PetscCall(SNESLineSearchSetNorms(ls, xnorm, fnorm, ynorm));
    PetscCall(SNESLineSearchSetLambda(ls, t));
    PetscCall(SNESLineSearchSetReason(ls, SNES_LINESEARCH_SUCCEEDED));
    PetscFunctionReturn(0);
}

/* newton.c's test: max|g|, max|dx| and an unshifted last Jacobian. */
static PetscErrorCode converged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal snorm,
                                PetscReal fnorm, SNESConvergedReason *reason, void *ctx) {
    nf_petsc *ps = ctx;
    const nf_newton_params *p = ps->np;
    Vec F, Y;
    PetscReal gmax, dmax;
    PetscFunctionBeginUser;
    *reason = SNES_CONVERGED_ITERATING;
    if (!isfinite((double)fnorm)) {
        *reason = SNES_DIVERGED_FNORM_NAN;
        PetscFunctionReturn(0);
    }
    if (it == 0) PetscFunctionReturn(0);
    PetscCall(SNESGetFunction(snes, &F, NULL, NULL));
    PetscCall(SNESGetSolutionUpdate(snes, &Y));
    PetscCall(VecNorm(F, NORM_INFINITY, &gmax));
    PetscCall(VecNorm(Y, NORM_INFINITY, &dmax));
    if (ps->attained) { /* X is the kept stable state */
        ps->attained = 0;
        ps->st->attained++;
        *reason = SNES_CONVERGED_FNORM_ABS;
        PetscFunctionReturn(0);
    }
    if (gmax <= p->tol_residual && dmax <= p->tol_step) {
        if (ps->stable) {
            *reason = SNES_CONVERGED_FNORM_ABS;
        } else {
            ps->saddle = 1;
            *reason = SNES_DIVERGED_LOCAL_MIN;
        }
        PetscFunctionReturn(0);
    }
    int64_t budget =
        p->max_iter + (ps->escaping < 9 * p->max_iter ? ps->escaping : 9 * p->max_iter);
    if (ps->its >= budget) *reason = SNES_DIVERGED_MAX_IT;
    PetscFunctionReturn(0);
}

/* ---- set-up -------------------------------------------------------------- */

/* Owner rank of every node: MatPartitioning on the node graph, every rank
 * giving a contiguous block of rows; gathered to every rank (owner size
 * n_nodes). */
static int partition_nodes(nf_petsc *ps, int *owner, char *method, size_t method_len) {
    const nf_system *sys = ps->sys;
    const nf_network *net = sys->net;
    const int64_t n = net->n_nodes;
    int rc = NF_OK;
    Mat adj = NULL;
    MatPartitioning part = NULL;
    IS is = NULL, all = NULL;
    int64_t *deg = NULL, *fill = NULL;
    if (ps->size == 1) {
        for (int64_t i = 0; i < n; i++)
            owner[i] = 0;
        snprintf(method, method_len, "none");
        return NF_OK;
    }
    PetscInt lo = (PetscInt)(n * ps->rank / ps->size);
    PetscInt hi = (PetscInt)(n * (ps->rank + 1) / ps->size);
    /* neighbours of each node over strand terms (no self), counted twice */
    deg = calloc((size_t)n + 1, sizeof *deg);
    fill = calloc((size_t)n + 1, sizeof *fill);
    if (!deg || !fill) {
        rc = nf_error(NF_ENOMEM, "out of memory partitioning %lld nodes", (long long)n);
        goto done;
    }
    for (int64_t s = 0; s < net->n_strands; s++) {
        int64_t t0 = sys->term_ptr[s], t1 = sys->term_ptr[s + 1];
        for (int64_t a = t0; a < t1; a++)
            deg[sys->term_node[a]] += t1 - t0 - 1;
    }
    PetscInt *ia, *ja, *wt;
    PCHK(PetscMalloc1(hi - lo + 1, &ia));
    ia[0] = 0;
    for (PetscInt i = lo; i < hi; i++)
        ia[i - lo + 1] = ia[i - lo] + (PetscInt)deg[i];
    PCHK(PetscMalloc1(ia[hi - lo] + 1, &ja));
    for (int64_t s = 0; s < net->n_strands; s++) {
        int64_t t0 = sys->term_ptr[s], t1 = sys->term_ptr[s + 1];
        for (int64_t a = t0; a < t1; a++) {
            int64_t i = sys->term_node[a];
            if (i < lo || i >= hi) continue;
            for (int64_t b = t0; b < t1; b++)
                if (b != a) ja[ia[i - lo] + fill[i]++] = (PetscInt)sys->term_node[b];
        }
    }
    /* sort and drop repeats (MPIAdj wants sorted rows without the diagonal) */
    PetscInt w = 0;
    for (PetscInt i = lo; i < hi; i++) {
        PetscInt a = ia[i - lo], b = a + (PetscInt)fill[i];
        PCHK(PetscSortInt(b - a, ja + a));
        ia[i - lo] = w;
        for (PetscInt k = a; k < b; k++)
            if (k == a || ja[k] != ja[k - 1]) ja[w++] = ja[k];
    }
    ia[hi - lo] = w;
    PCHK(MatCreateMPIAdj(PETSC_COMM_WORLD, hi - lo, (PetscInt)n, ia, ja, NULL, &adj));
    PCHK(MatPartitioningCreate(PETSC_COMM_WORLD, &part));
    PCHK(MatPartitioningSetAdjacency(part, adj));
    /* balance free coordinates, not nodes */
    PCHK(PetscMalloc1(hi - lo + 1, &wt));
    for (PetscInt i = lo; i < hi; i++) {
        wt[i - lo] = 1;
        for (int p = 0; p < sys->dim; p++)
            wt[i - lo] += sys->dof[sys->dim * i + p] >= 0;
    }
    PCHK(MatPartitioningSetVertexWeights(part, wt));
#if defined(PETSC_HAVE_PTSCOTCH)
    PCHK(MatPartitioningSetType(part, MATPARTITIONINGPTSCOTCH));
#elif defined(PETSC_HAVE_PARMETIS)
    PCHK(MatPartitioningSetType(part, MATPARTITIONINGPARMETIS));
#else
    PCHK(MatPartitioningSetType(part, MATPARTITIONINGCURRENT));
#endif
    PCHK(MatPartitioningSetFromOptions(part));
    MatPartitioningType type;
    PCHK(MatPartitioningGetType(part, &type));
    snprintf(method, method_len, "%s", type);
    PCHK(MatPartitioningApply(part, &is));
    PCHK(ISAllGather(is, &all));
    const PetscInt *o;
    PCHK(ISGetIndices(all, &o));
    for (int64_t i = 0; i < n; i++)
        owner[i] = (int)o[i];
    PCHK(ISRestoreIndices(all, &o));
done:
    ISDestroy(&all);
    ISDestroy(&is);
    MatPartitioningDestroy(&part);
    MatDestroy(&adj); /* frees ia, ja */
    free(deg);
    free(fill);
    return rc;
}

/* Defaults PETSc's options can override. -mat_mumps_icntl_13 1: MUMPS then
 * counts the inertia on every rank instead of leaving the root front to
 * ScaLAPACK, which does not report it. */
static void default_options(void) {
    /* -mg_levels_ksp_chebyshev_esteig 0,0.05,0,1.5 unless given: with
     * PETSc's 1.1 margin on the largest eigenvalue estimate GAMG's
     * Chebyshev smoothers became an indefinite preconditioner
     * (KSP_DIVERGED_INDEFINITE_PC, then no stable minimum) on the triangular
     * lattice at 40 layers near h_c; 1.5 cured it */
    static const char *const def[][2] = {
        {"-mat_mumps_icntl_13", "1"},
        {"-mg_levels_ksp_chebyshev_esteig", "0,0.05,0,1.5"},
    };
    for (size_t i = 0; i < sizeof def / sizeof def[0]; i++) {
        PetscBool set = PETSC_FALSE;
        PetscOptionsHasName(NULL, NULL, def[i][0], &set);
        if (!set) PetscOptionsSetValue(NULL, def[i][0], def[i][1]);
    }
}

int nf_petsc_create(nf_system *sys, const nf_solver_params *sp, nf_petsc **out) {
    *out = NULL;
    int rc = initialise(sp);
    if (rc < 0) return rc;
    if (sys->n_springs > 0)
        return nf_error(NF_EINVAL, "solver.backend = petsc does not carry the force "
                                   "decay's springs (run `netfrac decay` with cholmod)");
    nf_petsc *ps = calloc(1, sizeof *ps);
    int *owner = NULL;
    PetscInt *nnz_d = NULL, *nnz_o = NULL;
    IS from = NULL;
    if (!ps) return nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
    ps->sys = sys;
    MPI_Comm_rank(PETSC_COMM_WORLD, &ps->rank);
    MPI_Comm_size(PETSC_COMM_WORLD, &ps->size);
    const nf_network *net = sys->net;
    const int d = sys->dim;
    const int64_t nF = sys->n_free;
    if (nF >= PETSC_MAX_INT / 2) {
        rc = nf_error(NF_EINVAL,
                      "%lld unknowns: more than this PETSc's 32-bit indices "
                      "hold (build PETSc with --with-64-bit-indices)",
                      (long long)nF);
        goto done;
    }
    default_options();
    owner = malloc(((size_t)net->n_nodes + 1) * sizeof *owner);
    ps->gidx = malloc(((size_t)nF + 1) * sizeof *ps->gidx);
    ps->xw = calloc((size_t)sys->n_full + 1, sizeof *ps->xw);
    if (!owner || !ps->gidx || !ps->xw) goto oom;
    char method[64];
    if ((rc = partition_nodes(ps, owner, method, sizeof method)) < 0) goto done;

    /* global numbering: rank by rank, nodes in order, free components */
    PetscInt g = 0;
    for (int r = 0; r < ps->size; r++) {
        if (r == ps->rank) ps->rstart = g;
        for (int64_t i = 0; i < net->n_nodes; i++) {
            if (owner[i] != r) continue;
            for (int p = 0; p < d; p++) {
                int64_t k = sys->dof[d * i + p];
                if (k >= 0) ps->gidx[k] = g++;
            }
        }
        if (r == ps->rank) ps->n_own = g - ps->rstart;
    }
    /* this rank's strands and the free coordinates they touch */
    int64_t n_mine = 0;
    for (int64_t s = 0; s < net->n_strands; s++) {
        int64_t T = sys->term_ptr[s + 1] - sys->term_ptr[s];
        if (T > ps->max_terms) ps->max_terms = T;
        n_mine += owner[sys->term_node[sys->term_ptr[s]]] == ps->rank;
    }
    ps->mine = malloc(((size_t)n_mine + 1) * sizeof *ps->mine);
    unsigned char *need = calloc((size_t)nF + 1, 1);
    if (!ps->mine || !need) {
        free(need);
        goto oom;
    }
    for (int64_t s = 0; s < net->n_strands; s++) {
        if (owner[sys->term_node[sys->term_ptr[s]]] != ps->rank) continue;
        ps->mine[ps->n_mine++] = s;
        for (int64_t t = sys->term_ptr[s]; t < sys->term_ptr[s + 1]; t++)
            for (int p = 0; p < d; p++) {
                int64_t k = sys->dof[d * sys->term_node[t] + p];
                if (k >= 0) need[k] = 1;
            }
    }
    for (int64_t k = 0; k < nF; k++)
        ps->n_need += need[k];
    ps->need_k = malloc(((size_t)ps->n_need + 1) * sizeof *ps->need_k);
    PetscInt *need_g = malloc(((size_t)ps->n_need + 1) * sizeof *need_g);
    if (!ps->need_k || !need_g) {
        free(need), free(need_g);
        goto oom;
    }
    for (int64_t k = 0, j = 0; k < nF; k++)
        if (need[k]) ps->need_k[j] = (PetscInt)k, need_g[j++] = ps->gidx[k];
    free(need);
    size_t bw = (size_t)(d * ps->max_terms);
    ps->idx = malloc((bw + 1) * sizeof *ps->idx);
    ps->val = malloc((bw * bw + 1) * sizeof *ps->val);
    if (!ps->idx || !ps->val) {
        free(need_g);
        goto oom;
    }

    /* vectors and scatters */
    PCHK(VecCreateMPI(PETSC_COMM_WORLD, ps->n_own, (PetscInt)nF, &ps->X));
    PCHK(VecDuplicate(ps->X, &ps->R));
    PCHK(VecDuplicate(ps->X, &ps->W));
    PCHK(VecDuplicate(ps->X, &ps->X_kept));
    PCHK(VecSetOption(ps->R, VEC_IGNORE_NEGATIVE_INDICES, PETSC_TRUE)); /* prescribed */
    PCHK(VecCreateSeq(PETSC_COMM_SELF, ps->n_need, &ps->xneed));
    PCHK(ISCreateGeneral(PETSC_COMM_SELF, ps->n_need, need_g, PETSC_OWN_POINTER, &from));
    PCHK(VecScatterCreate(ps->X, from, ps->xneed, NULL, &ps->to_need));
    PCHK(VecScatterCreateToAll(ps->X, &ps->to_all, &ps->xall));

    /* the Hessian: preallocated from the serial pattern (upper CSC) */
    nnz_d = calloc((size_t)ps->n_own + 1, sizeof *nnz_d);
    nnz_o = calloc((size_t)ps->n_own + 1, sizeof *nnz_o);
    if (!nnz_d || !nnz_o) goto oom;
    const PetscInt r0 = ps->rstart, r1 = ps->rstart + ps->n_own;
    for (int64_t c = 0; c < nF; c++)
        for (int64_t e = sys->Ap[c]; e < sys->Ap[c + 1]; e++) {
            PetscInt gr = ps->gidx[sys->Ai[e]], gc = ps->gidx[c];
            for (int twice = 0; twice < (sys->Ai[e] == c ? 1 : 2); twice++) {
                if (gr >= r0 && gr < r1) {
                    if (gc >= r0 && gc < r1)
                        nnz_d[gr - r0]++;
                    else
                        nnz_o[gr - r0]++;
                }
                PetscInt tmp = gr;
                gr = gc, gc = tmp;
            }
        }
    PCHK(MatCreate(PETSC_COMM_WORLD, &ps->J));
    PCHK(MatSetSizes(ps->J, ps->n_own, ps->n_own, (PetscInt)nF, (PetscInt)nF));
    PCHK(MatSetType(ps->J, MATAIJ));
    PCHK(MatSeqAIJSetPreallocation(ps->J, 0, nnz_d));
    PCHK(MatMPIAIJSetPreallocation(ps->J, 0, nnz_d, 0, nnz_o));
    PCHK(MatSetOption(ps->J, MAT_SYMMETRIC, PETSC_TRUE));
    PCHK(MatSetOption(ps->J, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
    PCHK(MatSetOption(ps->J, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));

    /* SNES, KSP, PC: the preset, then the options */
    PC pc;
    SNESLineSearch ls;
    PCHK(SNESCreate(PETSC_COMM_WORLD, &ps->snes));
    PCHK(SNESSetType(ps->snes, SNESNEWTONLS));
    PCHK(SNESSetFunction(ps->snes, ps->R, form_function, ps));
    PCHK(SNESSetJacobian(ps->snes, ps->J, ps->J, form_jacobian, ps));
    PCHK(SNESSetConvergenceTest(ps->snes, converged, ps, NULL));
    PCHK(
        SNESSetTolerances(ps->snes, 0.0, 0.0, 0.0, PETSC_MAX_INT / 2, PETSC_MAX_INT / 2));
    PCHK(SNESGetKSP(ps->snes, &ps->ksp));
    PCHK(KSPGetPC(ps->ksp, &pc));
    if (sp->petsc_solver == NF_PETSC_DIRECT) {
        PCHK(KSPSetType(ps->ksp, KSPPREONLY));
        PCHK(PCSetType(pc, PCCHOLESKY));
        PCHK(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
    } else {
        /* GAMG: 5x faster than BoomerAMG on the triangular lattice (40
           layers), with the Chebyshev margin of default_options (PETSc's
           own made it an indefinite PC near h_c); -pc_type hypre is the
           alternative */
        PCHK(KSPSetType(ps->ksp, KSPCG));
        PCHK(PCSetType(pc, PCGAMG));
        /* the pattern never changes: keep the coarse spaces across Newton
           iterations, only the Galerkin products are redone */
        PCHK(PCGAMGSetReuseInterpolation(pc, PETSC_TRUE));
        PCHK(KSPSetTolerances(ps->ksp, 1e-10, 1e-50, PETSC_DEFAULT, 10000));
    }
    PCHK(SNESSetFromOptions(ps->snes));
    /* the line search is newton.c's whatever -snes_linesearch_type says */
    PCHK(SNESGetLineSearch(ps->snes, &ls));
    PCHK(SNESLineSearchSetType(ls, SNESLINESEARCHSHELL));
    PCHK(SNESLineSearchShellSetUserFunc(ls, line_search, ps));
    KSPType kt;
    PCType pt;
    MatSolverType mst = NULL;
    PCHK(KSPGetType(ps->ksp, &kt));
    PCHK(PCGetType(pc, &pt));
    PetscBool isfactor = PETSC_FALSE;
    PCHK(PetscObjectTypeCompareAny((PetscObject)pc, &isfactor, PCCHOLESKY, PCLU, ""));
    if (isfactor) PCHK(PCFactorGetMatSolverType(pc, &mst));
    ps->direct = isfactor && mst && !strcmp(mst, MATSOLVERMUMPS);
    snprintf(ps->what, sizeof ps->what, "%d ranks, partition %s, %s %s%s%s", ps->size,
             method, kt, pt, mst ? " " : "", mst ? mst : "");
    *out = ps;
    ps = NULL;
    goto done;
oom:
    rc = nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
done:
    ISDestroy(&from);
    free(owner);
    free(nnz_d);
    free(nnz_o);
    nf_petsc_destroy(&ps);
    return rc;
}

void nf_petsc_destroy(nf_petsc **p) {
    if (!p || !*p) return;
    nf_petsc *ps = *p;
    SNESDestroy(&ps->snes);
    MatDestroy(&ps->J);
    VecScatterDestroy(&ps->to_need);
    VecScatterDestroy(&ps->to_all);
    VecDestroy(&ps->xall);
    VecDestroy(&ps->xneed);
    VecDestroy(&ps->X);
    VecDestroy(&ps->R);
    VecDestroy(&ps->W);
    VecDestroy(&ps->X_kept);
    free(ps->gidx);
    free(ps->mine);
    free(ps->need_k);
    free(ps->idx);
    free(ps->val);
    free(ps->xw);
    free(ps);
    *p = NULL;
}

const char *nf_petsc_describe(const nf_petsc *ps) {
    return ps ? ps->what : "none";
}

/* x's free coordinates -> X (this rank's part). */
static PetscErrorCode load_x(nf_petsc *ps, const double *x) {
    const nf_system *sys = ps->sys;
    PetscScalar *a;
    PetscFunctionBeginUser;
    PetscCall(VecGetArray(ps->X, &a));
    for (int64_t k = 0; k < sys->n_free; k++) {
        PetscInt gk = ps->gidx[k];
        if (gk >= ps->rstart && gk < ps->rstart + ps->n_own)
            a[gk - ps->rstart] = x[sys->free_coord[k]];
    }
    PetscCall(VecRestoreArray(ps->X, &a));
    PetscFunctionReturn(0);
}

/* X -> every rank's x (free coordinates). */
static PetscErrorCode store_x(nf_petsc *ps, double *x) {
    const nf_system *sys = ps->sys;
    const PetscScalar *a;
    PetscFunctionBeginUser;
    PetscCall(
        VecScatterBegin(ps->to_all, ps->X, ps->xall, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(ps->to_all, ps->X, ps->xall, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecGetArrayRead(ps->xall, &a));
    for (int64_t k = 0; k < sys->n_free; k++)
        x[sys->free_coord[k]] = a[ps->gidx[k]];
    PetscCall(VecRestoreArrayRead(ps->xall, &a));
    PetscFunctionReturn(0);
}

static void describe_failure(nf_petsc *ps, SNESConvergedReason sr, char *buf, size_t n) {
    KSPConvergedReason kr = KSP_CONVERGED_ITERATING;
    KSPGetConvergedReason(ps->ksp, &kr);
    if (sr == SNES_DIVERGED_LINEAR_SOLVE)
        snprintf(buf, n, "PETSc SNES %s, KSP %s", SNESConvergedReasons[sr],
                 KSPConvergedReasons[kr]);
    else
        snprintf(buf, n, "PETSc SNES %s", SNESConvergedReasons[sr]);
}

int nf_petsc_solve(nf_petsc *ps, double *x, const nf_newton_params *p,
                   nf_solver_stats *st, nf_newton_report *rep) {
    nf_system *sys = ps->sys;
    int rc = NF_OK;
    double t_start = nf_clock();
    memset(rep, 0, sizeof *rep);
    ps->np = p, ps->st = st;
    ps->sigma = 0.0, ps->sigma_floor = 0.0, ps->stable = 0;
    ps->its = 0, ps->its_near = 0, ps->escaping = 0;
    memcpy(ps->xw, x, (size_t)sys->n_full * sizeof *x); /* prescribed coordinates */
    PCHK(load_x(ps, x));
    int restarts = 0;
    for (;;) {
        ps->saddle = 0;
        ps->attained = 0;
        PCHK(energy_at(ps, ps->X, &ps->U));
        /* the KSP solves: what SNESSolve spends outside our callbacks */
        double t_in = st->t_assembly + st->t_factor + st->t_linesearch, t0 = nf_clock();
        PCHK(SNESSolve(ps->snes, NULL, ps->X));
        st->t_solve +=
            fmax(0.0, nf_clock() - t0 -
                          (st->t_assembly + st->t_factor + st->t_linesearch - t_in));
        SNESConvergedReason sr;
        PCHK(SNESGetConvergedReason(ps->snes, &sr));
        if (sr > 0) {
            rep->reason = NF_NEWTON_CONVERGED;
            break;
        }
        if (ps->saddle) {
            if (rep->escapes >= p->max_escapes) {
                rep->reason = NF_NEWTON_UNSTABLE;
                break;
            }
            rep->escapes++;
            st->saddle_escapes++;
            PCHK(store_x(ps, x));
            nf__newton_perturb(sys, x, p->escape_size, rep->escapes);
            PCHK(load_x(ps, x));
            continue;
        }
        if (sr == SNES_DIVERGED_LINEAR_SOLVE && restarts < MAX_RESTARTS &&
            ps->its < p->max_iter + 9 * p->max_iter) {
            /* the KSP failed on H + sigma I (CG met negative curvature, or a
               factor failed): restart from the last iterate with a larger
               shift, as newton.c's ladder does */
            Vec diag;
            PetscReal dsum;
            PetscInt N;
            PCHK(MatCreateVecs(ps->J, &diag, NULL));
            PCHK(MatGetDiagonal(ps->J, diag));
            PCHK(VecNorm(diag, NORM_1, &dsum));
            PCHK(VecDestroy(&diag));
            PCHK(MatGetSize(ps->J, &N, NULL));
            double dscale = agree(N > 0 ? (double)dsum / (double)N : 1.0);
            ps->sigma_floor = fmax(FIRST_SHIFT * dscale, 10.0 * ps->sigma);
            restarts++;
            continue;
        }
        rep->reason =
            sr == SNES_DIVERGED_MAX_IT ? NF_NEWTON_MAX_ITER : NF_NEWTON_NO_DESCENT;
        describe_failure(ps, sr, rep->detail, sizeof rep->detail);
        break;
    }
    PCHK(store_x(ps, x));
    rep->iterations = ps->its;
    rep->iterations_near = ps->its_near;
    {
        Vec F;
        PetscReal gmax, dmax;
        PCHK(SNESGetFunction(ps->snes, &F, NULL, NULL));
        PCHK(VecNorm(F, NORM_INFINITY, &gmax));
        Vec Y;
        PCHK(SNESGetSolutionUpdate(ps->snes, &Y));
        PCHK(VecNorm(Y, NORM_INFINITY, &dmax));
        rep->residual = gmax, rep->step = dmax;
    }
    rep->energy = ps->U;
    /* hanging nodes at their masters' midpoints; g, f, L consistent with x on
       every rank (the protocol reads them) */
    nf_system_place_hanging(sys, x);
    if (rep->reason == NF_NEWTON_CONVERGED) {
        double t0 = nf_clock();
        nf_system_eval(sys, x, NF_EVAL_ENERGY | NF_EVAL_GRADIENT, &rep->energy);
        st->t_assembly += nf_clock() - t0;
    }
done:
    st->t_total += nf_clock() - t_start;
    ps->np = NULL, ps->st = NULL;
    return rc;
}

#endif /* NF_HAVE_PETSC */
