/* linsolve.h - the sparse symmetric solver behind Newton: CHOLMOD's
 * Cholesky factorisation, analysed once per sparsity pattern and refactored
 * numerically at every iteration (methods.md §4). The CHOLMOD state lives
 * behind this one opaque handle.
 *
 * The factorisation is forced to LL' (final_ll), so an indefinite matrix
 * is reported instead of silently factored as LDL'. Not positive definite is
 * an outcome (posdef = 0), not an error. */
#ifndef NETFRAC_LINSOLVE_H
#define NETFRAC_LINSOLVE_H

#include <stdint.h>

typedef struct nf_linsolve nf_linsolve;

/* Analyse the pattern of an n x n symmetric matrix given by its upper
 * triangle in CSC (Ap size n+1, Ai size Ap[n]); Ax is where the values will
 * be (read at each factor call; not owned). */
int nf_linsolve_create(int64_t n, const int64_t *Ap, const int64_t *Ai, double *Ax,
                       nf_linsolve **out);
void nf_linsolve_destroy(nf_linsolve **ls);

/* Factorise A + shift*I numerically. *posdef = 1 on success, 0 if the matrix
 * is not positive definite (then the factor must not be used). NF_ENOMEM or
 * NF_ESOLVER (CHOLMOD failure) otherwise. */
int nf_linsolve_factor(nf_linsolve *ls, double shift, int *posdef);

/* x = (A + shift I)^{-1} b with the last good factorisation (b, x size n;
 * may alias). */
int nf_linsolve_solve(nf_linsolve *ls, const double *b, double *x);

/* 1 (the default): CHOLMOD's per-supernode OpenMP regions run inline on the
 * calling thread; 0: as CHOLMOD opens them (linsolve.c; for benchmarks). */
void nf__linsolve_inline_openmp(int on);
/* OpenMP regions of CHOLMOD this thread has run inline so far. */
int64_t nf__linsolve_inlined_regions(void);
/* Nonzeros in the factor (fill), and the ordering method CHOLMOD chose. */
int64_t nf_linsolve_factor_nnz(const nf_linsolve *ls);
const char *nf_linsolve_ordering(const nf_linsolve *ls);
/* The flop count of one numeric factorisation, from the analysis (CHOLMOD's
 * count for LL'). */
double nf_linsolve_factor_flops(const nf_linsolve *ls);

#endif
