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
 * Equivalent strands. In 3D the crack front holds several strands
 * equivalent to the bridging one (its images under the z-translation of a
 * periodic slab or the mirror z -> -z): they reach L_f together, and
 * gamma0/M is the energy per strand when the whole front advances. Every
 * intact fine strand that is such an image (the same reference x, y of its
 * midpoint and of its end-to-end vector) and whose length at h_c is within
 * NF_DECAY_EQUIVALENT_TOL * L_f of the bridging strand's gets its own
 * spring; all are lengthened together, and the energies are per strand
 * (total / n_springs). In 2D n_springs = 1.
 *
 * Energy bookkeeping: at every equilibrium dU_net/dD = -F (U_net: the strand
 * energy of the network without the spring), so U_net(start) - U_net(end) =
 * the area (per strand: the springs' total work / n_springs, each spring's
 * F dD by the trapezoid rule) is checked against it.
 *
 * Conventions: lengths [length], forces [force], energies [force*length];
 * the controls in nf_decay_params (case.h, section [decay]) are relative
 * to L_f, f_f and the bridging strand's stiffness. Not reaching the force
 * tolerance is an outcome (nf_decay_end), not an error.
 */
#ifndef NETFRAC_DECAY_H
#define NETFRAC_DECAY_H

#include <stdint.h>

#include "netfrac/case.h"
#include "netfrac/newton.h"
#include "netfrac/puretest.h"
#include "netfrac/strand.h"

/* The energy balance |U_net drop - area| / area must stay below this; a run
 * reports its error and whether it held (the trapezoid error of a curve
 * resolved to decay.df_max is ~1e-5). */
#define NF_DECAY_BALANCE_TOL 1e-3

/* An image of the bridging strand is equivalent to it when |L - L_c| <= this
 * * L_f at h_c: symmetric images agree to the Newton tolerance (~1e-10 L0);
 * in the measured 3D cases the nearest strand that is not an image differs by
 * >= 5e-3 L_f (methods.md §6). */
#define NF_DECAY_EQUIVALENT_TOL 1e-6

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
 * the strand ends [length] and F = spring tension [force], each the mean
 * over the springs; U_net = strand energy of the network [force*length],
 * U_all = U_net + the springs' energy (totals); rest = the bridging strand's
 * spring's rest length [length]; stretch_max = longest intact fine strand /
 * L_f [-]; work = the springs' work so far per strand [force*length];
 * spread = max over the springs of |D_q - D| [length] (0 while they stay
 * equivalent). */
typedef struct nf_decay_curve {
    int64_t n, cap;
    double *D, *F, *U_net, *U_all, *rest, *stretch_max; /* size cap each */
    double *work, *spread;                              /* size cap each */
} nf_decay_curve;
void nf_decay_curve_free(nf_decay_curve *c);

typedef struct nf_decay_result {
    int end;                  /* nf_decay_end */
    char message[512];        /* human-readable detail of the end */
    int64_t strand;           /* the bridging strand (index in the critical network) */
    int64_t node_i, node_j;   /* its ends */
    int64_t n_springs;        /* strands equivalent to it (itself included),
                                 each replaced by a spring; 1 in 2D */
    double h;                 /* frozen grip height [length] */
    double L_start;           /* its length at h_c [length] (L_f to solver.hc_tol) */
    double f_start;           /* its force there [force] */
    double k_strand;          /* its stiffness dF/dL there [force/length] */
    double k_spring;          /* the spring's stiffness [force/length] */
    double U_strand;          /* int_{L0}^{L_f} f dL (nf_strand_get_info) */
    double u_start;           /* the strand's stored energy u(L_start) */
    double U_nonlocal;        /* the springs' work per strand: sum_q trapezoid
                                 of F_q dD_q / n_springs */
    double U_net_drop;        /* (U_net(first) - U_net(last)) / n_springs */
    double balance_error;     /* |U_net_drop - U_nonlocal| / |U_nonlocal| */
    double end_distance;      /* D where F first reaches force_tol f_f (linear
                                 interpolation), NAN if not reached [length] */
    double relaxation_length; /* end_distance - L_f [length] */
    double D_last, F_last;    /* the last recorded state */
    double stretch_max_other; /* longest other fine strand / L_f over the decay */
    double D_spread;          /* largest |D_q - D| over the decay [length] */
    double U_intact;          /* total strand energy at h_c, strand intact */
    double U_cut;             /* ... after the spring is removed from the last
                                 state and the network relaxes (NAN if that
                                 found no stable minimum) */
    double U_release_direct;  /* (U_intact - sum_q u(L_q) - U_cut) / n_springs:
                                 the nonlocal release per strand of a full
                                 relaxation [force*length] */
    int64_t steps;            /* accepted decay steps */
    int64_t rejected;         /* steps retried smaller (force change or Newton) */
    nf_solver_stats stats;    /* Newton work of the decay */
    double wall_time_s;
} nf_decay_result;

/* Run the protocol on the notched sample at h_c (critical, as returned by
 * nf_puretest_run) for its bridging strand `strand` (r->critical_strand)
 * and the strands equivalent to it.
 * critical is not modified (the protocol works on a copy). curve (may be
 * NULL) is overwritten with the recorded states. Returns NF_OK when the
 * protocol ran (see r->end), NF_EINVAL for a bad strand index or parameters,
 * NF_ENOMEM, NF_ESOLVER. */
int nf_decay_run(const nf_state *critical, int64_t strand, const nf_strand *law,
                 const nf_case *c, nf_decay_result *r, nf_decay_curve *curve);

#endif
