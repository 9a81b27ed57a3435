/* puretest.h - the pure-shear fracture test (methods.md §3): the notched
 * sample is loaded to the critical height h_c at which the first strand
 * reaches L_f; the un-notched twin is loaded to h_c and its work per unit
 * width is the intrinsic fracture energy gamma0. */
#ifndef NETFRAC_PURETEST_H
#define NETFRAC_PURETEST_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "netfrac/case.h"
#include "netfrac/newton.h"
#include "netfrac/strand.h"

/* How a test ended. > 0: an answer; < 0: no answer (the message says why). */
typedef enum nf_outcome {
    NF_OUTCOME_NONE = 0,
    NF_OUTCOME_RUPTURE = 1,                /* h_c located to solver.hc_tol */
    NF_OUTCOME_BROKEN_AT_H0 = 2,           /* prestressed notch already breaks at h0 */
    NF_OUTCOME_NO_RUPTURE = -1,            /* reached solver.h_max_over_h0 intact */
    NF_OUTCOME_DIVERGED = -2,              /* load step cut below solver.dh_min */
    NF_OUTCOME_NO_STABLE_MINIMUM = -3,     /* could not reach a positive definite state */
    NF_OUTCOME_FINE_REGION_TOO_SMALL = -4, /* coarse strands near L_f (coarse = auto) */
    NF_OUTCOME_INTERRUPTED = -5 /* stopped on request; a checkpoint was written */
} nf_outcome;
const char *nf_outcome_name(int outcome);

/* A growing table of loading states. Columns: h [length], force [force]
 * (total on the top grip), s = force/section [force/length^(d-1)] (section
 * w0 in 2D, w0 t0 in 3D), stretch_max =
 * longest intact strand / L_f [-]. */
typedef struct nf_curve {
    int64_t n, cap;
    double *h, *force, *s, *stretch_max; /* size cap each */
} nf_curve;
int nf_curve_push(nf_curve *c, double h, double force, double s, double stretch_max);
void nf_curve_free(nf_curve *c);

/* nf_solver_stats (work counters, timings) is in newton.h. */

typedef struct nf_puretest_result {
    int outcome;       /* nf_outcome */
    char message[512]; /* human-readable outcome detail */
    /* sample */
    int64_t nodes, strands, dofs, notched_strands;
    double h0, w0, t0;   /* height, width, thickness (3D; 0 in 2D) [length] */
    double section;      /* crack-plane reference area: w0 (2D), w0 t0 (3D) */
    double M, M_counted; /* [1/length] closed form, counted */
    /* notched sample */
    double h_c, h_c_over_h0;       /* critical height [length] */
    double h_c_rel_uncertainty;    /* bracket width / h_c at the end */
    int64_t critical_strand;       /* index of the first strand to reach L_f */
    double critical_x, critical_y; /* its midpoint in the reference [length] */
    double coarse_stretch_max;     /* longest coarse strand (L/m)/L_f at h_c [-] */
    double coarse_fine_radius;     /* fine region used (coarse = auto) [L0]; NAN if off */
    double coarse_level_width;     /* level width used (coarse = auto); NAN if off */
    double coarse_band_along;      /* bands used, along / across (coarse = auto; 0: */
    double coarse_band_across;     /* none) [R_l]; NAN if off */
    /* un-notched sample */
    double gamma0;            /* (U(h_c) - U(h0))/section [force/length^(d-2)] */
    double gamma0_integrated; /* trapezoid of s dh, a check [force/length] */
    double gamma0_cell;       /* periodic unit cell: h0 * W(h_c/h0) */
    /* the law */
    double U_strand, gamma0_over_M, alpha, lake_thomas_ratio;
    nf_solver_stats notched_stats, unnotched_stats;
    double wall_time_s;
} nf_puretest_result;

/* A state of a sample: its network (an owned copy, broken flags as at that
 * state), node positions (size dim*n_nodes [length]) and grip height h. */
typedef struct nf_state {
    nf_network *net;
    double *x;
    double h;
} nf_state;
void nf_state_free(nf_state *st);

/* Progress callback: phase ("notched", "un-notched"), current h/h0, and the
 * longest strand / L_f. May be NULL. Called from the calling thread. */
