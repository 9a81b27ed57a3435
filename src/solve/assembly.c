/* assembly.c - energy, gradient and Hessian of a strand network
 * (assembly.h; methods.md §4).
 *
 * Two passes per evaluation: the strand laws are evaluated for every strand
 * in parallel (the m-FJC inversion is the expensive part), then the results
 * are scattered into the gradient and into the fixed CSC pattern serially
 * (the scatter is memory-bound and a serial pass needs no colouring).
 */
#include "netfrac/assembly.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "netfrac/status.h"
#ifdef _OPENMP
#include <omp.h>
#endif

int nf_system_threads(int64_t requested) {
    if (requested > 0) return (int)requested;
#ifdef _OPENMP
    return omp_get_num_procs();
#else
    return 1;
#endif
}

/* Below this many strands a parallel region costs more than it saves. */
#define PARALLEL_MIN_STRANDS 20000

/* Node adjacency (every pair of nodes met in one strand's terms, self
 * included), CSR. */
typedef struct adjacency {
    int64_t *p; /* size n_nodes+1 */
    int64_t *j; /* size p[n_nodes] */
} adjacency;

static int cmp_i64(const void *a, const void *b) {
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static int adjacency_build(const nf_system *sys, adjacency *adj) {
    const nf_network *net = sys->net;
    int64_t n = net->n_nodes;
    adj->p = calloc((size_t)n + 1, sizeof *adj->p);
    int64_t *fill = calloc((size_t)n, sizeof *fill);
    if (!adj->p || !fill) goto oom;
    for (int64_t i = 0; i < n; i++)
        adj->p[i + 1] = 1; /* self */
    for (int64_t s = 0; s < net->n_strands; s++) {
        int64_t t0 = sys->term_ptr[s], t1 = sys->term_ptr[s + 1];
        for (int64_t k = t0; k < t1; k++)
            adj->p[sys->term_node[k] + 1] += t1 - t0 - 1;
    }
    for (int64_t i = 0; i < n; i++)
        adj->p[i + 1] += adj->p[i];
    adj->j = malloc(((size_t)adj->p[n] + 1) * sizeof *adj->j);
    if (!adj->j) goto oom;
    for (int64_t i = 0; i < n; i++)
        adj->j[adj->p[i] + fill[i]++] = i;
    for (int64_t s = 0; s < net->n_strands; s++) {
        int64_t t0 = sys->term_ptr[s], t1 = sys->term_ptr[s + 1];
        for (int64_t k = t0; k < t1; k++)
            for (int64_t l = t0; l < t1; l++) {
                if (l == k) continue;
                int64_t a = sys->term_node[k];
                adj->j[adj->p[a] + fill[a]++] = sys->term_node[l];
            }
    }
    /* sort and drop repeats in place; p is rewritten compactly */
    int64_t w = 0;
    for (int64_t i = 0; i < n; i++) {
        int64_t lo = adj->p[i], hi = lo + fill[i];
        qsort(adj->j + lo, (size_t)(hi - lo), sizeof *adj->j, cmp_i64);
        adj->p[i] = w;
        for (int64_t k = lo; k < hi; k++)
            if (k == lo || adj->j[k] != adj->j[k - 1]) adj->j[w++] = adj->j[k];
    }
    adj->p[n] = w;
    free(fill);
    return NF_OK;
oom:
    free(fill);
    free(adj->p);
    adj->p = NULL;
    return nf_error(NF_ENOMEM, "out of memory building the node adjacency of %lld nodes",
                    (long long)n);
}

/* Position of row r in column c of the pattern (must exist). */
static int64_t find_slot(const nf_system *sys, int64_t r, int64_t c) {
    int64_t lo = sys->Ap[c], hi = sys->Ap[c + 1] - 1;
    while (lo <= hi) {
        int64_t mid = (lo + hi) / 2;
        if (sys->Ai[mid] == r) return mid;
        if (sys->Ai[mid] < r)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

static int64_t upper_slot(const nf_system *sys, int64_t a, int64_t b) {
    if (a < 0 || b < 0) return -1;
    return a <= b ? find_slot(sys, a, b) : find_slot(sys, b, a);
}

/* Expansion of node i over free (non-hanging) nodes: append (node, coef)
 * pairs scaled by c to out (at most cap entries); returns the new count or
 * -1 if the chain of masters is too deep or cyclic. */
#define MAX_EXPANSION 16 /* hanging chains of a 2:1 balanced tree stay far below */
static int expand(const nf_network *net, int64_t i, double c, int64_t *node, double *coef,
                  int count, int depth) {
    if (depth > 8) return -1;
    if (net->master[2 * i] < 0) {
        for (int k = 0; k < count; k++)
            if (node[k] == i) {
                coef[k] += c;
                return count;
            }
        if (count >= MAX_EXPANSION) return -1;
        node[count] = i, coef[count] = c;
        return count + 1;
    }
    count = expand(net, net->master[2 * i], 0.5 * c, node, coef, count, depth + 1);
    if (count < 0) return -1;
    return expand(net, net->master[2 * i + 1], 0.5 * c, node, coef, count, depth + 1);
}

/* Terms of every strand and the expansions of the hanging nodes. */
static int build_terms(nf_system *sys) {
    const nf_network *net = sys->net;
    const int64_t nS = net->n_strands;
    int64_t node[MAX_EXPANSION];
    double coef[MAX_EXPANSION];
    int64_t cap = 2 * nS + 1, nt = 0;
    sys->term_ptr = malloc(((size_t)nS + 1) * sizeof *sys->term_ptr);
    sys->term_node = malloc((size_t)cap * sizeof *sys->term_node);
    sys->term_coef = malloc((size_t)cap * sizeof *sys->term_coef);
    if (!sys->term_ptr || !sys->term_node || !sys->term_coef) goto oom;
    for (int64_t s = 0; s < nS; s++) {
        int c = expand(net, net->ends[2 * s], -1.0, node, coef, 0, 0);
        if (c >= 0) c = expand(net, net->ends[2 * s + 1], 1.0, node, coef, c, 0);
        if (c < 0)
            return nf_error(NF_EINTERNAL, "strand %lld: hanging-node chain too deep",
                            (long long)s);
        sys->term_ptr[s] = nt;
        if (nt + c > cap) {
            cap = 2 * cap + c;
            int64_t *tn = realloc(sys->term_node, (size_t)cap * sizeof *tn);
            if (!tn) goto oom;
            sys->term_node = tn;
            double *tc = realloc(sys->term_coef, (size_t)cap * sizeof *tc);
            if (!tc) goto oom;
            sys->term_coef = tc;
        }
        for (int k = 0; k < c; k++) {
            if (coef[k] == 0.0)
                continue; /* cancelled (cannot happen for a real strand) */
            sys->term_node[nt] = node[k], sys->term_coef[nt] = coef[k], nt++;
        }
    }
    sys->term_ptr[nS] = nt;
    /* hanging nodes */
    int64_t nh = 0;
    for (int64_t i = 0; i < net->n_nodes; i++)
        nh += net->master[2 * i] >= 0;
    sys->n_hanging = nh;
    sys->hang_node = malloc(((size_t)nh + 1) * sizeof *sys->hang_node);
    sys->hang_ptr = malloc(((size_t)nh + 1) * sizeof *sys->hang_ptr);
    sys->hang_master =
        malloc(((size_t)nh * MAX_EXPANSION + 1) * sizeof *sys->hang_master);
    sys->hang_coef = malloc(((size_t)nh * MAX_EXPANSION + 1) * sizeof *sys->hang_coef);
    if (!sys->hang_node || !sys->hang_ptr || !sys->hang_master || !sys->hang_coef)
        goto oom;
    int64_t h = 0, ne = 0;
    for (int64_t i = 0; i < net->n_nodes; i++) {
        if (net->master[2 * i] < 0) continue;
        int c = expand(net, i, 1.0, node, coef, 0, 0);
        if (c < 0)
            return nf_error(NF_EINTERNAL, "node %lld: hanging-node chain too deep",
                            (long long)i);
        sys->hang_node[h] = i;
        sys->hang_ptr[h] = ne;
        for (int k = 0; k < c; k++)
            sys->hang_master[ne] = node[k], sys->hang_coef[ne++] = coef[k];
        h++;
    }
    sys->hang_ptr[nh] = ne;
    return NF_OK;
oom:
    return nf_error(NF_ENOMEM, "out of memory building the strand terms");
}

int nf_system_create(const nf_network *net, const nf_strand *law, int threads,
                     nf_system **out) {
    *out = NULL;
    const int d = net->dim;
    nf_system *sys = calloc(1, sizeof *sys);
    adjacency adj = {0};
    int rc = NF_OK;
    if (!sys) return nf_error(NF_ENOMEM, "out of memory creating the system");
    sys->net = net;
    sys->law = law;
    sys->dim = d;
    sys->threads = threads > 0 ? threads : 1;
    sys->n_full = (int64_t)d * net->n_nodes;
    const int64_t nS = net->n_strands;
    sys->dof = malloc((size_t)sys->n_full * sizeof *sys->dof);
    sys->g = calloc((size_t)sys->n_full, sizeof *sys->g);
    sys->f_strand = calloc((size_t)nS + 1, sizeof *sys->f_strand);
    sys->L_strand = calloc((size_t)nS + 1, sizeof *sys->L_strand);
    sys->k_strand = calloc((size_t)nS + 1, sizeof *sys->k_strand);
    if (!sys->dof || !sys->g || !sys->f_strand || !sys->L_strand || !sys->k_strand)
        goto oom;
    if ((rc = build_terms(sys)) < 0) goto fail;

    /* dof map: x fixed on every grip and side; y (and z) fixed on bottom and
       top; hanging nodes follow their masters */
    int64_t nf = 0, ntop = 0;
    for (int64_t i = 0; i < net->n_nodes; i++) {
        uint8_t r = net->role[i];
        int hanging = net->master[2 * i] >= 0;
        for (int p = 0; p < d; p++) {
            int fixed = hanging || (p == 0 && r) ||
                        (p >= 1 && (r & (NF_NODE_BOTTOM | NF_NODE_TOP)));
            sys->dof[d * i + p] = fixed ? -1 : nf++;
        }
        if ((r & NF_NODE_TOP) && !hanging) ntop++;
    }
    sys->n_free = nf;
    sys->free_coord = malloc(((size_t)nf + 1) * sizeof *sys->free_coord);
    sys->top_y = malloc(((size_t)ntop + 1) * sizeof *sys->top_y);
    if (!sys->free_coord || !sys->top_y) goto oom;
    for (int64_t c = 0; c < sys->n_full; c++)
        if (sys->dof[c] >= 0) sys->free_coord[sys->dof[c]] = c;
    for (int64_t i = 0; i < net->n_nodes; i++)
        if ((net->role[i] & NF_NODE_TOP) && net->master[2 * i] < 0)
            sys->top_y[sys->n_top_y++] = d * i + 1;

    /* pattern: column c (node j, component q) holds the free rows r <= c of
       every neighbour node; node-major dof order keeps rows sorted */
    if ((rc = adjacency_build(sys, &adj)) < 0) goto fail;
    sys->Ap = calloc((size_t)nf + 1, sizeof *sys->Ap);
    if (!sys->Ap) goto oom;
    for (int pass = 0; pass < 2; pass++) {
        int64_t nnz = 0;
        for (int64_t j = 0; j < net->n_nodes; j++)
            for (int q = 0; q < d; q++) {
                int64_t c = sys->dof[d * j + q];
                if (c < 0) continue;
                if (pass == 1) sys->Ap[c] = nnz;
                for (int64_t k = adj.p[j]; k < adj.p[j + 1]; k++)
                    for (int p = 0; p < d; p++) {
                        int64_t r = sys->dof[d * adj.j[k] + p];
                        if (r < 0 || r > c) continue;
                        if (pass == 1) sys->Ai[nnz] = r;
                        nnz++;
                    }
            }
        if (pass == 0) {
            sys->nnz = nnz;
            sys->Ai = malloc(((size_t)nnz + 1) * sizeof *sys->Ai);
            sys->Ax = calloc((size_t)nnz + 1, sizeof *sys->Ax);
            if (!sys->Ai || !sys->Ax) goto oom;
        }
    }
    sys->Ap[nf] = sys->nnz;
    free(adj.p);
    free(adj.j);
    adj.p = adj.j = NULL;

    /* slots: for every term pair k <= l of a strand, its block entries */
    sys->slot_ptr = malloc(((size_t)nS + 1) * sizeof *sys->slot_ptr);
    if (!sys->slot_ptr) goto oom;
    int64_t nslot = 0;
    for (int64_t s = 0; s < nS; s++) {
        int64_t T = sys->term_ptr[s + 1] - sys->term_ptr[s];
        sys->slot_ptr[s] = nslot;
        nslot += T * d * (d + 1) / 2 + T * (T - 1) / 2 * d * d;
    }
    sys->slot_ptr[nS] = nslot;
    sys->slot = malloc(((size_t)nslot + 1) * sizeof *sys->slot);
    if (!sys->slot) goto oom;
    for (int64_t s = 0; s < nS; s++) {
        int64_t *sl = sys->slot + sys->slot_ptr[s];
        int64_t t0 = sys->term_ptr[s], t1 = sys->term_ptr[s + 1];
        int64_t m = 0;
        for (int64_t k = t0; k < t1; k++)
            for (int64_t l = k; l < t1; l++) {
                const int64_t *dk = sys->dof + d * sys->term_node[k];
                const int64_t *dl = sys->dof + d * sys->term_node[l];
                for (int p = 0; p < d; p++)
                    for (int q = (k == l ? p : 0); q < d; q++)
                        sl[m++] = upper_slot(sys, dk[p], dl[q]);
            }
    }
    *out = sys;
    return NF_OK;
oom:
    rc = nf_error(NF_ENOMEM, "out of memory assembling a system of %lld nodes",
                  (long long)net->n_nodes);
fail:
    free(adj.p);
    free(adj.j);
    nf_system_destroy(&sys);
    return rc;
}

void nf_system_destroy(nf_system **p) {
    if (!p || !*p) return;
    nf_system *s = *p;
    free(s->dof);
    free(s->free_coord);
    free(s->Ap);
    free(s->Ai);
    free(s->Ax);
    free(s->term_ptr);
    free(s->term_node);
    free(s->term_coef);
    free(s->slot_ptr);
    free(s->slot);
    free(s->hang_node);
    free(s->hang_ptr);
    free(s->hang_master);
    free(s->hang_coef);
    free(s->top_y);
    free(s->g);
    free(s->f_strand);
    free(s->L_strand);
    free(s->k_strand);
    free(s->springs);
    free(s);
    *p = NULL;
}

void nf_system_apply_grip(const nf_system *sys, double h, double *x) {
    const nf_network *net = sys->net;
    for (int64_t c = 0; c < sys->n_full; c++)
        if (sys->dof[c] < 0) x[c] = net->X[c];
    for (int64_t k = 0; k < sys->n_top_y; k++)
        x[sys->top_y[k]] += h - net->h0;
    nf_system_place_hanging(sys, x);
}

void nf_system_place_hanging(const nf_system *sys, double *x) {
    const int d = sys->dim;
    for (int64_t h = 0; h < sys->n_hanging; h++) {
        double *xh = x + d * sys->hang_node[h];
        for (int p = 0; p < d; p++)
            xh[p] = 0.0;
        for (int64_t e = sys->hang_ptr[h]; e < sys->hang_ptr[h + 1]; e++)
            for (int p = 0; p < d; p++)
                xh[p] += sys->hang_coef[e] * x[d * sys->hang_master[e] + p];
    }
}

/* Force, stiffness and energy of strand s at length L: m in series, w in
 * parallel, F(L) = w f(L/m), K = (w/m) f'(L/m), U = w m u(L/m)
 * (methods.md §5). */
static inline void strand_law(const nf_system *sys, int64_t s, double L, double *f,
                              double *k, double *u) {
    const double m = sys->net->span[s], w = sys->net->weight[s];
    if (m == 1.0 && w == 1.0) {
        nf_strand_eval(sys->law, L, f, k, u);
        return;
    }
    double fm, km, um;
    nf_strand_eval(sys->law, L / m, &fm, &km, &um);
    if (f) *f = w * fm;
    if (k) *k = (w / m) * km;
    if (u) *u = w * m * um;
}

int nf_system_springs_on(nf_system *sys, int64_t n, const int64_t *strand,
                         const double *k, const double *rest) {
    const nf_network *net = sys->net;
    if (n < 1 || !strand || !k || !rest)
        return nf_error(NF_EINVAL, "artificial springs: %lld springs (expected >= 1)",
                        (long long)n);
    for (int64_t q = 0; q < n; q++) {
        int64_t s = strand[q];
        if (s < 0 || s >= net->n_strands)
            return nf_error(
                NF_EINVAL,
                "artificial spring %lld: strand %lld out of range (the network "
                "has %lld strands)",
                (long long)q, (long long)s, (long long)net->n_strands);
        if (sys->term_ptr[s + 1] - sys->term_ptr[s] < 2)
            return nf_error(NF_EINVAL,
                            "artificial spring %lld on strand %lld: the strand joins a "
                            "node to itself",
                            (long long)q, (long long)s);
        if (!(k[q] > 0) || !(rest[q] > 0) || !isfinite(k[q]) || !isfinite(rest[q]))
            return nf_error(NF_EINVAL,
                            "artificial spring %lld on strand %lld: k = %g, rest = %g "
                            "(expected k > 0, rest > 0)",
                            (long long)q, (long long)s, k[q], rest[q]);
    }
    if (n > sys->spring_cap) {
        nf_spring *a = realloc(sys->springs, (size_t)n * sizeof *a);
        if (!a)
            return nf_error(NF_ENOMEM, "out of memory for %lld artificial springs",
                            (long long)n);
        sys->springs = a;
        sys->spring_cap = n;
    }
    for (int64_t q = 0; q < n; q++) {
        nf_spring *sp = sys->springs + q;
        sp->strand = strand[q];
        sp->k = k[q], sp->rest = rest[q];
        sp->L = sp->f = 0.0;
    }
    sys->n_springs = n;
    return NF_OK;
}

void nf_system_spring_rest(nf_system *sys, int64_t q, double rest) {
    if (q >= 0 && q < sys->n_springs) sys->springs[q].rest = rest;
}

void nf_system_springs_off(nf_system *sys) {
    sys->n_springs = 0;
}

/* Unit vector n and length L of strand s at x: Delta = sum_k a_k x_k + o_s
 * (o_s the strand's periodic offset, network.h). */
static inline double strand_vector(const nf_system *sys, const double *x, int64_t s,
                                   double *n) {
    const int d = sys->dim;
    for (int p = 0; p < d; p++)
        n[p] = 0.0;
    for (int64_t k = sys->term_ptr[s]; k < sys->term_ptr[s + 1]; k++) {
        const double *xk = x + d * sys->term_node[k];
        for (int p = 0; p < d; p++)
            n[p] += sys->term_coef[k] * xk[p];
    }
    if (sys->net->offset)
        for (int p = 0; p < d; p++)
            n[p] += sys->net->offset[d * s + p];
    double L2 = 0;
    for (int p = 0; p < d; p++)
        L2 += n[p] * n[p];
    double L = sqrt(L2);
    for (int p = 0; p < d; p++)
        n[p] /= L;
    return L;
}

double nf_system_strand_eval(const nf_system *sys, const double *x, int64_t s, double *n,
                             double *f, double *k, double *u) {
    double L = strand_vector(sys, x, s, n);
    strand_law(sys, s, L, f, k, u);
    return L;
}

void nf_system_strand_block(int d, const double *n, double L, double f, double k,
                            double B[3][3]) {
    double t = f / L;
    for (int p = 0; p < d; p++)
        for (int q = 0; q < d; q++)
            B[p][q] =
                (k - t) * n[p] * n[q] + (p == q ? t : 0.0); /* k nn' + f/L (I-nn') */
}

/* Add tension f and stiffness k of a force law on the geometry of strand s
 * (length L, direction n) to the gradient and/or the Hessian: a strand, or
 * an artificial spring on its terms and slots. */
static void scatter(nf_system *sys, int64_t s, int what, double f, double k, double L,
                    const double *n) {
    const int d = sys->dim;
    const int64_t t0 = sys->term_ptr[s], t1 = sys->term_ptr[s + 1];
    if (what & NF_EVAL_GRADIENT)
        for (int64_t a = t0; a < t1; a++) {
            double *ga = sys->g + d * sys->term_node[a];
            for (int p = 0; p < d; p++)
                ga[p] += sys->term_coef[a] * f * n[p]; /* a_k f n */
        }
    if (!(what & NF_EVAL_HESSIAN)) return;
    double B[3][3];
    nf_system_strand_block(d, n, L, (what & NF_EVAL_CONVEX) && f < 0.0 ? 0.0 : f, k, B);
    const int64_t *sl = sys->slot + sys->slot_ptr[s];
    int64_t m = 0;
    for (int64_t a = t0; a < t1; a++)
        for (int64_t b = a; b < t1; b++) {
            double c = sys->term_coef[a] * sys->term_coef[b]; /* a_k a_l B */
            for (int p = 0; p < d; p++)
                for (int q = (a == b ? p : 0); q < d; q++, m++)
                    if (sl[m] >= 0) sys->Ax[sl[m]] += c * B[p][q];
        }
}

void nf_system_eval(nf_system *sys, const double *x, int what, double *U) {
    const nf_network *net = sys->net;
    const int64_t nS = net->n_strands;
    double energy = 0.0;
    int need_f = what & (NF_EVAL_GRADIENT | NF_EVAL_HESSIAN);
    int need_k = what & NF_EVAL_HESSIAN;

    /* pass 1: laws, in parallel */
#pragma omp parallel for schedule(static) reduction(+ : energy) num_threads(sys->threads) \
    if (sys->threads > 1 && net->n_strands > PARALLEL_MIN_STRANDS)
    for (int64_t s = 0; s < nS; s++) {
        if (net->broken[s]) {
            sys->f_strand[s] = 0.0;
            continue;
        }
        double n[3];
        double f, k, u;
        double L = nf_system_strand_eval(sys, x, s, n, need_f ? &f : NULL,
                                         need_k ? &k : NULL, &u);
        energy += u;
        if (need_f) sys->f_strand[s] = f;
        if (need_k) sys->k_strand[s] = k;
        sys->L_strand[s] = L;
    }
    for (int64_t q = 0; q < sys->n_springs; q++) { /* u = k/2 (L - rest)^2 */
        nf_spring *sp = sys->springs + q;
        double n[3];
        double L = strand_vector(sys, x, sp->strand, n), e = L - sp->rest;
        energy += 0.5 * sp->k * e * e;
        sp->L = L;
        sp->f = sp->k * e;
    }
    if (U) *U = energy;
    if (!need_f) return;

    /* pass 2: scatter */
    if (what & NF_EVAL_GRADIENT) memset(sys->g, 0, (size_t)sys->n_full * sizeof *sys->g);
    if (what & NF_EVAL_HESSIAN) memset(sys->Ax, 0, (size_t)sys->nnz * sizeof *sys->Ax);
    for (int64_t s = 0; s < nS; s++) {
        if (net->broken[s]) continue;
        double n[3];
        double L = strand_vector(sys, x, s, n);
        scatter(sys, s, what, sys->f_strand[s], sys->k_strand[s], L, n);
    }
    for (int64_t q = 0; q < sys->n_springs; q++) {
        const nf_spring *sp = sys->springs + q;
        double n[3];
        double L = strand_vector(sys, x, sp->strand, n);
        scatter(sys, sp->strand, what, sp->f, sp->k, L, n);
    }
}

/* End-to-end vector v (size dim) of strand s at x + t dx (dx over the free
 * coordinates), offset included; returns its length. */
static inline double strand_vector_along(const nf_system *sys, const double *x,
                                         const double *dx, double t, int64_t s,
                                         double *v) {
    const nf_network *net = sys->net;
    const int d = sys->dim;
    for (int p = 0; p < d; p++)
        v[p] = net->offset ? net->offset[d * s + p] : 0.0;
    for (int64_t k = sys->term_ptr[s]; k < sys->term_ptr[s + 1]; k++) {
        const int64_t *dk = sys->dof + d * sys->term_node[k];
        const double *xk = x + d * sys->term_node[k];
        for (int p = 0; p < d; p++)
            v[p] += sys->term_coef[k] * (xk[p] + (dk[p] >= 0 ? t * dx[dk[p]] : 0.0));
    }
    double L2 = 0;
    for (int p = 0; p < d; p++)
        L2 += v[p] * v[p];
    return sqrt(L2);
}

double nf_system_energy_along(const nf_system *sys, const double *x, const double *dx,
                              double t) {
    const nf_network *net = sys->net;
    double energy = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : energy) num_threads(sys->threads) \
    if (sys->threads > 1 && net->n_strands > PARALLEL_MIN_STRANDS)
    for (int64_t s = 0; s < net->n_strands; s++) {
        if (net->broken[s]) continue;
        double v[3], u;
        strand_law(sys, s, strand_vector_along(sys, x, dx, t, s, v), NULL, NULL, &u);
        energy += u;
    }
    for (int64_t q = 0; q < sys->n_springs; q++) {
        const nf_spring *sp = sys->springs + q;
        double v[3];
        double e = strand_vector_along(sys, x, dx, t, sp->strand, v) - sp->rest;
        energy += 0.5 * sp->k * e * e;
    }
    return energy;
}

double nf_system_strand_step(const nf_system *sys, int64_t s, const double *dx) {
    const int d = sys->dim;
    double v[3] = {0.0, 0.0, 0.0}, v2 = 0.0;
    for (int64_t k = sys->term_ptr[s]; k < sys->term_ptr[s + 1]; k++) {
        const int64_t *dk = sys->dof + d * sys->term_node[k];
        for (int p = 0; p < d; p++)
            if (dk[p] >= 0) v[p] += sys->term_coef[k] * dx[dk[p]];
    }
    for (int p = 0; p < d; p++)
        v2 += v[p] * v[p];
    return sqrt(v2) / sys->net->span[s];
}

double nf_system_strand_step_max(const nf_system *sys, const double *dx) {
    const nf_network *net = sys->net;
    double worst = 0.0;
    for (int64_t s = 0; s < net->n_strands; s++) {
        if (net->broken[s]) continue;
        worst = fmax(worst, nf_system_strand_step(sys, s, dx));
    }
    return worst / net->L0; /* max |dv| / (m L0) */
}

double nf_system_grip_force(const nf_system *sys) {
    double F = 0.0;
    for (int64_t k = 0; k < sys->n_top_y; k++)
        F += sys->g[sys->top_y[k]];
    return F;
}

double nf_system_stretch_max(const nf_system *sys, int64_t *which, double *coarse_max) {
    const nf_network *net = sys->net;
    nf_strand_info info;
    nf_strand_get_info(sys->law, &info);
    double best = 0.0, cbest = 0.0;
    int64_t arg = -1;
    for (int64_t s = 0; s < net->n_strands; s++) {
        if (net->broken[s]) continue;
        double r = sys->L_strand[s] / (net->span[s] * info.L_f);
        if (net->level[s] == 0) {
            if (r > best) {
                best = r;
                arg = s;
            }
        } else if (r > cbest) {
            cbest = r;
        }
    }
    if (which) *which = arg;
    if (coarse_max) *coarse_max = cbest;
    return best;
}
