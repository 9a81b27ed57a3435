/* decay.h - the post-rupture force-decay protocol (methods.md §6): where
 * the fracture energy comes from.
 *
 * At h_c, with the grip frozen, the bridging strand is replaced by a stiff
 * linear spring that holds its two ends at their distance D = L_c (~ L_f)
 * with the strand's force; the spring's rest length is then lengthened step
 * by step, each state re-equilibrated, and the pair of opposite forces F it
 * carries is recorded against D until F falls below decay.force_tol * f_f
 * (or D reaches decay.max_distance * L_f). The area under F(D) is the energy
 * the network releases nonlocally, U_nonlocal; the strand's own U_strand is
 * the local part. Paper: U_strand + U_nonlocal ~ gamma0/M, and D ends near
 * (n_loop - 1) L_f.
 *
 * Energy bookkeeping: at every equilibrium dU_net/dD = -F (U_net: the strand
 * energy of the network without the spring), so U_net(start) - U_net(end) =
 * the area; the trapezoid rule on the recorded curve is checked against it.
 *
 * Conventions: lengths [length], forces [force], energies [force*length];
 * the controls in nf_decay_params (config.h, section [decay]) are relative
 * to L_f, f_f and the bridging strand's stiffness. Not reaching the force
 * tolerance is an outcome (nf_decay_end), not an error.
 */
#ifndef NETFRAC_DECAY_H
#define NETFRAC_DECAY_H

#include <stdint.h>

#include "netfrac/config.h"
#include "netfrac/newton.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

/* The energy balance |U_net drop - area| / area must stay below this; a run
 * reports its error and whether it held (the trapezoid error of a curve
 * resolved to decay.df_max is ~1e-5). */
#define NF_DECAY_BALANCE_TOL 1e-3

/* How the decay ended. > 0: a curve; < 0: no curve (the message says why). */
typedef enum nf_decay_end {
    NF_DECAY_NONE = 0,
    NF_DECAY_FORCE_TOL = 1,         /* F fell below decay.force_tol * f_f */
    NF_DECAY_MAX_DISTANCE = 2,      /* D reached decay.max_distance * L_f first */
    NF_DECAY_DIVERGED = -1,         /* step cut below decay.step_min */
    NF_DECAY_NO_STABLE_MINIMUM = -2 /* Newton found no stable minimum */
} nf_decay_end;
const char *nf_decay_end_name(int end);

/* The recorded curve, one row per equilibrium. Columns: D = distance between
 * the strand ends [length], F = spring tension [force], U_net = strand energy
 * of the network [force*length], U_all = U_net + spring energy, rest = the
 * spring's rest length [length], stretch_max = longest other intact fine
 * strand / L_f [-]. */
typedef struct nf_decay_curve {
    int64_t n, cap;
    double *D, *F, *U_net, *U_all, *rest, *stretch_max; /* size cap each */
} nf_decay_curve;
void nf_decay_curve_free(nf_decay_curve *c);

typedef struct nf_decay_result {
    int end;                  /* nf_decay_end */
    char message[512];        /* human-readable detail of the end */
    int64_t strand;           /* the bridging strand (index in the critical network) */
    int64_t node_i, node_j;   /* its ends */
    double h;                 /* frozen grip height [length] */
    double L_start;           /* its length at h_c [length] (L_f to solver.hc_tol) */
    double f_start;           /* its force there [force] */
    double k_strand;          /* its stiffness dF/dL there [force/length] */
    double k_spring;          /* the spring's stiffness [force/length] */
    double U_strand;          /* int_{L0}^{L_f} f dL (nf_strand_get_info) */
    double u_start;           /* the strand's stored energy u(L_start) */
    double U_nonlocal;        /* trapezoid area under F(D) over the curve */
    double U_net_drop;        /* U_net(first) - U_net(last) */
    double balance_error;     /* |U_net_drop - U_nonlocal| / |U_nonlocal| */
    double end_distance;      /* D where F first reaches force_tol f_f (linear
                                 interpolation), NAN if not reached [length] */
    double relaxation_length; /* end_distance - L_f [length] */
    double D_last, F_last;    /* the last recorded state */
    double stretch_max_other; /* longest other fine strand / L_f over the decay */
    double U_intact;          /* total strand energy at h_c, strand intact */
    double U_cut;             /* ... after the spring is removed from the last
                                 state and the network relaxes (NAN if that
                                 found no stable minimum) */
    double U_release_direct;  /* U_intact - u_start - U_cut: the nonlocal
                               release of a full relaxation [force*length] */
    int64_t steps;            /* accepted decay steps */
    int64_t rejected;         /* steps retried smaller (force change or Newton) */
    nf_solver_stats stats;    /* Newton work of the decay */
    double wall_time_s;
} nf_decay_result;

/* Run the protocol on the notched sample at h_c (critical, as returned by
 * nf_puretest_run) for its bridging strand `strand` (r->critical_strand).
 * critical is not modified (the protocol works on a copy). curve (may be
 * NULL) is overwritten with the recorded states. Returns NF_OK when the
 * protocol ran (see r->end), NF_EINVAL for a bad strand index or parameters,
 * NF_ENOMEM, NF_ESOLVER. */
int nf_decay_run(const nf_state *critical, int64_t strand, const nf_strand *law,
                 const nf_case *c, nf_decay_result *r, nf_decay_curve *curve);

/* Write DIR/decay.csv (the curve), DIR/case.ini (the echo), DIR/decay.png
 * and DIR/decay.svg (the figure) and DIR/results.json ({"netfrac", "command":
 * "decay", "case", "derived", "results": U_strand, U_nonlocal, U_total =
 * their sum, gamma0_over_M, relative_difference, end_distance_over_Lf,
 * relaxation_length_over_Lf, n_loop, spring stiffness, energy balance,
 * steps, ... and the pure-shear summary}). Temporary names, renamed when
 * all are complete (results.json last); a failure leaves none of them.
 * NF_EIO naming the path, NF_ENOMEM. */
int nf_decay_write(const char *dir, const nf_case *c, const nf_strand *law,
                   const nf_puretest_result *pt, const nf_decay_result *r,
                   const nf_decay_curve *curve);

#endif
