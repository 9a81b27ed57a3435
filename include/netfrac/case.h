/* case.h - the case: every input of one run as a plain struct, what the
 * protocols (puretest.h, decay.h) take. Reading it from a case file and
 * --set overrides, its validation, defaults and echo are config.h's. */
#ifndef NETFRAC_CASE_H
#define NETFRAC_CASE_H

#include <stdint.h>

#include "netfrac/coarse.h"
#include "netfrac/lattice.h"
#include "netfrac/path.h"
#include "netfrac/solver.h"
#include "netfrac/strand.h"

#define NF_CASE_KEYS_MAX 64 /* room in nf_case.given; the table has fewer keys */

/* [decay]: controls of the post-rupture force-decay protocol (decay.h,
 * methods.md §6), relative to L_f, f_f and the bridging strand. */
typedef struct nf_decay_params {
    double stiffness;    /* spring k / dF/dL of the bridging strand at h_c [-] */
    double force_tol;    /* stop when the spring force < force_tol * f_f [-] */
    double max_distance; /* ... or the strand ends are max_distance * L_f apart [-] */
    double df_max;       /* target force change per step / max(F, 0.05 f_f) [-] */
    double step_max;     /* largest step of the spring's rest length / L_f [-] */
    double step_min;     /* smallest step / L_f before giving up [-] */
} nf_decay_params;

typedef struct nf_case {
    char name[256];               /* [case] name: label for outputs */
    nf_strand_params strand;      /* [strand] */
    char table_path[NF_PATH_MAX]; /* strand.table, resolved against the case dir */
    nf_lattice_params lattice;    /* [network]; lattice.L0 is filled from the strand */
    nf_solver_params solver;      /* [solver] */
    int64_t write_curves;         /* [output] curves = true|false */
    int64_t write_vtk;            /* [output] vtk = true|false */
    /* 1 = key i of the table was set explicitly (file or --set); drives the
     * default resolution of [strand] (see nf_case_strand_params). */
    unsigned char given[NF_CASE_KEYS_MAX];
    nf_decay_params decay;   /* [decay] */
    int coarse_mode;         /* [network] coarse: NF_COARSE_OFF | NF_COARSE_AUTO */
    nf_coarse_params coarse; /* [network] coarse_* (coarse.h) */
} nf_case;

enum { NF_COARSE_OFF = 0, NF_COARSE_AUTO = 1 };

#endif
