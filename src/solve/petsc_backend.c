/* petsc_backend.c - Newton's backend over MPI (backend.h; petsc_backend.h;
 * doc/cluster.md). The nonlinear method is newton.c's; this file holds
 * PETSc's data layout, the partition, the default options, the Mat/KSP/PC
 * set-up and MUMPS's inertia; PETSc's runtime (the command line's options,
 * the ranks, initialisation) is petsc_runtime.c.
 *
 * Layout. Every rank holds the network, the nf_system (dof map, strand
 * terms) and, from newton.c, the whole coordinate array x. The node graph
 * is partitioned (MatPartitioning: PTScotch when PETSc has it, else the
 * current contiguous split, a geometric slab split since lattices number
 * their nodes row by row), nodes are renumbered rank by rank, and a node's
 * free coordinates belong to its rank; a strand belongs to the rank of its
 * first term node. A rank evaluates its strands with nf_system_strand_eval
 * on x and adds their gradient and Hessian entries into the distributed Vec
 * and MPIAIJ Mat (off-rank entries travel in PETSc's stash). The Hessian
 * keeps the pattern of every strand (broken ones add zeros).
 *
 * Operations (backend.h). eval: the energy (a sum over the ranks), the
 * gradient (assembled, then gathered to every rank), the Hessian into J.
 * factor: J = H + sigma I; direct (PCCHOLESKY with MUMPS): the KSP is set
 * up (factorised) and the factor's inertia read (MUMPS ICNTL(13) = 1 so
 * ScaLAPACK does not hide it): a negative eigenvalue or a failed factor is
 * "not positive definite"; iterative (CG + GAMG, or whatever -ksp_type /
 * -pc_type say): the preconditioner is set up and definiteness is left to
 * the solve. solve: the right-hand side into the distributed Vec, KSPSolve,
 * the step gathered to every rank; a KSP that did not converge (CG's
 * KSP_DIVERGED_INDEFINITE_MAT on negative curvature, or any other
 * divergence) is a failed solve, and newton.c raises the shift; its
 * converged reason is the report's detail. energy_along and
 * strand_step_max: this rank's strands, reduced over the ranks.
 *
 * Agreement across ranks: max norms and MUMPS's inertia are exact
 * reductions; sums (energy, mean diagonal) are broadcast from rank 0 after
 * the reduction; vectors are gathered from their owners to every rank; so
 * every value newton.c decides on is bit-identical on every rank.
 */
#include "netfrac/petsc_backend.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"
#include "solve/backend.h"
#include "solve/petsc_options.h"

#ifndef NF_HAVE_PETSC

int nf_backend_petsc(nf_system *sys, const nf_solver_params *sp, nf_backend *out) {
    out->ops = NULL, out->ctx = NULL;
    return nf_error(NF_EINVAL,
                    "solver.backend = 'petsc': this netfrac was built without "
                    "PETSc (install petsc-dev and rebuild; see doc/cluster.md)");
}

#else /* NF_HAVE_PETSC */

#include <petscksp.h>

typedef struct nf_petsc {
    nf_system *sys;
    int rank, size;
    int direct;      /* the PC is a MUMPS factorisation: inertia is known */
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
    double *xw;       /* x + t dx for energy_along, size n_full */
    Vec R, Y;         /* gradient or right-hand side, solution (n_own here) */
    Vec xall;         /* sequential, size n_free (global order), every rank */
    VecScatter to_all;
    Mat J; /* H + shift I */
    KSP ksp;
    double shift;            /* sigma on J's diagonal now */
    double dmean;            /* mean |H_ii| of the last Hessian (agreed) */
    KSPConvergedReason last; /* of the last KSPSolve */
} nf_petsc;

static void petsc_destroy(nf_petsc **ps);