typedef void (*nf_progress_fn)(void *ctx, const char *phase, double h_over_h0,
                               double stretch_max);

/* Run both samples. Returns NF_OK when the test ran (look at r->outcome),
 * negative on an error (out of memory, internal). Curves may be NULL.
 * critical (may be NULL) receives the notched sample at h_c (the bracket
 * state whose critical strand has just reached L_f) when the outcome is
 * NF_OUTCOME_RUPTURE; it is left empty otherwise. */
int nf_puretest_run(const nf_case *c, const nf_strand *s, nf_puretest_result *r,
                    nf_curve *notched, nf_curve *unnotched, nf_state *critical,
                    nf_progress_fn progress, void *ctx);

/* Checkpoints (methods.md §3). Between load steps and between the
 * iterations that locate h_c, the test writes DIR/checkpoint.bin (a
 * temporary renamed into place, so the file is always whole) every every_s
 * seconds of wall time, and when *stop is nonzero it writes one and ends
 * with NF_OUTCOME_INTERRUPTED. The file holds everything that decides the
 * path from there (the sample's states and history, the load step, the
 * curves, the work counters, Newton's memory, the notched results once the
 * un-notched phase runs), so a run resumed from it gives bit for bit the
 * result of an uninterrupted run (with the same number of threads: the
 * energy sums are reduced over them). It is refused (NF_EINVAL) when it was
 * written for another case (case_hash: every key that can change the
 * result; the netfrac version; the strand table's size and time) or sample size, or is
 * truncated or corrupt (size, checksum). CHOLMOD backend only. */
#define NF_CHECKPOINT_FILE "checkpoint.bin"
typedef struct nf_checkpoint {
    const char *dir;             /* DIR of DIR/checkpoint.bin (must exist) */
    uint64_t case_hash;          /* nf_case_hash (config.h) of the case: every key
                                    that can change the result (0: none, then
                                    only the version, the strand table and the
                                    sample size are checked) */
    double every_s;              /* wall time between checkpoints [s]; 0: only
                                    on *stop */
    int resume;                  /* continue from DIR/checkpoint.bin if it exists
                                    (else start from the beginning) */
    volatile sig_atomic_t *stop; /* may be NULL; set by a signal handler */
    int64_t stop_after_steps;    /* test hook: as if *stop were set once both
                                    samples' load steps reach this (and this
                                    call has taken one); 0 off */
    /* out */
    int resumed;               /* 1: continued from a checkpoint */
    const char *resumed_phase; /* "notched sample", "notched sample, locating
                                  h_c,", "un-notched sample" */
    double resumed_h_over_h0;  /* where it continued */
    int64_t resumed_threads;   /* threads of the run that wrote it */
    int64_t written;           /* checkpoints written by this call */
} nf_checkpoint;

/* nf_puretest_run with checkpoints (ck may be NULL: none). */
int nf_puretest_run_checkpointed(const nf_case *c, const nf_strand *s,
                                 nf_puretest_result *r, nf_curve *notched,
                                 nf_curve *unnotched, nf_state *critical,
                                 nf_progress_fn progress, void *ctx, nf_checkpoint *ck);

/* Remove DIR/checkpoint.bin if it exists (a run that ended). */
int nf_checkpoint_remove(const char *dir);

/* The un-notched sample alone, loaded from h0 to h_stop_over_h0 * h0, its
 * states appended to curve (h, force, s, stretch_max); nothing breaks.
 * Returns NF_OK with *outcome = 1 when h_stop was reached or a negative
 * nf_outcome with msg; negative on an error. */
int nf_puretest_unnotched(const nf_case *c, const nf_strand *law, double h_stop_over_h0,
                          nf_curve *curve, int *outcome, char *msg, size_t msg_len);

/* The un-notched sample loaded through the stretches lambda (size n,
 * increasing, >= 1), an equilibrium at each; s[i] = grip force / w0 there
 * [force/length]. *outcome = 1 when all were reached, else a negative
 * nf_outcome with msg; negative return on an error. */
int nf_puretest_unnotched_at(const nf_case *c, const nf_strand *law, const double *lambda,
                             int64_t n, double *s, int *outcome, char *msg,
                             size_t msg_len);

#endif
