/* network.c - the network container (network.h): allocation, deep copy,
 * strand vectors and pruning.
 *
 * Pruning (nf_network_prune): free nodes (no role, not a master of a hanging
 * node) with fewer than 2 intact strands are removed, repeatedly;
 * then nodes with no path of intact strands to a BOTTOM or TOP node. Only
 * degree < 2 is pruned (degree-2 kinks stay). Strands with a removed end go
 * too (a notched strand included). Nodes are renumbered compactly, in their
 * old order.
 *
 * Every array is calloc'd, so a fresh network has all roles, levels, broken
 * and crossing flags zero. Failure behaviour: NF_ENOMEM (with a message) and
 * *out = NULL; nothing is leaked.
 */
#include "netfrac/network.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geom/builders.h"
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
    if (!net->X || !net->role || !net->master || !net->ends || !net->level ||
        !net->span || !net->weight || !net->broken || !net->crossing)
        goto oom;
    for (size_t s = 0; s < ns; s++)
        net->span[s] = net->weight[s] = 1.0; /* fine strands */
    for (size_t i = 0; i < 2 * nn; i++)
        net->master[i] = -1; /* no hanging */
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
    free(p->offset);
    free(p);
    *net = NULL;
}

void nf__network_copy_strands(nf_network *d, const nf_network *src) {
    const size_t ns = (size_t)src->n_strands;
    memcpy(d->ends, src->ends, 2 * ns * sizeof *d->ends);
    memcpy(d->level, src->level, ns * sizeof *d->level);
    memcpy(d->span, src->span, ns * sizeof *d->span);
    memcpy(d->weight, src->weight, ns * sizeof *d->weight);
    memcpy(d->broken, src->broken, ns * sizeof *d->broken);
    memcpy(d->crossing, src->crossing, ns * sizeof *d->crossing);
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
    if (ns) nf__network_copy_strands(d, src);
    if (src->offset) {
        if (nf_network_offsets_alloc(d) < 0) {
            nf_network_destroy(out);
            return NF_ENOMEM;
        }
        memcpy(d->offset, src->offset, (size_t)src->dim * ns * sizeof *d->offset);
    }
    d->L0 = src->L0;
    d->h0 = src->h0;
    d->w0 = src->w0;
    d->t0 = src->t0;
    d->z_periodic = src->z_periodic;
    d->y_crack = src->y_crack;
    d->n_notched = src->n_notched;
    return NF_OK;
}

int nf_network_offsets_alloc(nf_network *net) {
    if (net->offset) return NF_OK;
    size_t ns = (size_t)(net->n_strands > 0 ? net->n_strands : 1);
    net->offset = calloc((size_t)net->dim * ns, sizeof *net->offset);
    if (!net->offset)
        return nf_error(NF_ENOMEM, "network: out of memory for %lld strand offsets",
                        (long long)net->n_strands);
    return NF_OK;
}

double nf_network_strand_vector(const nf_network *net, const double *x, int64_t s,
                                double *v) {
    const int dim = net->dim;
    const double *a = x + dim * net->ends[2 * s];
    const double *b = x + dim * net->ends[2 * s + 1];
    const double *o = net->offset ? net->offset + dim * s : NULL;
    double r2 = 0.0;
    for (int d = 0; d < dim; d++) {
        v[d] = b[d] - a[d] + (o ? o[d] : 0.0);
        r2 += v[d] * v[d];
    }
    return sqrt(r2);
}

double nf_network_strand_length0(const nf_network *net, int64_t s) {
    double v[3];
    return nf_network_strand_vector(net, net->X, s, v);
}

double nf_network_section(const nf_network *net) {
    return net->dim == 3 ? net->w0 * net->t0 : net->w0;
}

