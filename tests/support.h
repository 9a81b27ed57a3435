/* support.h - what several test programs share: a closeness assertion and
 * the small cases of the protocol tests. Include after <cmocka.h>. Every
 * function is static inline: a test that does not use one compiles it away.
 */
#ifndef NETFRAC_TESTS_SUPPORT_H
#define NETFRAC_TESTS_SUPPORT_H

#include <math.h>

#include "netfrac/config.h"
#include "netfrac/status.h"
#include "netfrac/strand.h"

/* |a - b| <= tol, with the values in the failure message (this cmocka has no
 * assert_near). */
#define assert_near(a, b, tol)                                                           \
    do {                                                                                 \
        double a_ = (a), b_ = (b);                                                       \
        if (!(fabs(a_ - b_) <= (tol)))                                                   \
            fail_msg("%s = %.17g, expected %.17g (tol %g)", #a, a_, b_, (double)(tol));  \
    } while (0)

/* The default case on a sample of kind with layers layers. */
static inline void kind_case(nf_case *c, nf_lattice_kind kind, int64_t layers) {
    nf_case_default(c);
    c->lattice.kind = kind;
    c->lattice.layers = layers;
}

/* The default case on a small sample of kind, one thread. */
static inline void small_case(nf_case *c, nf_lattice_kind kind, int64_t layers,
                              double nonlin) {
    kind_case(c, kind, layers);
    c->strand.nonlinearity = nonlin;
    c->solver.threads = 1;
}

/* The strand of case c, its L0 copied into the lattice (fails the test if
 * the law cannot be made). */
static inline nf_strand *case_law(nf_case *c) {
    nf_strand_params p;
    assert_int_equal(nf_case_strand_params(c, &p), NF_OK);
    nf_strand *s = NULL;
    int rc = nf_strand_create(&p, &s);
    if (rc != NF_OK) fail_msg("%s", nf_error_message());
    nf_strand_info info;
    nf_strand_get_info(s, &info);
    c->lattice.L0 = info.L0;
    return s;
}

#endif
