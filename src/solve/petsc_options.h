/* petsc_options.h - the PETSc options a case file may give
 * (solver.petsc_options; doc/cluster.md).
 *
 * A case file (or a sweep's base case, or --set) is data, not a program. PETSc's
 * option database can start a debugger on a path (-start_in_debugger,
 * -on_error_attach_debugger), read another options file (-options_file) and write
 * anywhere (-log_view :/path, any -*_view or -*_monitor with a viewer). So the case
 * key accepts only a reviewed set of solver and preconditioner options, each with a
 * plain value ([A-Za-z0-9_.+-], no ':' or '/', so no viewer or file), and refuses
 * the rest by name. Options typed on the command line after the case keys are the
 * user's own and are passed to PETSc unchanged.
 *
 * The check needs no PETSc: it runs at parse time in every build. */
#ifndef NETFRAC_PETSC_OPTIONS_H
#define NETFRAC_PETSC_OPTIONS_H

#include <stddef.h>

#include "netfrac/solver.h"

/* 0 if every word of text (options separated by blanks, each followed by at most
 * one value) is allowed; otherwise -1 with why (size n) naming the first refused
 * word and what is allowed. */
int nf_petsc_options_check(const char *text, char *why, size_t n);

/* The allowed option names as one line ("-ksp_type, -ksp_rtol, ..., -mat_mumps_icntl_N"),
 * for messages and documentation. */
const char *nf_petsc_options_allowed(void);

/* PetscInitialize once, with the case's petsc_options (sp) and the command
 * line's (petsc_runtime.c; later words win); NF_OK if PETSc runs already.
 * Only in a build with PETSc. */
int nf__petsc_initialise(const nf_solver_params *sp);

#endif