/* The nodes nf_network_prune keeps: alive[v] = 1. NF_OK or NF_ENOMEM. */
static int prune(const nf_network *net, uint8_t *alive) {
    const int64_t n = net->n_nodes, m = net->n_strands;
    int rc = NF_OK;
    int64_t *off = calloc((size_t)n + 1, sizeof *off);
    int64_t *adj = malloc((size_t)(2 * m + 1) * sizeof *adj);
    int64_t *deg = calloc((size_t)n + 1, sizeof *deg);
    int64_t *queue = malloc((size_t)(n + 1) * sizeof *queue);
    if (!off || !adj || !deg || !queue) {
        rc = nf_error(NF_ENOMEM, "network: out of memory pruning %lld nodes",
                      (long long)n);
        goto done;
    }
    /* adjacency of intact strands (CSR) */
    for (int64_t s = 0; s < m; s++)
        if (!net->broken[s]) {
            off[net->ends[2 * s] + 1]++;
            off[net->ends[2 * s + 1] + 1]++;
        }
    for (int64_t v = 0; v < n; v++)
        off[v + 1] += off[v];
    for (int64_t s = 0; s < m; s++)
        if (!net->broken[s]) {
            int64_t a = net->ends[2 * s], b = net->ends[2 * s + 1];
            adj[off[a] + deg[a]++] = b;
            adj[off[b] + deg[b]++] = a;
        }
    /* dangling free nodes, repeatedly */
    int64_t head = 0, tail = 0;
    /* a master of a hanging node carries the hanging node's strands: it
       counts as held (like a node with a role) */
    uint8_t *held = calloc((size_t)n + 1, 1);
    if (!held) {
        rc = nf_error(NF_ENOMEM, "network: out of memory pruning %lld nodes",
                      (long long)n);
        goto done;
    }
    for (int64_t v = 0; v < n; v++) /* 1: has a role, 3: is a master */
        if (net->master[2 * v] >= 0)
            held[net->master[2 * v]] = held[net->master[2 * v + 1]] = 3;
    for (int64_t v = 0; v < n; v++)
        held[v] |= net->role[v] != 0;
    for (int64_t v = 0; v < n; v++) {
        alive[v] = 1;
        if ((deg[v] == 0 && held[v] != 3) || (!held[v] && deg[v] < 2)) {
            alive[v] = 0;
            queue[tail++] = v;
        }
    }
    while (head < tail) {
        int64_t v = queue[head++];
        for (int64_t k = off[v]; k < off[v + 1]; k++) {
            int64_t u = adj[k];
            if (!alive[u]) continue;
            deg[u]--;
            if ((deg[u] == 0 && held[u] != 3) || (!held[u] && deg[u] < 2)) {
                alive[u] = 0;
                queue[tail++] = u;
            }
        }
    }
    /* keep what a grip can reach */
    head = tail = 0;
    for (int64_t v = 0; v < n; v++)
        if (alive[v] && (net->role[v] & (NF_NODE_BOTTOM | NF_NODE_TOP))) {
            alive[v] = 2;
            queue[tail++] = v;
        }
    while (head < tail) {
        int64_t v = queue[head++];
        for (int64_t k = off[v]; k < off[v + 1]; k++) {
            int64_t u = adj[k];
            if (alive[u] == 1) {
                alive[u] = 2;
                queue[tail++] = u;
            }
        }
    }
    for (int64_t v = 0; v < n; v++)
        alive[v] = alive[v] == 2;
    /* the masters of a kept hanging node stay */
    for (int64_t v = 0; v < n; v++)
        if (alive[v] && net->master[2 * v] >= 0)
            alive[net->master[2 * v]] = alive[net->master[2 * v + 1]] = 1;
    free(held);
done:
    free(off);
    free(adj);
    free(deg);
    free(queue);
    return rc;
}

/* Copy the alive nodes and the strands between them into a new network. */
static int compact(const nf_network *full, const uint8_t *alive, nf_network **out) {
    const int dim = full->dim;
    int64_t *map = malloc((size_t)(full->n_nodes + 1) * sizeof *map);
    if (!map)
        return nf_error(NF_ENOMEM, "network: out of memory renumbering %lld nodes",
                        (long long)full->n_nodes);
    int64_t n = 0, m = 0;
    for (int64_t v = 0; v < full->n_nodes; v++)
        map[v] = alive[v] ? n++ : -1;
    for (int64_t s = 0; s < full->n_strands; s++)
        m += map[full->ends[2 * s]] >= 0 && map[full->ends[2 * s + 1]] >= 0;
    int rc = nf_network_create(dim, n, m, out);
    if (rc >= 0 && full->offset) rc = nf_network_offsets_alloc(*out);
    if (rc < 0) {
        nf_network_destroy(out);
        free(map);
        return rc;
    }
    nf_network *net = *out;
    for (int64_t v = 0; v < full->n_nodes; v++)
        if (map[v] >= 0) {
            for (int d = 0; d < dim; d++)
                net->X[dim * map[v] + d] = full->X[dim * v + d];
            net->role[map[v]] = full->role[v];
            if (full->master[2 * v] >= 0) {
                net->master[2 * map[v]] = map[full->master[2 * v]];
                net->master[2 * map[v] + 1] = map[full->master[2 * v + 1]];
            }
        }
    int64_t k = 0;
    net->n_notched = 0;
    for (int64_t s = 0; s < full->n_strands; s++) {
        int64_t a = map[full->ends[2 * s]], b = map[full->ends[2 * s + 1]];
        if (a < 0 || b < 0) continue;
        net->ends[2 * k] = a;
        net->ends[2 * k + 1] = b;
        net->broken[k] = full->broken[s];
        net->crossing[k] = full->crossing[s];
        net->level[k] = full->level[s];
        net->span[k] = full->span[s];
        net->weight[k] = full->weight[s];
        if (full->offset)
            for (int d = 0; d < dim; d++)
                net->offset[dim * k + d] = full->offset[dim * s + d];
        net->n_notched += full->broken[s] != 0;
        k++;
    }
    net->L0 = full->L0;
    net->h0 = full->h0;
    net->w0 = full->w0;
    net->t0 = full->t0;
    net->z_periodic = full->z_periodic;
    net->y_crack = full->y_crack;
    free(map);
    return NF_OK;
}

int nf_network_prune(nf_network **net) {
    const int64_t n = (*net)->n_nodes;
    uint8_t *alive = malloc((size_t)n + 1);
    if (!alive)
        return nf_error(NF_ENOMEM, "network: out of memory for %lld nodes", (long long)n);
    int rc = prune(*net, alive);
    int64_t n_alive = 0;
    for (int64_t v = 0; rc >= 0 && v < n; v++)
        n_alive += alive[v];
    if (rc >= 0 && n_alive < n) {
        nf_network *small = NULL;
        rc = compact(*net, alive, &small);
        if (rc >= 0) {
            nf_network_destroy(net);
            *net = small;
        }
    }
    free(alive);
    return rc;
}