/* A PETSc error inside a callback chain becomes one netfrac error. */
#define PCHK(call)                                                                       \
    do {                                                                                 \
        PetscErrorCode perr__ = (call);                                                  \
        if (perr__) {                                                                    \
            rc = nf_error(NF_ESOLVER, "PETSc error %d in %s", (int)perr__, #call);       \
            goto done;                                                                   \
        }                                                                                \
    } while (0)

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

/* Energy of this rank's strands at x, summed over the ranks. */
static double energy_here(const nf_petsc *ps, const double *x) {
    const nf_system *sys = ps->sys;
    double e = 0.0, n[3], u;
    for (int64_t m = 0; m < ps->n_mine; m++) {
        int64_t s = ps->mine[m];
        if (sys->net->broken[s]) continue;
        nf_system_strand_eval(sys, x, s, n, NULL, NULL, &u);
        e += u;
    }
    return global_sum(e);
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

/* R = dU/dx over the free coordinates at x. */
static PetscErrorCode assemble_gradient(nf_petsc *ps, const double *x) {
    const nf_system *sys = ps->sys;
    const int d = sys->dim;
    PetscFunctionBeginUser;
    PetscCall(VecZeroEntries(ps->R));
    for (int64_t m = 0; m < ps->n_mine; m++) {
        int64_t s = ps->mine[m];
        if (sys->net->broken[s]) continue;
        double n[3], f;
        nf_system_strand_eval(sys, x, s, n, &f, NULL, NULL);
        PetscInt nr = strand_rows(ps, s), r = 0;
        for (int64_t t = sys->term_ptr[s]; t < sys->term_ptr[s + 1]; t++)
            for (int p = 0; p < d; p++)
                ps->val[r++] = sys->term_coef[t] * f * n[p]; /* a_k f n */
        PetscCall(VecSetValues(ps->R, nr, ps->idx, ps->val, ADD_VALUES));
    }
    PetscCall(VecAssemblyBegin(ps->R));
    PetscCall(VecAssemblyEnd(ps->R));
    PetscFunctionReturn(0);
}

/* V (distributed) -> out (serial free order, size n_free) on every rank. */
static PetscErrorCode gather_all(nf_petsc *ps, Vec V, double *out) {
    const PetscScalar *a;
    PetscFunctionBeginUser;
    PetscCall(VecScatterBegin(ps->to_all, V, ps->xall, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(ps->to_all, V, ps->xall, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecGetArrayRead(ps->xall, &a));
    for (int64_t k = 0; k < ps->sys->n_free; k++)
        out[k] = a[ps->gidx[k]];
    PetscCall(VecRestoreArrayRead(ps->xall, &a));
    PetscFunctionReturn(0);
}

/* H over the free coordinates into J (pattern of every strand, zeros for
 * broken ones; the diagonal always present for MatShift); convex: without
 * the compressed strands' geometric stiffness (backend.h). */
static PetscErrorCode assemble_hessian(nf_petsc *ps, const double *x, int convex, Mat J) {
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
            double L = nf_system_strand_eval(sys, x, s, n, &f, &k, NULL);
            nf_system_strand_block(d, n, L, convex && f < 0.0 ? 0.0 : f, k, B);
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

/* A PETSc error in an operation becomes one netfrac error. */
static int petsc_failed(PetscErrorCode e, const char *what) {
    return e ? nf_error(NF_ESOLVER, "PETSc error %d in %s", (int)e, what) : NF_OK;
}

/* ---- the operations (backend.h) ------------------------------------------ */

static PetscErrorCode eval_(nf_petsc *ps, const double *x, int hessian, double *U,
                            double *gf) {
    PetscFunctionBeginUser;
    *U = energy_here(ps, x);
    PetscCall(assemble_gradient(ps, x));
    PetscCall(gather_all(ps, ps->R, gf));
    if (hessian) {
        Vec diag;
        PetscReal dsum;
        PetscInt N;
        PetscCall(assemble_hessian(ps, x, hessian == NF_HESSIAN_CONVEX, ps->J));
        ps->shift = 0.0;
        PetscCall(MatCreateVecs(ps->J, &diag, NULL));
        PetscCall(MatGetDiagonal(ps->J, diag));
        PetscCall(VecNorm(diag, NORM_1, &dsum));
        PetscCall(VecDestroy(&diag));
        PetscCall(MatGetSize(ps->J, &N, NULL));
        ps->dmean = agree(N > 0 ? (double)dsum / (double)N : 1.0);
    }
    PetscFunctionReturn(0);
}

static int pb_eval(void *ctx, const double *x, int hessian, double *U, double *gf) {
    return petsc_failed(eval_(ctx, x, hessian, U, gf), "the evaluation");
}

static double pb_diagonal_mean(void *ctx) {
    return ((nf_petsc *)ctx)->dmean;
}

static PetscErrorCode factor_(nf_petsc *ps, double sigma, int *posdef) {
    PetscFunctionBeginUser;
    PetscCall(MatShift(ps->J, sigma - ps->shift)); /* J = H + sigma I */
    ps->shift = sigma;
    if (ps->direct) {
        PetscCall(factor_check(ps, ps->J, posdef));
    } else { /* the preconditioner; CG tells definiteness in the solve */
        PetscCall(KSPSetOperators(ps->ksp, ps->J, ps->J));
        PetscCall(KSPSetUp(ps->ksp));
        *posdef = 1;
    }
    PetscFunctionReturn(0);
}

static int pb_factor(void *ctx, double sigma, int *posdef) {
    *posdef = 0;
    return petsc_failed(factor_(ctx, sigma, posdef), "the factorisation");
}

static PetscErrorCode solve_(nf_petsc *ps, const double *rhs, double *out, int *failed) {
    const nf_system *sys = ps->sys;
    PetscScalar *a;
    PetscFunctionBeginUser;
    PetscCall(VecGetArray(ps->R, &a));
    for (int64_t k = 0; k < sys->n_free; k++) {
        PetscInt gk = ps->gidx[k];
        if (gk >= ps->rstart && gk < ps->rstart + ps->n_own) a[gk - ps->rstart] = rhs[k];
    }
    PetscCall(VecRestoreArray(ps->R, &a));
    PetscCall(KSPSolve(ps->ksp, ps->R, ps->Y));
    PetscCall(KSPGetConvergedReason(ps->ksp, &ps->last));
    *failed = ps->last < 0;
    if (!*failed) PetscCall(gather_all(ps, ps->Y, out));
    PetscFunctionReturn(0);
}

static int pb_solve(void *ctx, const double *rhs, double *out, int *failed) {
    *failed = 0;
    return petsc_failed(solve_(ctx, rhs, out, failed), "the solve");
}

static double pb_energy_along(void *ctx, const double *x, const double *dx, double t) {
    nf_petsc *ps = ctx;
    const nf_system *sys = ps->sys;
    memcpy(ps->xw, x, (size_t)sys->n_full * sizeof *x);
    for (PetscInt j = 0; j < ps->n_need; j++) {
        int64_t k = ps->need_k[j], c = sys->free_coord[k];
        ps->xw[c] = x[c] + t * dx[k];
    }
    return energy_here(ps, ps->xw);
}

static double pb_strand_step_max(void *ctx, const double *dx) {
    const nf_petsc *ps = ctx;
    const nf_system *sys = ps->sys;
    double worst = 0.0, all = 0.0;
    for (int64_t m = 0; m < ps->n_mine; m++) {
        int64_t s = ps->mine[m];
        if (sys->net->broken[s]) continue;
        worst = fmax(worst, nf_system_strand_step(sys, s, dx));
    }
    MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD); /* exact */
    return all / sys->net->L0;
}

static void pb_detail(void *ctx, char *buf, size_t n) {
    const nf_petsc *ps = ctx;
    if (ps->last < 0)
        snprintf(buf, n, "PETSc KSP %s", KSPConvergedReasons[ps->last]);
    else
        buf[0] = '\0';
}

static void pb_destroy(void *ctx) {
    nf_petsc *ps = ctx;
    petsc_destroy(&ps);
}

static int pb_proves_definite(void *ctx) {
    return ((nf_petsc *)ctx)->direct;
}

static const nf_backend_ops petsc_ops = {
    .name = "petsc",
    .eval = pb_eval,
    .diagonal_mean = pb_diagonal_mean,
    .factor = pb_factor,
    .solve = pb_solve,
    .energy_along = pb_energy_along,
    .strand_step_max = pb_strand_step_max,
    .detail = pb_detail,
    .destroy = pb_destroy,
    .proves_definite = pb_proves_definite,
};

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

/* Global numbering: rank by rank, nodes in order, free components. */
static void number_globally(nf_petsc *ps, const int *owner) {
    const nf_system *sys = ps->sys;
    const nf_network *net = sys->net;
    const int d = sys->dim;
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
}

/* This rank's strands and the free coordinates they touch; the buffers of
 * one strand's entries. */
static int own_strands(nf_petsc *ps, const int *owner) {
    const nf_system *sys = ps->sys;
    const nf_network *net = sys->net;
    const int d = sys->dim;
    const int64_t nF = sys->n_free;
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
        return nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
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
    if (!ps->need_k) {
        free(need);
        return nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
    }
    for (int64_t k = 0, j = 0; k < nF; k++)
        if (need[k]) ps->need_k[j++] = (PetscInt)k;
    free(need);
    size_t bw = (size_t)(d * ps->max_terms);
    ps->idx = malloc((bw + 1) * sizeof *ps->idx);
    ps->val = malloc((bw * bw + 1) * sizeof *ps->val);
    if (!ps->idx || !ps->val)
        return nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
    return NF_OK;
}

/* The vectors and the gather to every rank. */
static int create_vectors(nf_petsc *ps) {
    const int64_t nF = ps->sys->n_free;
    int rc = NF_OK;
    PCHK(VecCreateMPI(PETSC_COMM_WORLD, ps->n_own, (PetscInt)nF, &ps->R));
    PCHK(VecDuplicate(ps->R, &ps->Y));
    PCHK(VecSetOption(ps->R, VEC_IGNORE_NEGATIVE_INDICES, PETSC_TRUE)); /* prescribed */
    PCHK(VecScatterCreateToAll(ps->R, &ps->to_all, &ps->xall));
done:
    return rc;
}

/* The Hessian: preallocated from the serial pattern (upper CSC). */
static int create_hessian(nf_petsc *ps) {
    const nf_system *sys = ps->sys;
    const int64_t nF = sys->n_free;
    PetscInt *nnz_d = NULL, *nnz_o = NULL;
    int rc = NF_OK;
    nnz_d = calloc((size_t)ps->n_own + 1, sizeof *nnz_d);
    nnz_o = calloc((size_t)ps->n_own + 1, sizeof *nnz_o);
    if (!nnz_d || !nnz_o) {
        rc = nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
        goto done;
    }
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
done:
    free(nnz_d);
    free(nnz_o);
    return rc;
}

/* KSP, PC: the preset of sp->petsc_solver, then the options. */
static int create_solver(nf_petsc *ps, const nf_solver_params *sp) {
    int rc = NF_OK;
    PC pc;
    PCHK(KSPCreate(PETSC_COMM_WORLD, &ps->ksp));
    PCHK(KSPSetOperators(ps->ksp, ps->J, ps->J));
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
    PCHK(KSPSetFromOptions(ps->ksp));
    MatSolverType mst = NULL;
    PetscBool isfactor = PETSC_FALSE;
    PCHK(PetscObjectTypeCompareAny((PetscObject)pc, &isfactor, PCCHOLESKY, PCLU, ""));
    if (isfactor) PCHK(PCFactorGetMatSolverType(pc, &mst));
    ps->direct = isfactor && mst && !strcmp(mst, MATSOLVERMUMPS);
done:
    return rc;
}

int nf_backend_petsc(nf_system *sys, const nf_solver_params *sp, nf_backend *out) {
    out->ops = NULL, out->ctx = NULL;
    int rc = nf__petsc_initialise(sp);
    if (rc < 0) return rc;
    if (sys->n_springs > 0)
        return nf_error(NF_EINVAL, "solver.backend = petsc does not carry the force "
                                   "decay's springs (run `netfrac decay` with cholmod)");
    nf_petsc *ps = calloc(1, sizeof *ps);
    int *owner = NULL;
    if (!ps) return nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
    ps->sys = sys;
    MPI_Comm_rank(PETSC_COMM_WORLD, &ps->rank);
    MPI_Comm_size(PETSC_COMM_WORLD, &ps->size);
    const nf_network *net = sys->net;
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
    if (!owner || !ps->gidx || !ps->xw) {
        rc = nf_error(NF_ENOMEM, "out of memory creating the PETSc backend");
        goto done;
    }
    char method[64];
    if ((rc = partition_nodes(ps, owner, method, sizeof method)) < 0) goto done;
    number_globally(ps, owner);
    if ((rc = own_strands(ps, owner)) < 0 || (rc = create_vectors(ps)) < 0 ||
        (rc = create_hessian(ps)) < 0 || (rc = create_solver(ps, sp)) < 0)
        goto done;
    out->ops = &petsc_ops, out->ctx = ps;
    ps = NULL;
done:
    free(owner);
    petsc_destroy(&ps);
    return rc;
}

static void petsc_destroy(nf_petsc **p) {
    if (!p || !*p) return;
    nf_petsc *ps = *p;
    KSPDestroy(&ps->ksp);
    MatDestroy(&ps->J);
    VecScatterDestroy(&ps->to_all);
    VecDestroy(&ps->xall);
    VecDestroy(&ps->R);
    VecDestroy(&ps->Y);
    free(ps->gidx);
    free(ps->mine);
    free(ps->need_k);
    free(ps->idx);
    free(ps->val);
    free(ps->xw);
    free(ps);
    *p = NULL;
}

#endif /* NF_HAVE_PETSC */
