/* network.c - the network container (network.h): allocation, deep copy and
 * reference strand lengths.
 *
 * Every array is calloc'd, so a fresh network has all roles, levels, broken
 * and crossing flags zero. Failure behaviour: NF_ENOMEM (with a message) and
 * *out = NULL; nothing is leaked.
 */
#include "netfrac/network.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"

int nf_network_create(int dim, int64_t n_nodes, int64_t n_strands, nf_network **out) {
    *out = NULL;
    if ((dim != 2 && dim != 3) || n_nodes < 0 || n_strands < 0)
        return nf_error(NF_EINVAL,
                        "network: dim = %d, nodes = %lld, strands = %lld: need dim 2 or "
                        "3 and counts >= 0",
                        dim, (long long)n_nodes, (long long)n_strands);
    nf_network *net = calloc(1, sizeof *net);
    if (!net) goto oom;
    net->dim = dim;
    net->n_nodes = n_nodes;
    net->n_strands = n_strands;
    /* calloc(0, ..) may return NULL: ask for at least one element */
    size_t nn = (size_t)(n_nodes > 0 ? n_nodes : 1);
    size_t ns = (size_t)(n_strands > 0 ? n_strands : 1);
    net->X = calloc((size_t)dim * nn, sizeof *net->X);
    net->role = calloc(nn, sizeof *net->role);
    net->master = malloc(2 * nn * sizeof *net->master);
    net->ends = calloc(2 * ns, sizeof *net->ends);
    net->level = calloc(ns, sizeof *net->level);
    net->span = malloc(ns * sizeof *net->span);
    net->weight = malloc(ns * sizeof *net->weight);
    net->broken = calloc(ns, sizeof *net->broken);
    net->crossing = calloc(ns, sizeof *net->crossing);
    if (!net->X || !net->role || !net->master || !net->ends || !net->level || !net->span || !net->weight ||
        !net->broken || !net->crossing)
        goto oom;
    for (size_t s = 0; s < ns; s++) net->span[s] = net->weight[s] = 1.0; /* fine strands */
    for (size_t i = 0; i < 2 * nn; i++) net->master[i] = -1;             /* no hanging */
    *out = net;
    return NF_OK;
oom:
    nf_network_destroy(&net);
    return nf_error(NF_ENOMEM, "network: out of memory for %lld nodes and %lld strands",
                    (long long)n_nodes, (long long)n_strands);
}

void nf_network_destroy(nf_network **net) {
    if (!net || !*net) return;
    nf_network *p = *net;
    free(p->X);
    free(p->role);
    free(p->master);
    free(p->ends);
    free(p->level);
    free(p->span);
    free(p->weight);
    free(p->broken);
    free(p->crossing);
    free(p);
    *net = NULL;
}

int nf_network_copy(const nf_network *src, nf_network **out) {
    NF_TRY(nf_network_create(src->dim, src->n_nodes, src->n_strands, out));
    nf_network *d = *out;
    size_t nn = (size_t)src->n_nodes, ns = (size_t)src->n_strands;
    if (nn) {
        memcpy(d->X, src->X, (size_t)src->dim * nn * sizeof *d->X);
        memcpy(d->role, src->role, nn * sizeof *d->role);
        memcpy(d->master, src->master, 2 * nn * sizeof *d->master);
    }
    if (ns) {
        memcpy(d->ends, src->ends, 2 * ns * sizeof *d->ends);
        memcpy(d->level, src->level, ns * sizeof *d->level);
        memcpy(d->span, src->span, ns * sizeof *d->span);
        memcpy(d->weight, src->weight, ns * sizeof *d->weight);
        memcpy(d->broken, src->broken, ns * sizeof *d->broken);
        memcpy(d->crossing, src->crossing, ns * sizeof *d->crossing);
    }
    d->L0 = src->L0;
    d->h0 = src->h0;
    d->w0 = src->w0;
    d->y_crack = src->y_crack;
    d->n_notched = src->n_notched;
    return NF_OK;
}

double nf_network_strand_length0(const nf_network *net, int64_t s) {
    const int dim = net->dim;
    const double *a = net->X + dim * net->ends[2 * s];
    const double *b = net->X + dim * net->ends[2 * s + 1];
    double r2 = 0.0;
    for (int d = 0; d < dim; d++)
        r2 += (b[d] - a[d]) * (b[d] - a[d]);
    return sqrt(r2);
}
