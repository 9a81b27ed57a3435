/* converge.c - the large-sample limit of alpha from doubling sizes
 * (converge.h). */
#include "netfrac/converge.h"

#include <math.h>

#include "netfrac/status.h"

/* The largest ratio of successive changes that is extrapolated: 0.75, an
 * order of 0.42 over doublings (a correction of order 1/h0 gives 0.5).
 * Nearer 1 the correction d2 r / (1 - r) grows without bound while the
 * changes themselves hardly shrink: the sizes are not in the asymptotic
 * range, and a Richardson limit from them is a guess. */
#define RICHARDSON_MAX_RATIO 0.75

const char *nf_converge_model_name(nf_converge_model m) {
    switch (m) {
    case NF_CONVERGE_LAST:
        return "last size";
    case NF_CONVERGE_RICHARDSON:
        return "Richardson in 1/h0";
    default:
        return "none";
    }
}

int nf_converge_limit_of(const double *h0, const double *alpha, int64_t n, double tol,
                         double layout_err, nf_converge_limit *out) {
    *out = (nf_converge_limit){.model = NF_CONVERGE_NONE, .alpha_limit = NAN,
                               .alpha_limit_err = NAN, .extrapolation_err = NAN,
                               .order = NAN, .last_change = NAN,
                               .previous_change = NAN, .converged = 0};
    if (!(tol > 0.0) || !(layout_err >= 0.0) || !isfinite(layout_err))
        return nf_error(NF_EINVAL,
                        "converge: tol = %g, layout error = %g (expected > 0, "
                        ">= 0)",
                        tol, layout_err);
    for (int64_t i = 0; i < n; i++) {
        if (!isfinite(h0[i]) || !(h0[i] > 0.0) || !isfinite(alpha[i]) ||
            (i > 0 && !(h0[i] > h0[i - 1])))
            return nf_error(NF_EINVAL,
                            "converge: size %lld: h0 = %g, alpha = %g (expected finite, "
                            "h0 > 0 and increasing)",
                            (long long)i + 1, h0[i], alpha[i]);
    }
    if (n < 2) return NF_OK;
    const double a3 = alpha[n - 1], a2 = alpha[n - 2], d2 = a3 - a2;
    out->last_change = d2 / a3;
    if (n >= 3) out->previous_change = (a2 - alpha[n - 3]) / a2;
    out->converged =
        n >= 3 && fabs(d2) <= tol * fabs(a3) && fabs(a2 - alpha[n - 3]) <= tol * fabs(a2);
    out->model = NF_CONVERGE_LAST;
    out->alpha_limit = a3;
    out->extrapolation_err = fabs(d2);
    if (n >= 3) {
        const double d1 = a2 - alpha[n - 3];
        const double q = h0[n - 1] / h0[n - 2], q1 = h0[n - 2] / h0[n - 3];
        const double r = d1 != 0.0 ? d2 / d1 : NAN;
        if (fabs(q - q1) <= 1e-9 * q && r > 0.0 && r <= RICHARDSON_MAX_RATIO) {
            out->model = NF_CONVERGE_RICHARDSON;
            out->order = -log(r) / log(q);
            out->alpha_limit = a3 + d2 * r / (1.0 - r);
            out->extrapolation_err = fmax(fabs(out->alpha_limit - a3), fabs(d2));
        } else if (r > RICHARDSON_MAX_RATIO && r < 1.0) {
            /* contracting too slowly to extrapolate: what the geometric series
               of the changes still holds is the error */
            out->extrapolation_err = fabs(d2) * r / (1.0 - r);
        }
    }
    out->alpha_limit_err = out->extrapolation_err + layout_err;
    return NF_OK;
}
