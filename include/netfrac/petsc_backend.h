/* petsc_backend.h - Newton's backend over the MPI ranks with PETSc
 * (solver.backend = petsc; backend.h, doc/cluster.md, methods.md §4).
 *
 * The protocol (puretest.c) and Newton (newton.c) run unchanged on every
 * rank with the whole network and the whole coordinate vector; what is
 * distributed is the work and the memory that grow fastest: the free
 * coordinates are partitioned over the ranks (PTScotch on the node graph
 * through MatPartitioning), each rank evaluates its own strands with
 * assembly.c's kernel (nf_system_strand_eval), and the gradient, the
 * Hessian, its factor or preconditioner and the Krylov vectors are PETSc
 * objects split over the ranks (KSP and PC only: the nonlinear iteration is
 * newton.c's). Every value the backend gives newton.c (energies, gathered
 * gradients and steps, definiteness) is the same on every rank, so every
 * rank takes the same decisions.
 *
 * Stable minima only, as with CHOLMOD: with the direct solver (MUMPS
 * Cholesky, LDL' for symmetric matrices) H + sigma I is positive definite
 * when the factor's inertia has no negative eigenvalue; with CG + GAMG when
 * CG meets no negative curvature (weaker: CG sees only the Krylov space it
 * builds). A KSP that fails is a failed solve: newton.c raises the shift,
 * and reports the KSP's converged reason in nf_newton_report.detail when it
 * gives up.
 *
 * Built without PETSc (no pkg-config PETSc at configure time),
 * nf_backend_petsc (solve/backend.h) returns NF_EINVAL saying so and the rest are no-ops. */
#ifndef NETFRAC_PETSC_BACKEND_H
#define NETFRAC_PETSC_BACKEND_H

#include <stdint.h>

#include "netfrac/assembly.h"
#include "netfrac/solver.h"

/* 1 if netfrac was built with PETSc. */
int nf_petsc_available(void);

/* Take PETSc's own options (-ksp_*, -pc_*, -mat_*, -log_view, ...,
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

#endif
