/* bench_common.h - what the benchmark drivers share: the sample of a case
 * built and assembled, with the message on stderr when a step fails. */
#ifndef NETFRAC_BENCH_COMMON_H
#define NETFRAC_BENCH_COMMON_H

#include <stdio.h>

#include "netfrac/assembly.h"
#include "netfrac/coarse.h"
#include "netfrac/config.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

/* The strand of case c (its L0 copied into the lattice), the sample
 * (coarse-grained when c says so) and its system on one thread: 0, or 1
 * after printing the error. */
static inline int bench_system(nf_case *c, nf_strand **law, nf_network **net,
                               nf_system **sys) {
    nf_strand_params sp;
    if (nf_case_strand_params(c, &sp) || nf_strand_create(&sp, law))
        return fprintf(stderr, "%s\n", nf_error_message()), 1;
    nf_strand_info info;
    nf_strand_get_info(*law, &info);
    c->lattice.L0 = info.L0;
    nf_coarse_params cp = c->coarse;
    cp.tip_fraction = c->lattice.notch;
    int rc = nf_sample_build(&c->lattice, c->coarse_mode == NF_COARSE_AUTO ? &cp : NULL,
                             *law, net);
    if (rc || nf_system_create(*net, *law, 1, sys))
        return fprintf(stderr, "%s\n", nf_error_message()), 1;
    return 0;
}

#endif
