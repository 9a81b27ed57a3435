/* solver.h - controls of the equilibrium solver and the load stepping
 * (case file section [solver]; methods.md §4). */
#ifndef NETFRAC_SOLVER_H
#define NETFRAC_SOLVER_H

#include <stdint.h>

typedef struct nf_solver_params {
    double newton_tol;        /* stop when max|dx| < newton_tol * L0 [-] */
    double residual_tol;      /* ... and max|F| < residual_tol * f_f [-] */
    int64_t max_newton;       /* Newton iterations per load step before a cut */
    double dh_initial;        /* first load step / h0 [-] */
    double dh_max;            /* largest load step / h0 [-] */
    double dh_min;            /* smallest load step / h0 before giving up [-] */
    double hc_tol;            /* relative tolerance on h_c [-] */
    double h_max_over_h0;     /* give up if no rupture below this stretch [-] */
    int64_t threads;          /* worker threads for assembly/BLAS (0 = all cores) */
    double checkpoint_every;  /* netfrac run: wall time between checkpoints [s]; 0 = only
                                 on SIGTERM/SIGINT (puretest.h) */
    int backend;              /* NF_BACKEND_CHOLMOD | NF_BACKEND_PETSC */
    int petsc_solver;         /* NF_PETSC_DIRECT (MUMPS) | NF_PETSC_ITERATIVE (CG+GAMG) */
    char petsc_options[1024]; /* extra PETSc options, "-ksp_rtol 1e-12 ..." */
} nf_solver_params;

/* Who solves one equilibrium: CHOLMOD in this process, or PETSc over the
 * ranks of MPI_COMM_WORLD (petsc_backend.h). */
enum { NF_BACKEND_CHOLMOD = 0, NF_BACKEND_PETSC = 1 };
enum { NF_PETSC_DIRECT = 0, NF_PETSC_ITERATIVE = 1 };

/* The defaults documented in the README. */
void nf_solver_params_default(nf_solver_params *p);

#endif
