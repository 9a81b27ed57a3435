/* petsc_backend.h - one equilibrium solved by PETSc over the MPI ranks
 * (solver.backend = petsc; doc/cluster.md, methods.md §4).
 *
 * The protocol (puretest.c) runs unchanged on every rank with the whole
 * network and the whole coordinate vector; what is distributed is the work
 * and the memory that grow fastest: the free coordinates are partitioned
 * over the ranks (PTScotch on the node graph through MatPartitioning), each
 * rank evaluates its own strands with assembly.c's kernel
 * (nf_system_strand_eval), and the gradient, the Hessian, its factor or
 * preconditioner and the Krylov vectors are PETSc objects split over the
 * ranks. SNES (Newton with a backtracking line search on the energy, the
 * serial one) solves g = 0; the solution is gathered back to every rank so
 * that every rank takes the same decisions.
 *
 * Stable minima only, as in newton.c: each Jacobian is H + sigma I with
 * sigma from the same shift ladder; with the direct solver (MUMPS
 * Cholesky, LDL' for symmetric matrices) a shift is accepted when the
 * factor's inertia has no negative eigenvalue; with CG + GAMG when CG meets
 * no negative curvature (weaker: CG sees only the Krylov space it builds).
 * A point is accepted only if its last Jacobian needed no shift.
 *
 * Non-convergence is an outcome: SNES's and KSP's converged reasons go
 * into nf_newton_report.detail and the reason into rep->reason, so the
 * protocol cuts the load step and stops as it does for the serial Newton.
 *
 * Built without PETSc (no pkg-config PETSc at configure time), create
 * returns NF_EINVAL saying so and the rest are no-ops. */
#ifndef NETFRAC_PETSC_BACKEND_H
#define NETFRAC_PETSC_BACKEND_H

#include <stdint.h>

#include "netfrac/assembly.h"
#include "netfrac/solver.h"

struct nf_newton_params;
struct nf_newton_report;
struct nf_solver_stats;

typedef struct nf_petsc nf_petsc;

/* 1 if netfrac was built with PETSc. */
int nf_petsc_available(void);

/* Take PETSc's own options (-snes_*, -ksp_*, -pc_*, -mat_*, -log_view, ...,
 * each with its value) out of argv[0..*argc-1] and keep them for PETSc's
 * initialisation; argv is compacted and *argc lowered. Without PETSc nothing
 * is taken (the caller then rejects them as unknown options). */
void nf_petsc_take_options(int *argc, char **argv);

/* Rank of this process in MPI_COMM_WORLD and the number of ranks: from MPI
 * once PETSc is initialised, before that from the launcher's environment
 * (mpirun, srun), 0 and 1 without one. Only rank 0 writes outputs. */
int nf_petsc_rank(void);
int nf_petsc_size(void);

/* Finalize PETSc and MPI if this process initialised them (call once, at
 * the end of main, on every rank). */
void nf_petsc_finalize(void);

/* Partition sys over the ranks and set up SNES, KSP, PC from sp
 * (petsc_solver, petsc_options) and the options taken from the command line
 * (PETSc's own, which win). Initialises PETSc on first use. Collective. */
int nf_petsc_create(nf_system *sys, const nf_solver_params *sp, nf_petsc **out);
void nf_petsc_destroy(nf_petsc **ps);

/* nf_newton_solve's contract (newton.h) on the ranks: x (size n_full, the
 * same on every rank, prescribed coordinates set) is the guess; on return
 * it holds the last iterate on every rank, and on convergence sys->g,
 * f_strand, L_strand are those of x. Collective. */
int nf_petsc_solve(nf_petsc *ps, double *x, const struct nf_newton_params *p,
                   struct nf_solver_stats *st, struct nf_newton_report *rep);

/* Ranks, partitioner and KSP/PC actually used ("mumps cholesky", "cg gamg"),
 * for the outputs. */
const char *nf_petsc_describe(const nf_petsc *ps);

#endif
