/* sample_steps.c - the steps every sample builder shares (builders.h):
 * the checks of a sample's size, the crack plane of a rotated sample, and
 * the strands crossing it, the notched ones broken. */
#include "geom/builders.h"

#include <math.h>
#include <stddef.h>

#include "netfrac/status.h"

int nf_lattice_check_sample(const nf_lattice_params *p) {
    NF_TRY(nf_lattice_check_orientation(p));
    if (!(isfinite(p->L0) && p->L0 > 0))
        return nf_error(NF_EINVAL, "strand.L0 = %g: must be a finite length > 0", p->L0);
    if (p->layers < 2)
        return nf_error(NF_EINVAL, "network.layers = %lld: must be an integer >= 2",
                        (long long)p->layers);
    if (!(isfinite(p->width_ratio) && p->width_ratio > 0))
        return nf_error(NF_EINVAL, "network.width_ratio = %g: must be finite and > 0",
                        p->width_ratio);
    if (!isfinite(p->angle))
        return nf_error(NF_EINVAL, "network.angle = %g: must be a finite angle [degrees]",
                        p->angle);
    if (!(p->notch >= 0 && p->notch < 1))
        return nf_error(NF_EINVAL, "network.notch = %g: must be in [0, 1)", p->notch);
    /* the sample (up to 2 L0 per layer, w0 = width_ratio h0) and the cell area
     * ~ L0^2 within the floating-point range: lattice coordinates stay finite
     * and their integer row and column indices representable */
    double h = 2.0 * (double)p->layers * p->L0, w = p->width_ratio * h;
    if (!(p->L0 * p->L0 >= 1e-300 && w * h <= 1e300))
        return nf_error(
            NF_EINVAL,
            "strand.L0 = %g with network.layers = %lld and "
            "network.width_ratio = %g: the sample (about %g x %g) is outside the "
            "floating-point range (check strand.L_f, strand.stretch_f, strand.L0)",
            p->L0, (long long)p->layers, p->width_ratio, w, h);
    return NF_OK;
}

double nf_lattice_crack_plane_rotated(const nf_network *net, double eps) {
    const int dim = net->dim;
    double yc = 0.5 * net->h0;
    for (int iter = 0; iter < 20; iter++) {
        double y_on = -INFINITY, y_above = INFINITY;
        for (int64_t v = 0; v < net->n_nodes; v++) {
            double y = net->X[dim * v + 1];
            if (fabs(y - yc) < eps) {
                if (y > y_on) y_on = y;
            } else if (y > yc && y < y_above) {
                y_above = y;
            }
        }
        if (y_on == -INFINITY) break;
        if (y_above == INFINITY) y_above = yc + 2 * eps;
        yc = 0.5 * (y_on + y_above);
    }
    return yc;
}

void nf_lattice_mark_crack(nf_network *net, double x_notch) {
    const int dim = net->dim;
    const double yc = net->y_crack;
    net->n_notched = 0;
    for (int64_t e = 0; e < net->n_strands; e++) {
        const double *a = &net->X[dim * net->ends[2 * e]];
        double v[3];
        nf_network_strand_vector(net, net->X, e, v);
        double by = a[1] + v[1]; /* the far end, unwrapped */
        if ((a[1] < yc) == (by < yc)) continue;
        net->crossing[e] = 1;
        double x = a[0] + (yc - a[1]) / v[1] * v[0];
        if (x < x_notch) {
            net->broken[e] = 1;
            net->n_notched++;
        }
    }
}

int nf_lattice_finish(nf_network **net, double x_notch, nf_network **out) {
    nf_lattice_mark_crack(*net, x_notch);
    int rc = nf_network_prune(net);
    if (rc < 0) {
        nf_network_destroy(net);
        return rc;
    }
    *out = *net;
    *net = NULL;
    return rc;
}
